"""Cell list and event tree of the scene engine.

* an O(N) cell list (doubly linked lists per cell) built on the virtual
  start positions x0 at the start of a step; a particle whose trajectory
  changes is moved to the cell of its new x0 (:func:`rebin`);
* a tournament tree over the particles, keyed by (event time, index), yields
  the next event in O(log N).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


# ---------------------------------------------------------------------------
# cell list
# ---------------------------------------------------------------------------
@njit(cache=True)
def coord(x, glo, gw, gn, per):
    """Cell index along one axis: floor((x - glo)/gw), wrapped or clamped."""
    c = int(math.floor((x - glo) / gw))
    if per:
        c = c % gn
    elif c < 0:
        c = 0
    elif c >= gn:
        c = gn - 1
    return c


@njit(cache=True)
def cell_coord(x, ax, glo, gw, gn, periodic):
    return coord(x, glo[ax], gw[ax], gn[ax], periodic[ax])


@njit(cache=True)
def cell_of_particle(x0, i, glo, gw, gn, periodic):
    c0 = cell_coord(x0[i, 0], 0, glo, gw, gn, periodic)
    c1 = cell_coord(x0[i, 1], 1, glo, gw, gn, periodic)
    c2 = cell_coord(x0[i, 2], 2, glo, gw, gn, periodic)
    return (c0 * gn[1] + c1) * gn[2] + c2


@njit(cache=True)
def cell_insert(i, c, head, nxt, prv, cell_of):
    cell_of[i] = c
    prv[i] = -1
    nxt[i] = head[c]
    if head[c] >= 0:
        prv[head[c]] = i
    head[c] = i


@njit(cache=True)
def cell_remove(i, head, nxt, prv, cell_of):
    c = cell_of[i]
    if prv[i] >= 0:
        nxt[prv[i]] = nxt[i]
    else:
        head[c] = nxt[i]
    if nxt[i] >= 0:
        prv[nxt[i]] = prv[i]
    nxt[i] = -1
    prv[i] = -1
    cell_of[i] = -1


@njit(cache=True)
def wrap(a, n):
    """a mod n for -n <= a < 2n (a neighbour offset never exceeds one period)."""
    if a < 0:
        return a + n
    if a >= n:
        return a - n
    return a


@njit(cache=True)
def axis_range(c, k, n, periodic):
    """(start, stop, wrap) of the cell indices within k layers of c."""
    if periodic:
        if 2 * k + 1 >= n:
            return 0, n, False
        return c - k, c + k + 1, True
    return max(0, c - k), min(n, c + k + 1), False


@njit(cache=True)
def rebin(i, x0, glo, gw, gn, periodic, head, nxt, prv, cell_of):
    """Move particle i to the cell of its (new) virtual start position."""
    cell_remove(i, head, nxt, prv, cell_of)
    cell_insert(i, cell_of_particle(x0, i, glo, gw, gn, periodic), head, nxt, prv, cell_of)


@njit(cache=True)
def build_grid(pos, alive, lo, hi, periodic, rmax, hcell, cap, glo, gw, gn, head, nxt, prv, cell_of):
    """Cell grid on the start positions and every live particle binned into it.

    Cells of width >= hcell [m] over the box (periodic / walled axes) or the
    particles' extent plus r_max (open axes); hcell grows by 1.25 until at
    most ``cap`` cells remain.  Writes glo, gw, gn (grid origin [m], cell
    width [m], cells per axis) and the lists; returns ``head`` (reallocated
    when the grid outgrew it).
    """
    n = pos.shape[0]
    ext = np.zeros(3)
    for ax in range(3):
        if math.isinf(lo[ax]) or math.isinf(hi[ax]):
            mn = np.inf
            mx = -np.inf
            for i in range(n):
                if alive[i]:
                    mn = min(mn, pos[i, ax])
                    mx = max(mx, pos[i, ax])
            glo[ax] = mn - rmax
            ext[ax] = mx - mn + 2.0 * rmax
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
            break
        hcell *= 1.25
    ncell = gn[0] * gn[1] * gn[2]
    if head.shape[0] < ncell:
        head = np.full(ncell, -1, dtype=np.int64)
    else:
        head[:ncell] = -1
    for i in range(n):
        if alive[i]:
            cell_insert(i, cell_of_particle(pos, i, glo, gw, gn, periodic), head, nxt, prv, cell_of)
    return head


# ---------------------------------------------------------------------------
# event tree (tournament tree over particles, keyed by (event time, index))
# ---------------------------------------------------------------------------
@njit(cache=True)
def better(a, b, ev_t):
    """Particle a's event precedes b's (earlier time, then lower index; -1 loses)."""
    if a < 0:
        return False
    if b < 0:
        return True
    if ev_t[a] < ev_t[b]:
        return True
    if ev_t[a] == ev_t[b] and a < b:
        return True
    return False


@njit(cache=True)
def tree_build(tree, M, n, ev_t):
    """Fill the tree (2 M nodes, M >= n leaves) bottom-up from the event times."""
    for k in range(M):
        tree[M + k] = k if k < n else -1
    for node in range(M - 1, 0, -1):
        l = tree[2 * node]
        r = tree[2 * node + 1]
        tree[node] = l if better(l, r, ev_t) else r


@njit(cache=True)
def tree_update(tree, M, i, ev_t):
    """Replay the matches on the path of leaf i after ev_t[i] changed."""
    node = (M + i) // 2
    while node >= 1:
        l = tree[2 * node]
        r = tree[2 * node + 1]
        tree[node] = l if better(l, r, ev_t) else r
        node //= 2


