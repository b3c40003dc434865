"""Radau IIA continuation of the default method for stiff (heavily damped) collisions.

When the damping eigenvalue -(5/4) beta F_el'(x) holds the explicit DOP853
step at its stability limit, :mod:`cohesive.integrator.kernels` continues
with the L-stable 3-stage Radau IIA (order 5; Hairer & Wanner, Solving ODEs
II, IV.5): simplified Newton on the six stage unknowns of (x, w), the
quadratures t, j, J_el from the stage values, and a step-doubling error
estimate.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.integrator.fields import NSTATE, jac_s, put_vec, rhs_s

ERR_EXP_STIFF = -1.0 / 6.0  # error exponent of the order-5 method

# Butcher matrix of Radau IIA, 3 stages, order 5 (Hairer & Wanner, Solving ODEs II, IV.5)
_S6 = math.sqrt(6.0)
_RA = np.array(
    [
        [(88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0, (-2.0 + 3.0 * _S6) / 225.0],
        [(296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0, (-2.0 - 3.0 * _S6) / 225.0],
        [(16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0],
    ]
)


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
    jwx, jww = jac_s(x0, w0, g, beta, law)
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
            f = rhs_s(x0 + Z[2 * j], w0 + Z[2 * j + 1], g, beta, law)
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
        f = rhs_s(xj, w0 + Z[2 * j + 1], g, beta, law)
        st += _RA[2, j] * f[2]
        sj += _RA[2, j] * f[3]
        se += _RA[2, j] * f[4]
    cnt[0] += 3
    out[2] = y[2] + h * st
    out[3] = y[3] + h * sj
    out[4] = y[4] + h * se
    return True


@njit(cache=True)
def stiff_step(y, h, g, beta, law, ynew, fnew, rtol, cnt):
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
    put_vec(fnew, rhs_s(ynew[0], ynew[1], g, beta, law))
    fnew[5] = ynew[0]
    cnt[0] += 1
    return err
