"""Kinds ``none`` and ``direct``: the soft-sphere integrator run for each collision's own conditions.

``none``
    Standard hard spheres: J_c = J_c_comp = J_c_rec = 0; e_m the soft-sphere
    integrator's e at gamma = 0 (or, with a ``restitution``, the ``fixed``
    kind with J_c = 0).
``direct``
    e_m from gamma = 0, and with ``impulse="paper"`` J_c = int F_adh dt
    and its compression/recovery parts (the paper's model), or with
    ``impulse="consistent"`` J_c = J_eff = m* (e_m - e) v0, J_c_comp = 0,
    J_c_rec = J_eff, for which the hard-sphere normal rebound
    e_m v0 - J_c/m* equals the soft-sphere one, e v0 (docs/model.md §7).

A stuck soft-sphere contact gives J_c = J_c_rec = +inf and J_c_comp = 0, which the
hard-sphere operators treat as certain agglomeration / deposition.  The
kernels return NaN in all four fields when the integrator fails.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from cohesive.integrator import collide_kernel
from cohesive.integrator.api import DEFAULT_MAX_STEPS, DEFAULT_RTOL, DEFAULT_STEPS_PER_HERTZ_TIME
from cohesive.integrator.kernels import METHODS
from cohesive.integrator.outputs import OUT_E as _R_E
from cohesive.integrator.outputs import OUT_J_C as _R_J_C
from cohesive.integrator.outputs import OUT_J_C_COMP as _R_J_C_COMP
from cohesive.integrator.outputs import OUT_J_C_REC as _R_J_C_REC
from cohesive.integrator.outputs import OUT_STATUS as _R_STATUS
from cohesive.integrator.outputs import STATUS_MESSAGES, STATUS_STUCK
from cohesive.physics import jkr
from cohesive.physics.validation import InputError, check_interval, check_positive
from cohesive.providers.base import Provider
from cohesive.providers.fixed import fixed_arrays
from cohesive.providers.layout import (
    FP_RTOL, FP_STEPS, IMPULSE_PAPER, IMPULSES, IP_BREAK, IP_IMPULSE, IP_LAW, IP_MAX_STEPS, IP_METHOD,
    KIND_DIRECT, KIND_NONE, N_FP_INTEGRATOR, N_IP_INTEGRATOR, PO_E_M,
)


@njit(cache=True)
def _soft_sphere(iparams, fparams, R, m, E, gamma, A, v0):
    return collide_kernel(R, m, E, gamma, A, v0, iparams[IP_METHOD], iparams[IP_LAW], iparams[IP_BREAK],
                          fparams[FP_RTOL], fparams[FP_STEPS], iparams[IP_MAX_STEPS])


@njit(cache=True)
def none_outcome(iparams, fparams, R, m, E, gamma, A, v0):
    """(e_m, 0, 0, 0) with e_m the integrator's e at gamma = 0; NaN if it failed."""
    r0 = _soft_sphere(iparams, fparams, R, m, E, 0.0, A, v0)
    if r0[_R_STATUS] < 0:
        return math.nan, math.nan, math.nan, math.nan
    return r0[_R_E], 0.0, 0.0, 0.0


@njit(cache=True)
def direct_outcome(iparams, fparams, R, m, E, gamma, A, v0):
    """(e_m, J_c, J_c_comp, J_c_rec) of the integrator at the collision's conditions; NaN if it failed."""
    nan = math.nan
    r = _soft_sphere(iparams, fparams, R, m, E, gamma, A, v0)
    if r[_R_STATUS] < 0:
        return nan, nan, nan, nan
    if gamma == 0.0:
        e_m = r[_R_E]
    else:
        r0 = _soft_sphere(iparams, fparams, R, m, E, 0.0, A, v0)
        if r0[_R_STATUS] < 0:
            return nan, nan, nan, nan
        e_m = r0[_R_E]
    if r[_R_STATUS] == STATUS_STUCK:
        # certain sticking (either impulse); for `consistent` m*(e_m - 0) v0 would sit
        # exactly on the agglomeration threshold, where round-off decides.  J_c_comp = 0
        # as for the map kind: a creeping pair's own J_c_comp is inf, and the wall
        # operator's J_c_rec - e_m J_c_comp needs a finite one
        return e_m, math.inf, 0.0, math.inf
    if iparams[IP_IMPULSE] == IMPULSE_PAPER:
        return e_m, r[_R_J_C], r[_R_J_C_COMP], r[_R_J_C_REC]
    J_eff = m * (e_m - r[_R_E]) * v0
    return e_m, J_eff, 0.0, J_eff


@dataclass(frozen=True)
class _IntegratorSettings(Provider):
    """Soft-sphere integrator options shared by ``none`` and ``direct`` (see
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

    def _integrator_arrays(self, impulse: int):
        ip = np.zeros(N_IP_INTEGRATOR, dtype=np.int64)
        ip[IP_METHOD] = METHODS[self.method]
        ip[IP_LAW] = jkr.dissipation_code(self.dissipation)
        ip[IP_BREAK] = jkr.break_code(self.break_point)
        ip[IP_MAX_STEPS] = DEFAULT_MAX_STEPS[self.method] if self.max_steps is None else int(self.max_steps)
        ip[IP_IMPULSE] = impulse
        fp = np.zeros(N_FP_INTEGRATOR)
        fp[FP_RTOL] = DEFAULT_RTOL if self.rtol is None else float(self.rtol)
        fp[FP_STEPS] = (DEFAULT_STEPS_PER_HERTZ_TIME if self.steps_per_hertz_time is None
                        else float(self.steps_per_hertz_time))
        return ip, fp

    def check_failed(self, flat, out):
        """RuntimeError naming the first collision the integrator failed on, with its status message."""
        bad = np.isnan(out[:, PO_E_M])
        if not bad.any():
            return
        i = int(np.flatnonzero(bad)[0])
        ip, fp = self._integrator_arrays(IMPULSE_PAPER)
        args = [float(a[i]) for a in flat]
        r = _soft_sphere(ip, fp, *args)
        if r[_R_STATUS] >= 0:  # the gamma = 0 run failed
            r = _soft_sphere(ip, fp, *args[:3], 0.0, *args[4:])
        st = int(r[_R_STATUS]) if r[_R_STATUS] < 0 else -1
        raise RuntimeError(
            f"soft-sphere integrator failed for {int(bad.sum())} collision(s), first at index {i} "
            f"(R_eff={flat[0][i]!r}, m_eff={flat[1][i]!r}, E_eff={flat[2][i]!r}, gamma={flat[3][i]!r}, "
            f"A={flat[4][i]!r}, v0={flat[5][i]!r}): {STATUS_MESSAGES.get(st, st)}"
        )


@dataclass(frozen=True)
class NoCohesion(_IntegratorSettings):
    """Standard hard spheres: no cohesive impulse (kind ``none``).

    Attributes
    ----------
    restitution : float or None
        A fixed restitution coefficient e_m in [0, 1] (e.g. 1 for the
        channel's walls; served by the ``fixed`` kind); None takes e_m from
        the soft-sphere integrator at gamma = 0 for each collision's
        conditions.
    method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps
        Integrator options (used only when ``restitution`` is None).
    """

    restitution: float | None = None

    def __post_init__(self):
        if self.restitution is not None:
            check_interval("restitution", self.restitution, 0.0, 1.0)
        self._validate_integrator()

    def kernel_arrays(self):
        if self.restitution is not None:
            return fixed_arrays(float(self.restitution), 0.0)
        return (KIND_NONE, *self._integrator_arrays(IMPULSE_PAPER))


@dataclass(frozen=True)
class DirectIntegrator(_IntegratorSettings):
    """The soft-sphere integrator run for each collision (kind ``direct``, the accuracy reference).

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
        return (KIND_DIRECT, *self._integrator_arrays(IMPULSES[self.impulse]))
