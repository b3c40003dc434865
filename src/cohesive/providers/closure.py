"""Kind ``closure`` (config kinds ``paper`` / ``consistent`` / ``closure``): fitted or printed closures.

e_m from an e_m closure (clipped to [0, 1]), the impulse from a J_c closure
(the paper's model) or a J_eff = m*(e_m - e) v0 closure (the
soft-sphere-consistent model), and optionally a sticking-speed closure
(v0 <= v_stick: stuck, J_c = +inf).  gamma = 0 gives J_c = 0.  A closure
gives no compression/recovery split: all of J_c acts on recovery.

Range: a collision is *in range* if every closure it uses (e_m always; the
impulse and v_stick closures when gamma > 0) is evaluated inside its fitted
region (:func:`cohesive.closures.kernel.in_range`: the validity box and,
where the closure stores one, the occupancy grid of its fitted points).  The
Python form warns (``ClosureRangeWarning``) or refuses
(``ClosureRangeError``) outside it, as configured by ``on_out_of_range``;
the numba form evaluates anywhere and :func:`closure_in_range` reports the
flag that the scene engine records per collision.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cohesive.closures.kernel import evaluate as closure_evaluate
from cohesive.closures.kernel import in_range as closure_point_in_range
from cohesive.closures.printed import PRINTED, printed_closure
from cohesive.physics.validation import InputError
from cohesive.providers.base import Provider
from cohesive.providers.layout import (
    CL_E_M, CL_HEADER, CL_IMPULSE, CL_V_STICK, IP_CL_NF, IP_CL_NI, KIND_CLOSURE, OUT_OF_RANGE,
)

#: config kinds served by closures: the impulse closure's targets each accepts
CLOSURE_KINDS = {"paper": ("J_c",), "consistent": ("J_eff",), "closure": ("J_c", "J_eff")}


def load_closure(ref, targets=None):
    """A :class:`cohesive.closures.Closure` from a Closure, a JSON path or ``printed:<name>``.

    ``printed:`` names are the paper's own fits
    (:func:`cohesive.closures.printed.paper_closures`: eq34_reading_A,
    eq34_reading_B, eq37_printed).  ``targets`` restricts the closure's target.

    Raises
    ------
    cohesive.physics.validation.InputError
        On an unknown printed name or a target not in ``targets``.
    """
    from cohesive.closures.model import Closure

    if isinstance(ref, Closure):
        c = ref
    elif str(ref).startswith(PRINTED):
        try:
            c = printed_closure(str(ref)[len(PRINTED):])
        except KeyError as err:
            raise InputError(err.args[0]) from None
    else:
        c = Closure.load(ref)
    if targets is not None and c.target not in targets:
        raise InputError(f"closure {ref!r} has target {c.target!r}; expected one of {list(targets)}")
    return c


def closure_arrays(e_m, impulse, v_stick=None):
    """(iparams, fparams) of a closure provider from :class:`cohesive.closures.Closure` objects.

    Layout (``CL_*`` of :mod:`cohesive.providers.layout`): iparams =
    [int lengths of the e_m, impulse, v_stick arrays; their float lengths;
    the closures' int arrays], fparams = [the closures' float arrays], with
    each closure's ``kernel_arrays()`` (lengths 0: no sticking closure).
    """
    ints = np.zeros(CL_HEADER, dtype=np.int64)
    iparts, fparts = [ints], []
    for k, c in ((CL_E_M, e_m), (CL_IMPULSE, impulse), (CL_V_STICK, v_stick)):
        if c is None:
            continue
        ia, fa = c.kernel_arrays()
        ints[IP_CL_NI + k] = ia.shape[0]
        ints[IP_CL_NF + k] = fa.shape[0]
        iparts.append(ia.astype(np.int64))
        fparts.append(fa.astype(np.float64))
    fp = np.concatenate(fparts) if fparts else np.zeros(0)
    return np.concatenate(iparts), fp


@njit(cache=True)
def _segment(iparams, k):
    """(i0, i1, f0, f1): closure k's slices of iparams and fparams."""
    i0 = CL_HEADER
    f0 = 0
    for q in range(k):
        i0 += iparams[IP_CL_NI + q]
        f0 += iparams[IP_CL_NF + q]
    return i0, i0 + iparams[IP_CL_NI + k], f0, f0 + iparams[IP_CL_NF + k]


@njit(cache=True)
def _value(iparams, fparams, k, R, m, E, gamma, A, v0):
    i0, i1, f0, f1 = _segment(iparams, k)
    return closure_evaluate(iparams[i0:i1], fparams[f0:f1], R, m, E, gamma, A, v0)


@njit(cache=True)
def _inside(iparams, fparams, k, R, m, E, gamma, A, v0):
    i0, i1, f0, f1 = _segment(iparams, k)
    if i1 == i0:
        return True  # closure absent
    return closure_point_in_range(iparams[i0:i1], fparams[f0:f1], R, m, E, gamma, A, v0)


@njit(cache=True)
def closure_outcome(iparams, fparams, R, m, E, gamma, A, v0):
    """(e_m, J_c, J_c_comp, J_c_rec) from the closures (no range check)."""
    e_m = _value(iparams, fparams, CL_E_M, R, m, E, gamma, A, v0)
    e_m = min(1.0, max(0.0, e_m))
    if gamma <= 0.0:
        return e_m, 0.0, 0.0, 0.0
    if iparams[IP_CL_NI + CL_V_STICK] > 0:
        if v0 <= _value(iparams, fparams, CL_V_STICK, R, m, E, gamma, A, v0):
            return e_m, math.inf, 0.0, math.inf
    J = _value(iparams, fparams, CL_IMPULSE, R, m, E, gamma, A, v0)
    if not J > 0.0:
        J = 0.0
    return e_m, J, 0.0, J


@njit(cache=True)
def closure_in_range(iparams, fparams, R, m, E, gamma, A, v0):
    """True if every closure this collision uses is inside its fitted region."""
    if not _inside(iparams, fparams, CL_E_M, R, m, E, gamma, A, v0):
        return False
    if gamma <= 0.0:
        return True
    return (_inside(iparams, fparams, CL_IMPULSE, R, m, E, gamma, A, v0)
            and _inside(iparams, fparams, CL_V_STICK, R, m, E, gamma, A, v0))


@dataclass(frozen=True)
class ClosureProvider(Provider):
    """e_m and the cohesive impulse from fitted closures (``paper`` / ``consistent``).

    Attributes
    ----------
    e_m : Closure
        Mechanical restitution closure (target e_m) [-].
    impulse : Closure
        Target J_c (the paper's model) or J_eff = m*(e_m - e) v0 (the
        soft-sphere-consistent one) [kg m/s].
    v_stick : Closure or None
        Sticking-speed closure [m/s]; v0 <= v_stick gives J_c = +inf.
    on_out_of_range : {"warn", "error", "ignore"}
        What :meth:`outcome` and the scenes do outside a closure's fitted
        region.
    """

    e_m: object = None
    impulse: object = None
    v_stick: object = None
    on_out_of_range: str = "warn"

    def __post_init__(self):
        if self.e_m is None or self.impulse is None:
            raise InputError("a closure provider needs an e_m and an impulse closure")
        load_closure(self.e_m, ("e_m",))
        load_closure(self.impulse, ("J_c", "J_eff"))
        if self.v_stick is not None:
            load_closure(self.v_stick, ("v_stick",))
        if self.on_out_of_range not in OUT_OF_RANGE:
            raise InputError(f"on_out_of_range = {self.on_out_of_range!r}; allowed: {list(OUT_OF_RANGE)}")

    @property
    def model(self) -> str:
        """``paper`` (J_c closure) or ``consistent`` (J_eff closure)."""
        return "paper" if self.impulse.target == "J_c" else "consistent"

    @property
    def closures(self) -> tuple:
        """The closures in use: (e_m, impulse[, v_stick])."""
        return tuple(c for c in (self.e_m, self.impulse, self.v_stick) if c is not None)

    def kernel_arrays(self):
        """(kind, iparams, fparams) for :func:`cohesive.providers.kernel.provider_outcome`."""
        return (KIND_CLOSURE, *closure_arrays(self.e_m, self.impulse, self.v_stick))

    def check_range(self, flat):
        """Closure.predict's warning / error for every closure this batch uses."""
        if self.on_out_of_range == "ignore":
            return
        self.e_m.predict(*flat, on_out_of_range=self.on_out_of_range)
        cohesive = flat[3] > 0  # the impulse closures are not used at gamma = 0
        if cohesive.any():
            sub = [a[cohesive] for a in flat]
            for c in (self.impulse, self.v_stick):
                if c is not None:
                    c.predict(*sub, on_out_of_range=self.on_out_of_range)

    @classmethod
    def from_config(cls, kind, cfg, name=""):
        """From a ``{"kind": "paper", "e_m": REF, "impulse": REF, "v_stick": REF, ...}`` mapping."""
        allowed = {"e_m", "impulse", "v_stick", "on_out_of_range"}
        unknown = sorted(set(cfg) - allowed)
        if unknown or "e_m" not in cfg or "impulse" not in cfg:
            raise InputError(f"provider {kind!r}: needs keys e_m, impulse (optional v_stick, on_out_of_range); "
                             f"unknown: {unknown}")
        return cls(
            e_m=load_closure(cfg["e_m"], ("e_m",)),
            impulse=load_closure(cfg["impulse"], CLOSURE_KINDS[kind]),
            v_stick=load_closure(cfg["v_stick"], ("v_stick",)) if cfg.get("v_stick") else None,
            on_out_of_range=cfg.get("on_out_of_range", "warn"),
            name=name,
        )


def closure_files(spec) -> list:
    """The JSON files a closure provider's config mapping reads (a rule's inputs)."""
    if spec.get("kind") not in CLOSURE_KINDS:
        return []
    return [str(spec[k]) for k in ("e_m", "impulse", "v_stick")
            if spec.get(k) and not str(spec[k]).startswith(PRINTED)]
