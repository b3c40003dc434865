"""Cohesion providers: e_m and J_c for the extended hard-sphere model.

A provider turns a pair's properties (R* [m], m* [kg], E* [Pa], gamma
[J/m^2], A [s]) and its normal approach speed v0 [m/s] into the inputs of
:mod:`cohesive.hardsphere`:

    e_m [-], J_c [kg m/s] (pair operator), J_c_comp, J_c_rec [kg m/s] (wall)

Kinds
-----
``none``
    Standard hard spheres: J_c = J_c_comp = J_c_rec = 0; e_m either a fixed
    restitution coefficient or the soft-sphere integrator's e at gamma = 0.
``direct``
    The soft-sphere integrator (:mod:`cohesive.integrator`) run for the
    collision's own conditions: e_m from gamma = 0, and with
    ``impulse="paper"`` J_c = int F_adh dt and its compression/recovery
    parts (the paper's model), or with ``impulse="consistent"``
    J_c = J_eff = m* (e_m - e) v0, J_c_comp = 0, J_c_rec = J_eff, for which
    the hard-sphere normal rebound e_m v0 - J_c/m* equals the soft-sphere
    one, e v0 (SPEC 7).
``paper`` / ``consistent`` (kind ``closure``)
    Fitted (or printed) closures of :mod:`cohesive.closures`: e_m from an
    e_m closure (clipped to [0, 1]), the impulse from a J_c closure (the
    paper's model) or a J_eff = m*(e_m - e) v0 closure (the soft-sphere-
    consistent model), and optionally a sticking-speed closure (v0 <=
    v_stick: stuck, J_c = +inf).  gamma = 0 gives J_c = 0.  The Python form
    warns (``ClosureRangeWarning``) or refuses (``ClosureRangeError``)
    outside the range each closure was fitted on, as configured; the numba
    form evaluates wherever a scene needs it (range checks cannot raise
    inside a kernel).

Two forms of each provider:

* a frozen dataclass with ``outcome(R_eff, m_eff, E_eff, gamma, A, v0)``
  (arrays in, arrays out, validated input);
* a numba form for scene kernels: ``provider.kernel_arrays()`` returns
  (kind, iparams, fparams) for :func:`provider_outcome`, an ``@njit``
  function returning the tuple (e_m, J_c, J_c_comp, J_c_rec).  It assumes
  valid input and returns NaN in all four when the integrator fails
  (status < 0): a scene kernel must check ``e_m != e_m``.

A stuck soft-sphere contact gives J_c = J_c_rec = +inf, which the
hard-sphere operators treat as certain agglomeration / deposition.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from cohesive.physics import jkr
from cohesive.closures.kernel import evaluate as _closure_evaluate
from cohesive.integrator import collide_kernel
from cohesive.integrator.api import DEFAULT_MAX_STEPS, DEFAULT_RTOL, DEFAULT_STEPS_PER_HERTZ_TIME
from cohesive.integrator.kernels import METHODS, STATUS_MESSAGES, STATUS_STUCK
from cohesive.integrator.outputs import OUT_E, OUT_J_C, OUT_J_C_COMP, OUT_J_C_REC, OUT_STATUS
from cohesive.physics.validation import InputError, check_array, check_interval, check_positive

#: provider kind codes of :func:`provider_outcome`
KIND_NONE = 0
KIND_DIRECT = 1
KIND_CLOSURE = 2
PROVIDER_KINDS = {"none": KIND_NONE, "direct": KIND_DIRECT, "closure": KIND_CLOSURE}
#: config kinds served by closures: the impulse closure's target they require
CLOSURE_KINDS = {"paper": ("J_c",), "consistent": ("J_eff",), "closure": ("J_c", "J_eff")}
#: closure references of the form "printed:<name>" name the paper's own fits
PRINTED = "printed:"

#: which impulse a ``direct`` provider returns
IMPULSE_PAPER = 0
IMPULSE_CONSISTENT = 1
IMPULSES = {"paper": IMPULSE_PAPER, "consistent": IMPULSE_CONSISTENT}

# layout of the parameter arrays (indices into iparams / fparams)
_I_METHOD, _I_LAW, _I_BREAK, _I_MAX_STEPS, _I_IMPULSE, _I_FIXED = range(6)
_F_RTOL, _F_STEPS, _F_RESTITUTION = range(3)


def closure_arrays(e_m, impulse, v_stick=None):
    """(iparams, fparams) of a closure provider from :class:`cohesive.closures.Closure` objects.

    Layout: iparams = [n_e, iarr_e..., n_j, iarr_j..., n_v, iarr_v...],
    fparams = [len_e, farr_e..., len_j, farr_j..., len_v, farr_v...] with the
    closures' ``kernel_arrays()`` (n_v = len_v = 0: no sticking closure).
    """
    ints, flts = [], []
    for c in (e_m, impulse, v_stick):
        if c is None:
            ints.append(0)
            flts.append(0.0)
            continue
        ia, fa = c.kernel_arrays()
        ints.append(len(ia))
        ints.extend(int(v) for v in ia)
        flts.append(float(len(fa)))
        flts.extend(float(v) for v in fa)
    return np.array(ints, dtype=np.int64), np.array(flts, dtype=np.float64)


@njit(cache=True)
def _closure_outcome(iparams, fparams, R, m, E, gamma, A, v0):
    ni_e = iparams[0]
    nf_e = int(fparams[0])
    oi = 1 + ni_e
    of = 1 + nf_e
    ni_j = iparams[oi]
    nf_j = int(fparams[of])
    oi2 = oi + 1 + ni_j
    of2 = of + 1 + nf_j
    ni_v = iparams[oi2]
    nf_v = int(fparams[of2])
    e_m = _closure_evaluate(iparams[1:oi], fparams[1:of], R, m, E, gamma, A, v0)
    e_m = min(1.0, max(0.0, e_m))
    if gamma <= 0.0:
        return e_m, 0.0, 0.0, 0.0
    if ni_v > 0:
        if v0 <= _closure_evaluate(iparams[oi2 + 1:oi2 + 1 + ni_v], fparams[of2 + 1:of2 + 1 + nf_v], R, m, E, gamma, A, v0):
            return e_m, math.inf, 0.0, math.inf
    J = _closure_evaluate(iparams[oi + 1:oi2], fparams[of + 1:of2], R, m, E, gamma, A, v0)
    if not J > 0.0:
        J = 0.0
    # a closure gives no compression/recovery split: all of it acts on recovery
    return e_m, J, 0.0, J


@njit(cache=True)
def provider_outcome(kind, iparams, fparams, R, m, E, gamma, A, v0):
    """e_m and cohesive impulses of one collision (numba form of a provider).

    Parameters
    ----------
    kind : int
        ``PROVIDER_KINDS`` code.
    iparams : ndarray of int64
        none/direct: [method, dissipation law, break point, max steps,
        impulse, fixed-e flag]; closure: :func:`closure_arrays`.
    fparams : ndarray of float64
        none/direct: [rtol, steps per Hertz time, fixed restitution];
        closure: :func:`closure_arrays`.
    R, m, E, gamma, A, v0 : float
        R* [m], m* [kg], E* [Pa], gamma [J/m^2], A [s], v0 [m/s] (valid).

    Returns
    -------
    tuple of float
        (e_m [-], J_c [kg m/s], J_c_comp [kg m/s], J_c_rec [kg m/s]); all NaN
        if the integrator failed.
    """
    nan = math.nan
    method, law, brk, cap = iparams[_I_METHOD], iparams[_I_LAW], iparams[_I_BREAK], iparams[_I_MAX_STEPS]
    rtol, nsteps = fparams[_F_RTOL], fparams[_F_STEPS]
    if kind == KIND_NONE:
        if iparams[_I_FIXED] != 0:
            return fparams[_F_RESTITUTION], 0.0, 0.0, 0.0
        r0 = collide_kernel(R, m, E, 0.0, A, v0, method, law, brk, rtol, nsteps, cap)
        if r0[OUT_STATUS] < 0:
            return nan, nan, nan, nan
        return r0[OUT_E], 0.0, 0.0, 0.0
    if kind == KIND_DIRECT:
        r = collide_kernel(R, m, E, gamma, A, v0, method, law, brk, rtol, nsteps, cap)
        if r[OUT_STATUS] < 0:
            return nan, nan, nan, nan
        if gamma == 0.0:
            e_m = r[OUT_E]
        else:
            r0 = collide_kernel(R, m, E, 0.0, A, v0, method, law, brk, rtol, nsteps, cap)
            if r0[OUT_STATUS] < 0:
                return nan, nan, nan, nan
            e_m = r0[OUT_E]
        if iparams[_I_IMPULSE] == IMPULSE_PAPER:
            return e_m, r[OUT_J_C], r[OUT_J_C_COMP], r[OUT_J_C_REC]
        if r[OUT_STATUS] == STATUS_STUCK:
            # certain sticking; m*(e_m - 0) v0 would sit exactly on the
            # agglomeration threshold, where round-off decides
            return e_m, math.inf, 0.0, math.inf
        J_eff = m * (e_m - r[OUT_E]) * v0
        return e_m, J_eff, 0.0, J_eff
    if kind == KIND_CLOSURE:
        return _closure_outcome(iparams, fparams, R, m, E, gamma, A, v0)
    return nan, nan, nan, nan


@njit(parallel=True, cache=True)
def _outcome_batch(kind, iparams, fparams, R, m, E, gamma, A, v0, out):
    for i in prange(R.shape[0]):
        res = provider_outcome(kind, iparams, fparams, R[i], m[i], E[i], gamma[i], A[i], v0[i])
        for j in range(4):
            out[i, j] = res[j]


def _validated_inputs(R_eff, m_eff, E_eff, gamma, A, v0):
    """Broadcast shape and flat, contiguous, checked copies of the six inputs."""
    arrays = np.broadcast_arrays(*(np.asarray(q, dtype=float) for q in (R_eff, m_eff, E_eff, gamma, A, v0)))
    flat = [np.ascontiguousarray(a.ravel()) for a in arrays]
    for name, arr, kind in zip(("R_eff", "m_eff", "E_eff", "gamma", "A", "v0"), flat,
                               ("positive", "positive", "positive", "nonnegative", "nonnegative", "positive")):
        check_array(name, arr, kind)
    return arrays[0].shape, flat


@dataclass(frozen=True)
class _IntegratorSettings:
    """Soft-sphere integrator options shared by the providers (see
    :func:`cohesive.integrator.collide`)."""

    method: str = "default"
    dissipation: str = "consistent"
    break_point: str = "pull-off"
    rtol: float | None = None
    steps_per_hertz_time: float | None = None
    max_steps: int | None = None

    def _validate_integrator(self):
        if self.method not in METHODS:
            raise InputError(f"method = {self.method!r} is unknown; allowed: {sorted(METHODS)}")
        try:
            jkr.dissipation_code(self.dissipation)
            jkr.break_code(self.break_point)
        except ValueError as err:
            raise InputError(str(err)) from None
        if self.rtol is not None:
            check_positive("rtol", self.rtol)
        if self.steps_per_hertz_time is not None:
            check_positive("steps_per_hertz_time", self.steps_per_hertz_time)
        if self.max_steps is not None:
            check_positive("max_steps", self.max_steps)

    def _int_params(self, impulse: int, fixed: int) -> np.ndarray:
        cap = DEFAULT_MAX_STEPS[self.method] if self.max_steps is None else int(self.max_steps)
        return np.array(
            [METHODS[self.method], jkr.dissipation_code(self.dissipation), jkr.break_code(self.break_point),
             cap, impulse, fixed],
            dtype=np.int64,
        )

    def _float_params(self, restitution: float) -> np.ndarray:
        rtol = DEFAULT_RTOL if self.rtol is None else float(self.rtol)
        n = DEFAULT_STEPS_PER_HERTZ_TIME if self.steps_per_hertz_time is None else float(self.steps_per_hertz_time)
        return np.array([rtol, n, restitution], dtype=np.float64)

    def kernel_arrays(self):
        """(kind, iparams, fparams) for :func:`provider_outcome`."""
        raise NotImplementedError  # pragma: no cover - defined by subclasses

    def outcome(self, R_eff, m_eff, E_eff, gamma, A, v0):
        """e_m, J_c, J_c_comp, J_c_rec for arrays of collisions.

        Parameters
        ----------
        R_eff, m_eff, E_eff : array_like
            R* [m], m* [kg], E* [Pa], > 0.
        gamma : array_like
            Surface energy per surface [J/m^2], >= 0.
        A : array_like
            Dissipation constant [s], >= 0.
        v0 : array_like
            Normal approach speed [m/s], > 0.

        Returns
        -------
        e_m, J_c, J_c_comp, J_c_rec : ndarray
            [-], [kg m/s] x 3, broadcast shape of the inputs.

        Raises
        ------
        cohesive.physics.validation.InputError
            On invalid input (naming the array and the first bad index).
        RuntimeError
            If the integrator failed for some collision (status < 0).
        """
        shape, flat = _validated_inputs(R_eff, m_eff, E_eff, gamma, A, v0)
        kind, ip, fp = self.kernel_arrays()
        out = np.empty((flat[0].shape[0], 4))
        _outcome_batch(kind, ip, fp, *flat, out)
        bad = np.isnan(out[:, 0])
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            r = collide_kernel(*(float(a[i]) for a in flat), int(ip[_I_METHOD]), int(ip[_I_LAW]), int(ip[_I_BREAK]),
                               float(fp[_F_RTOL]), float(fp[_F_STEPS]), int(ip[_I_MAX_STEPS]))
            st = int(r[OUT_STATUS]) if r[OUT_STATUS] < 0 else -1
            raise RuntimeError(
                f"soft-sphere integrator failed for {int(bad.sum())} collision(s), first at index {i} "
                f"(R_eff={flat[0][i]!r}, m_eff={flat[1][i]!r}, E_eff={flat[2][i]!r}, gamma={flat[3][i]!r}, "
                f"A={flat[4][i]!r}, v0={flat[5][i]!r}): {STATUS_MESSAGES.get(st, st)}"
            )
        return tuple(out[:, j].reshape(shape) for j in range(4))


@dataclass(frozen=True)
class NoCohesion(_IntegratorSettings):
    """Standard hard spheres: no cohesive impulse.

    Attributes
    ----------
    restitution : float or None
        A fixed restitution coefficient e_m in [0, 1] (e.g. 1 for the
        channel's walls); None takes e_m from the soft-sphere integrator at
        gamma = 0 for each collision's conditions.
    method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps
        Integrator options (used only when ``restitution`` is None).
    """

    restitution: float | None = None

    def __post_init__(self):
        if self.restitution is not None:
            check_interval("restitution", self.restitution, 0.0, 1.0)
        self._validate_integrator()

    def kernel_arrays(self):
        fixed = self.restitution is not None
        return (
            KIND_NONE,
            self._int_params(IMPULSE_PAPER, int(fixed)),
            self._float_params(float(self.restitution) if fixed else math.nan),
        )


@dataclass(frozen=True)
class DirectIntegrator(_IntegratorSettings):
    """The soft-sphere integrator run for each collision (the accuracy reference).

    Attributes
    ----------
    impulse : {"paper", "consistent"}
        ``paper``: J_c = int F_adh dt with its compression and recovery
        parts; ``consistent``: J_c = m* (e_m - e) v0 (as recovery impulse),
        whose hard-sphere rebound is the soft-sphere one.
    method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps
        Integrator options.
    """

    impulse: str = "paper"

    def __post_init__(self):
        if self.impulse not in IMPULSES:
            raise InputError(f"impulse = {self.impulse!r} is unknown; allowed: {sorted(IMPULSES)}")
        self._validate_integrator()

    def kernel_arrays(self):
        return KIND_DIRECT, self._int_params(IMPULSES[self.impulse], 0), self._float_params(math.nan)


def load_closure(ref, targets=None):
    """A :class:`cohesive.closures.Closure` from a JSON path or ``printed:<name>``.

    ``printed:`` names are the paper's own fits (:func:`cohesive.study.tables.paper_closures`:
    eq34_reading_A, eq34_reading_B, eq37_printed).  ``targets`` restricts the
    closure's target.
    """
    from cohesive.closures.model import Closure

    if isinstance(ref, Closure):
        c = ref
    elif str(ref).startswith(PRINTED):
        from cohesive.study.tables import paper_closures

        name = str(ref)[len(PRINTED):]
        found = {c.name: c for c in paper_closures()}
        if name not in found:
            raise InputError(f"closure {ref!r} is unknown; allowed: {[PRINTED + n for n in sorted(found)]}")
        c = found[name]
    else:
        c = Closure.load(ref)
    if targets is not None and c.target not in targets:
        raise InputError(f"closure {ref!r} has target {c.target!r}; expected one of {list(targets)}")
    return c


@dataclass(frozen=True)
class ClosureProvider:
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
        What :meth:`outcome` does outside a closure's fitted range.
    """

    e_m: object
    impulse: object
    v_stick: object = None
    on_out_of_range: str = "warn"

    def __post_init__(self):
        load_closure(self.e_m, ("e_m",))
        load_closure(self.impulse, ("J_c", "J_eff"))
        if self.v_stick is not None:
            load_closure(self.v_stick, ("v_stick",))
        if self.on_out_of_range not in ("warn", "error", "ignore"):
            raise InputError(f"on_out_of_range = {self.on_out_of_range!r}; allowed: 'warn', 'error', 'ignore'")

    @property
    def model(self) -> str:
        """``paper`` (J_c closure) or ``consistent`` (J_eff closure)."""
        return "paper" if self.impulse.target == "J_c" else "consistent"

    def kernel_arrays(self):
        """(kind, iparams, fparams) for :func:`provider_outcome`."""
        return (KIND_CLOSURE, *closure_arrays(self.e_m, self.impulse, self.v_stick))

    def outcome(self, R_eff, m_eff, E_eff, gamma, A, v0):
        """e_m, J_c, J_c_comp, J_c_rec for arrays of collisions (see :meth:`NoCohesion.outcome`).

        Raises
        ------
        cohesive.closures.ClosureRangeError
            Outside a closure's fitted range when ``on_out_of_range="error"``
            (``"warn"`` emits ClosureRangeWarning instead).
        """
        shape, flat = _validated_inputs(R_eff, m_eff, E_eff, gamma, A, v0)
        if self.on_out_of_range != "ignore":
            self.e_m.predict(*flat, on_out_of_range=self.on_out_of_range)
            cohesive = flat[3] > 0  # the impulse closures are not used at gamma = 0
            if cohesive.any():
                sub = [a[cohesive] for a in flat]
                for c in (self.impulse, self.v_stick):
                    if c is not None:
                        c.predict(*sub, on_out_of_range=self.on_out_of_range)
        kind, ip, fp = self.kernel_arrays()
        out = np.empty((flat[0].shape[0], 4))
        _outcome_batch(kind, ip, fp, *flat, out)
        return tuple(out[:, j].reshape(shape) for j in range(4))


def make_provider(config: dict):
    """A provider from a scene's config mapping.

    Parameters
    ----------
    config : dict
        ``{"kind": "none", "restitution": 1.0}``,
        ``{"kind": "none"}`` (e_m from the integrator),
        ``{"kind": "direct", "impulse": "consistent", "method": "default", ...}``,
        ``{"kind": "paper", "e_m": PATH, "impulse": PATH_J_c, "v_stick": PATH}``,
        ``{"kind": "consistent", "e_m": PATH, "impulse": PATH_J_eff, ...}``
        (``kind: closure`` takes either impulse target; a PATH may be
        ``printed:<name>`` for the paper's own fits); the remaining keys are
        the dataclass fields.

    Returns
    -------
    NoCohesion, DirectIntegrator or ClosureProvider

    Raises
    ------
    cohesive.physics.validation.InputError
        On an unknown kind or key, or a closure of the wrong target.
    """
    cfg = dict(config)
    kind = cfg.pop("kind", None)
    classes = {"none": NoCohesion, "direct": DirectIntegrator}
    if kind in CLOSURE_KINDS:
        allowed = {"e_m", "impulse", "v_stick", "on_out_of_range"}
        unknown = sorted(set(cfg) - allowed)
        if unknown or "e_m" not in cfg or "impulse" not in cfg:
            raise InputError(f"provider {kind!r}: needs keys e_m, impulse (optional v_stick, on_out_of_range); "
                             f"unknown: {unknown}")
        return ClosureProvider(
            e_m=load_closure(cfg["e_m"], ("e_m",)),
            impulse=load_closure(cfg["impulse"], CLOSURE_KINDS[kind]),
            v_stick=load_closure(cfg["v_stick"], ("v_stick",)) if cfg.get("v_stick") else None,
            on_out_of_range=cfg.get("on_out_of_range", "warn"),
        )
    if kind not in classes:
        raise InputError(f"provider kind = {kind!r} is unknown; allowed: {sorted(classes) + sorted(CLOSURE_KINDS)}")
    cls = classes[kind]
    fields = set(cls.__dataclass_fields__)
    unknown = sorted(set(cfg) - fields)
    if unknown:
        raise InputError(f"provider {kind!r}: unknown key(s) {unknown}; allowed: {sorted(fields)}")
    return cls(**cfg)
