"""Python API of the soft-sphere collision integrator.

:func:`collide` integrates one collision and returns a :class:`CollisionResult`
(status, counts and message in the manner of ``scipy.integrate``);
:func:`collide_batch` runs arrays of collisions in parallel (numba prange).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike
from numba import njit, prange

from cohesive.physics import jkr, scaling
from cohesive.physics.validation import InputError, check_array, check_nonnegative, check_positive
from cohesive.integrator import kernels, outputs as o
from cohesive.integrator.kernels import METHODS, collide_kernel
from cohesive.integrator.outputs import EXTRA_KEYS, INPUT_KEYS, INPUT_KINDS, OUTPUT_KEYS, STATUS_MESSAGES, STATUS_STUCK

#: default relative tolerance of the default method (see benchmarks/: gives
#: <= 1e-8 relative error in J_c and e)
DEFAULT_RTOL = 1e-10
#: default RK4 steps per Hertz contact time for method "rk4"
DEFAULT_STEPS_PER_HERTZ_TIME = 2000.0
#: caps on step attempts per collision (reaching one returns status -1)
DEFAULT_MAX_STEPS = {"default": 200_000, "rk4": 50_000_000, "paper": 50_000_000}



@dataclass(frozen=True)
class CollisionResult:
    """Outcome of one soft-sphere collision.

    Attributes
    ----------
    J_c, J_c_comp, J_c_rec : float
        Cohesive impulse of F_adh over the contact, and its compression and
        recovery parts [kg m/s]; inf (total and recovery) for a stuck pair.
    e : float
        Restitution coefficient -delta_dot(t_end)/v0 [-]; 0 when stuck.
    e_m : float
        Restitution coefficient of the same collision with gamma = 0 [-]
        (NaN when ``partner=False``).
    t_col : float
        Contact time [s]; inf when stuck.
    a_max, delta_max : float
        Maximum contact radius and overlap [m].
    stuck : bool
        The pair turned back inside the adhesive well.
    status : int
        0 separated, 1 stuck, -1 step cap reached, -2 non-finite state,
        -3 the energy grew over the collision (a step beyond the method's
        stability limit or accuracy), -4 an output violates a physical bound
        (e outside [0, 1], a negative cohesive impulse).  For every status
        < 0 all float outputs are NaN (:mod:`cohesive.integrator.outputs`).
    message : str
        Human-readable status.
    n_steps, n_eval : int
        Step attempts and force evaluations (of this collision, not the
        partner).
    J_el, J_dis : float
        Impulses of the elastic and dissipative forces [kg m/s];
        m* v0 (1 + e) = J_el + J_dis.
    """

    J_c: float
    J_c_comp: float
    J_c_rec: float
    e: float
    e_m: float
    t_col: float
    a_max: float
    delta_max: float
    stuck: bool
    status: int
    message: str
    n_steps: int
    n_eval: int
    J_el: float
    J_dis: float

    @property
    def success(self) -> bool:
        """True when the integration ended physically (separated or stuck)."""
        return self.status >= 0

    def as_dict(self) -> dict:
        """The result as a plain dict (JSON-serialisable)."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _settings(method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps) -> tuple:
    """Validated settings of :func:`collide` / :func:`collide_batch` as the kernel's arguments.

    Returns (method, law, break, rtol, steps_per_hertz_time, max_steps):
    the first three as codes, the knobs with their defaults filled in.
    Raises :class:`InputError` naming the bad setting.
    """
    try:
        mc = METHODS[method]
    except KeyError:
        raise InputError(f"method = {method!r} is unknown; allowed: {sorted(METHODS)}") from None
    try:
        lc = jkr.dissipation_code(dissipation)
        bc = jkr.break_code(break_point)
    except ValueError as err:
        raise InputError(str(err)) from None
    rtol = DEFAULT_RTOL if rtol is None else check_positive("rtol", rtol)
    if not rtol < 1e-2:
        raise InputError(f"rtol = {rtol!r} is out of range; allowed: 0 < rtol < 1e-2")
    n = DEFAULT_STEPS_PER_HERTZ_TIME if steps_per_hertz_time is None else check_positive(
        "steps_per_hertz_time", steps_per_hertz_time
    )
    cap = DEFAULT_MAX_STEPS[method] if max_steps is None else int(check_positive("max_steps", max_steps))
    return mc, lc, bc, rtol, n, cap


_SCALAR_CHECKS = {"positive": check_positive, "nonnegative": check_nonnegative}


def validate_inputs(R_eff, m_eff, E_eff, gamma, A, v0):
    """Check one set of collision inputs; raise :class:`InputError` naming the bad one."""
    for name, value, kind in zip(INPUT_KEYS, (R_eff, m_eff, E_eff, gamma, A, v0), INPUT_KINDS):
        _SCALAR_CHECKS[kind](name, value)


def _batch_inputs(*inputs) -> tuple:
    """The six inputs of :func:`collide_batch` broadcast, flat, contiguous float arrays, checked."""
    arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(q, dtype=float)) for q in inputs))
    flat = tuple(np.ascontiguousarray(a.ravel()) for a in arrays)
    for name, arr, kind in zip(INPUT_KEYS, flat, INPUT_KINDS):
        check_array(name, arr, kind)
    return flat


def collide(
    R_eff: float,
    m_eff: float,
    E_eff: float,
    gamma: float,
    A: float,
    v0: float,
    *,
    method: str = "default",
    dissipation: str = "consistent",
    break_point: str = "pull-off",
    rtol: float | None = None,
    steps_per_hertz_time: float | None = None,
    max_steps: int | None = None,
    partner: bool = True,
) -> CollisionResult:
    """Integrate one normal collision of two adhesive viscoelastic spheres.

    Parameters
    ----------
    R_eff : float
        Effective radius R* [m].
    m_eff : float
        Effective mass m* [kg].
    E_eff : float
        Effective modulus E* [Pa].
    gamma : float
        Surface energy per surface [J/m^2] (work of adhesion 2 gamma).
    A : float
        Viscoelastic dissipation constant [s].
    v0 : float
        Normal approach speed [m/s], > 0.
    method : {"default", "rk4", "paper"}
        ``default``: adaptive DOP853 in the regularised variable (see
        :mod:`cohesive.integrator.kernels`); ``rk4``: classical RK4 in time
        with ``steps_per_hertz_time`` steps per t_H; ``paper``: RK4 at the
        paper's dt = t_est/10^4 (the baseline).
    dissipation : {"consistent", "paper"}
        Dissipation law (docs/model.md §3).
    break_point : {"pull-off", "stable-branch-end"}
        Where the contact breaks (docs/model.md §2).
    rtol : float, optional
        Relative tolerance of the default method (default 1e-10).
    steps_per_hertz_time : float, optional
        Steps per Hertz time for ``rk4`` (default 2000).
    max_steps : int, optional
        Cap on step attempts; reaching it gives status -1.
    partner : bool
        Also integrate the gamma = 0 partner for ``e_m``.

    Returns
    -------
    CollisionResult
    """
    validate_inputs(R_eff, m_eff, E_eff, gamma, A, v0)
    k = _settings(method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps)
    r = collide_kernel(float(R_eff), float(m_eff), float(E_eff), float(gamma), float(A), float(v0), *k)
    e_m = math.nan
    if partner:
        e_m = collide_kernel(float(R_eff), float(m_eff), float(E_eff), 0.0, float(A), float(v0), *k)[o.OUT_E]
    fields = dict(zip(o.KERNEL_FIELDS, r))
    for k in o.INT_KEYS:
        fields[k] = int(fields[k])
    fields["stuck"] = bool(fields["stuck"])
    return CollisionResult(e_m=e_m, message=STATUS_MESSAGES[fields["status"]], **fields)


@njit(parallel=True, cache=True)
def _batch_kernel(R, m, E, gamma, A, v0, method, law, brk, rtol, nsteps, cap, partner, out):
    """Rows of collide_batch: columns outputs.BATCH_COLUMNS (the kernel's fields, then e_m)."""
    for i in prange(R.shape[0]):
        r = collide_kernel(R[i], m[i], E[i], gamma[i], A[i], v0[i], method, law, brk, rtol, nsteps, cap)
        out[i, o.OUT_J_C] = r[o.OUT_J_C]
        out[i, o.OUT_J_C_COMP] = r[o.OUT_J_C_COMP]
        out[i, o.OUT_J_C_REC] = r[o.OUT_J_C_REC]
        out[i, o.OUT_E] = r[o.OUT_E]
        out[i, o.OUT_T_COL] = r[o.OUT_T_COL]
        out[i, o.OUT_A_MAX] = r[o.OUT_A_MAX]
        out[i, o.OUT_DELTA_MAX] = r[o.OUT_DELTA_MAX]
        out[i, o.OUT_STUCK] = r[o.OUT_STUCK]
        out[i, o.OUT_STATUS] = r[o.OUT_STATUS]
        out[i, o.OUT_N_STEPS] = r[o.OUT_N_STEPS]
        out[i, o.OUT_N_EVAL] = r[o.OUT_N_EVAL]
        out[i, o.OUT_J_EL] = r[o.OUT_J_EL]
        out[i, o.OUT_J_DIS] = r[o.OUT_J_DIS]
        if not partner:
            out[i, o.COL_E_M] = np.nan
        elif gamma[i] == 0.0:
            out[i, o.COL_E_M] = r[o.OUT_E]
        else:
            r0 = collide_kernel(R[i], m[i], E[i], 0.0, A[i], v0[i], method, law, brk, rtol, nsteps, cap)
            out[i, o.COL_E_M] = r0[o.OUT_E]


@njit(parallel=True, cache=True)
def _fill_e_m(R, m, E, gamma, A, v0, method, law, brk, rtol, nsteps, cap, e_m, out):
    """e_m column from given values (a collision map's e_m(beta)); the partner is integrated where they are NaN."""
    for i in prange(R.shape[0]):
        if gamma[i] == 0.0:
            out[i, o.COL_E_M] = out[i, o.OUT_E]
        elif math.isnan(e_m[i]):
            r0 = collide_kernel(R[i], m[i], E[i], 0.0, A[i], v0[i], method, law, brk, rtol, nsteps, cap)
            out[i, o.COL_E_M] = r0[o.OUT_E]
        else:
            out[i, o.COL_E_M] = e_m[i]


def collide_batch(
    R_eff: ArrayLike,
    m_eff: ArrayLike,
    E_eff: ArrayLike,
    gamma: ArrayLike,
    A: ArrayLike,
    v0: ArrayLike,
    *,
    method: str = "default",
    dissipation: str = "consistent",
    break_point: str = "pull-off",
    rtol: float | None = None,
    steps_per_hertz_time: float | None = None,
    max_steps: int | None = None,
    partner: bool = True,
    e_m_from=None,
    threads: int | None = None,
    progress: bool = False,
    chunk: int = 4096,
) -> dict[str, np.ndarray]:
    """Integrate many collisions in parallel.

    Parameters
    ----------
    R_eff, m_eff, E_eff, gamma, A, v0 : array_like
        Inputs as in :func:`collide` (broadcast to a common 1-D shape).
    method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps, partner
        As in :func:`collide`.
    e_m_from : object, optional
        Take e_m from a collision map's 1-D e_m(beta) instead of integrating
        the gamma = 0 partner (half the cost of a row): any object with
        ``dissipation``, ``break_point`` and ``e_m_scaled(beta) -> array`` (NaN
        outside its range), e.g. a :class:`cohesive.collision_map.CollisionMap`;
        rows outside its range integrate their partner.  Error: that of the
        map's e_m, <= 3e-10 relative (results/collision_map/validation.csv).
    threads : int, optional
        numba thread count for this call.
    progress : bool
        Show a tqdm progress bar (only when stderr is a terminal).
    chunk : int
        Rows per parallel block (progress granularity).

    Returns
    -------
    dict of numpy.ndarray
        Keys :data:`OUTPUT_KEYS` + :data:`EXTRA_KEYS`; ``stuck`` is bool,
        ``status``, ``n_steps``, ``n_eval`` are int.
    """
    R, m, E, g, Ad, v = _batch_inputs(R_eff, m_eff, E_eff, gamma, A, v0)
    k = _settings(method, dissipation, break_point, rtol, steps_per_hertz_time, max_steps)
    e_m_map = None
    if partner and e_m_from is not None:
        e_m_map = _map_e_m(e_m_from, dissipation, break_point, R, m, E, Ad, v)
    out = np.empty((R.shape[0], len(o.BATCH_COLUMNS)))
    old = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    try:
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=R.shape[0], unit="collision", disable=None)
        for s in range(0, R.shape[0], max(1, int(chunk))):
            sl = slice(s, s + chunk)
            _batch_kernel(R[sl], m[sl], E[sl], g[sl], Ad[sl], v[sl], *k, bool(partner) and e_m_map is None, out[sl])
            if e_m_map is not None:
                _fill_e_m(R[sl], m[sl], E[sl], g[sl], Ad[sl], v[sl], *k, e_m_map[sl], out[sl])
            if bar is not None:
                bar.update(out[sl].shape[0])
        if bar is not None:
            bar.close()
    finally:
        numba.set_num_threads(old)
    res = {key: out[:, o.BATCH_COLUMNS.index(key)].copy() for key in OUTPUT_KEYS + EXTRA_KEYS}
    res["stuck"] = res["stuck"].astype(bool)
    for key in o.INT_KEYS:
        res[key] = res[key].astype(np.int64)
    return res


def _map_e_m(e_m_from, dissipation, break_point, R, m, E, A, v0) -> np.ndarray:
    """e_m per row from a collision map's e_m(beta) (NaN outside its range); the map must match the settings."""
    if (e_m_from.dissipation, e_m_from.break_point) != (dissipation, break_point):
        raise InputError(f"e_m_from is a map for {e_m_from.dissipation!r}/{e_m_from.break_point!r}; "
                         f"the batch runs {dissipation!r}/{break_point!r}")
    return np.asarray(e_m_from.e_m_scaled(scaling.damping_parameter(R, m, E, A, v0)), dtype=float)


def status_message(status: int) -> str:
    """Text of a status code."""
    return STATUS_MESSAGES.get(int(status), f"unknown status {status}")


__all__ = [
    "CollisionResult",
    "collide",
    "collide_batch",
    "OUTPUT_KEYS",
    "EXTRA_KEYS",
    "INPUT_KEYS",
    "STATUS_STUCK",
    "status_message",
    "kernels",
]
