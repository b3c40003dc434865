"""The :class:`CollisionMap`: file round trip, vectorised evaluation, domain
check and fall-back to the integrator.

File format (docs/collision_map.md): an uncompressed ``.npz`` (a zip of
``.npy`` arrays, readable with numpy alone or from C/Fortran with any unzip
and the 10-line ``.npy`` header) holding ``header`` (a JSON string) and the
arrays ``meta``, ``{strip,boundary,zero,comp,trans,over}_{nodes,split,box,coef,grid,gbox}``.
"""
from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
from numba import njit, prange

from cohesive.atomic import atomic_write
from cohesive.collision_map.chebyshev import FIXED_1D, FIXED_2D, eval_tree
from cohesive.collision_map.kernel import STATUS_OUTSIDE, in_domain_scaled, map_collide, map_scaled
from cohesive.integrator.outputs import INPUT_KEYS, INPUT_KINDS
from cohesive.physics import scaling
from cohesive.physics.validation import InputError, check_array

FORMAT = "cohesive-collision-map"
FORMAT_VERSION = 3
TREES = ("strip", "boundary", "zero", "comp", "trans", "over")
#: the trees over ln beta alone (the others are 2-D)
LINE_TREES = ("boundary", "zero", "trans")
TREE_ARRAYS = ("nodes", "split", "box", "coef", "grid", "gbox")
#: keys of :meth:`CollisionMap.evaluate` (those of ``collide_batch`` plus J_eff and fallback)
EVAL_KEYS = ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "stuck", "status", "J_eff",
             "fallback")
SCALED_KEYS = ("status", "J", "J_comp", "e", "t_col", "x_max", "delta_max", "e_m")
OUTSIDE_POLICIES = ("integrator", "warn", "refuse")


class MapFileError(ValueError):
    """A file that is not a readable collision map; the message names the file."""


@njit(cache=True)
def pack(meta, s0, s1, s2, s3, s4, s5, b0, b1, b2, b3, b4, b5, z0, z1, z2, z3, z4, z5, c0, c1, c2, c3, c4, c5,
         t0, t1, t2, t3, t4, t5, o0, o1, o2, o3, o4, o5):
    """The ``data`` tuple from its 37 arrays (numba's parallel loops cannot take
    tuples as arguments: pass :meth:`CollisionMap.flat` and pack inside the loop)."""
    return (meta, (s0, s1, s2, s3, s4, s5), (b0, b1, b2, b3, b4, b5), (z0, z1, z2, z3, z4, z5),
            (c0, c1, c2, c3, c4, c5), (t0, t1, t2, t3, t4, t5), (o0, o1, o2, o3, o4, o5))


@njit(parallel=True, cache=True)
def _eval_kernel(meta, s0, s1, s2, s3, s4, s5, b0, b1, b2, b3, b4, b5, z0, z1, z2, z3, z4, z5, c0, c1, c2, c3, c4,
                 c5, t0, t1, t2, t3, t4, t5, o0, o1, o2, o3, o4, o5, R, m, E, gamma, A, v0, out, stuck, status):
    """:meth:`CollisionMap.evaluate`'s work: out[0:8] the first eight outputs of map_collide
    (EVAL_KEYS order), out[8] J_eff, ``stuck`` (bool) and ``status`` (int64) per point."""
    for i in prange(R.shape[0]):
        data = pack(meta, s0, s1, s2, s3, s4, s5, b0, b1, b2, b3, b4, b5, z0, z1, z2, z3, z4, z5, c0, c1, c2, c3, c4, c5,
                    t0, t1, t2, t3, t4, t5, o0, o1, o2, o3, o4, o5)
        r = map_collide(data, R[i], m[i], E[i], gamma[i], A[i], v0[i])
        for j in range(8):
            out[j, i] = r[j]
        stuck[i] = r[8] == 1.0
        status[i] = np.int64(r[9])
        # J_eff = m* (e_m - e) v0 [kg m/s], NaN when stuck (and outside: e_m, e are NaN)
        out[8, i] = math.nan if r[8] == 1.0 else m[i] * (r[4] - r[3]) * v0[i]


@njit(parallel=True, cache=True)
def _scaled_kernel(meta, s0, s1, s2, s3, s4, s5, b0, b1, b2, b3, b4, b5, z0, z1, z2, z3, z4, z5, c0, c1, c2, c3, c4,
                   c5, t0, t1, t2, t3, t4, t5, o0, o1, o2, o3, o4, o5, g, beta, out):
    for i in prange(g.shape[0]):
        data = pack(meta, s0, s1, s2, s3, s4, s5, b0, b1, b2, b3, b4, b5, z0, z1, z2, z3, z4, z5, c0, c1, c2, c3, c4, c5,
                    t0, t1, t2, t3, t4, t5, o0, o1, o2, o3, o4, o5)
        r = map_scaled(data, g[i], beta[i])
        for j in range(8):
            out[i, j] = r[j]


@njit(parallel=True, cache=True)
def _line_kernel(lo, hi, b0, b1, b2, b3, beta, out):
    """Output 0 of a 1-D tree at ln beta (NaN outside [lo, hi] or where the tree has no patch)."""
    for i in prange(beta.shape[0]):
        X = np.log(beta[i])
        if not (lo <= X <= hi) or b2.shape[0] == 0:
            out[i] = np.nan
        else:
            out[i] = eval_tree(b0, b1, b2, b3, 0, X, 0.0)


@njit(parallel=True, cache=True)
def _domain_kernel(meta, g, beta, out):
    for i in prange(g.shape[0]):
        out[i] = in_domain_scaled(meta, g[i], beta[i])


@njit(cache=True)
def _inputs_valid(R, m, E, gamma, A, v0):
    """True when every input is finite and in range (INPUT_KINDS: R*, m*, E*, v0 > 0; gamma, A >= 0), in one pass.

    Counts the valid rows with bitwise ``&`` and no early exit (a NaN compares
    false, hence invalid), which the compiler vectorises: 1.7 ns per row
    against 4.5 ns for the loop that returns at the first bad row (measured
    2026-12-22; a bad row is the exception, and then check_array names it).
    """
    inf = math.inf
    good = 0
    for i in range(R.shape[0]):
        good += ((0.0 < R[i]) & (R[i] < inf) & (0.0 < m[i]) & (m[i] < inf) & (0.0 < E[i]) & (E[i] < inf)
                 & (0.0 < v0[i]) & (v0[i] < inf) & (0.0 <= gamma[i]) & (gamma[i] < inf) & (0.0 <= A[i]) & (A[i] < inf))
    return good == R.shape[0]


def _inputs(R_eff, m_eff, E_eff, gamma, A, v0):
    """The six inputs as contiguous float arrays of one length, checked (InputError naming the first bad value)."""
    arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(q, dtype=float)) for q in (R_eff, m_eff, E_eff, gamma, A, v0)))
    cols = [np.ascontiguousarray(a.ravel()) for a in arrays]
    if not _inputs_valid(*cols):  # the per-array checks (several passes each) only to name the bad value
        for name, kind, arr in zip(INPUT_KEYS, INPUT_KINDS, cols):
            check_array(name, arr, kind)
    return cols


def layout_errors(arrays: dict) -> list:
    """What in a map's arrays the kernels cannot evaluate (empty: nothing).

    The kernels index without bounds checks, so the shapes are checked once
    here: ``meta`` of 10, per tree ``nodes`` [n, 3], ``split`` [n], ``box``
    [P, 4], ``coef`` [P, K, nx, ny], ``grid`` 2-D, ``gbox`` [4]; the patches of
    the 1-D trees (``boundary``, ``zero``, ``trans``) of FIXED_1D terms, of the
    2-D trees of FIXED_2D x FIXED_2D (the stored layout, the only sizes the
    kernels take).
    """
    bad = []
    if np.shape(arrays["meta"]) != (10,):
        bad.append(f"meta has shape {np.shape(arrays['meta'])}, not (10,)")
    for t in TREES:
        nodes, split, box, coef, grid, gbox = (np.shape(arrays[f"{t}_{k}"]) for k in TREE_ARRAYS)
        if len(nodes) != 2 or nodes[1] != 3 or split != nodes[:1] or len(box) != 2 or box[1] != 4 \
                or len(coef) != 4 or coef[0] != box[0] or len(grid) != 2 or gbox != (4,):
            bad.append(f"{t}: shapes nodes {nodes}, split {split}, box {box}, coef {coef}, grid {grid}, gbox {gbox}")
        elif coef[0] and t in LINE_TREES and coef[2:] != (FIXED_1D, 1):
            bad.append(f"{t}: 1-D patches of {coef[2]} x {coef[3]} terms, not {FIXED_1D} x 1")
        elif coef[0] and t not in LINE_TREES and coef[2:] != (FIXED_2D, FIXED_2D):
            bad.append(f"{t}: 2-D patches of {coef[2]} x {coef[3]} terms, not {FIXED_2D} x {FIXED_2D}")
    return bad


@dataclass
class CollisionMap:
    """A tabulated soft-sphere collision law for one (dissipation, break point).

    Attributes
    ----------
    header : dict
        Self-description (domain, variables, law, version, build and
        validation summaries).
    arrays : dict of numpy.ndarray
        ``meta`` and the arrays of the trees :data:`TREES`.
    outside : {"integrator", "warn", "refuse"}
        What :meth:`evaluate` does with points outside the domain: run the
        integrator (default), return NaN with a warning, or raise.
    n_fallback : int
        Points sent to the integrator so far (cumulative over calls).
    """

    header: dict
    arrays: dict
    outside: str = "integrator"
    n_fallback: int = 0
    _data: tuple = field(default=None, repr=False)

    def __post_init__(self):
        if self.outside not in OUTSIDE_POLICIES:
            raise InputError(f"outside = {self.outside!r} is unknown; allowed: {OUTSIDE_POLICIES}")
        a = self.arrays
        bad = layout_errors(a)
        if bad:
            raise MapFileError(f"arrays the evaluation kernels cannot read: {'; '.join(bad)}")
        self._data = (np.ascontiguousarray(a["meta"], dtype=float),) + tuple(
            tuple(np.ascontiguousarray(a[f"{t}_{k}"], dtype=np.int64 if k in ("nodes", "grid") else float)
                  for k in TREE_ARRAYS) for t in TREES
        )

    # ---------------------------------------------------------------- I/O
    @classmethod
    def from_build(cls, built: dict, header: dict, **kw) -> "CollisionMap":
        arrays = {"meta": built["meta"]}
        for t in TREES:
            for k in TREE_ARRAYS:
                arrays[f"{t}_{k}"] = built[t][k]
        return cls(header=header, arrays=arrays, **kw)

    def save(self, path) -> Path:
        """Write the map atomically (uncompressed .npz, JSON header)."""
        header = np.array(json.dumps(self.header, sort_keys=True, allow_nan=False))

        def write(tmp):
            with open(tmp, "wb") as fh:  # a file object: numpy adds no suffix
                np.savez(fh, header=header, **self.arrays)

        atomic_write(path, write)
        return Path(path)

    @classmethod
    def load(cls, path, *, outside: str = "integrator") -> "CollisionMap":
        """Read a map written by :meth:`save` (numpy only, no pickle)."""
        path = Path(path)
        if not path.is_file():
            raise MapFileError(f"collision map {str(path)!r} does not exist")
        try:
            with np.load(path, allow_pickle=False) as z:
                header = json.loads(str(z["header"]))
                arrays = {k: z[k] for k in z.files if k != "header"}
        except (OSError, ValueError, KeyError) as err:
            raise MapFileError(f"{str(path)!r} is not a collision map file: {err}") from None
        if header.get("format") != FORMAT or header.get("format_version") != FORMAT_VERSION:
            raise MapFileError(f"{str(path)!r}: format {header.get('format')!r} v{header.get('format_version')!r}; "
                               f"expected {FORMAT!r} v{FORMAT_VERSION} (rebuild the map: snakemake results/collision_map/...)")
        missing = [k for k in ["meta"] + [f"{t}_{a}" for t in TREES for a in TREE_ARRAYS] if k not in arrays]
        if missing:
            raise MapFileError(f"{str(path)!r} lacks arrays {missing}")
        try:
            return cls(header=header, arrays=arrays, outside=outside)
        except MapFileError as err:
            raise MapFileError(f"{str(path)!r}: {err}") from None

    # ---------------------------------------------------------- properties
    @property
    def data(self) -> tuple:
        """The tuple passed to :func:`cohesive.collision_map.kernel.map_collide` in a numba kernel."""
        return self._data

    @property
    def flat(self) -> tuple:
        """The 37 arrays of :attr:`data` in order (for numba parallel loops: rebuild with :func:`pack`)."""
        return (self._data[0],) + sum(self._data[1:], ())

    @property
    def dissipation(self) -> str:
        return self.header["dissipation"]

    @property
    def break_point(self) -> str:
        return self.header["break_point"]

    # ---------------------------------------------------------- evaluation
    def in_domain(self, R_eff, m_eff, E_eff, gamma, A, v0) -> np.ndarray:
        """Bool array: the collisions whose (g, beta) lie in the map's domain."""
        R, m, E, gam, Ad, v = _inputs(R_eff, m_eff, E_eff, gamma, A, v0)
        return self.in_domain_scaled(scaling.adhesion_parameter(R, m, E, gam, v), scaling.damping_parameter(R, m, E, Ad, v))

    def in_domain_scaled(self, g, beta) -> np.ndarray:
        """Bool array: (g, beta) in the domain."""
        g, beta = (np.ascontiguousarray(a.ravel(), dtype=float) for a in np.broadcast_arrays(np.atleast_1d(g), np.atleast_1d(beta)))
        out = np.empty(g.size, dtype=np.bool_)
        _domain_kernel(self._data[0], g, beta, out)
        return out

    def evaluate(self, R_eff, m_eff, E_eff, gamma, A, v0, *, threads=None) -> dict:
        """Collision outputs from the map (broadcast 1-D arrays, SI units).

        Returns
        -------
        dict of numpy.ndarray
            :data:`EVAL_KEYS`: the keys of ``collide_batch`` (a stuck pair has
            J_c = J_c_rec = t_col = inf, e = 0, J_c_comp = NaN and a_max,
            delta_max from the stuck side's tree), ``J_eff`` = m*(e_m - e) v0
            [kg m/s] (NaN when stuck) and ``fallback`` (the row came from the
            integrator).
            Outside the domain: see :attr:`outside`.
        """
        R, m, E, gam, Ad, v = _inputs(R_eff, m_eff, E_eff, gamma, A, v0)
        out = np.empty((9, R.size))  # one contiguous row per output: the results are views, no copies
        stuck = np.empty(R.size, dtype=bool)
        status = np.empty(R.size, dtype=np.int64)
        old = numba.get_num_threads()
        if threads is not None:
            numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
        try:
            _eval_kernel(*self.flat, R, m, E, gam, Ad, v, out, stuck, status)
        finally:
            numba.set_num_threads(old)
        res = {k: out[j] for j, k in enumerate(EVAL_KEYS[:8])}
        res.update(stuck=stuck, status=status, J_eff=out[8], fallback=np.zeros(R.size, dtype=bool))
        outside = status == int(STATUS_OUTSIDE)
        if outside.any():
            self._outside(res, outside, (R, m, E, gam, Ad, v), threads)
            if self.outside == "integrator":
                with np.errstate(invalid="ignore"):
                    res["J_eff"][outside] = np.where(stuck, np.nan, m * (res["e_m"] - res["e"]) * v)[outside]
        return res

    def _outside(self, res, mask, cols, threads):
        n = int(mask.sum())
        if self.outside == "refuse":
            i = int(np.flatnonzero(mask)[0])
            raise InputError(f"{n} collisions lie outside the collision map's domain (first: row {i}); "
                             f"domain {self.header['domain']}")
        if self.outside == "warn":
            warnings.warn(f"{n} collisions outside the collision map's domain: NaN", stacklevel=3)
            return
        from cohesive.integrator import collide_batch

        sub = collide_batch(*(c[mask] for c in cols), dissipation=self.dissipation, break_point=self.break_point,
                            rtol=self.header.get("fallback_rtol", 1e-10), threads=threads)
        for k in EVAL_KEYS[:10]:
            res[k][mask] = sub[k]
        res["fallback"][mask] = True
        self.n_fallback += n

    def e_m_scaled(self, beta) -> np.ndarray:
        """e_m(beta) from the map's 1-D e_m(beta) (the g = 0 line); NaN outside the beta range."""
        beta = np.ascontiguousarray(np.atleast_1d(np.asarray(beta, dtype=float)).ravel())
        return self.scaled_batch(np.zeros(beta.size), beta)["e_m"]

    def scaled_batch(self, g, beta) -> dict:
        """Scaled outputs at (g, beta) arrays: status, J, J_comp, e, t_col, x_max, delta_max, e_m
        (units of :func:`cohesive.collision_map.kernel.map_scaled`)."""
        g, beta = (np.ascontiguousarray(a.ravel(), dtype=float) for a in np.broadcast_arrays(np.atleast_1d(g), np.atleast_1d(beta)))
        out = np.empty((g.size, 8))
        _scaled_kernel(*self.flat, g, beta, out)
        res = {k: out[:, j] for j, k in enumerate(SCALED_KEYS)}
        res["status"] = res["status"].astype(np.int64)
        return res

    def boundary_ln_g(self, beta) -> np.ndarray:
        """ln g_s(beta), the sticking boundary (NaN outside its beta range; beyond it every pair sticks)."""
        beta = np.ascontiguousarray(np.atleast_1d(np.asarray(beta, dtype=float)).ravel())
        out = np.empty(beta.size)
        meta = self._data[0]
        _line_kernel(meta[2], meta[4], *self._data[2][:4], beta, out)
        return out

    def transition_ln_g(self, beta) -> np.ndarray:
        """ln g_t(beta), the creep transition of the stuck side (the level set ln(x_max/x_eq) = 1e-9;
        NaN below beta_comp, where it lies above g_max, and when the map has none)."""
        beta = np.ascontiguousarray(np.atleast_1d(np.asarray(beta, dtype=float)).ravel())
        out = np.empty(beta.size)
        meta = self._data[0]
        _line_kernel(meta[7], meta[3], *self._data[5][:4], beta, out)
        return out

    def summary(self) -> str:
        d = self.header["domain"]
        return (f"collision map {self.dissipation}/{self.break_point}: g in [{d['g_min']:.3g}, {d['g_max']:.3g}] "
                f"(and g = 0), beta in [{d['beta_min']:.3g}, {d['beta_max']:.3g}]")
