"""Evaluation kernels of a collision map (numba; callable from other kernels).

``data`` is the tuple :attr:`cohesive.collision_map.CollisionMap.data`:
``(meta, strip, boundary, zero, comp, trans, over)`` with ``meta`` = float64
[ln g_min, ln g_max, ln beta_min, ln beta_max, ln beta_end, u_max, band,
ln beta_comp, w_min, w_max] and each
of ``strip``, ``boundary``, ``zero``, ``comp``, ``trans``, ``over`` a tree ``(nodes, split, box, coef,
grid, gbox)`` (:mod:`cohesive.collision_map.chebyshev`, the index grid of
:mod:`cohesive.collision_map.index`):

* ``boundary``: ln g_s(ln beta), the sticking boundary, on
  [ln beta_min, ln beta_end]; beyond ln beta_end every pair in the domain sticks;
* ``strip``: the separated side in (ln beta, u), u = sqrt(ln g_s - band - ln g)
  (a pair with ln g >= ln g_s - band counts as stuck),
  outputs ln(J/g), ln(J_comp/g), e, ln t_col, ln x_max, ln delta_max;
* ``zero``: the line g = 0 over ln beta, outputs ln e_m, ln t_col, ln x_max,
  ln delta_max (e_m(beta) is the e of this line);
* ``comp``: the compression phase over the stuck side in (ln beta, ln g)
  for ln beta <= ln beta_comp, outputs ln x_max, ln delta_max (smooth across the boundary: the
  compression does not know the outcome);
* ``trans``: ln g_t(ln beta), the creep transition, on [ln beta_comp, ln beta_max]:
  a stuck pair with ln g >= ln g_t - exp(w_min) creeps into the JKR
  equilibrium, x_max = x_eq = (3g/2)^(1/3) and delta_max = g x_eq/2 exactly;
* ``over``: the overshooting stuck side below it in (ln beta, w),
  w = ln d + d >= w_min with d = ln g_t - ln g, outputs ln x_max, ln delta_max.

Units as in :func:`cohesive.integrator.collide_scaled`: impulses in m* v0,
time in delta_H/v0, x_max = sqrt(a_max/a_H), delta_max in delta_H.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.collision_map.chebyshev import borrowed, find_leaf, line_values, patch_values, scratch

#: status of a point outside the map's domain
STATUS_OUTSIDE = -10.0
STATUS_SEPARATED = 0.0
STATUS_STUCK = 1.0
#: 4 pi and 15/16 of g and delta_H (:mod:`cohesive.physics.scaling`, :mod:`cohesive.physics.hertz`)
_FOUR_PI = 4.0 * math.pi
_HERTZ = 15.0 / 16.0
#: ln(3/2) and ln(1/2) of the JKR equilibrium x_eq^3 = 3g/2, delta_eq/delta_H = x_eq^4 - g x_eq = g x_eq/2
_LN_THREE_HALVES = math.log(1.5)
_LN_HALF = math.log(0.5)


@njit(cache=True)
def in_domain_scaled(meta, g, beta):
    """True when (g, beta) lies in the map's domain (g = 0 is inside for beta in range)."""
    if not (beta > 0.0 and math.isfinite(beta) and g >= 0.0 and math.isfinite(g)):
        return False
    return _in_domain_log(meta, math.log(beta), g == 0.0, math.log(g) if g > 0.0 else 0.0)


@njit(cache=True, inline="always")
def _in_domain_log(meta, X, g_zero, L):
    """The domain test on X = ln beta and L = ln g (``g_zero``: g = 0, L unused)."""
    if not (meta[2] <= X <= meta[3]):
        return False
    return g_zero or meta[0] <= L <= meta[1]


@njit(cache=True, inline="always")
def _tree_values(tree, x, y, k0, k1, out):
    """Outputs k0..k1-1 of a tree at (x, y) into ``out``; False in an empty patch."""
    nodes, split, box, coef, grid, gbox = tree
    p = find_leaf(nodes, split, grid, gbox, x, y)
    if p < 0:
        return False
    if coef.shape[3] == 1:
        line_values(coef, box, p, x, k0, k1, out)
    else:
        patch_values(coef, box, p, x, y, k0, k1, out)
    return True


@njit(cache=True, inline="always")
def _stuck_compression(meta, comp, trans, over, X, L, v):
    """ln x_max, ln delta_max of a stuck pair into v[5], v[6]; False where the map has none.

    Up to ln beta_comp the ``comp`` tree in (X, L); beyond it the creep
    transition decides: within ~exp(w_min) of ln g_t or above it the pair
    creeps into the equilibrium (closed form), below it ``over`` in
    (X, w = ln d + d), d = ln g_t - ln g.
    """
    if X <= meta[7]:
        return _tree_values(comp, X, L, 0, 2, v[5:])
    if not _tree_values(trans, X, 0.0, 0, 1, v[5:]):
        return False
    d = v[5] - L  # ln g_t - ln g
    if d > 0.0:
        w = math.log(d) + d
        if w >= meta[8]:
            return _tree_values(over, X, w, 0, 2, v[5:])
    # jkr.scaled_equilibrium and jkr.scaled_overlap at x_eq, in logarithms (no powers in this kernel)
    v[5] = (_LN_THREE_HALVES + L) / 3.0  # ln x_eq
    v[6] = _LN_HALF + L + v[5]  # ln delta_eq = ln(x_eq^4 - g x_eq) = ln(g x_eq / 2)
    return True


@njit(cache=True, inline="always")
def map_log(data, X, g_zero, L, v, n_strip=6):
    """The map at X = ln beta and L = ln g in stored (logarithmic) form.

    Parameters
    ----------
    data : tuple
        :attr:`CollisionMap.data`.
    X, L : float
        ln beta and ln g (L unused when ``g_zero``).
    g_zero : bool
        g = 0 (the gamma = 0 line).
    n_strip : int
        Separated-side outputs evaluated: 6 (all) or 3 (ln(J/g), ln(J_comp/g),
        e: what an impulse needs; then v[4:7] and the stuck side's
        compression outputs are left undefined).
    v : ndarray
        float64 buffer of >= 7 elements, filled with v[0] = ln e_m and
        v[1:7] = ln(J/g), ln(J_comp/g), e, ln t_col, ln x_max, ln delta_max
        (separated; g = 0: J = J_comp = 0 as ln = -inf, e = e_m); stuck:
        ln x_max, ln delta_max in v[5], v[6] from the compression tree (NaN
        outside it; beyond ln beta_comp from ``over`` or the equilibrium),
        v[1] = v[4] = inf, v[3] = 0, v[2] = NaN (J_comp is not represented on
        the stuck side).

    Returns
    -------
    float
        The status: 0 separated, 1 stuck, -10 outside (v undefined).
    """
    meta, strip, bnd, zero, comp, trans, over = borrowed(data)
    if not _in_domain_log(meta, X, g_zero, L):
        return STATUS_OUTSIDE
    if g_zero:
        _tree_values(zero, X, 0.0, 0, 4, v[3:])
        v[0] = v[3]
        v[1] = -math.inf
        v[2] = -math.inf
        v[3] = math.exp(v[0])
        return STATUS_SEPARATED
    _tree_values(zero, X, 0.0, 0, 1, v)
    B = -math.inf  # beyond the boundary's end every pair of the domain sticks
    if X < meta[4]:
        _tree_values(bnd, X, 0.0, 0, 1, v[1:])
        B = v[1] - meta[6]
    if L >= B:
        v[1] = math.inf
        v[2] = math.nan  # J_comp: not represented on the stuck side
        v[3] = 0.0
        v[4] = math.inf
        if n_strip < 6 or not _stuck_compression(meta, comp, trans, over, X, L, v):
            v[5] = math.nan
            v[6] = math.nan
        return STATUS_STUCK
    if not _tree_values(strip, X, math.sqrt(B - L), 0, n_strip, v[1:]):
        return STATUS_OUTSIDE
    return STATUS_SEPARATED


@njit(cache=True, inline="always")
def map_scaled(data, g, beta):
    """One collision from the map in scaled variables.

    Returns
    -------
    tuple
        (status, J, J_comp, e, t_col, x_max, delta_max, e_m), all float: status
        0 separated, 1 stuck, -10 outside the domain (then every other value is
        NaN).  A stuck pair has J = t_col = inf, e = 0, J_comp = NaN and
        x_max, delta_max from the stuck side's trees or the equilibrium
        (docs/collision_map.md).
    """
    nan = math.nan
    if not (beta > 0.0 and math.isfinite(beta) and g >= 0.0 and math.isfinite(g)):
        return (STATUS_OUTSIDE, nan, nan, nan, nan, nan, nan, nan)
    v = scratch(8)
    st = map_log(data, math.log(beta), g == 0.0, math.log(g) if g > 0.0 else 0.0, v)
    if st == STATUS_OUTSIDE:
        return (STATUS_OUTSIDE, nan, nan, nan, nan, nan, nan, nan)
    return (st, g * math.exp(v[1]), g * math.exp(v[2]), v[3], math.exp(v[4]), math.exp(v[5]), math.exp(v[6]),
            math.exp(v[0]))


@njit(cache=True, inline="always")
def _log_inputs(R, m, E, gamma, v0):
    """(sqrt R*, ln delta_H, g = 0, ln g) of SI inputs: two logarithms, no powers."""
    sR = math.sqrt(R)
    ln_d = 0.4 * math.log(_HERTZ * m * v0 * v0 / (E * sR))  # ln delta_H
    g_zero = gamma == 0.0
    L = 0.0 if g_zero else 0.5 * math.log(_FOUR_PI * gamma * sR / E) - 0.75 * ln_d
    return sR, ln_d, g_zero, L


@njit(cache=True, inline="always")
def _si_lookup(data, R, m, E, gamma, A, v0, v, n_strip):
    """The map's stored values of SI inputs into ``v``: (status, sqrt R*, ln delta_H, g = 0, ln g).

    A = 0 or v0 = 0 (beta = 0) is outside the domain without a test of its
    own: ln beta is then -inf or NaN, which the domain test rejects.  (A
    branch around the inlined :func:`map_log` made the whole evaluation
    ~1.4x slower: measured, docs/collision_map.md section 2.)
    """
    sR, ln_d, g_zero, L = _log_inputs(R, m, E, gamma, v0)
    st = map_log(data, math.log(A * v0) - ln_d, g_zero, L, v, n_strip)
    return st, sR, ln_d, g_zero, L


@njit(cache=True, inline="always")
def map_impulse(data, R, m, E, gamma, A, v0):
    """The impulse outputs of one collision from the map, SI units (what a scene needs).

    As :func:`map_collide` but only the outputs an impulse model needs, at
    about half the cost (three of the six separated-side series, no
    compression outputs on the stuck side, four exponentials fewer).

    Returns
    -------
    tuple
        (e_m, J_c, J_c_comp [kg m/s], e [-], stuck (0/1), status); a stuck pair
        has J_c = inf, J_c_comp = NaN, e = 0; status -10 outside the domain
        (every other value NaN); a stuck pair has J_c_comp = NaN and a_max,
        delta_max from the stuck side's compression tree.
    """
    nan = math.nan
    v = scratch(8)  # in this frame: a stack buffer lives only as long as its caller
    st, sR, ln_d, g_zero, L = _si_lookup(data, R, m, E, gamma, A, v0, v, 3)
    if st == STATUS_OUTSIDE:
        return (nan, nan, nan, nan, nan, STATUS_OUTSIDE)
    e_m = math.exp(v[0])
    if g_zero:
        return (e_m, 0.0, 0.0, e_m, 0.0, STATUS_SEPARATED)
    if st == STATUS_STUCK:
        return (e_m, math.inf, nan, 0.0, 1.0, STATUS_STUCK)
    p = m * v0
    return (e_m, math.exp(L + v[1]) * p, math.exp(L + v[2]) * p, v[3], 0.0, STATUS_SEPARATED)


@njit(cache=True, inline="always")
def map_collide(data, R, m, E, gamma, A, v0):
    """One collision from the map in SI units (the map's analogue of
    :func:`cohesive.integrator.collide_kernel`; inputs assumed valid).

    ``data`` is :attr:`CollisionMap.data`; R*, m*, E*, gamma, A, v0 in SI units as for
    :func:`cohesive.integrator.collide_kernel`.  g and beta are formed as
    logarithms (ln delta_H, ln beta, ln g: three logarithms, no powers).

    Returns
    -------
    tuple
        (J_c, J_c_comp, J_c_rec [kg m/s], e, e_m [-], t_col [s], a_max,
        delta_max [m], stuck (0/1), status); status -10 outside the domain
        (every other value NaN); a stuck pair has J_c_comp = NaN and a_max,
        delta_max from the stuck side's compression tree.
    """
    nan = math.nan
    v = scratch(8)  # in this frame: a stack buffer lives only as long as its caller
    st, sR, ln_d, g_zero, L = _si_lookup(data, R, m, E, gamma, A, v0, v, 6)
    if st == STATUS_OUTSIDE:
        return (nan, nan, nan, nan, nan, nan, nan, nan, nan, STATUS_OUTSIDE)
    p = m * v0
    e_m = math.exp(v[0])
    t = math.exp(v[4] + ln_d) / v0
    a = math.exp(2.0 * v[5] + 0.5 * ln_d) * sR
    d = math.exp(v[6] + ln_d)
    if g_zero:
        return (0.0, 0.0, 0.0, e_m, e_m, t, a, d, 0.0, STATUS_SEPARATED)
    if st == STATUS_STUCK:
        return (math.inf, nan, math.inf, 0.0, e_m, math.inf, a, d, 1.0, STATUS_STUCK)
    J_comp = math.exp(L + v[2]) * p
    J = math.exp(L + v[1]) * p
    return (J, J_comp, J - J_comp, v[3], e_m, t, a, d, 0.0, STATUS_SEPARATED)
