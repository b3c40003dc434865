"""The evaluation layout of built trees: index grids and uniform 1-D patches.

Both are derived from a built tree (:func:`cohesive.collision_map.chebyshev.build_tree`)
without new integrator samples, and both only make evaluation cheaper:

* :func:`index_grid`: a uniform grid of cells over a tree's root box, each
  holding the deepest node whose box contains the whole cell.  A point's
  patch is found by one cell lookup and a short descent from that node
  instead of a descent from the root (up to 24 dependent, unpredictable
  comparisons in the separated strip).  Descending from the root gives the
  same patch: the grid is an accelerator, not data.
* :func:`uniform_line`: a 1-D tree re-expanded on 2^k equal patches of a
  lower degree (the Chebyshev series of a polynomial piece restricted to a
  sub-interval), so that its patch is the cell index itself and its sum has
  fewer terms; k is the smallest for which the re-expansion reproduces the
  tree to ``tol`` at points between the new nodes.
"""
from __future__ import annotations

import numpy as np

from cohesive.collision_map.chebyshev import cheb_points, coefficients, eval_points


def index_grid(tree: dict, root: tuple, cells: tuple) -> tuple:
    """Start node of every cell of a uniform grid over ``root``.

    Parameters
    ----------
    tree : dict
        ``nodes``, ``split`` of a built tree.
    root : tuple of float
        (x0, x1, y0, y1) of the tree's root box (y0 = y1 for a 1-D tree).
    cells : tuple of int
        Cells per direction (1 along y for a 1-D tree).

    Returns
    -------
    grid : numpy.ndarray
        int64 [cells_x, cells_y], the node to descend from.
    gbox : numpy.ndarray
        float64 [4]: x0, cells per unit x, y0, cells per unit y (0 for a 1-D tree).
    """
    nodes, split = tree["nodes"], tree["split"]
    gx, gy = int(cells[0]), int(cells[1])
    ex = np.linspace(root[0], root[1], gx + 1)
    ey = np.linspace(root[2], root[3], gy + 1) if gy > 1 else np.array([-np.inf, np.inf])
    lo = [np.repeat(ex[:-1], gy), np.tile(ey[:-1], gx)]
    hi = [np.repeat(ex[1:], gy), np.tile(ey[1:], gx)]
    node = np.zeros(gx * gy, dtype=np.int64)
    active = np.ones(node.size, bool)
    while active.any():
        d = nodes[node, 0]
        active &= d >= 0
        dd = np.where(active, d, 0)
        s = split[node]
        low = np.choose(dd, lo)
        high = np.choose(dd, hi)
        left = active & (high <= s)
        right = active & (low >= s)
        node = np.where(left, nodes[node, 1], np.where(right, nodes[node, 2], node))
        active &= left | right
    span_x = root[1] - root[0]
    span_y = root[3] - root[2]
    gbox = np.array([root[0], gx / span_x, root[2], gy / span_y if gy > 1 else 0.0])
    return node.reshape(gx, gy), gbox


def _complete_tree(x0: float, x1: float, k: int) -> tuple:
    """nodes, split of a complete binary tree of depth k over [x0, x1] (leaves left to right = patches 0..2^k-1)."""
    n_leaf = 2**k
    n_inner = n_leaf - 1
    nodes = np.full((n_inner + n_leaf, 3), -1, dtype=np.int64)
    split = np.zeros(n_inner + n_leaf)
    edges = np.linspace(x0, x1, n_leaf + 1)
    for i in range(n_inner):
        level = int(np.floor(np.log2(i + 1)))
        pos = i + 1 - 2**level
        width = n_leaf >> level
        nodes[i] = (0, 2 * i + 1, 2 * i + 2)
        split[i] = edges[pos * width + width // 2]
    nodes[n_inner:, 1] = np.arange(n_leaf)
    return nodes, split


def uniform_line(tree: dict, x0: float, x1: float, n: int, tol, k_min: int = 0, k_max: int = 12) -> dict:
    """Re-expand a 1-D tree on 2^k equal patches of n Chebyshev terms.

    Parameters
    ----------
    tree : dict
        A built 1-D tree (``nodes``, ``split``, ``box``, ``coef``) over [x0, x1].
    n : int
        Chebyshev terms per new patch.
    tol : array_like
        Largest allowed |new - old| per output, checked at the midpoints
        between the new Chebyshev points and at +-0.999 of each new patch.
    k_min, k_max : int
        Range of k tried (the smallest that meets ``tol`` is kept).

    Returns
    -------
    dict
        A tree (``nodes``, ``split``, ``box``, ``coef``) with ``k`` and
        ``max_change`` (per output, at the check points).
    """
    tol = np.asarray(tol, dtype=float)
    n_out = tree["coef"].shape[1]

    def old(x):
        return eval_points(tree, x)

    t = cheb_points(n)
    # inside the patch only: the old tree may jump at its own patch edges by its noise
    chk = np.concatenate([[-0.999, 0.999], 0.5 * (t[1:] + t[:-1])])
    for k in range(k_min, k_max + 1):
        edges = np.linspace(x0, x1, 2**k + 1)
        a, b = edges[:-1, None], edges[1:, None]
        xs = 0.5 * (a + b) + 0.5 * (b - a) * t[None, :]
        F = old(xs.ravel()).reshape(2**k, n, 1, n_out)
        C = coefficients(F)
        xc = 0.5 * (a + b) + 0.5 * (b - a) * chk[None, :]
        Tm = np.cos(np.outer(np.arccos(np.clip(chk, -1, 1)), np.arange(n)))  # [n_chk, n]
        new = np.einsum("pon,cn->pco", C[:, :, :, 0], Tm)
        change = np.abs(new - old(xc.ravel()).reshape(2**k, chk.size, n_out)).max(axis=(0, 1))
        if (change <= tol).all() or k == k_max:
            break
    nodes, split = _complete_tree(x0, x1, k)
    box = np.column_stack([edges[:-1], edges[1:], np.zeros(2**k), np.zeros(2**k)])
    return {"nodes": nodes, "split": split, "box": box, "coef": C, "k": k, "max_change": change.tolist()}


#: index-grid cells per direction of the 2-D trees (powers of two: the cells
#: then align with the trees' halvings)
GRID_2D = (64, 64)
#: largest |change| of a 1-D output on re-expansion (:func:`uniform_line`),
#: far below the build tolerances (1e-9 in ln g_s, 1e-8 elsewhere)
LINE_TOL = 1e-11


#: largest |change| of a 2-D output on re-expansion (:func:`reexpand_2d`), as a
#: fraction of the tree's build tolerance: a tenth (1e-9 for the default 1e-8,
#: relative in the logarithmic outputs, absolute in e; below a hundredth of the
#: validated errors)
PATCH_TOL_FRACTION = 0.1


def evaluation_layout(trees: dict, meta, n_line: int, n_patch: int, tols: dict) -> dict:
    """The trees as stored: 1-D trees on uniform patches, 2-D trees on n_patch x n_patch terms, index grids.

    Parameters
    ----------
    trees : dict
        Built trees ``strip``, ``boundary``, ``zero``, ``comp``, ``trans`` and ``over``
        (the last three may be None: then empty trees, every point outside them).
    meta : array_like
        The map's meta vector (:mod:`cohesive.collision_map.kernel`).
    n_line : int
        Chebyshev terms per uniform 1-D patch.
    n_patch : int
        Chebyshev terms per direction of the stored 2-D patches (the
        evaluation kernels take no other size): a tree built with more is
        re-expanded (:func:`reexpand_2d`, to ``PATCH_TOL_FRACTION`` x its
        tolerance), one built with fewer padded with zero coefficients (the
        same series).
    tols : dict
        Build tolerance of each 2-D tree (``strip``, ``comp``, ``over``).

    Returns
    -------
    dict
        Tree name -> dict with ``nodes``, ``split``, ``box``, ``coef``, ``grid``, ``gbox``
        (and ``k``, ``max_change`` for the 1-D trees).

    Raises
    ------
    ValueError
        A built patch that no division into at most 8 x 8 sub-patches
        reproduces (then the map cannot be stored; the message says what to change).
    """
    L0, L1, X0, X1, X_end, u_max = (float(v) for v in meta[:6])
    X_comp, W0, W1 = (float(v) for v in meta[7:10])
    out = {}
    for name, (a, b) in (("boundary", (X0, X_end)), ("zero", (X0, X1)), ("trans", (X_comp, X1))):
        if trees.get(name) is None:
            line = _empty_tree(1, n_line, 1)
            line["grid"], line["gbox"] = index_grid(line, (a, a + 1.0, 0.0, 0.0), (1, 1))
        else:
            line = uniform_line(trees[name], a, b, n_line, LINE_TOL)
            line["grid"], line["gbox"] = index_grid(line, (a, b, 0.0, 0.0), (2 ** line["k"], 1))
        out[name] = line
    roots = {"strip": (X0, X_end, 0.0, u_max), "comp": (X0, X_comp if X_comp > X0 else X0 + 1.0, L0, L1),
             "over": (X_comp, X1 if X1 > X_comp else X_comp + 1.0, W0, W1)}
    for name, root in roots.items():
        t = trees.get(name)
        t = dict(_empty_tree(2, n_patch, n_patch) if t is None else t)
        m = t["coef"].shape[2]
        if t["coef"].shape[0] and m > n_patch:
            tol = PATCH_TOL_FRACTION * tols[name]
            t = reexpand_2d(t, n_patch, tol)
            if t["kept"]:
                raise ValueError(f"{name} tree: {t['kept']} built patches of {m} x {m} terms cannot be re-expanded on "
                                 f"at most 8 x 8 sub-patches of {n_patch} x {n_patch} terms to {tol:g}; build with "
                                 f"degree <= {n_patch} or a larger tolerance")
        elif t["coef"].shape[0] and m < n_patch:
            t = pad_2d(t, n_patch)
        t["grid"], t["gbox"] = index_grid(t, root, GRID_2D)
        out[name] = t
    return out


def pad_2d(tree: dict, n: int) -> dict:
    """A 2-D tree of fewer terms with its coefficients padded to n x n by zeros (the same series)."""
    C = tree["coef"]
    P, K, mx, my = C.shape
    coef = np.zeros((P, K, n, n))
    coef[:, :, :mx, :my] = C
    return dict(tree, coef=coef, max_change=[0.0] * K)


def _empty_tree(n_out: int, nx: int, ny: int) -> dict:
    """A tree without patches (every point outside it), in the stored layout's array kinds."""
    return {"nodes": np.array([[-1, -1, -1]], dtype=np.int64), "split": np.zeros(1), "box": np.zeros((0, 4)),
            "coef": np.zeros((0, n_out, nx, ny))}


def _tmat(t, n):
    """T_0..T_{n-1} at the points t: [len(t), n]."""
    return np.cos(np.outer(np.arccos(np.clip(t, -1.0, 1.0)), np.arange(n)))


def _sub_coefficients(C, m, sx, sy, a, b):
    """Degree-m coefficients [P, n_out, m, m] of the old series C on sub-patch (a, b) of an sx x sy division."""
    n = C.shape[2]
    tn = cheb_points(m)
    xa, xb = -1.0 + 2.0 * a / sx, -1.0 + 2.0 * (a + 1) / sx
    ya, yb = -1.0 + 2.0 * b / sy, -1.0 + 2.0 * (b + 1) / sy
    Tx = _tmat(0.5 * (xa + xb) + 0.5 * (xb - xa) * tn, n)
    Ty = _tmat(0.5 * (ya + yb) + 0.5 * (yb - ya) * tn, n)
    # the stored coefficients: kept in the three-operand form, whose rounding the map files have
    F = np.einsum("xi,pkij,yj->pxyk", Tx, C, Ty)
    return coefficients(F), (xa, xb, ya, yb)


def _values(C, Tx, Ty):
    """Values [P, n_out, nx, ny] of the series C [P, n_out, n, n] at the T-matrices Tx [nx, n], Ty [ny, n].

    One direction at a time: the three-operand einsum loops over every (i, j)
    per value, ~10x slower (only the acceptance test of :func:`reexpand_2d`
    uses this; its values differ from that form by rounding).
    """
    return np.einsum("pkxj,yj->pkxy", np.einsum("xi,pkij->pkxj", Tx, C), Ty)


def _sub_change(C, Cn, m, lim):
    """Largest |new - old| per patch at check points inside one sub-patch (lim: its old local box)."""
    n = C.shape[2]
    tn = cheb_points(m)
    chk = np.concatenate([[-0.999, 0.999], 0.5 * (tn[1:] + tn[:-1])])
    xa, xb, ya, yb = lim
    old = _values(C, _tmat(0.5 * (xa + xb) + 0.5 * (xb - xa) * chk, n), _tmat(0.5 * (ya + yb) + 0.5 * (yb - ya) * chk, n))
    new = _values(Cn, _tmat(chk, m), _tmat(chk, m))
    return np.abs(new - old).max(axis=(2, 3))


#: sub-divisions (halvings along x, along y) tried per patch by :func:`reexpand_2d`, fewest patches first
_DIVISIONS = sorted(((lx, ly) for lx in range(4) for ly in range(4)), key=lambda d: (d[0] + d[1], abs(d[0] - d[1])))


def reexpand_2d(tree: dict, m: int, tol) -> dict:
    """Re-expand every patch of a 2-D tree on 2^lx x 2^ly sub-patches of m x m Chebyshev terms.

    Each patch gets the fewest sub-patches (at most 8 x 8) whose series
    reproduce the old one to ``tol`` (per output) at points between the new
    Chebyshev points.

    Returns
    -------
    dict
        A tree with the same root, with ``max_change`` per output and
        ``kept``: the number of patches no division met (then nothing is
        re-expanded and the old tree is returned unchanged).
    """
    tol = np.asarray(tol, dtype=float)
    C = tree["coef"]
    P, K = C.shape[:2]
    choice = np.full(P, -1)
    subs = {}
    change = np.zeros(K)
    for di, (lx, ly) in enumerate(_DIVISIONS):
        todo = np.flatnonzero(choice < 0)
        if not todo.size:
            break
        sx, sy = 2**lx, 2**ly
        ok = np.ones(todo.size, bool)
        worst = np.zeros((todo.size, K))
        blocks = {}
        for a in range(sx):
            for b in range(sy):
                Cn, lim = _sub_coefficients(C[todo], m, sx, sy, a, b)
                ch = _sub_change(C[todo], Cn, m, lim)
                worst = np.maximum(worst, ch)
                ok &= (ch <= tol).all(axis=1)
                blocks[a, b] = Cn
        for r in np.flatnonzero(ok):
            p = todo[r]
            choice[p] = di
            subs[p] = {ab: blk[r] for ab, blk in blocks.items()}
            change = np.maximum(change, worst[r])
    if (choice < 0).any():
        return dict(tree, kept=int((choice < 0).sum()), max_change=change.tolist())
    return _subdivided_tree(tree, choice, subs, change)


def _subdivided_tree(tree, choice, subs, change):
    """The tree with every leaf replaced by a complete dyadic subtree of its chosen sub-patches."""
    nodes = [list(r) for r in tree["nodes"]]
    split = list(tree["split"])
    boxes, coefs = [], []

    def grow(nid, box, p, lx, ly, a, b):
        # halve along x while lx > 0, then along y; (a, b): index of the sub-patch block
        if lx or ly:
            d = 0 if lx else 1
            mid = 0.5 * (box[2 * d] + box[2 * d + 1])
            left, right = len(nodes), len(nodes) + 1
            nodes.extend([[-1, -1, -1], [-1, -1, -1]])
            split.extend([0.0, 0.0])
            nodes[nid] = [d, left, right]
            split[nid] = mid
            lo, hi = list(box), list(box)
            lo[2 * d + 1] = mid
            hi[2 * d] = mid
            if d == 0:
                grow(left, lo, p, lx - 1, ly, 2 * a, b)
                grow(right, hi, p, lx - 1, ly, 2 * a + 1, b)
            else:
                grow(left, lo, p, 0, ly - 1, a, 2 * b)
                grow(right, hi, p, 0, ly - 1, a, 2 * b + 1)
            return
        nodes[nid] = [-1, len(boxes), -1]
        boxes.append(box)
        coefs.append(subs[p][a, b])

    for nid in range(len(tree["nodes"])):
        if tree["nodes"][nid, 0] < 0 and tree["nodes"][nid, 1] >= 0:
            p = int(tree["nodes"][nid, 1])
            lx, ly = _DIVISIONS[choice[p]]
            grow(nid, list(tree["box"][p]), p, lx, ly, 0, 0)
    return {"nodes": np.array(nodes, dtype=np.int64), "split": np.array(split), "box": np.array(boxes),
            "coef": np.array(coefs), "kept": 0, "max_change": change.tolist()}
