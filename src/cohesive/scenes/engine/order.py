"""Cell-ordered storage of the scene engine: every step the particles are re-sorted along the cell grid.

At the start of a step every per-particle array (the :class:`State` fields)
is permuted so that the slots of one cell are consecutive and cells follow
their linear index (x-major).  Neighbour searches then read nearby memory
whatever the number of particles, and the cell lists follow from the sorted
cell keys without a linked-list build over random slots.  ``ids[s]`` is the
original particle id of slot s: every decision that depends on an index
(tie-breaks, the (lower, higher) order of a pair, which slot survives a
merge, the record) uses ids, so the run is bit-identical to one in the
original order.  Dead slots (removed by a merge) go to the end.

The phases that touch every particle, the two passes of the counting sort
included, are ``prange`` loops over fixed chunks (:data:`N_CHUNKS`, also
the number of key ranges of the sort), each writing only its own slots or
its own partial maximum; only the sort's offsets (N_CHUNKS² counts) are
serial here.  Results are therefore the same bit for bit for any number of
threads.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from cohesive.scenes.engine.cells import cell_of_particle

#: The per-particle arrays carried by the permutation: positions, velocities,
#: angular velocities (N, 3), radii, masses (N,), alive flags, collision
#: counters, original ids and the cell keys (N,).
State = namedtuple("State", ["pos", "vel", "omg", "rad", "mass", "alive", "cnt", "ids", "key", "bdy"])

#: chunks of the parallel loops (independent of the thread count)
N_CHUNKS = 64
# columns of the per-chunk bounds: v_max, r_max, min x, y, z (negated), max x, y, z, live count
N_BOUNDS = 9


@njit(cache=True)
def chunk(c, n):
    """Slots [start, stop) of chunk c of n slots."""
    size = (n + N_CHUNKS - 1) // N_CHUNKS
    return min(n, c * size), min(n, (c + 1) * size)


@njit(cache=True, parallel=True)
def bounds(pos, vel, rad, alive, part):
    """Largest speed [m/s] and radius [m] and the extent [m] of the live particles.

    ``part`` (N_CHUNKS, N_BOUNDS) is scratch.  Returns (vmax, rmax, mn, mx,
    n_alive), mn/mx of shape (3,) (inf / -inf without live particles).
    """
    n = pos.shape[0]
    for c in prange(N_CHUNKS):
        for k in range(N_BOUNDS):
            part[c, k] = -np.inf
        part[c, 0] = 0.0
        part[c, 1] = 0.0
        part[c, 8] = 0.0
        s0, s1 = chunk(c, n)
        for i in range(s0, s1):
            if alive[i]:
                v = math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)
                part[c, 0] = max(part[c, 0], v)
                part[c, 1] = max(part[c, 1], rad[i])
                part[c, 8] += 1.0
                for ax in range(3):
                    part[c, 2 + ax] = max(part[c, 2 + ax], -pos[i, ax])
                    part[c, 5 + ax] = max(part[c, 5 + ax], pos[i, ax])
    vmax = 0.0
    rmax = 0.0
    mn = np.full(3, np.inf)
    mx = np.full(3, -np.inf)
    n_alive = 0
    for c in range(N_CHUNKS):
        n_alive += int(part[c, 8])
        vmax = max(vmax, part[c, 0])
        rmax = max(rmax, part[c, 1])
        for ax in range(3):
            mn[ax] = min(mn[ax], -part[c, 2 + ax])
            mx[ax] = max(mx[ax], part[c, 5 + ax])
    return vmax, rmax, mn, mx, n_alive


@njit(cache=True)
def grid_shape(lo, hi, mn, mx, rmax, hcell, cap, glo, gw, gn):
    """Cells of width >= hcell [m] over the box (periodic / walled axes) or the
    particles' extent mn..mx plus r_max (open axes); hcell grows by 1.25 until
    at most ``cap`` cells remain.  Writes glo, gw, gn (grid origin [m], cell
    width [m], cells per axis); returns the number of cells."""
    ext = np.zeros(3)
    for ax in range(3):
        if math.isinf(lo[ax]) or math.isinf(hi[ax]):
            glo[ax] = mn[ax] - rmax
            ext[ax] = mx[ax] - mn[ax] + 2.0 * rmax
        else:
            glo[ax] = lo[ax]
            ext[ax] = hi[ax] - lo[ax]
    while True:
        total = 1
        for ax in range(3):
            gn[ax] = max(1, int(ext[ax] / hcell))
            gw[ax] = ext[ax] / gn[ax]
            total *= gn[ax]
        if total <= cap:
            return total
        hcell *= 1.25


@njit(cache=True)
def key_range(k, ncell):
    """The key range (0 .. N_CHUNKS - 1) of cell key k in 0 .. ncell: contiguous, non-decreasing in k."""
    return (k * N_CHUNKS) // (ncell + 1)


@njit(cache=True, parallel=True)
def cell_keys(pos, alive, glo, gw, gn, periodic, ncell, key, counts):
    """key[s]: the cell of slot s (ncell for a dead slot); counts[c, r]: the slots of
    chunk c in key range r (:func:`key_range`), the first pass of :func:`counting_sort`."""
    n = pos.shape[0]
    for c in prange(N_CHUNKS):
        for r in range(N_CHUNKS):
            counts[c, r] = 0
        s0, s1 = chunk(c, n)
        for s in range(s0, s1):
            k = cell_of_particle(pos, s, glo, gw, gn, periodic) if alive[s] else ncell
            key[s] = k
            counts[c, key_range(k, ncell)] += 1


@njit(cache=True)
def counting_sort(key, ncell, start, dest, head, key_sorted, tmp, counts):
    """Stable sort of the slots by cell key, in two parallel passes.

    Writes dest[s] (the new slot of slot s), key_sorted[dest[s]] = key[s] and
    head[c] (the first new slot of cell c, -1 if empty; c < ncell).
    ``start`` (>= ncell + 1 entries) and ``tmp`` (N) are scratch; ``counts``
    (N_CHUNKS + 1, N_CHUNKS) holds the per-chunk counts of the key ranges
    (:func:`cell_keys`).  Pass 1 splits the slots into N_CHUNKS contiguous
    key ranges (stable, from the per-chunk counts); pass 2 sorts every range
    by counting its cells.  The result is the serial stable counting sort's,
    for any number of threads.
    """
    c_hi = counts.shape[0] - 1
    total = 0
    for r in range(N_CHUNKS):  # offsets, range-major then chunk: counts[c, r] -> first slot
        for c in range(c_hi):
            m = counts[c, r]
            counts[c, r] = total
            total += m
    for r in range(N_CHUNKS):
        counts[c_hi, r] = counts[0, r]
    split_ranges(key, ncell, counts, tmp)
    sort_ranges(key, ncell, counts[c_hi], start, dest, head, key_sorted, tmp)


@njit(cache=True, parallel=True)
def split_ranges(key, ncell, offsets, tmp):
    """tmp: the slots grouped by key range, in slot order within a range (offsets[c, r]: first position)."""
    n = key.shape[0]
    for c in prange(N_CHUNKS):
        s0, s1 = chunk(c, n)
        for s in range(s0, s1):
            r = key_range(key[s], ncell)
            tmp[offsets[c, r]] = s
            offsets[c, r] += 1


@njit(cache=True, parallel=True)
def sort_ranges(key, ncell, first, start, dest, head, key_sorted, tmp):
    """Counting sort of every key range r (slots tmp[first[r]:first[r+1]], keys of the range only)."""
    n = key.shape[0]
    for r in prange(N_CHUNKS):
        k0 = -((-r * (ncell + 1)) // N_CHUNKS)  # the smallest key of range r
        k1 = -((-(r + 1) * (ncell + 1)) // N_CHUNKS)
        p0 = first[r]
        p1 = first[r + 1] if r + 1 < N_CHUNKS else n
        for k in range(k0, k1):
            start[k] = 0
        for p in range(p0, p1):
            start[key[tmp[p]]] += 1
        pos = p0
        for k in range(k0, k1):
            m = start[k]
            if k < ncell:
                head[k] = pos if m > 0 else -1
            start[k] = pos
            pos += m
        for p in range(p0, p1):
            s = tmp[p]
            k = key[s]
            dest[s] = start[k]
            key_sorted[start[k]] = k
            start[k] += 1


@njit(cache=True)
def permute(dest, a, b, ncell, nxt, prv, cell_of):
    """b[dest[s]] = a[s] for every per-particle array of state a (into state b, whose
    ``key`` is already sorted), and the cell lists of b (see :func:`permute_arrays`)."""
    permute_arrays(dest, a.pos, a.vel, a.omg, a.rad, a.mass, a.alive, a.cnt, a.ids,
                   b.pos, b.vel, b.omg, b.rad, b.mass, b.alive, b.cnt, b.ids, b.key, ncell, nxt, prv, cell_of)


@njit(cache=True, parallel=True)
def permute_arrays(dest, pos, vel, omg, rad, mass, alive, cnt, ids,
                   pos2, vel2, omg2, rad2, mass2, alive2, cnt2, ids2, key2, ncell, nxt, prv, cell_of):
    """The gather of :func:`permute` (flat arrays: parallel loops take no tuples) and the
    cell lists of the sorted keys key2: the runs of equal keys, in slot order."""
    n = dest.shape[0]
    for c in prange(N_CHUNKS):
        s0, s1 = chunk(c, n)
        for s in range(s0, s1):
            d = dest[s]
            for k in range(3):
                pos2[d, k] = pos[s, k]
                vel2[d, k] = vel[s, k]
                omg2[d, k] = omg[s, k]
            rad2[d] = rad[s]
            mass2[d] = mass[s]
            alive2[d] = alive[s]
            cnt2[d] = cnt[s]
            ids2[d] = ids[s]
            k = key2[s]
            if k >= ncell:
                nxt[s] = -1
                prv[s] = -1
                cell_of[s] = -1
            else:
                cell_of[s] = k
                prv[s] = s - 1 if s > 0 and key2[s - 1] == k else -1
                nxt[s] = s + 1 if s + 1 < n and key2[s + 1] == k else -1


@njit(cache=True, parallel=True)
def inverse(ids, slot):
    """slot[ids[s]] = s."""
    n = ids.shape[0]
    for c in prange(N_CHUNKS):
        s0, s1 = chunk(c, n)
        for s in range(s0, s1):
            slot[ids[s]] = s
