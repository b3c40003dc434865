"""Numba kernels of the soft-sphere collision integrator.

The collision is integrated in the Hertz-scaled variables of
:mod:`cohesive.physics.scaling`: overlap in delta_H, velocity in v0, time in
delta_H/v0, force in F_H, impulse in m* v0, and x = sqrt(a/a_H).  Two
parameters remain: the adhesion g and the damping beta.

Formulations
------------
``default``: a change of independent variable, dt = (d delta/dx) ds, so that
dx/ds = w (= d delta/dt / v0).  With the polynomial JKR relations of
:mod:`cohesive.physics.jkr` the equations of motion become

    dx/ds = w
    dw/ds = -(5/4) [F_el(x) S(x) + beta F_el'(x) w],  S(x) = d delta/dx = 4x^3 - g
    dt/ds = S(x)
    dj/ds = (15/8) x^3 S(x)               (J_c / (m* v0) = g j)
    dJ_el/ds = (5/4) F_el(x) S(x)

a polynomial vector field: smooth at contact start even for gamma = 0
(where delta(t) has a t^(3/2) singularity in time), no Newton solve for the
contact radius, and regular at the end of the stable branch, where da/dt
diverges in time.  It is integrated with the embedded Dormand-Prince
8(5,3) pair with step-size control; events (maximum compression w = 0, the
break point x = x_b) are located by safeguarded Newton iteration on the
step length, so the last step ends exactly on the break point.

``rk4`` and ``paper``: classical RK4 in time on (delta, w) with the contact
radius from the overlap by Newton's method (as the paper does); fixed step
h = t_H/N (``rk4``) or the paper's h = t_est/10^4 with Eq. 29's estimate.
The end of contact is located inside the last step the same way.

State layout (both): y = [q, w, t, j, J_el] with q = x (default) or
q = delta (time-stepping methods).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.physics import hertz, jkr, scaling
from cohesive.integrator._tableau import B as _B
from cohesive.integrator._tableau import E3 as _E3
from cohesive.integrator._tableau import E5 as _E5
from cohesive.integrator._tableau import A_COL as _A_COL
from cohesive.integrator._tableau import A_PTR as _A_PTR
from cohesive.integrator._tableau import A_VAL as _A_VAL
from cohesive.integrator._tableau import B_COL as _B_COL
from cohesive.integrator._tableau import E_COL as _E_COL
from cohesive.integrator._tableau import N_STAGES

METHOD_DEFAULT = 0
METHOD_RK4 = 1
METHOD_PAPER = 2
METHODS = {"default": METHOD_DEFAULT, "rk4": METHOD_RK4, "paper": METHOD_PAPER}

STATUS_SEPARATED = 0
STATUS_STUCK = 1
STATUS_MAX_STEPS = -1
STATUS_NONFINITE = -2
STATUS_UNSTABLE = -3
STATUS_MESSAGES = {
    STATUS_SEPARATED: "the pair separated at the break point",
    STATUS_STUCK: "the pair turned back inside the adhesive well: stuck",
    STATUS_MAX_STEPS: "step cap reached before the contact ended",
    STATUS_NONFINITE: "the state became non-finite",
    STATUS_UNSTABLE: "the energy increased: the step is beyond the method's stability limit",
}

NSTATE = 5
#: scaled step of the paper's recipe, (t_est / 10^4) / (delta_H / v0)
PAPER_SCALED_STEP = hertz.PAPER_TIME_ESTIMATE_PREFACTOR / (15.0 / 16.0) ** 0.4 / 1.0e4
#: t_H in units of delta_H/v0
SCALED_HERTZ_TIME = hertz.HERTZ_TIME_FACTOR

_SAFETY = 0.9
_MIN_FACTOR = 0.2
_MAX_FACTOR = 10.0
_ERR_EXP = -1.0 / 8.0
_ERR_EXP_STIFF = -1.0 / 6.0  # Radau IIA is order 5
#: step attempts after which the default method switches to Radau IIA
STIFF_SWITCH_STEPS = 400
#: h |lambda| above which the explicit step counts as stability-limited
#: (DOP853's stability region reaches about -6 on the real axis)
STIFF_SWITCH_HLAMBDA = 3.0
METHOD_STIFF = 3  # internal: entered by the default method, never chosen

# Radau IIA, 3 stages, order 5 (Hairer & Wanner, Solving ODEs II, IV.5)
_S6 = math.sqrt(6.0)
_RA = np.array(
    [
        [(88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0, (-2.0 + 3.0 * _S6) / 225.0],
        [(296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0, (-2.0 - 3.0 * _S6) / 225.0],
        [(16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0],
    ]
)


# --------------------------------------------------------------------------
# right-hand sides
# --------------------------------------------------------------------------
@njit(cache=True)
def _rhs_s(x, w, g, beta, law):
    """Vector field of the default formulation (independent variable s).

    Depends on (x, w) only: t, j and J_el are quadratures.
    Returns (dx, dw, dt, dj, dJ_el)/ds.
    """
    S = jkr.scaled_overlap_slope(x, g)
    Fel = jkr.scaled_elastic_force(x, g)
    dw = -1.25 * (Fel * S + beta * jkr.scaled_elastic_force_slope(x, g, law) * w)
    return w, dw, S, 1.875 * x * x * x * S, 1.25 * Fel * S


@njit(cache=True)
def _rhs_t(delta, w, g, beta, law, xg):
    """Vector field in time (state [delta, w, t, j, J_el]).

    Returns (d delta, dw, dt, dj, dJ_el)/dt and the contact x it used
    (the warm start of the next evaluation).
    """
    x = jkr.scaled_contact_x(delta, g, xg)
    S = jkr.scaled_overlap_slope(x, g)
    Fel = jkr.scaled_elastic_force(x, g)
    # F_dis = beta F_el'(x) dx/dt,  dx/dt = w/S.  S -> 0 only at the end of
    # the stable branch (break option "stable-branch-end"), where the time
    # formulation is singular; there the dissipation is cut off.
    ratio = jkr.scaled_elastic_force_slope(x, g, law) / S if S > 0.0 else 0.0
    return w, -1.25 * (Fel + beta * ratio * w), 1.0, 1.875 * x * x * x, 1.25 * Fel, x


@njit(cache=True)
def _put(K, s, f):
    K[s, 0] = f[0]
    K[s, 1] = f[1]
    K[s, 2] = f[2]
    K[s, 3] = f[3]
    K[s, 4] = f[4]


@njit(cache=True)
def _eval(method, y, g, beta, law, out):
    """f(y) into out (slot 5: the contact x of the time formulation)."""
    if method == METHOD_DEFAULT:
        f = _rhs_s(y[0], y[1], g, beta, law)
        _put_vec(out, f)
        out[5] = y[0]
    else:
        f6 = _rhs_t(y[0], y[1], g, beta, law, out[5] if out[5] > 0.0 else 0.0)
        _put_vec(out, f6)
        out[5] = f6[5]


@njit(cache=True)
def _put_vec(out, f):
    out[0] = f[0]
    out[1] = f[1]
    out[2] = f[2]
    out[3] = f[3]
    out[4] = f[4]


# --------------------------------------------------------------------------
# one step
# --------------------------------------------------------------------------
@njit(cache=True)
def _jac_s(x, w, g, beta, law):
    """d(dw/ds)/dx and d(dw/ds)/dw of the default field (d(dx/ds)/dw = 1)."""
    x2 = x * x
    x3 = x2 * x
    S = 4.0 * x3 - g
    Fel = x3 * (x3 - 1.5 * g)
    dFel = x2 * (6.0 * x3 - 4.5 * g)
    c = 1.0 if law == 0 else math.sqrt(0.5)
    D = x2 * (6.0 * x3 - 4.5 * c * g)
    dD = 30.0 * x2 * x2 - 9.0 * c * g * x
    return -1.25 * (dFel * S + Fel * 12.0 * x2 + beta * dD * w), -1.25 * beta * D


@njit(cache=True)
def _solve_inplace(M, b):
    """Solve M x = b (small dense) by Gaussian elimination with partial
    pivoting; M and b are overwritten, x is left in b.  Returns False for a
    singular or non-finite system instead of raising (kernels must not
    raise inside prange)."""
    n = b.shape[0]
    for c in range(n):
        p = c
        best = abs(M[c, c])
        for r in range(c + 1, n):
            if abs(M[r, c]) > best:
                best = abs(M[r, c])
                p = r
        if not (best > 0.0) or not math.isfinite(best):
            return False
        if p != c:
            for j in range(n):
                M[c, j], M[p, j] = M[p, j], M[c, j]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, n):
            f = M[r, c] / M[c, c]
            if f != 0.0:
                for j in range(c, n):
                    M[r, j] -= f * M[c, j]
                b[r] -= f * b[c]
    for c in range(n - 1, -1, -1):
        s = b[c]
        for j in range(c + 1, n):
            s -= M[c, j] * b[j]
        b[c] = s / M[c, c]
    return math.isfinite(b.sum())


@njit(cache=True)
def _radau(y, h, g, beta, law, out, cnt, rtol):
    """One Radau IIA step of the default field from y; out <- y(s + h).

    The implicit system couples only (x, w) at the three stages (six
    unknowns); t, j and J_el are the Radau quadratures of the stage values.
    Simplified Newton with the Jacobian at the start of the step.  Returns
    False when Newton does not converge (the caller shrinks the step).
    """
    x0 = y[0]
    w0 = y[1]
    jwx, jww = _jac_s(x0, w0, g, beta, law)
    M = np.zeros((6, 6))
    for i in range(3):
        for j in range(3):
            a = h * _RA[i, j]
            M[2 * i, 2 * j + 1] -= a
            M[2 * i + 1, 2 * j] -= a * jwx
            M[2 * i + 1, 2 * j + 1] -= a * jww
        M[2 * i, 2 * i] += 1.0
        M[2 * i + 1, 2 * i + 1] += 1.0
    Z = np.zeros(6)
    G = np.empty(6)
    Mw = np.empty((6, 6))
    fx = np.empty(3)
    fw = np.empty(3)
    ok = False
    newton_tol = max(1e-3 * rtol, 1e-14) * (1.0 + abs(x0) + abs(w0))
    prev = math.inf
    for it in range(15):
        for j in range(3):
            f = _rhs_s(x0 + Z[2 * j], w0 + Z[2 * j + 1], g, beta, law)
            fx[j] = f[0]
            fw[j] = f[1]
        cnt[0] += 3
        for i in range(3):
            sx = 0.0
            sw = 0.0
            for j in range(3):
                sx += _RA[i, j] * fx[j]
                sw += _RA[i, j] * fw[j]
            G[2 * i] = -(Z[2 * i] - h * sx)
            G[2 * i + 1] = -(Z[2 * i + 1] - h * sw)
        for i in range(6):
            for j in range(6):
                Mw[i, j] = M[i, j]
        if not _solve_inplace(Mw, G):
            return False
        dZ = G
        nrm = 0.0
        for i in range(6):
            Z[i] += dZ[i]
            nrm = max(nrm, abs(dZ[i]))
        if not math.isfinite(nrm):
            return False
        # Newton only needs to beat the step's own error; demanding more
        # fails at round-off when the forces are huge (g >> 1)
        if nrm <= newton_tol or (it >= 2 and nrm > 0.5 * prev and nrm <= 100.0 * newton_tol):
            ok = True  # converged, or stalled at round-off just above the target
            break
        prev = nrm
    if not ok:
        return False
    out[0] = x0 + Z[4]
    out[1] = w0 + Z[5]
    st = 0.0
    sj = 0.0
    se = 0.0
    for j in range(3):
        xj = x0 + Z[2 * j]
        f = _rhs_s(xj, w0 + Z[2 * j + 1], g, beta, law)
        st += _RA[2, j] * f[2]
        sj += _RA[2, j] * f[3]
        se += _RA[2, j] * f[4]
    cnt[0] += 3
    out[2] = y[2] + h * st
    out[3] = y[3] + h * sj
    out[4] = y[4] + h * se
    return True


@njit(cache=True)
def _stiff_step(y, h, g, beta, law, ynew, fnew, rtol, cnt):
    """Radau IIA with a step-doubling error estimate (order 5: /(2^5 - 1)).

    Returns the error norm; ynew is the two-half-step solution.
    """
    n = NSTATE
    full = np.empty(n + 1)
    mid = np.empty(n + 1)
    if not (_radau(y, h, g, beta, law, full, cnt, rtol) and _radau(y, 0.5 * h, g, beta, law, mid, cnt, rtol)):
        return 1e10
    if not _radau(mid, 0.5 * h, g, beta, law, ynew, cnt, rtol):
        return 1e10
    err = 0.0
    for i in range(n):
        sc = rtol * (1.0 + max(abs(y[i]), abs(ynew[i])))
        err = max(err, abs(ynew[i] - full[i]) / (31.0 * sc))
    _put_vec(fnew, _rhs_s(ynew[0], ynew[1], g, beta, law))
    fnew[5] = ynew[0]
    cnt[0] += 1
    return err
@njit(cache=True)
def _step(method, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt):
    """Advance y by h; fill ynew, fnew = f(ynew); return the error norm (0 for RK4).

    Stage values are formed for (q, w) only: the field does not depend on
    t, j or J_el, which are quadratures summed with the weights at the end.
    """
    n = NSTATE
    if method == METHOD_STIFF:
        return _stiff_step(y, h, g, beta, law, ynew, fnew, rtol, cnt)
    if method == METHOD_DEFAULT:
        cnt[0] += N_STAGES
        for i in range(n):
            K[0, i] = f0[i]
        for s in range(1, N_STAGES):
            ax = 0.0
            aw = 0.0
            for p in range(_A_PTR[s], _A_PTR[s + 1]):
                c = _A_COL[p]
                ax += _A_VAL[p] * K[c, 0]
                aw += _A_VAL[p] * K[c, 1]
            _put(K, s, _rhs_s(y[0] + h * ax, y[1] + h * aw, g, beta, law))
        for i in range(n):
            acc = 0.0
            for p in range(_B_COL.shape[0]):
                j = _B_COL[p]
                acc += _B[j] * K[j, i]
            ynew[i] = y[i] + h * acc
        _put_vec(fnew, _rhs_s(ynew[0], ynew[1], g, beta, law))
        fnew[5] = ynew[0]
        for i in range(n):
            K[N_STAGES, i] = fnew[i]
        e5 = 0.0
        e3 = 0.0
        for i in range(n):
            sc = rtol * (1.0 + max(abs(y[i]), abs(ynew[i])))
            a5 = 0.0
            a3 = 0.0
            for p in range(_E_COL.shape[0]):
                j = _E_COL[p]
                a5 += _E5[j] * K[j, i]
                a3 += _E3[j] * K[j, i]
            e5 += (a5 / sc) ** 2
            e3 += (a3 / sc) ** 2
        if e5 == 0.0 and e3 == 0.0:
            return 0.0
        return abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)
    # classical RK4 in time; the contact radius x warm-starts from stage to
    # stage (slot 5 of a derivative vector holds the x it was evaluated at)
    cnt[0] += 4
    for i in range(n + 1):
        K[0, i] = f0[i]
    f = _rhs_t(y[0] + 0.5 * h * K[0, 0], y[1] + 0.5 * h * K[0, 1], g, beta, law, K[0, n])
    _put(K, 1, f)
    K[1, n] = f[5]
    f = _rhs_t(y[0] + 0.5 * h * K[1, 0], y[1] + 0.5 * h * K[1, 1], g, beta, law, K[1, n])
    _put(K, 2, f)
    K[2, n] = f[5]
    f = _rhs_t(y[0] + h * K[2, 0], y[1] + h * K[2, 1], g, beta, law, K[2, n])
    _put(K, 3, f)
    K[3, n] = f[5]
    for i in range(n):
        ynew[i] = y[i] + h / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
    f = _rhs_t(ynew[0], ynew[1], g, beta, law, K[3, n])
    _put_vec(fnew, f)
    fnew[n] = f[5]
    return 0.0


@njit(cache=True)
def _hermite_root(p0, d0, p1, d1, h):
    """Root in (0, h) of the cubic Hermite interpolant with p(0) = p0,
    p'(0) = d0, p(h) = p1, p'(h) = d1, where p0 and p1 differ in sign."""
    lo = 0.0
    hi = 1.0
    th = p0 / (p0 - p1)
    m0 = d0 * h
    m1 = d1 * h
    for _ in range(20):
        t2 = th * th
        t3 = t2 * th
        p = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + th) * m0 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1
        if (p > 0.0) == (p0 > 0.0):
            lo = th
        else:
            hi = th
        dp = (6 * t2 - 6 * th) * p0 + (3 * t2 - 4 * th + 1) * m0 + (-6 * t2 + 6 * th) * p1 + (3 * t2 - 2 * th) * m1
        th_new = th - p / dp if dp != 0.0 else 0.5 * (lo + hi)
        if not (lo < th_new < hi):
            th_new = 0.5 * (lo + hi)
        if abs(th_new - th) < 1e-12:
            th = th_new
            break
        th = th_new
    return th * h


@njit(cache=True)
def _locate(method, y, f0, h_hi, comp, target, g, beta, law, K, ynew, fnew, rtol, cnt):
    """Step length h in (0, h_hi] with ynew[comp] == target; fills ynew, fnew.

    Safeguarded Newton iteration on the step length (derivative fnew[comp]),
    bisection whenever Newton leaves the bracket.  Each iterate is a full
    step of the method, so the located state has the method's own accuracy.
    Returns (h, number of steps taken).
    """
    lo = 0.0
    hi = h_hi
    phi_lo = y[comp] - target
    phi_hi = ynew[comp] - target  # the caller's step of length h_hi
    # first guess: root of the cubic Hermite interpolant of the step (free,
    # O(h^4) accurate), so that Newton needs two or three more steps
    h = _hermite_root(phi_lo, f0[comp], phi_hi, fnew[comp], h_hi)
    tol = 1e-14 * (1.0 + abs(target))
    nit = 0
    for _ in range(60):
        if not (lo < h < hi):
            h = 0.5 * (lo + hi)
        _step(method, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt)
        nit += 1
        phi = ynew[comp] - target
        if abs(phi) <= tol or hi - lo <= 1e-15 * h_hi:
            break
        if (phi > 0.0) == (phi_lo > 0.0):
            lo = h
            phi_lo = phi
        else:
            hi = h
        d = fnew[comp]
        h = h - phi / d if d != 0.0 else 0.5 * (lo + hi)
    return h, nit


# --------------------------------------------------------------------------
# one collision, scaled
# --------------------------------------------------------------------------
@njit(cache=True)
def collide_scaled(g, beta, method, law, brk, rtol, steps_per_hertz_time, max_steps):
    """One collision in Hertz-scaled variables.

    Parameters
    ----------
    g, beta : float
        Adhesion and damping parameters (:mod:`cohesive.physics.scaling`) [-].
    method : int
        METHOD_DEFAULT, METHOD_RK4 or METHOD_PAPER.
    law, brk : int
        Dissipation law and break-point codes (:mod:`cohesive.physics.jkr`).
    rtol : float
        Relative tolerance of the default method [-].
    steps_per_hertz_time : float
        RK4 steps per Hertz contact time (METHOD_RK4 only).
    max_steps : int
        Cap on step attempts; reaching it returns STATUS_MAX_STEPS.

    Returns
    -------
    tuple
        (J, J_comp, e, t_col, x_max, delta_max, J_el, J_dis, status,
        n_steps, n_eval), impulses in m* v0, time in delta_H/v0, x_max =
        sqrt(a_max/a_H), delta_max in delta_H.
    """
    n = NSTATE
    # one spare slot: derivative vectors of the time formulation carry x
    K = np.zeros((N_STAGES + 1, n + 1))
    ynew = np.zeros(n + 1)
    fnew = np.zeros(n + 1)
    f0 = np.zeros(n + 1)
    y = np.zeros(n + 1)
    x0 = jkr.scaled_contact_onset(g)
    xb = jkr.scaled_break_point(g, brk)
    if method == METHOD_DEFAULT:
        y[0] = x0
        target_end = xb
        adaptive = True
        h = 0.5 * rtol**0.125
    else:
        y[0] = 0.0  # delta = 0 at contact start
        target_end = jkr.scaled_overlap(xb, g)
        adaptive = False
        h = SCALED_HERTZ_TIME / steps_per_hertz_time if method == METHOD_RK4 else PAPER_SCALED_STEP
    y[1] = 1.0
    f0[5] = x0
    _eval(method, y, g, beta, law, f0)
    cnt = np.ones(1, dtype=np.int64)  # force evaluations
    meth = method
    err_exp = _ERR_EXP
    n_steps = 0
    phase = 0  # 0 compression (w > 0), 1 recovery
    status = STATUS_MAX_STEPS
    J_comp = 0.0
    q_turn = y[0]
    rejected = False
    # Trapping test: with a non-negative dissipation rate (pull-off break,
    # either law) the energy E = w^2/2 + (5/4) Phi(x) never increases, so
    # E < (5/4) Phi(x_b) means the break point can never be reached again.
    trap_test = brk == 0 and g > 0.0
    E_break = 1.25 * jkr.scaled_elastic_energy(xb, g)
    # An overdamped trapped pair creeps towards equilibrium without turning
    # back; stop once its speed is negligible (a_max then within ~w_small).
    # "Negligible" is relative to the speed scale of the well, sqrt(2|E_b|),
    # which dwarfs v0 when adhesion dominates (g >> 1).
    w_scale = max(1.0, math.sqrt(2.0 * abs(E_break)))
    w_small = (1e-3 * math.sqrt(rtol) if adaptive else 1e-10) * w_scale
    # ... or once it is within sqrt(rtol) of the equilibrium x^3 = 3g/2 it
    # creeps towards (an overdamped approach never passes it): a_max is then
    # the equilibrium radius to that accuracy
    x_settle = (1.5 * g) ** (1.0 / 3.0) * (1.0 - math.sqrt(rtol))
    # Without adhesion a heavily damped pair creeps out towards delta = 0 and
    # reaches it only asymptotically; below x_cut the remaining change of w,
    # (5/4)(beta x^6 + x^10/|w|...), is far below the tolerance.
    x_cut = 0.0
    if g == 0.0:
        x_cut = min(1e-3, (1e-3 * (rtol if adaptive else 1e-13) / max(beta, 1e-300)) ** (1.0 / 6.0))
    q_cut = x_cut if method == METHOD_DEFAULT else x_cut**4
    while n_steps < max_steps:
        if meth == METHOD_DEFAULT and (
            n_steps >= STIFF_SWITCH_STEPS
            or h * 1.25 * beta * abs(jkr.scaled_elastic_force_slope(y[0], g, law)) > STIFF_SWITCH_HLAMBDA
        ):
            # The damping term has eigenvalue -(5/4) beta F_el'(x) ~ -(15/2)
            # beta x^5.  Once the step is held near the explicit pair's
            # stability limit (or a regular 30-70-step collision has taken
            # this many), the controller only trims noise of size rtol into
            # w: continue with the L-stable Radau IIA.
            meth = METHOD_STIFF
            err_exp = _ERR_EXP_STIFF
        err = _step(meth, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt)
        n_steps += 1
        finite = math.isfinite(err)
        for i in range(n):
            finite = finite and math.isfinite(ynew[i])
        if not finite:
            if adaptive and h > 1e-12:
                h *= _MIN_FACTOR
                rejected = True
                continue
            status = STATUS_NONFINITE
            break
        if adaptive and err > 1.0:
            h *= max(_MIN_FACTOR, _SAFETY * err**err_exp)
            rejected = True
            continue
        # accepted step: check events in order
        if phase == 0 and ynew[1] <= 0.0:
            _, nit = _locate(meth, y, f0, h, 1, 0.0, g, beta, law, K, ynew, fnew, rtol, cnt)
            n_steps += nit
            phase = 1
            q_turn = ynew[0]
            J_comp = ynew[3]
            for i in range(n + 1):
                y[i] = ynew[i]
                f0[i] = fnew[i]
            y[1] = 0.0
            continue
        if trap_test and (
            phase == 1 or ynew[1] < w_small or (method == METHOD_DEFAULT and ynew[0] >= x_settle)
        ):
            E = 0.5 * ynew[1] ** 2 + 1.25 * jkr.scaled_elastic_energy(
                ynew[0] if method == METHOD_DEFAULT else fnew[NSTATE], g
            )
            if E < E_break:
                for i in range(n + 1):
                    y[i] = ynew[i]
                if phase == 0:
                    q_turn = ynew[0]
                    J_comp = ynew[3]
                status = STATUS_STUCK
                break
        if phase == 1:
            if 0.0 < ynew[0] <= q_cut and ynew[0] > target_end:
                for i in range(n + 1):
                    y[i] = ynew[i]
                status = STATUS_SEPARATED
                break
            h_break = h if ynew[0] <= target_end else -1.0
            if h_break < 0.0 and ynew[1] > 0.0:
                if g == 0.0:
                    # Without adhesion a pair cannot turn back in recovery (at
                    # w = 0 the only force, F_el = x^6, pushes apart); a sign
                    # change means w ~ -(2/3) x^4/beta has fallen below the
                    # tolerance in a creeping, overdamped exit: e = 0 to
                    # within rtol.
                    for i in range(n):
                        y[i] = ynew[i]
                    y[1] = 0.0
                    status = STATUS_SEPARATED
                    break
                # w changed sign inside the step.  Near the sticking
                # threshold the trajectory of the (smooth, polynomial) field
                # can dip below x_b and come back within one step: find the
                # turning point and look at x there before calling it stuck.
                h_w, nit = _locate(meth, y, f0, h, 1, 0.0, g, beta, law, K, ynew, fnew, rtol, cnt)
                n_steps += nit
                if ynew[0] > target_end:
                    for i in range(n):
                        y[i] = ynew[i]
                    status = STATUS_STUCK
                    break
                h_break = h_w
            if h_break > 0.0:
                # the break point lies inside (0, h_break]; ynew holds the
                # state at h_break, beyond it
                _, nit = _locate(meth, y, f0, h_break, 0, target_end, g, beta, law, K, ynew, fnew, rtol, cnt)
                n_steps += nit
                for i in range(n):
                    y[i] = ynew[i]
                y[0] = target_end
                status = STATUS_SEPARATED
                break
        for i in range(n + 1):
            y[i] = ynew[i]
            f0[i] = fnew[i]
        if adaptive:
            if err == 0.0:
                factor = _MAX_FACTOR
            else:
                factor = min(_MAX_FACTOR, _SAFETY * err**err_exp)
            if rejected:
                factor = min(1.0, factor)
            rejected = False
            h *= factor
    # ---- outputs
    if method == METHOD_DEFAULT:
        x_max = q_turn
        delta_max = jkr.scaled_overlap(q_turn, g)
    else:
        delta_max = q_turn
        x_max = jkr.scaled_contact_x(q_turn, g, 0.0)
    # impulse of F_dis = beta * integral of F_el'(x) dx: exact antiderivative
    c = 1.0 if law == 0 else math.sqrt(0.5)
    x_end = xb if status == STATUS_SEPARATED else (y[0] if method == METHOD_DEFAULT else jkr.scaled_contact_x(y[0], g, 0.0))
    P_end = x_end**6 - 1.5 * c * g * x_end**3
    P_0 = x0**6 - 1.5 * c * g * x0**3
    J_dis = 1.25 * beta * (P_end - P_0)
    if status == STATUS_SEPARATED and brk == 0:
        # with the pull-off break both laws dissipate: the energy cannot grow
        E_start = 0.5 + 1.25 * jkr.scaled_elastic_energy(x0, g)
        E_end = 0.5 * y[1] * y[1] + E_break
        if E_end > E_start + 1e-6 * (1.0 + abs(E_start)):
            status = STATUS_UNSTABLE
    if status == STATUS_SEPARATED:
        J = g * y[3]
        e = -y[1]
        t_col = y[2]
    else:
        J = math.inf if status == STATUS_STUCK else math.nan
        e = 0.0 if status == STATUS_STUCK else math.nan
        t_col = math.inf if status == STATUS_STUCK else math.nan
    return (J, g * J_comp, e, t_col, x_max, delta_max, y[4], J_dis, status, n_steps, cnt[0])


@njit(cache=True)
def collide_kernel(R, m, E, gamma, A, v0, method, law, brk, rtol, steps_per_hertz_time, max_steps):
    """One collision in SI units (inputs assumed validated).

    Parameters
    ----------
    R, m, E : float
        R* [m], m* [kg], E* [Pa].
    gamma : float
        Surface energy per surface [J/m^2].
    A : float
        Dissipation constant [s].
    v0 : float
        Normal approach speed [m/s].
    method, law, brk, rtol, steps_per_hertz_time, max_steps
        See :func:`collide_scaled`.

    Returns
    -------
    tuple
        (J_c [kg m/s], J_c_comp [kg m/s], J_c_rec [kg m/s], e [-],
        t_col [s], a_max [m], delta_max [m], stuck (0/1), status,
        n_steps, n_eval, J_el [kg m/s], J_dis [kg m/s]).
    """
    d_H = hertz.max_overlap(R, m, E, v0)
    a_H = math.sqrt(R * d_H)
    g = scaling.adhesion_parameter(R, m, E, gamma, v0)
    beta = scaling.damping_parameter(R, m, E, A, v0)
    J, Jc, e, t, xm, dm, Jel, Jdis, st, ns, ne = collide_scaled(
        g, beta, method, law, brk, rtol, steps_per_hertz_time, max_steps
    )
    p = m * v0
    stuck = 1.0 if st == STATUS_STUCK else 0.0
    return (J * p, Jc * p, (J - Jc) * p, e, t * d_H / v0, xm * xm * a_H, dm * d_H, stuck, st, ns, ne, Jel * p, Jdis * p)
