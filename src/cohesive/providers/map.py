"""Kind ``map``: e_m and the cohesive impulse from the collision map (:mod:`cohesive.collision_map`).

The map tabulates the soft-sphere integrator's outputs over (g, beta) to
~1e-7 relative (docs/collision_map.md), so this kind is the ``direct`` kind
at closure cost:

``impulse="paper"`` (config provider ``map``)
    J_c = int F_adh dt of the map with its compression/recovery parts (the
    paper's model);
``impulse="consistent"`` (config provider ``map_consistent``)
    J_c = J_eff = m* (e_m - e) v0, J_c_comp = 0, J_c_rec = J_eff.

e_m is the map's e_m(beta) (its g = 0 line).  A pair the map finds stuck
gets J_c = J_c_rec = +inf and J_c_comp = 0 (the map does not tabulate the
stuck side's compression share; a stuck contact agglomerates / deposits
whatever it is).  Outside the map's domain the collision goes to the
integrator exactly as the ``direct`` kind would (default integrator
settings, the map's dissipation law and break point): the *fall-back*.  The
range flag (:func:`map_in_range`) is the domain test, so the scene records
count fall-backs where closure kinds count out-of-range collisions (the
tables' ``out_of_range_fraction``); ``on_out_of_range`` (default
``ignore``: the fall-back is exact) can warn about or refuse them.

Numba form: the map's arrays flattened into (iparams, fparams) (layout
``IP_MAP_*`` / ``FP_MAP_META`` of :mod:`cohesive.providers.layout`), viewed
back as the :attr:`cohesive.collision_map.CollisionMap.data` tuple inside
the kernel.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from numba import njit, types
from numba.core import cgutils
from numba.core.imputils import impl_ret_untracked
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array

from cohesive.closures import ClosureRangeError, ClosureRangeWarning
from cohesive.collision_map import STATUS_OUTSIDE, CollisionMap, MapFileError, in_domain_scaled, map_impulse
from cohesive.physics import scaling
from cohesive.physics.validation import InputError
from cohesive.providers.base import Provider
from cohesive.providers.integrated import DirectIntegrator, direct_outcome
from cohesive.providers.layout import (
    FP_MAP_META, IMPULSE_PAPER, IMPULSES, IP_IMPULSE, IP_MAP_NMETA, IP_MAP_TREES, KIND_MAP, MAP_HEADER,
    N_FP_INTEGRATOR, N_IP_INTEGRATOR, N_MAP_SHAPE, N_MAP_TREES, OUT_OF_RANGE,
)

#: config keys of kind ``map``
MAP_KEYS = ("file", "impulse", "on_out_of_range")


def map_arrays(cm: CollisionMap, fallback_ip, fallback_fp):
    """(iparams, fparams) of a map provider: the fall-back integrator's arrays, then the map's.

    Parameters
    ----------
    cm : CollisionMap
        The map.
    fallback_ip, fallback_fp : ndarray
        iparams (N_IP_INTEGRATOR, with IP_IMPULSE) and fparams (N_FP_INTEGRATOR)
        of the ``direct`` kind used outside the domain.
    """
    meta, *trees = cm.data
    head = np.zeros(MAP_HEADER - N_IP_INTEGRATOR, dtype=np.int64)
    head[IP_MAP_NMETA - N_IP_INTEGRATOR] = meta.shape[0]
    iparts, fparts = [np.asarray(fallback_ip, dtype=np.int64), head], [np.asarray(fallback_fp, dtype=float), meta]
    for t, (nodes, split, box, coef, grid, gbox) in enumerate(trees):
        h = IP_MAP_TREES - N_IP_INTEGRATOR + N_MAP_SHAPE * t
        head[h:h + N_MAP_SHAPE] = (nodes.shape[0], box.shape[0], *coef.shape[1:], *grid.shape)
        iparts += [nodes.astype(np.int64).ravel(), grid.astype(np.int64).ravel()]
        fparts += [split.astype(float).ravel(), box.astype(float).ravel(), coef.astype(float).ravel(),
                   gbox.astype(float).ravel()]
    return np.concatenate(iparts), np.concatenate(fparts)


@intrinsic
def _view(typingctx, arr, start, shape):
    """C-contiguous view of ``arr[start:start + prod(shape)]`` with ``shape`` (a tuple of ints), borrowed.

    What ``arr[start:stop].reshape(shape)`` returns, without the run-time
    reshape algorithm and without reference counting (the view has no
    meminfo): the nine views of one provider call cost ~0.1 µs instead of
    ~0.5 µs, which was as much as the map evaluation itself.  Valid only while
    ``arr`` is alive, so only inside the kernel that received ``arr``: never
    return a view (or :func:`_map_data`) from a kernel.  No bounds check: the
    layout comes from :func:`map_arrays`.
    """
    if not (isinstance(arr, types.Array) and arr.ndim == 1 and arr.layout == "C"
            and isinstance(shape, types.BaseTuple) and all(isinstance(t, types.Integer) for t in shape.types)):
        return None
    ret = types.Array(arr.dtype, len(shape.types), "C")

    def codegen(context, builder, sig, args):
        a, st, shp = args
        src = make_array(sig.args[0])(context, builder, a)
        dst = make_array(ret)(context, builder)
        dims = [context.cast(builder, d, t, types.intp)
                for d, t in zip(cgutils.unpack_tuple(builder, shp, len(shape.types)), shape.types)]
        strides, acc = [], src.itemsize
        for d in reversed(dims):
            strides.insert(0, acc)
            acc = builder.mul(acc, d)
        data = builder.gep(src.data, [context.cast(builder, st, sig.args[1], types.intp)])
        populate_array(dst, data=data, shape=dims, strides=strides, itemsize=src.itemsize, meminfo=None)
        return impl_ret_untracked(context, builder, ret, dst._getvalue())

    return ret(arr, start, shape), codegen


@njit(cache=True)
def _tree(iparams, fparams, t, io, fo):
    """Tree t (nodes, split, box, coef, grid, gbox) viewed in the flat arrays from offsets io, fo; the next offsets."""
    h = IP_MAP_TREES + N_MAP_SHAPE * t
    nn, npat, nout, nx, ny = iparams[h], iparams[h + 1], iparams[h + 2], iparams[h + 3], iparams[h + 4]
    gx, gy = iparams[h + 5], iparams[h + 6]
    nodes = _view(iparams, io, (nn, 3))
    grid = _view(iparams, io + 3 * nn, (gx, gy))
    split = _view(fparams, fo, (nn,))
    fo += nn
    box = _view(fparams, fo, (npat, 4))
    fo += 4 * npat
    coef = _view(fparams, fo, (npat, nout, nx, ny))
    fo += npat * nout * nx * ny
    gbox = _view(fparams, fo, (4,))
    return (nodes, split, box, coef, grid, gbox), io + 3 * nn + gx * gy, fo + 4


@njit(cache=True)
def _map_data(iparams, fparams):
    """The map's ``data`` tuple (:attr:`CollisionMap.data`) as borrowed views of a map provider's arrays
    (:func:`_view`: use inside the calling kernel only)."""
    nmeta = iparams[IP_MAP_NMETA]
    meta = fparams[FP_MAP_META:FP_MAP_META + nmeta]
    strip, io, fo = _tree(iparams, fparams, 0, MAP_HEADER, FP_MAP_META + nmeta)
    bnd, io, fo = _tree(iparams, fparams, 1, io, fo)
    zero, io, fo = _tree(iparams, fparams, 2, io, fo)
    comp, io, fo = _tree(iparams, fparams, 3, io, fo)
    trans, io, fo = _tree(iparams, fparams, 4, io, fo)
    over, io, fo = _tree(iparams, fparams, 5, io, fo)
    return (meta, strip, bnd, zero, comp, trans, over)


@njit(cache=True)
def map_outcome(iparams, fparams, R, m, E, gamma, A, v0):
    """(e_m, J_c, J_c_comp, J_c_rec) from the map; the ``direct`` kind outside its domain."""
    e_m, J_c, J_cc, e, stuck, st = map_impulse(_map_data(iparams, fparams), R, m, E, gamma, A, v0)
    if st == STATUS_OUTSIDE:
        return direct_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    if stuck != 0.0:
        return e_m, math.inf, 0.0, math.inf
    if iparams[IP_IMPULSE] == IMPULSE_PAPER:
        return e_m, J_c, J_cc, J_c - J_cc
    J_eff = m * (e_m - e) * v0
    return e_m, J_eff, 0.0, J_eff


@njit(cache=True)
def map_in_range(iparams, fparams, R, m, E, gamma, A, v0):
    """True if the collision's (g, beta) lie in the map's domain (False: it falls back to the integrator)."""
    meta = fparams[FP_MAP_META:FP_MAP_META + iparams[IP_MAP_NMETA]]
    g = scaling.adhesion_parameter(R, m, E, gamma, v0)
    beta = scaling.damping_parameter(R, m, E, A, v0)
    return in_domain_scaled(meta, g, beta)


def load_map(path) -> CollisionMap:
    """The collision map at ``path``; InputError naming the path if it is missing or not a map."""
    try:
        return CollisionMap.load(path)
    except MapFileError as err:
        raise InputError(f"provider kind 'map': file = {str(path)!r}: {err} (the pipeline writes "
                         "results/collision_map/<dissipation>_<break point>.npz, config collision_map.maps)") from None


@dataclass(frozen=True)
class MapProvider(Provider):
    """e_m and the cohesive impulse from a collision map (kind ``map``).

    Attributes
    ----------
    file : str
        Path of the map (``results/collision_map/<dissipation>_<break point>.npz``).
    impulse : {"paper", "consistent"}
        ``paper``: the map's J_c with its compression/recovery split;
        ``consistent``: J_eff = m* (e_m - e) v0 (as recovery impulse).
    on_out_of_range : {"ignore", "warn", "error"}
        Collisions outside the map's domain are integrated (``ignore``,
        default), integrated with a warning, or refused.
    """

    file: str = ""
    impulse: str = "paper"
    on_out_of_range: str = "ignore"
    _map: CollisionMap = field(default=None, init=False, repr=False, compare=False)
    _arrays: tuple = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self):
        if self.impulse not in IMPULSES:
            raise InputError(f"impulse = {self.impulse!r} is unknown; allowed: {sorted(IMPULSES)}")
        if self.on_out_of_range not in OUT_OF_RANGE:
            raise InputError(f"on_out_of_range = {self.on_out_of_range!r}; allowed: {list(OUT_OF_RANGE)}")
        cm = load_map(self.file)
        object.__setattr__(self, "_map", cm)
        ip, fp = self.reference._integrator_arrays(IMPULSES[self.impulse])
        object.__setattr__(self, "_arrays", (KIND_MAP, *map_arrays(cm, ip, fp)))

    @property
    def map(self) -> CollisionMap:
        """The loaded :class:`cohesive.collision_map.CollisionMap`."""
        return self._map

    @property
    def reference(self) -> DirectIntegrator:
        """The ``direct`` provider this one stands for (and falls back to outside the domain)."""
        return DirectIntegrator(impulse=self.impulse, dissipation=self._map.dissipation,
                                break_point=self._map.break_point, name=f"{self.name}:fallback")

    def kernel_arrays(self):
        """(kind, iparams, fparams) for :func:`cohesive.providers.kernel.provider_outcome`."""
        return self._arrays

    def check_range(self, flat):
        """Warn about or refuse collisions outside the map's domain (policy ``on_out_of_range``)."""
        if self.on_out_of_range == "ignore":
            return
        n = int((~self._map.in_domain(*flat)).sum())
        if not n:
            return
        msg = (f"provider {self.name!r}: {n} of {flat[0].shape[0]} collisions outside the collision map's domain "
               f"{self._map.header['domain']}")
        if self.on_out_of_range == "error":
            raise ClosureRangeError(msg)
        warnings.warn(msg + " (integrated instead)", ClosureRangeWarning, stacklevel=4)

    def check_failed(self, flat, out):
        """The fall-back integrator's RuntimeError (the map itself never fails inside its domain)."""
        self.reference.check_failed(flat, out)

    @classmethod
    def from_config(cls, cfg, name=""):
        """From a ``{"file": PATH, "impulse": "paper", "on_out_of_range": "ignore"}`` mapping (kind removed)."""
        unknown = sorted(set(cfg) - set(MAP_KEYS))
        if unknown or "file" not in cfg:
            raise InputError(f"provider 'map': needs key file (optional impulse, on_out_of_range); unknown: {unknown}")
        return cls(**cfg, name=name)


def map_files(spec) -> list:
    """The map file a ``kind: map`` config mapping reads (a rule's input)."""
    return [str(spec["file"])] if spec.get("kind") == "map" and spec.get("file") else []
