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
from numba import njit, types
from numba.core import cgutils
from numba.core.imputils import impl_ret_untracked
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array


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
#: floating-point licence of the summation kernels: reassociation (so that the
#: compiler vectorises the sums) and fused multiply-adds; no assumption about
#: NaN or infinity (the callers test for them)
FASTMATH = {"reassoc", "contract"}
#: the stored layout's Chebyshev terms per direction of a 2-D patch and of a
#: 1-D patch: the evaluation kernels take them as compile-time constants, and
#: no other size (a map file with another is refused when loaded)
FIXED_2D = 7
FIXED_1D = 10


@intrinsic
def scratch(typingctx, n):
    """A float64 array of ``n`` (a literal int) elements on the caller's stack.

    No heap allocation and no reference counting: valid only inside the
    function that called it (never return it).  numba cannot allocate a
    fixed-size local array otherwise; ``np.empty`` per evaluation cost
    ~50 ns, a fifth of the whole map evaluation.
    """
    if not isinstance(n, types.IntegerLiteral):
        return None
    size = n.literal_value
    ret = types.Array(types.float64, 1, "C")

    def codegen(context, builder, sig, args):
        ptr = cgutils.alloca_once(builder, context.get_value_type(types.float64), size=size)
        ary = make_array(ret)(context, builder)
        intp = context.get_value_type(types.intp)
        populate_array(ary, data=ptr, shape=[intp(size)], strides=[intp(8)], itemsize=intp(8), meminfo=None)
        return impl_ret_untracked(context, builder, ret, ary._getvalue())

    return ret(n), codegen


def _unowned(context, builder, ty, val):
    """``val`` (an array or a nested tuple of arrays) with every array's meminfo and parent cleared."""
    if isinstance(ty, types.Array):
        a = make_array(ty)(context, builder, val)
        a.meminfo = cgutils.get_null_value(a.meminfo.type)
        a.parent = cgutils.get_null_value(a.parent.type)
        return a._getvalue()
    if isinstance(ty, types.BaseTuple):
        out = cgutils.get_null_value(val.type)
        for i, t in enumerate(ty.types):
            out = builder.insert_value(out, _unowned(context, builder, t, builder.extract_value(val, i)), i)
        return out
    return val


@intrinsic
def borrowed(typingctx, data):
    """``data`` (a nested tuple of arrays) as borrowed views without reference counts.

    Unpacking a tuple of arrays makes numba take and drop a reference to
    every array (an atomic operation each); the map's ``data`` holds 25
    arrays, and those reference counts cost ~0.1 us per evaluation.  The
    views are valid while ``data`` is, i.e. inside the calling kernel only:
    never return or store them.
    """
    if not isinstance(data, (types.BaseTuple, types.Array)):
        return None

    def codegen(context, builder, sig, args):
        return impl_ret_untracked(context, builder, sig.return_type, _unowned(context, builder, sig.args[0], args[0]))

    return data(data), codegen


@intrinsic
def sub_view(typingctx, arr, i, n):
    """1-D view of elements [i n, (i + 1) n) of a C-contiguous array in flat (C) order, borrowed.

    E.g. ``sub_view(coef, p * n_out + k, nx * ny)`` is the coefficient block
    of output k of patch p.  No reshape at run time, no reference counting and
    no bounds check: valid only while ``arr`` is alive, inside the caller.
    """
    if not (isinstance(arr, types.Array) and arr.layout == "C" and isinstance(i, types.Integer)
            and isinstance(n, types.Integer)):
        return None
    ret = types.Array(arr.dtype, 1, "C")

    def codegen(context, builder, sig, args):
        a, ii, nn = args
        src = make_array(sig.args[0])(context, builder, a)
        dst = make_array(ret)(context, builder)
        intp = types.intp
        ii = context.cast(builder, ii, sig.args[1], intp)
        nn = context.cast(builder, nn, sig.args[2], intp)
        data = builder.gep(src.data, [builder.mul(ii, nn)])
        populate_array(dst, data=data, shape=[nn], strides=[src.itemsize], itemsize=src.itemsize, meminfo=None)
        return impl_ret_untracked(context, builder, ret, dst._getvalue())

    return ret(arr, i, n), codegen


@njit(cache=True)
def find_patch(nodes, split, x, y):
    """Patch index of (x, y) by descent from the root (-1: an empty patch outside the domain)."""
    return descend(nodes, split, 0, x, y)


@njit(cache=True, inline="always")
def descend(nodes, split, i, x, y):
    """Patch index of (x, y) by descent from node ``i``."""
    while nodes[i, 0] >= 0:
        v = x if nodes[i, 0] == 0 else y
        i = nodes[i, 1] if v < split[i] else nodes[i, 2]
    return nodes[i, 1]


@njit(cache=True, inline="always")
def find_leaf(nodes, split, grid, gbox, x, y):
    """Patch index of (x, y) through the index grid (:func:`index_grid`), then descent.

    ``gbox`` = (x0, cells per unit x, y0, cells per unit y); a point outside
    the grid is clamped to its edge cells (the descent decides).
    """
    cx = int((x - gbox[0]) * gbox[1])
    cy = int((y - gbox[2]) * gbox[3])
    cx = min(max(cx, 0), grid.shape[0] - 1)
    cy = min(max(cy, 0), grid.shape[1] - 1)
    return descend(nodes, split, grid[cx, cy], x, y)


@njit(cache=True, inline="always")
def _local(box, p, d, v):
    """The local coordinate in [-1, 1] of v along direction d (0: x, 1: y) of patch p."""
    a = box[p, 2 * d]
    b = box[p, 2 * d + 1]
    return (2.0 * v - a - b) / (b - a)


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def patch_values(coef, box, p, x, y, k0, k1, out):
    """Outputs k0..k1-1 of 2-D patch p at (x, y) into out[0:k1-k0].

    For patches of FIXED_2D x FIXED_2D terms only (the stored layout,
    :func:`cohesive.collision_map.index.evaluation_layout`; checked when a map
    is loaded), with every loop bound a compile-time constant: per output,
    the rows of the coefficient block are summed with weights T_i(xi) into
    FIXED_2D accumulators (r_j = sum_i c_ij T_i(xi)), then r . T(eta); the
    compiler unrolls the loops and keeps the recurrences in registers.

    Measured 2026-12-22 (one 7 x 7 patch hot in L1): one output 23 ns, six
    62 ns, against 46 and 77 ns for the previous form for any size (the
    products T_i T_j formed once into a buffer, one dot product per output:
    its scalar stores stall the dot product's vector loads).  A branch to
    that form for other sizes, in this function, cost 15 ns per call here
    and in the callers ~12 s more compile time: hence one size.
    ``error_model="numpy"``: no ZeroDivisionError branch for the box widths
    (never zero).
    """
    n = FIXED_2D
    n_out = coef.shape[1]
    tx = scratch(FIXED_2D)
    ty = scratch(FIXED_2D)
    r = scratch(FIXED_2D)
    _recurrence(_local(box, p, 0, x), n, tx)
    _recurrence(_local(box, p, 1, y), n, ty)
    for k in range(k0, k1):
        c = sub_view(coef, p * n_out + k, n * n)
        t0 = tx[0]
        for j in range(n):
            r[j] = t0 * c[j]
        for i in range(1, n):
            ti = tx[i]
            for j in range(n):
                r[j] += ti * c[i * n + j]
        acc = 0.0
        for j in range(n):
            acc += r[j] * ty[j]
        out[k - k0] = acc


@njit(cache=True, inline="always")
def _recurrence(t, n, out):
    """T_0(t) .. T_{n-1}(t) into out[0:n] (n >= 2), the last two values carried in registers."""
    a = 1.0
    b = t
    out[0] = a
    out[1] = b
    for i in range(2, n):
        c = 2.0 * t * b - a
        out[i] = c
        a = b
        b = c


@njit(cache=True, fastmath=FASTMATH, error_model="numpy")
def line_values(coef, box, p, x, k0, k1, out):
    """Outputs k0..k1-1 of 1-D patch p at x into out[0:k1-k0].

    For patches of FIXED_1D terms only (the stored layout, checked when a
    map is loaded): T_0..T_{n-1} once, then one dot product per output.
    Clenshaw per output (the previous form) is a chain of n dependent
    multiply-adds for every output, the shared T_i one chain for all of
    them (one output: 20 vs 24 ns, the four of the g = 0 line: 20 vs 52 ns;
    one patch hot in L1, measured 2026-12-22).
    """
    n = FIXED_1D
    n_out = coef.shape[1]
    t = scratch(FIXED_1D)
    _recurrence(_local(box, p, 0, x), n, t)
    for k in range(k0, k1):
        c = sub_view(coef, p * n_out + k, n)
        acc = 0.0
        for i in range(n):
            acc += c[i] * t[i]
        out[k - k0] = acc


@njit(cache=True)
def eval_output(coef, box, p, k, x, y):
    """Value of output k of patch p at (x, y) (Clenshaw in y inside a sum over T_i(x)).

    The reference form (one output, no scratch); :func:`patch_values` is the fast path.
    """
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
    """Output k of a tree at (x, y) (descent from the root); NaN in an empty patch."""
    p = find_patch(nodes, split, x, y)
    if p < 0:
        return math.nan
    return eval_output(coef, box, p, k, x, y)


@njit(cache=True)
def _eval_points(nodes, split, box, coef, x, y, out):
    for i in range(x.shape[0]):
        for k in range(out.shape[1]):
            out[i, k] = eval_tree(nodes, split, box, coef, k, x[i], y[i])


def eval_points(tree: dict, x, y=None) -> np.ndarray:
    """Every output of a tree (:func:`eval_tree`) at the points (x, y): [n, n_out] (the builder's batch form)."""
    x = np.ascontiguousarray(np.asarray(x, dtype=float).ravel())
    y = np.zeros(x.size) if y is None else np.ascontiguousarray(np.broadcast_to(np.asarray(y, dtype=float).ravel(), x.shape))
    out = np.empty((x.size, tree["coef"].shape[1]))
    _eval_points(tree["nodes"], tree["split"], tree["box"], tree["coef"], x, y, out)
    return out
