"""The integrator as the map's oracle: scaled collisions in parallel, and the
sticking boundary and the creep transition by bisection.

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
from cohesive.physics import jkr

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


@njit(inline="always")
def _upper_side(g, beta, law, brk, rtol, level):
    """True on the bisection's upper side: stuck (``level`` < 0), or stuck and overshooting the
    JKR equilibrium x_eq by less than ``level`` in ln x_max - ln x_eq (creeping: 0, J_comp = inf)."""
    r = collide_scaled(g, beta, _METHOD_DEFAULT, law, brk, rtol, 2000.0, _MAX_STEPS)
    if level < 0.0:
        return r[8] == 1
    return r[8] == 1 and (r[1] == math.inf or math.log(r[4] / jkr.scaled_equilibrium(g)) < level)


@njit(parallel=True, cache=True)
def _bisect_kernel(beta, lo0, hi0, law, brk, rtol, iters, level, order, workers, counter, out):
    for _w in prange(workers):
        while True:
            i = _next_point(counter, order)
            if i < 0:
                break
            lo = lo0[i]
            hi = hi0[i]
            for _it in range(iters):
                mid = 0.5 * (lo + hi)
                if _upper_side(math.exp(mid), beta[i], law, brk, rtol, level):
                    hi = mid
                else:
                    lo = mid
                if hi - lo <= 1e-15 * max(1.0, abs(mid)):
                    break
            out[i] = 0.5 * (lo + hi)


def upper_side(beta, g, law: int, brk: int, rtol: float, level: float) -> np.ndarray:
    """The bisections' criterion (:func:`_upper_side`) at every (beta, g), vectorised: stuck
    (``level`` < 0), or stuck and overshooting x_eq by less than ``level`` in ln x_max - ln x_eq."""
    beta = np.atleast_1d(np.asarray(beta, dtype=float))
    g = np.ascontiguousarray(np.broadcast_to(np.asarray(g, dtype=float), beta.shape))
    out = scaled_outputs(g, beta, law, brk, rtol)
    with np.errstate(divide="ignore"):
        small = (out[:, 1] == math.inf) | (np.log(out[:, 4] / jkr.scaled_equilibrium(g)) < level)
    return (out[:, 6] == 1) & (small if level >= 0 else True)


def _bisect(beta, law, brk, rtol, ln_g_lo, ln_g_hi, level: float, what: str, guess=None, width=0.0,
            resolution=1e-15) -> np.ndarray:
    """ln g of the change to the upper side (:func:`_upper_side`) at every beta, bracket checked.

    With ``guess`` (ln g per beta), the bracket is guess -+ width where both
    ends check out and [ln_g_lo, ln_g_hi] elsewhere; the bisection stops at
    ``resolution`` (relative, at least 1) in ln g.
    """
    beta = np.ascontiguousarray(np.asarray(beta, dtype=float).ravel())
    lo, hi = np.full(beta.size, float(ln_g_lo)), np.full(beta.size, float(ln_g_hi))
    if guess is not None:
        glo = np.clip(np.asarray(guess, float) - width, ln_g_lo, ln_g_hi)
        ghi = np.clip(np.asarray(guess, float) + width, ln_g_lo, ln_g_hi)
        ok = ~upper_side(beta, np.exp(glo), law, brk, rtol, level) & upper_side(beta, np.exp(ghi), law, brk, rtol, level)
        lo[ok], hi[ok] = glo[ok], ghi[ok]
    wide = lo == ln_g_lo
    if wide.any():
        bad = upper_side(beta[wide], np.exp(lo[wide]), law, brk, rtol, level) | ~upper_side(beta[wide], np.exp(hi[wide]), law, brk, rtol, level)
        if bad.any():
            raise ValueError(f"{what} not bracketed by g in [{math.exp(ln_g_lo):.3g}, {math.exp(ln_g_hi):.3g}] "
                             f"at beta = {beta[wide][bad][:5].tolist()}")
    iters = int(math.ceil(math.log2(max(float((hi - lo).max()), 1e-300) / resolution))) + 2
    out = np.empty(beta.size)
    _bisect_kernel(beta, lo, hi, law, brk, rtol, min(max(iters, 1), 80), level, cost_order(beta, np.zeros(beta.size)),
                   _workers(beta.size), np.zeros(1, np.int64), out)
    return out


def sticking_boundary(beta, law: int, brk: int, rtol: float, ln_g_lo: float = math.log(1e-14),
                      ln_g_hi: float = math.log(10.0)) -> np.ndarray:
    """ln g_s(beta): the sticking boundary by bisection in ln g with the integrator.

    Every beta must separate at exp(ln_g_lo) and stick at exp(ln_g_hi) (the
    bracket is checked).  The bisection runs to 1e-15 in ln g, i.e. to the
    resolution of the integrator's own stuck/separated decision.
    """
    return _bisect(beta, law, brk, rtol, ln_g_lo, ln_g_hi, -1.0, "sticking boundary")


def creep_transition(beta, law: int, brk: int, rtol: float, ln_g_lo: float, ln_g_hi: float,
                     level: float, guess=None, width: float = 0.05) -> np.ndarray:
    """ln g_t(beta): where a trapped pair's overshoot of the JKR equilibrium falls to ``level``.

    A stuck pair below the creep transition turns at a true maximum beyond
    x_eq = (3g/2)^(1/3); above it, it creeps up to x_eq from below and
    reaches it only as t -> inf (x_max = x_eq, J_comp = inf: docs/integrator.md,
    sticking).  Where the equilibrium is near critical damping the overshoot
    vanishes so flatly (like d^3 and steeper in d = ln g_t - ln g) that the
    integrator's overshoot/creep decision wanders by ~1e-4 in ln g; the
    level set ln(x_max/x_eq) = ``level`` (> 0, small) is a smooth curve, as
    sharp as the integrator's x_max, and as close to the transition as the
    overshoot allows.  By bisection in ln g to 1e-15; every beta must
    overshoot by more at exp(ln_g_lo) (or separate) and by less at
    exp(ln_g_hi) (checked).  ``guess`` (ln g per beta, e.g. interpolated
    from earlier samples) narrows the bracket to guess -+ ``width`` where
    that brackets (checked); the bisection stops at 1e-12 in ln g, a
    thousandth of the map's tolerance on the curve.
    """
    if not level > 0:
        raise ValueError(f"level = {level!r}; allowed: > 0")
    return _bisect(beta, law, brk, rtol, ln_g_lo, ln_g_hi, level, "creep transition", guess, width, 1e-12)
