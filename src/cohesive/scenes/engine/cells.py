"""Cell list and event tree of the scene engine.

* an O(N) cell list (doubly linked lists per cell) on the virtual start
  positions x0, built at the start of a step from the cell-ordered storage
  (:mod:`.order`); a particle whose trajectory changes is moved to the cell
  of its new x0 (:func:`rebin`);
* a tournament tree over the slots, keyed by (event time, original id),
  yields the next event in O(log N).
"""
from __future__ import annotations

import math
from collections import namedtuple

from numba import njit, prange

#: subtrees of the event tree built in parallel (independent of the thread count)
TREE_SUBTREES = 64


@njit(cache=True)
def min_image(d, L, periodic):
    """Minimum-image component of a separation d along a periodic axis."""
    if periodic:
        return d - L * math.floor(d / L + 0.5)
    return d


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


# ---------------------------------------------------------------------------
# event tree (tournament tree over slots, keyed by (event time, original id))
# ---------------------------------------------------------------------------
@njit(cache=True)
def better(a, b, ev_t, ids):
    """Slot a's event precedes b's (earlier time, then lower original id; -1 loses)."""
    if a < 0:
        return False
    if b < 0:
        return True
    if ev_t[a] < ev_t[b]:
        return True
    if ev_t[a] == ev_t[b] and ids[a] < ids[b]:
        return True
    return False


@njit(cache=True, parallel=True)
def tree_build(tree, M, n, ev_t, ids):
    """Fill the tree (2 M nodes, M >= n leaves, M a power of 2) bottom-up from the event times.

    The subtrees below level ``top`` (at most TREE_SUBTREES of them) are built
    in parallel, then the nodes above them; every node is the same match of
    its two children as in a serial build.
    """
    top = 1
    while top < TREE_SUBTREES and top < M:
        top *= 2
    width = M // top  # leaves per subtree
    for t in prange(top):
        for k in range(t * width, (t + 1) * width):
            tree[M + k] = k if k < n else -1
        span = 1
        while span < width:  # levels from the leaves up to the subtree's root, top + t
            span *= 2
            first = (M + t * width) // span
            for node in range(first, first + width // span):
                l = tree[2 * node]
                r = tree[2 * node + 1]
                tree[node] = l if better(l, r, ev_t, ids) else r
    for node in range(top - 1, 0, -1):
        l = tree[2 * node]
        r = tree[2 * node + 1]
        tree[node] = l if better(l, r, ev_t, ids) else r


@njit(cache=True)
def tree_update(tree, M, i, ev_t, ids):
    """Replay the matches on the path of leaf i after ev_t[i] changed."""
    node = (M + i) // 2
    while node >= 1:
        l = tree[2 * node]
        r = tree[2 * node + 1]
        tree[node] = l if better(l, r, ev_t, ids) else r
        node //= 2


#: The cell grid of a step: list heads per cell, next / previous slot in the
#: cell, the cell of every slot, grid origin [m], cell width [m], cells per axis.
Grid = namedtuple("Grid", ["head", "nxt", "prv", "cell_of", "glo", "gw", "gn"])
#: The event queue of a step: every slot's earliest event (time [s from the
#: step start], partner code, the partner's collision counter at prediction)
#: and the tournament tree (2 M nodes, M = tree.shape[0] // 2 leaves).
Queue = namedtuple("Queue", ["ev_t", "ev_p", "ev_c", "tree"])
