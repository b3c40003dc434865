"""The integrator as the map's oracle: scaled collisions in parallel, and the
sticking boundary by bisection.

Only the public kernel :func:`cohesive.integrator.collide_scaled` is used:
for a fixed dissipation law and break point every scaled output is a
function of (g, beta) alone (docs/integrator.md, section 1).

Load balance: a collision's cost grows by two orders of magnitude with beta
(30 us at beta <= 1, 2.5 ms at beta ~ 80: overdamped exits creep), and
numba's parallel loop hands each thread one fixed contiguous block, so a
batch in patch order left one thread with ~90 % of the work.  The kernels
therefore schedule dynamically: one worker per thread, each taking the next
point of the batch from a shared atomic counter (:func:`_take`), the points
ordered by decreasing beta (largest first; :func:`cost_order`).  A thread
that is descheduled on a shared machine also leaves its points to the
others.  Each point's result depends on that point alone, so the outputs are
the same bit for bit at any thread count and any schedule.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import njit, prange, types
from numba.extending import intrinsic
from numba.np.arrayobj import make_array

from cohesive.integrator import collide_scaled

#: columns of :func:`scaled_outputs`
SCALED_COLUMNS = ("J", "J_comp", "e", "t_col", "x_max", "delta_max", "status")
_METHOD_DEFAULT = 0
_MAX_STEPS = 200_000


@intrinsic
def _take(typingctx, counter):
    """``counter[0]`` before an atomic increment by one (``counter``: an int64 array shared by the workers)."""
    if not (isinstance(counter, types.Array) and counter.dtype == types.int64):
        return None

    def codegen(context, builder, sig, args):
        ary = make_array(sig.args[0])(context, builder, args[0])
        return builder.atomic_rmw("add", ary.data, context.get_constant(types.int64, 1), "monotonic")

    return types.int64(counter), codegen


def cost_order(beta, g) -> np.ndarray:
    """Point indices by decreasing beta, then decreasing g: the dearest collisions first (int64)."""
    return np.lexsort((-np.asarray(g, float), -np.asarray(beta, float))).astype(np.int64)


@njit(inline="always")
def _next_point(counter, order):
    """The next point a worker takes (dearest first), or -1 when the batch is done."""
    j = _take(counter)
    return order[j] if j < order.shape[0] else -1


def _workers(n: int) -> int:
    """Workers of a batch of n points: numba's thread count (at least 1, at most n)."""
    return max(1, min(int(n), numba.get_num_threads()))


@njit(parallel=True, cache=True)
def _scaled_kernel(g, beta, law, brk, rtol, order, workers, counter, out):
    for _w in prange(workers):
        while True:
            i = _next_point(counter, order)
            if i < 0:
                break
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
    _scaled_kernel(g, beta, law, brk, rtol, cost_order(beta, g), _workers(g.size), np.zeros(1, np.int64), out)
    return out


@njit(parallel=True, cache=True)
def _bisect_kernel(beta, lo0, hi0, law, brk, rtol, iters, order, workers, counter, out):
    for _w in prange(workers):
        while True:
            i = _next_point(counter, order)
            if i < 0:
                break
            lo = lo0
            hi = hi0
            for _it in range(iters):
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
    _bisect_kernel(beta, ln_g_lo, ln_g_hi, law, brk, rtol, 80, cost_order(beta, np.zeros(beta.size)), _workers(beta.size),
                   np.zeros(1, np.int64), out)
    return out
