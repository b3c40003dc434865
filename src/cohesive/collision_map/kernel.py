"""Evaluation kernels of a collision map (numba; callable from other kernels).

``data`` is the tuple :attr:`cohesive.collision_map.CollisionMap.data`:
``(meta, strip, boundary, zero)`` with ``meta`` = float64
[ln g_min, ln g_max, ln beta_min, ln beta_max, ln beta_end, u_max, band] and each
of ``strip``, ``boundary``, ``zero`` a tree ``(nodes, split, box, coef)``
(:mod:`cohesive.collision_map.chebyshev`):

* ``boundary``: ln g_s(ln beta), the sticking boundary, on
  [ln beta_min, ln beta_end]; beyond ln beta_end every pair in the domain sticks;
* ``strip``: the separated side in (ln beta, u), u = sqrt(ln g_s - band - ln g)
  (a pair with ln g >= ln g_s - band counts as stuck),
  outputs ln(J/g), ln(J_comp/g), e, ln t_col, ln x_max, ln delta_max;
* ``zero``: the line g = 0 over ln beta, outputs ln e_m, ln t_col, ln x_max,
  ln delta_max (e_m(beta) is the e of this line).

Units as in :func:`cohesive.integrator.collide_scaled`: impulses in m* v0,
time in delta_H/v0, x_max = sqrt(a_max/a_H), delta_max in delta_H.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.collision_map.chebyshev import eval_output, eval_patch, eval_tree, find_patch
from cohesive.physics import hertz, scaling

#: status of a point outside the map's domain
STATUS_OUTSIDE = -10.0
STATUS_SEPARATED = 0.0
STATUS_STUCK = 1.0


@njit(cache=True)
def in_domain_scaled(meta, g, beta):
    """True when (g, beta) lies in the map's domain (g = 0 is inside for beta in range)."""
    if not (beta > 0.0 and math.isfinite(beta) and g >= 0.0 and math.isfinite(g)):
        return False
    X = math.log(beta)
    if X < meta[2] or X > meta[3]:
        return False
    if g == 0.0:
        return True
    L = math.log(g)
    return meta[0] <= L <= meta[1]


@njit(cache=True)
def map_scaled(data, g, beta):
    """One collision from the map in scaled variables.

    Returns
    -------
    tuple
        (status, J, J_comp, e, t_col, x_max, delta_max, e_m), all float: status
        0 separated, 1 stuck, -10 outside the domain (then every other value is
        NaN).  A stuck pair has J = t_col = inf, e = 0 and J_comp = x_max =
        delta_max = NaN (not represented: docs/collision_map.md).
    """
    meta, strip, bnd, zero = data
    nan = math.nan
    if not in_domain_scaled(meta, g, beta):
        return (STATUS_OUTSIDE, nan, nan, nan, nan, nan, nan, nan)
    X = math.log(beta)
    pz = find_patch(zero[0], zero[1], X, 0.0)
    e_m = math.exp(eval_output(zero[3], zero[2], pz, 0, X, 0.0))
    if g == 0.0:
        t = math.exp(eval_output(zero[3], zero[2], pz, 1, X, 0.0))
        xm = math.exp(eval_output(zero[3], zero[2], pz, 2, X, 0.0))
        dm = math.exp(eval_output(zero[3], zero[2], pz, 3, X, 0.0))
        return (STATUS_SEPARATED, 0.0, 0.0, e_m, t, xm, dm, e_m)
    L = math.log(g)
    if X >= meta[4]:
        return (STATUS_STUCK, math.inf, nan, 0.0, math.inf, nan, nan, e_m)
    B = eval_tree(bnd[0], bnd[1], bnd[2], bnd[3], 0, X, 0.0) - meta[6]
    if L >= B:
        return (STATUS_STUCK, math.inf, nan, 0.0, math.inf, nan, nan, e_m)
    u = math.sqrt(B - L)
    p = find_patch(strip[0], strip[1], X, u)
    if p < 0:
        return (STATUS_OUTSIDE, nan, nan, nan, nan, nan, nan, nan)
    v = np.empty(6)
    eval_patch(strip[3], strip[2], p, X, u, 0, 6, v)
    return (STATUS_SEPARATED, g * math.exp(v[0]), g * math.exp(v[1]), v[2], math.exp(v[3]), math.exp(v[4]),
            math.exp(v[5]), e_m)


@njit(cache=True)
def map_collide(data, R, m, E, gamma, A, v0):
    """One collision from the map in SI units (the map's analogue of
    :func:`cohesive.integrator.collide_kernel`; inputs assumed valid).

    ``data`` is :attr:`CollisionMap.data`; R*, m*, E*, gamma, A, v0 in SI units as for
    :func:`cohesive.integrator.collide_kernel`.

    Returns
    -------
    tuple
        (J_c, J_c_comp, J_c_rec [kg m/s], e, e_m [-], t_col [s], a_max,
        delta_max [m], stuck (0/1), status); status -10 outside the domain.
    """
    d_H = hertz.max_overlap(R, m, E, v0)
    g = scaling.adhesion_parameter(R, m, E, gamma, v0)
    beta = scaling.damping_parameter(R, m, E, A, v0)
    st, J, Jc, e, t, xm, dm, e_m = map_scaled(data, g, beta)
    p = m * v0
    a_H = math.sqrt(R * d_H)
    stuck = 1.0 if st == STATUS_STUCK else 0.0
    return (J * p, Jc * p, (J - Jc) * p if st == STATUS_SEPARATED else J, e, e_m, t * d_H / v0,
            xm * xm * a_H, dm * d_H, stuck, st)
