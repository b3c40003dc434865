"""Where a closure was fitted, beyond its min/max box: an occupancy grid of the fitted points.

For a closure of two inputs (e.g. (g, beta)) the fitted points fill only
part of their min/max box: a design sampled in the Pi groups maps onto a
slanted band in (g, beta) that covers about half of the box in log space.
The *support* is a coarse grid over (ln x_1, ln x_2) spanning the validity
box, with the cells that hold at least one fitted point marked occupied; a
point is inside the fitted region if it is inside the box and its cell is
occupied.  The grid has ``bins`` = clip(floor(sqrt(n/4)), 2, 16) cells per
axis for n fitted points (at least ~4 points per cell of a uniformly filled
box, so that interior cells of the band are not left empty by chance).

Stored in the closure JSON as ``support: {"grid": "log_occupancy", "rows":
["0110", ...]}`` (row i = bin i of the first input, character j = bin j of
the second, "1" occupied); closures of one or three inputs keep the box
(their designs fill it).
"""
from __future__ import annotations

import numpy as np

GRID = "log_occupancy"
MIN_BINS = 2
MAX_BINS = 16


def n_bins(n_points: int) -> int:
    """Cells per axis for ``n_points`` fitted points."""
    return int(np.clip(int(np.sqrt(n_points / 4.0)), MIN_BINS, MAX_BINS))


def cell_index(x, lo, hi, bins):
    """Cell indices (n, 2) of points ``x`` (n, 2) on the log grid over [lo, hi] (clamped to the grid)."""
    x = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (np.log(x) - np.log(lo)) / (np.log(hi) - np.log(lo)) * bins
    u = np.nan_to_num(u, nan=0.0, posinf=bins - 1, neginf=0.0)
    return np.clip(np.floor(u), 0, bins - 1).astype(np.int64)


def occupancy(xs, lo, hi) -> tuple:
    """The support rows of fitted points ``xs`` (n, 2) in the box [lo, hi]; () if the box is degenerate.

    Parameters
    ----------
    xs : ndarray, shape (n, 2)
        Fitted inputs (> 0).
    lo, hi : sequence of 2 floats
        The validity box (min and max of ``xs``).
    """
    xs = np.asarray(xs, dtype=float)
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    if xs.ndim != 2 or xs.shape[1] != 2 or not np.all(lo > 0) or not np.all(hi > lo):
        return ()
    bins = n_bins(xs.shape[0])
    occ = np.zeros((bins, bins), dtype=bool)
    idx = cell_index(xs, lo, hi, bins)
    occ[idx[:, 0], idx[:, 1]] = True
    return tuple("".join("1" if v else "0" for v in row) for row in occ)


def inside(x, lo, hi, rows) -> np.ndarray:
    """Boolean mask of the points ``x`` (n, 2) whose cell of the support ``rows`` is occupied (box not checked)."""
    bins = len(rows)
    occ = np.array([[c == "1" for c in r] for r in rows], dtype=bool)
    idx = cell_index(x, np.asarray(lo, float), np.asarray(hi, float), bins)
    return occ[idx[:, 0], idx[:, 1]]


def as_flags(rows) -> list:
    """The support as a flat list of 0/1 ints, row-major (the kernel layout)."""
    return [1 if c == "1" else 0 for r in rows for c in r]
