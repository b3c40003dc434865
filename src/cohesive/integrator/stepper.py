"""One step of each method, and events located inside a step.

``_step`` advances the state of :mod:`cohesive.integrator.fields` by one
step of the embedded Dormand-Prince 8(5,3) pair (default; error estimate
from scipy's DOP853 coefficients in :mod:`cohesive.integrator._tableau`),
Radau IIA (:mod:`cohesive.integrator.radau`) or classical RK4 in time.
:func:`locate` finds the step length at which a state component hits a
target (maximum compression, the break point) by safeguarded Newton
iteration on the step length, each iterate a full step of the method.
"""
from __future__ import annotations

import math

from numba import njit

from cohesive.integrator._tableau import B as _B
from cohesive.integrator._tableau import E3 as _E3
from cohesive.integrator._tableau import E5 as _E5
from cohesive.integrator._tableau import A_COL as _A_COL
from cohesive.integrator._tableau import A_PTR as _A_PTR
from cohesive.integrator._tableau import A_VAL as _A_VAL
from cohesive.integrator._tableau import B_COL as _B_COL
from cohesive.integrator._tableau import E_COL as _E_COL
from cohesive.integrator._tableau import N_STAGES
from cohesive.integrator.fields import (
    METHOD_DEFAULT,
    METHOD_STIFF,
    METHOD_TIME_U,
    NSTATE,
    put_row,
    put_vec,
    rhs_s,
    rhs_t,
    rhs_time_u,
)
from cohesive.integrator.radau import stiff_step
from cohesive.physics import jkr


@njit(cache=True)
def step(method, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt):
    """Advance y by h; fill ynew, fnew = f(ynew); return the error norm (0 for RK4).

    Stage values are formed for (q, w) only: the field does not depend on
    t, j or J_el, which are quadratures summed with the weights at the end.
    """
    n = NSTATE
    if method == METHOD_STIFF:
        return stiff_step(y, h, g, beta, law, ynew, fnew, rtol, cnt)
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
            put_row(K, s, rhs_s(y[0] + h * ax, y[1] + h * aw, g, beta, law))
        for i in range(n):
            acc = 0.0
            for p in range(_B_COL.shape[0]):
                j = _B_COL[p]
                acc += _B[j] * K[j, i]
            ynew[i] = y[i] + h * acc
        put_vec(fnew, rhs_s(ynew[0], ynew[1], g, beta, law))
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
    if method == METHOD_TIME_U:
        return _rk4_u(y, f0, h, g, beta, law, K, ynew, fnew, cnt)
    # classical RK4 in time; the contact radius x warm-starts from stage to
    # stage (slot 5 of a derivative vector holds the x it was evaluated at)
    cnt[0] += 4
    for i in range(n + 1):
        K[0, i] = f0[i]
    f = rhs_t(y[0] + 0.5 * h * K[0, 0], y[1] + 0.5 * h * K[0, 1], g, beta, law, K[0, n])
    put_row(K, 1, f)
    K[1, n] = f[5]
    f = rhs_t(y[0] + 0.5 * h * K[1, 0], y[1] + 0.5 * h * K[1, 1], g, beta, law, K[1, n])
    put_row(K, 2, f)
    K[2, n] = f[5]
    f = rhs_t(y[0] + h * K[2, 0], y[1] + h * K[2, 1], g, beta, law, K[2, n])
    put_row(K, 3, f)
    K[3, n] = f[5]
    for i in range(n):
        ynew[i] = y[i] + h / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
    f = rhs_t(ynew[0], ynew[1], g, beta, law, K[3, n])
    put_vec(fnew, f)
    fnew[n] = f[5]
    return 0.0


@njit(cache=True)
def _rk4_u(y, f0, h, g, beta, law, K, ynew, fnew, cnt):
    """Classical RK4 in time on (delta, u), u = w + (5/4) beta P(x) (:func:`fields.rhs_time_u`).

    du/dt = -dJ_el/dt, so the stages of u are formed from slot 4 of the
    stage derivatives and u(t + h) from the J_el quadrature; w is returned
    in ynew[1] as for the other methods.  Returns 0 (no error estimate).
    """
    n = NSTATE
    cnt[0] += 4
    for i in range(n + 1):
        K[0, i] = f0[i]
    u0 = y[1] + 1.25 * beta * jkr.scaled_dissipation_potential(f0[n], g, law)
    f = rhs_time_u(y[0] + 0.5 * h * K[0, 0], u0 - 0.5 * h * K[0, 4], g, beta, law, K[0, n])
    put_row(K, 1, f)
    K[1, n] = f[5]
    f = rhs_time_u(y[0] + 0.5 * h * K[1, 0], u0 - 0.5 * h * K[1, 4], g, beta, law, K[1, n])
    put_row(K, 2, f)
    K[2, n] = f[5]
    f = rhs_time_u(y[0] + h * K[2, 0], u0 - h * K[2, 4], g, beta, law, K[2, n])
    put_row(K, 3, f)
    K[3, n] = f[5]
    for i in range(n):
        ynew[i] = y[i] + h / 6.0 * (K[0, i] + 2.0 * K[1, i] + 2.0 * K[2, i] + K[3, i])
    f = rhs_time_u(ynew[0], u0 - (ynew[4] - y[4]), g, beta, law, K[3, n])
    put_vec(fnew, f)
    fnew[n] = f[5]
    ynew[1] = f[0]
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
def locate(method, y, f0, h_hi, comp, target, g, beta, law, K, ynew, fnew, rtol, cnt):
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
        step(method, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt)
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
        h = h - phi / d if (d != 0.0 and math.isfinite(d)) else 0.5 * (lo + hi)
    return h, nit
