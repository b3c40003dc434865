"""Piecewise tensor-product Chebyshev series on a k-d tree of patches.

A *tree* is four arrays (the layout of the map file, docs/collision_map.md):

* ``nodes`` int64 [n_nodes, 3]: (split dimension, left, right) of an inner
  node; a leaf has split dimension -1 and ``left`` = its patch index (-1 for
  a patch outside the domain, never built);
* ``split`` float64 [n_nodes]: split coordinate of an inner node (a point
  with coordinate < split goes left);
* ``box`` float64 [n_patches, 4]: (x0, x1, y0, y1) of each patch;
* ``coef`` float64 [n_patches, n_out, nx, ny]: Chebyshev coefficients, the
  value of output k at (x, y) being sum_ij coef[p, k, i, j] T_i(xi) T_j(eta)
  with xi = (2x - x0 - x1)/(x1 - x0), eta likewise (ny = 1 for a 1-D tree).

Patches are built adaptively (:func:`build_tree`): the function is sampled
at the Chebyshev points of the first kind of a patch, the coefficients follow
from a discrete cosine transform, and the patch is halved along every
direction whose trailing coefficients exceed the tolerance (an a posteriori
error estimate; the tail of a Chebyshev series of an analytic function
decays geometrically, so the last two coefficients bound the truncation
error to within a small factor).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


def cheb_points(n: int) -> np.ndarray:
    """Chebyshev points of the first kind on [-1, 1] (n of them, descending)."""
    return np.cos(np.pi * (np.arange(n) + 0.5) / n)


def cheb_matrix(n: int) -> np.ndarray:
    """Matrix M with coefficients c = M f for values f at :func:`cheb_points`."""
    k = np.arange(n)[:, None]
    j = np.arange(n)[None, :]
    M = 2.0 / n * np.cos(np.pi * k * (j + 0.5) / n)
    M[0] *= 0.5
    return M


def patch_points(boxes: np.ndarray, nx: int, ny: int) -> tuple:
    """Sample points of patches: arrays X, Y of shape [n_patches, nx, ny]."""
    tx = cheb_points(nx)
    ty = cheb_points(ny) if ny > 1 else np.zeros(1)
    x0, x1, y0, y1 = (boxes[:, i][:, None, None] for i in range(4))
    X = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * tx[None, :, None]
    Y = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * ty[None, None, :]
    return np.broadcast_to(X, (boxes.shape[0], nx, ny)).copy(), np.broadcast_to(Y, (boxes.shape[0], nx, ny)).copy()


def coefficients(F: np.ndarray) -> np.ndarray:
    """Coefficients [n_patches, n_out, nx, ny] of values F [n_patches, nx, ny, n_out]."""
    nx, ny = F.shape[1], F.shape[2]
    Mx = cheb_matrix(nx)
    My = cheb_matrix(ny) if ny > 1 else np.ones((1, 1))
    return np.einsum("ki,pijo,lj->pokl", Mx, F, My)


def tails(C: np.ndarray) -> tuple:
    """Trailing-coefficient error estimates per patch and output along x and y.

    Returns four arrays [n_patches, n_out]: max |c_ij| over the last two i
    (all j) and over the last two j (zero for a 1-D tree), and the same over
    the middle orders n/2 <= i < n - 2 (resp. j): a tail as large as the
    middle is a plateau, i.e. the noise of the samples, not truncation.
    """
    nx, ny = C.shape[2], C.shape[3]
    tx = np.abs(C[:, :, -2:, :]).max(axis=(2, 3))
    mx = np.abs(C[:, :, nx // 2:nx - 2, :]).max(axis=(2, 3))
    if ny > 2:
        ty = np.abs(C[:, :, :, -2:]).max(axis=(2, 3))
        my = np.abs(C[:, :, :, ny // 2:ny - 2]).max(axis=(2, 3))
    else:
        ty = my = np.zeros_like(tx)
    return tx, ty, mx, my


def _refinement(tx, ty, mx, my, tol, b, depth, max_depth, min_width, noise):
    """Whether one patch is halved: (can, want, stalled, ratio).

    ``want``: a tail (per direction, trailing coefficients ``tx``/``ty``
    against ``tol``) is above the tolerance and not accepted by the noise
    allowance; ``stalled``: accepted by it (tails within ``noise`` x tol
    and a plateau, at least a tenth of the middle-order coefficients
    ``mx``/``my``); ``can``: per direction, wanted and below the depth and
    width caps; ``ratio``: the largest tail / tol per direction.
    """
    wide = (b[1] - b[0] > min_width[0], b[3] - b[2] > min_width[1])
    ratio = (float((tx / tol).max()), float((ty / tol).max()))
    want = [ratio[d] > 1.0 for d in (0, 1)]
    plateau = (bool(((tx <= tol) | (tx >= 0.1 * mx)).all()), bool(((ty <= tol) | (ty >= 0.1 * my)).all()))
    stalled = [want[d] and ratio[d] <= noise and plateau[d] for d in (0, 1)]
    noise_limited = any(stalled) and not any(w and not s for w, s in zip(want, stalled))
    if noise_limited:
        want = [False, False]
    can = [want[d] and depth[d] < max_depth[d] and wide[d] for d in (0, 1)]
    return can, any(want), noise_limited, ratio


def _halve(b, can, ratio):
    """(direction, midpoint, lower half, upper half) of patch ``b``: the direction with the larger tail if both can."""
    d = 0 if can[0] else 1
    if can[0] and can[1]:
        d = 0 if ratio[0] >= ratio[1] else 1
    mid = 0.5 * (b[2 * d] + b[2 * d + 1])
    lo, hi = b.copy(), b.copy()
    lo[2 * d + 1] = mid
    hi[2 * d] = mid
    return d, mid, lo, hi


def _split_node(nodes, split, nid, d, mid):
    """Make node ``nid`` an inner node halved in direction ``d`` at ``mid``; returns its two new (empty) children."""
    left, right = len(nodes), len(nodes) + 1
    nodes[nid] = [d, left, right]
    split[nid] = mid
    nodes += [[-1, -1, -1], [-1, -1, -1]]
    split += [0.0, 0.0]
    return left, right


def build_tree(func, box, nx, ny, tol, *, keep=None, max_depth=(24, 24), min_width=(0.0, 0.0), noise=1.0):
    """Adaptive patches of ``func`` over ``box``.

    Parameters
    ----------
    func : callable
        ``func(X, Y) -> F`` for flat arrays of points, F of shape [n, n_out].
    box : tuple of float
        (x0, x1, y0, y1) of the root patch (y0, y1 ignored when ny = 1).
    nx, ny : int
        Chebyshev points per patch and direction (ny = 1: a 1-D tree).
    tol : array_like
        Tolerance per output on the trailing coefficients.
    keep : callable, optional
        ``keep(boxes) -> bool array``; patches for which it is False lie
        outside the domain and are left empty (never sampled).
    max_depth : tuple of int
        Largest number of halvings per direction.
    min_width : tuple of float
        Patches narrower than this are never halved further.
    noise : float
        Noise allowance: a patch whose tail exceeds the tolerance by at most
        this factor is accepted when the tail is a plateau (at least a tenth
        of the middle-order coefficients: the noise of the samples, not
        truncation, which halving would not reduce).

    Returns
    -------
    dict
        ``nodes``, ``split``, ``box``, ``coef`` (see module docstring),
        ``n_samples`` (function evaluations), ``unresolved`` (patches that
        met a depth or width cap with the tail above tolerance) and
        ``noise_limited`` (patches accepted by the noise allowance).
    """
    tol = np.asarray(tol, dtype=float)
    nodes = [[-1, -1, -1]]
    split = [0.0]
    boxes_out, coefs_out = [], []
    pending = [(0, np.asarray(box, dtype=float), (0, 0))]
    n_samples = 0
    unresolved = 0
    noisy = 0
    while pending:
        boxes = np.array([p[1] for p in pending])
        alive = np.ones(len(pending), bool) if keep is None else np.asarray(keep(boxes), bool)
        idx = np.flatnonzero(alive)
        nxt = []
        for i in np.flatnonzero(~alive):
            nodes[pending[i][0]] = [-1, -1, -1]
        if idx.size:
            X, Y = patch_points(boxes[idx], nx, ny)
            F = np.asarray(func(X.ravel(), Y.ravel())).reshape(idx.size, nx, ny, -1)
            n_samples += X.size
            C = coefficients(F)
            tx, ty, mx, my = tails(C)
            for r, i in enumerate(idx):
                nid, b, depth = pending[i]
                can, want, stalled, ratio = _refinement(tx[r], ty[r], mx[r], my[r], tol, b, depth, max_depth, min_width, noise)
                noisy += stalled
                if not any(can):
                    unresolved += want
                    nodes[nid] = [-1, len(boxes_out), -1]
                    boxes_out.append(b)
                    coefs_out.append(C[r])
                    continue
                d, mid, lo, hi = _halve(b, can, ratio)
                left, right = _split_node(nodes, split, nid, d, mid)
                dl = (depth[0] + 1, depth[1]) if d == 0 else (depth[0], depth[1] + 1)
                nxt += [(left, lo, dl), (right, hi, dl)]
        pending = nxt
    n_out = tol.size
    return {
        "nodes": np.array(nodes, dtype=np.int64),
        "split": np.array(split, dtype=float),
        "box": np.array(boxes_out, dtype=float).reshape(-1, 4),
        "coef": np.array(coefs_out, dtype=float).reshape(-1, n_out, nx, ny),
        "n_samples": int(n_samples),
        "unresolved": int(unresolved),
        "noise_limited": int(noisy),
    }


# --------------------------------------------------------------------------
# evaluation kernels (callable from other numba kernels)
# --------------------------------------------------------------------------
@njit(cache=True)
def find_patch(nodes, split, x, y):
    """Patch index of (x, y) (-1: an empty patch outside the domain)."""
    i = 0
    while nodes[i, 0] >= 0:
        v = x if nodes[i, 0] == 0 else y
        i = nodes[i, 1] if v < split[i] else nodes[i, 2]
    return nodes[i, 1]


@njit(cache=True)
def eval_output(coef, box, p, k, x, y):
    """Value of output k of patch p at (x, y) (Clenshaw in y inside a sum over T_i(x))."""
    nx = coef.shape[2]
    ny = coef.shape[3]
    xi = (2.0 * x - box[p, 0] - box[p, 1]) / (box[p, 1] - box[p, 0])
    eta = 0.0
    if ny > 1:
        eta = (2.0 * y - box[p, 2] - box[p, 3]) / (box[p, 3] - box[p, 2])
    acc = 0.0
    t_prev = 1.0
    t_cur = xi
    for i in range(nx):
        ti = 1.0 if i == 0 else (xi if i == 1 else 2.0 * xi * t_cur - t_prev)
        if i >= 2:
            t_prev = t_cur
            t_cur = ti
        # inner sum over j by Clenshaw
        b1 = 0.0
        b2 = 0.0
        for j in range(ny - 1, 0, -1):
            b0 = coef[p, k, i, j] + 2.0 * eta * b1 - b2
            b2 = b1
            b1 = b0
        acc += ti * (coef[p, k, i, 0] + eta * b1 - b2)
    return acc


@njit(cache=True)
def eval_tree(nodes, split, box, coef, k, x, y):
    """Output k of a tree at (x, y); NaN in an empty patch."""
    p = find_patch(nodes, split, x, y)
    if p < 0:
        return math.nan
    return eval_output(coef, box, p, k, x, y)


@njit(cache=True)
def eval_patch(coef, box, p, x, y, k0, k1, out):
    """Outputs k0..k1-1 of patch p at (x, y) into out[0:k1-k0] (2-D patches).

    The Chebyshev polynomials are formed once per direction and every output
    is an independent sum of products (no dependency chain per term), which
    the compiler vectorises: several times faster than :func:`eval_output`
    per output.
    """
    nx = coef.shape[2]
    ny = coef.shape[3]
    xi = (2.0 * x - box[p, 0] - box[p, 1]) / (box[p, 1] - box[p, 0])
    eta = (2.0 * y - box[p, 2] - box[p, 3]) / (box[p, 3] - box[p, 2])
    T = np.empty(nx + ny)
    T[0] = 1.0
    T[1] = xi
    for i in range(2, nx):
        T[i] = 2.0 * xi * T[i - 1] - T[i - 2]
    T[nx] = 1.0
    T[nx + 1] = eta
    for j in range(2, ny):
        T[nx + j] = 2.0 * eta * T[nx + j - 1] - T[nx + j - 2]
    for k in range(k0, k1):
        acc = 0.0
        for i in range(nx):
            s = 0.0
            for j in range(ny):
                s += coef[p, k, i, j] * T[nx + j]
            acc += T[i] * s
        out[k - k0] = acc
