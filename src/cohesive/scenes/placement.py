"""Seeded random placement of non-overlapping spheres in a box.

Random sequential addition: candidate centres, uniform in the box shrunk by
the radius, are accepted in order if they do not overlap an accepted sphere
(checked on a cell grid of width 2r + gap).  The candidates come from
``numpy.random.default_rng(seed)`` in batches; a larger batch extends the
same stream, so the result depends only on the seed.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.physics.validation import InputError


@njit(cache=True)
def _rsa(cand, n, r, gap, lo, size):
    """Accept candidates (unit-cube coordinates) in order; returns (pos, count)."""
    h = 2.0 * r + gap
    inner = np.empty(3)
    gn = np.empty(3, dtype=np.int64)
    for ax in range(3):
        inner[ax] = size[ax] - 2.0 * r
        gn[ax] = max(1, int(size[ax] / h))
    head = np.full(gn[0] * gn[1] * gn[2], -1, dtype=np.int64)
    nxt = np.full(n, -1, dtype=np.int64)
    pos = np.empty((n, 3))
    count = 0
    lim2 = h * h
    for c in range(cand.shape[0]):
        if count == n:
            break
        x = np.empty(3)
        cc = np.empty(3, dtype=np.int64)
        for ax in range(3):
            x[ax] = lo[ax] + r + cand[c, ax] * inner[ax]
            k = int((x[ax] - lo[ax]) / size[ax] * gn[ax])
            cc[ax] = min(max(k, 0), gn[ax] - 1)
        ok = True
        for a in range(max(0, cc[0] - 1), min(gn[0], cc[0] + 2)):
            for b in range(max(0, cc[1] - 1), min(gn[1], cc[1] + 2)):
                for d in range(max(0, cc[2] - 1), min(gn[2], cc[2] + 2)):
                    j = head[(a * gn[1] + b) * gn[2] + d]
                    while j >= 0 and ok:
                        s = 0.0
                        for ax in range(3):
                            s += (pos[j, ax] - x[ax]) ** 2
                        if s < lim2:
                            ok = False
                        j = nxt[j]
        if ok:
            for ax in range(3):
                pos[count, ax] = x[ax]
            cell = (cc[0] * gn[1] + cc[1]) * gn[2] + cc[2]
            nxt[count] = head[cell]
            head[cell] = count
            count += 1
    return pos, count


def random_spheres(n, radius, lo, size, seed, gap=0.0, max_tries=200):
    """n non-overlapping sphere centres in the box [lo, lo + size].

    Parameters
    ----------
    n : int
        Number of spheres.
    radius : float
        Radius [m] (all equal).
    lo, size : 3 floats
        Corner [m] and edge lengths [m] of the box; spheres lie inside.
    seed : int or numpy.random.SeedSequence
        Seed of the candidate stream.
    gap : float
        Minimum surface gap between spheres [m].
    max_tries : int
        Candidates per sphere before giving up.

    Returns
    -------
    ndarray, shape (n, 3)
        Centres [m].
    """
    lo = np.asarray(lo, dtype=float)
    size = np.asarray(size, dtype=float)
    if np.any(size <= 2 * radius):
        raise InputError(f"box {size.tolist()} m is too small for spheres of radius {radius} m")
    phi = n * 4.0 / 3.0 * math.pi * (radius + 0.5 * gap) ** 3 / float(np.prod(size))
    if phi > 0.3:
        raise InputError(f"volume fraction {phi:.3f} is too high for random sequential addition (<= 0.3)")
    rng = np.random.default_rng(seed)
    cand = rng.random((2 * n, 3))
    while True:
        pos, count = _rsa(cand, n, float(radius), float(gap), lo, size)
        if count == n:
            return pos
        if cand.shape[0] >= max_tries * n:
            raise InputError(f"placed only {count} of {n} spheres after {cand.shape[0]} candidates")
        cand = np.concatenate([cand, rng.random((cand.shape[0], 3))])
