"""The integrator as the map's oracle: scaled collisions in parallel, and the
sticking boundary by bisection.

Only the public kernel :func:`cohesive.integrator.collide_scaled` is used:
for a fixed dissipation law and break point every scaled output is a
function of (g, beta) alone (docs/integrator.md, section 1).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from cohesive.integrator import collide_scaled

#: columns of :func:`scaled_outputs`
SCALED_COLUMNS = ("J", "J_comp", "e", "t_col", "x_max", "delta_max", "status")
_METHOD_DEFAULT = 0
_MAX_STEPS = 200_000


@njit(parallel=True, cache=True)
def _scaled_kernel(g, beta, law, brk, rtol, out):
    for i in prange(g.shape[0]):
        r = collide_scaled(g[i], beta[i], _METHOD_DEFAULT, law, brk, rtol, 2000.0, _MAX_STEPS)
        out[i, 0] = r[0]
        out[i, 1] = r[1]
        out[i, 2] = r[2]
        out[i, 3] = r[3]
        out[i, 4] = r[4]
        out[i, 5] = r[5]
        out[i, 6] = r[8]


def scaled_outputs(g, beta, law: int, brk: int, rtol: float) -> np.ndarray:
    """Scaled integrator outputs [n, 7] (:data:`SCALED_COLUMNS`) at (g, beta).

    J, J_comp in m* v0; t_col in delta_H/v0; x_max = sqrt(a_max/a_H);
    delta_max in delta_H; status as the integrator's.
    """
    g = np.ascontiguousarray(np.asarray(g, dtype=float).ravel())
    beta = np.ascontiguousarray(np.broadcast_to(np.asarray(beta, dtype=float).ravel(), g.shape))
    out = np.empty((g.size, 7))
    _scaled_kernel(g, beta, law, brk, rtol, out)
    return out


@njit(parallel=True, cache=True)
def _bisect_kernel(beta, lo0, hi0, law, brk, rtol, iters, out):
    for i in prange(beta.shape[0]):
        lo = lo0
        hi = hi0
        for _ in range(iters):
            mid = 0.5 * (lo + hi)
            st = collide_scaled(math.exp(mid), beta[i], _METHOD_DEFAULT, law, brk, rtol, 2000.0, _MAX_STEPS)[8]
            if st == 1:
                hi = mid
            else:
                lo = mid
            if hi - lo <= 1e-15 * max(1.0, abs(mid)):
                break
        out[i] = 0.5 * (lo + hi)


def sticking_boundary(beta, law: int, brk: int, rtol: float, ln_g_lo: float = math.log(1e-14),
                      ln_g_hi: float = math.log(10.0)) -> np.ndarray:
    """ln g_s(beta): the sticking boundary by bisection in ln g with the integrator.

    Every beta must separate at exp(ln_g_lo) and stick at exp(ln_g_hi) (the
    bracket is checked).  The bisection runs to 1e-15 in ln g, i.e. to the
    resolution of the integrator's own stuck/separated decision.
    """
    beta = np.ascontiguousarray(np.asarray(beta, dtype=float).ravel())
    lo = scaled_outputs(np.full(beta.size, math.exp(ln_g_lo)), beta, law, brk, rtol)[:, 6]
    hi = scaled_outputs(np.full(beta.size, math.exp(ln_g_hi)), beta, law, brk, rtol)[:, 6]
    if (lo != 0).any() or (hi != 1).any():
        bad = beta[(lo != 0) | (hi != 1)]
        raise ValueError(
            f"sticking boundary not bracketed by g in [{math.exp(ln_g_lo):.3g}, {math.exp(ln_g_hi):.3g}] "
            f"at beta = {bad[:5].tolist()}"
        )
    out = np.empty(beta.size)
    _bisect_kernel(beta, ln_g_lo, ln_g_hi, law, brk, rtol, 80, out)
    return out
