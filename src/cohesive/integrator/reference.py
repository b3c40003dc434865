"""An independent reference: scipy's ``solve_ivp`` on the equations in time.

Integrates m* delta'' = -F_el(a) - F_dis in *dimensional* time with the
contact radius from :func:`cohesive.physics.jkr.contact_radius` (Newton on the
dimensional quartic) and the dissipation from
:func:`cohesive.physics.jkr.dissipative_force`, i.e. through code paths that the
default method does not use.  Slow (pure Python right-hand side): for tests
and benchmarks only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.integrate import solve_ivp

from cohesive.physics import hertz, jkr
from cohesive.physics.validation import InputError


@dataclass(frozen=True)
class ReferenceResult:
    """Outcome of :func:`collide_reference` (SI units, see CollisionResult).

    Attributes
    ----------
    J_c, e, t_col, a_max, delta_max : float
    J_c_comp : float
        Cohesive impulse up to maximum compression [kg m/s].
    stuck : bool
    nfev : int
        Right-hand-side evaluations of ``solve_ivp``.
    message : str
    """

    J_c: float
    e: float
    t_col: float
    a_max: float
    delta_max: float
    J_c_comp: float
    stuck: bool
    nfev: int
    message: str


def collide_reference(R_eff, m_eff, E_eff, gamma, A, v0, *, dissipation="consistent", rtol=1e-12, atol_scale=1e-14,
                      method="DOP853", t_max_hertz=200.0):
    """One collision with ``solve_ivp(method="DOP853")`` in time.

    Parameters
    ----------
    R_eff, m_eff, E_eff, gamma, A, v0 : float
        As in :func:`cohesive.integrator.collide` (SI units).
    dissipation : {"consistent", "paper"}
    rtol : float
        Relative tolerance of solve_ivp.
    atol_scale : float
        Absolute tolerance relative to the Hertz scales.
    method : str
        solve_ivp method ("DOP853"; "Radau" for heavily damped collisions).
    t_max_hertz : float
        Integration horizon in Hertz times (a contact still open then is
        reported as stuck).

    Returns
    -------
    ReferenceResult
        Only the pull-off break point is supported.
    """
    law = jkr.dissipation_code(dissipation)
    d_H = hertz.max_overlap(R_eff, m_eff, E_eff, v0)
    t_H = hertz.contact_time(R_eff, m_eff, E_eff, v0)
    delta_c = jkr.pull_off_overlap(R_eff, E_eff, gamma) if gamma > 0 else 0.0
    a_on = jkr.contact_onset_radius(R_eff, E_eff, gamma) if gamma > 0 else 0.0

    def radius(delta):
        if gamma == 0.0:
            return math.sqrt(R_eff * max(delta, 0.0))
        a = jkr.contact_radius(delta, R_eff, E_eff, gamma)
        return a if math.isfinite(a) else jkr.stable_branch_end_radius(R_eff, E_eff, gamma)

    def rhs(t, y):
        delta, v, _ = y
        a = radius(delta)
        if a <= 0.0:
            return [v, 0.0, 0.0]
        F = jkr.elastic_force(a, R_eff, E_eff, gamma) + jkr.dissipative_force(a, v, R_eff, E_eff, gamma, A, law)
        return [v, -F / m_eff, jkr.adhesive_force(a, E_eff, gamma)]

    def ended(t, y):
        return y[0] - delta_c

    ended.terminal = True
    ended.direction = -1

    def turned_back(t, y):  # returns to compression inside the well: stuck
        return y[1]

    turned_back.terminal = False
    turned_back.direction = 0
    atol = [atol_scale * d_H, atol_scale * v0, atol_scale * m_eff * v0]
    sol = solve_ivp(
        rhs, (0.0, t_max_hertz * t_H), [0.0, v0, 0.0], method=method, rtol=rtol, atol=atol,
        events=(ended, turned_back), dense_output=True, max_step=t_H / 20.0,
    )  # fmt: skip
    if sol.status < 0:
        raise InputError(f"solve_ivp failed: {sol.message}")
    turns = sol.t_events[1]
    t_turn = turns[0] if len(turns) else sol.t[-1]
    if len(turns) >= 2 or (len(sol.t_events[0]) == 0):
        stuck = True
    else:
        stuck = False
    delta_max, _, J_comp = (float(q) for q in sol.sol(t_turn))
    a_max = radius(delta_max) if delta_max > 0 or gamma > 0 else 0.0
    if stuck:
        return ReferenceResult(math.inf, 0.0, math.inf, a_max, delta_max, J_comp, True, sol.nfev, "stuck")
    t_end = float(sol.t_events[0][0])
    y_end = sol.y_events[0][0]
    return ReferenceResult(float(y_end[2]), float(-y_end[1] / v0), t_end, a_max, delta_max, J_comp, False, sol.nfev,
                           sol.message)
