"""Numba kernels of the soft-sphere collision integrator.

The collision is integrated in the Hertz-scaled variables of
:mod:`cohesive.physics.scaling`: overlap in delta_H, velocity in v0, time in
delta_H/v0, force in F_H, impulse in m* v0, and x = sqrt(a/a_H).  Two
parameters remain: the adhesion g and the damping beta.

Formulations
------------
``default``: a change of independent variable, dt = (d delta/dx) ds, so that
dx/ds = w (= d delta/dt / v0).  With the polynomial JKR relations of
:mod:`cohesive.physics.jkr` the equations of motion become

    dx/ds = w
    dw/ds = -(5/4) [F_el(x) S(x) + beta F_el'(x) w],  S(x) = d delta/dx = 4x^3 - g
    dt/ds = S(x)
    dj/ds = (15/8) x^3 S(x)               (J_c / (m* v0) = g j)
    dJ_el/ds = (5/4) F_el(x) S(x)

a polynomial vector field: smooth at contact start even for gamma = 0
(where delta(t) has a t^(3/2) singularity in time), no Newton solve for the
contact radius, and regular at the end of the stable branch, where da/dt
diverges in time.  It is integrated with the embedded Dormand-Prince
8(5,3) pair with step-size control; events (maximum compression w = 0, the
break point x = x_b) are located by safeguarded Newton iteration on the
step length, so the last step ends exactly on the break point.

``rk4`` and ``paper``: classical RK4 in time on (delta, w) with the contact
radius from the overlap by Newton's method (as the paper does); fixed step
h = t_H/N (``rk4``) or the paper's h = t_est/10^4 with Eq. 29's estimate.
The end of contact is located inside the last step the same way.  With the
``stable-branch-end`` break, where dw/dt has an integrable 1/S singularity,
they step (delta, u), u = w + (5/4) beta P(x), whose field is bounded.

Modules: :mod:`~cohesive.integrator.fields` (vector fields, state layout),
:mod:`~cohesive.integrator.stepper` (one step, event location),
:mod:`~cohesive.integrator.radau` (stiff continuation), this module (the
collision driver, in phases: contact start, compression, trap test,
recovery and break, outputs and their physical checks), and
:mod:`~cohesive.integrator.outputs` (statuses, output positions).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cohesive.integrator._tableau import N_STAGES
from cohesive.integrator.fields import (  # noqa: F401  (METHOD_* re-exported)
    METHOD_DEFAULT,
    METHOD_PAPER,
    METHOD_RK4,
    METHOD_STIFF,
    METHOD_TIME_U,
    METHODS,
    NSTATE,
    evaluate,
)
from cohesive.integrator.outputs import (  # noqa: F401  (STATUS_* re-exported)
    STATUS_MAX_STEPS,
    STATUS_MESSAGES,
    STATUS_NONFINITE,
    STATUS_SEPARATED,
    STATUS_STUCK,
    STATUS_UNPHYSICAL,
    STATUS_UNSTABLE,
)
from cohesive.integrator.radau import ERR_EXP_STIFF
from cohesive.integrator.stepper import locate, step
from cohesive.physics import hertz, jkr, scaling

#: scaled step of the paper's recipe, (t_est / 10^4) / (delta_H / v0)
PAPER_SCALED_STEP = hertz.PAPER_TIME_ESTIMATE_PREFACTOR / (15.0 / 16.0) ** 0.4 / 1.0e4
#: t_H in units of delta_H/v0
SCALED_HERTZ_TIME = hertz.HERTZ_TIME_FACTOR
#: step attempts after which the default method switches to Radau IIA
STIFF_SWITCH_STEPS = 400
#: h |lambda| above which the explicit step counts as stability-limited
#: (DOP853's stability region reaches about -6 on the real axis)
STIFF_SWITCH_HLAMBDA = 3.0
#: relative slack of the physical checks (energy, e <= 1) at the end
BOUND_TOL = 1e-6

_SAFETY = 0.9
_MIN_FACTOR = 0.2
_MAX_FACTOR = 10.0
_ERR_EXP = -1.0 / 8.0
_CONTINUE = 99  # internal: recovery goes on
_ACCEPT, _RETRY, _FAIL = 0, 1, 2  # internal: verdicts on a step attempt
_FREE, _TRAPPED, _STUCK_NOW = 0, 1, 2  # internal: trap verdicts
# Helpers called on every step take scalars only: a call with array
# arguments (reference counting) made the step loop 13-25 % slower (measured).


# --------------------------------------------------------------------------
# phases of one collision
# --------------------------------------------------------------------------
@njit(cache=True)
def _contact_start(g, beta, method, law, brk, rtol, steps_per_hertz_time, y, f0):
    """State at contact start (delta = 0, w = 1) into y, f0; returns (target_end, h).

    target_end is the break point in the method's first state variable (x
    for the default, delta in time); h the first (adaptive) or fixed step.
    """
    x0 = jkr.scaled_contact_onset(g)
    xb = jkr.scaled_break_point(g, brk)
    if method == METHOD_DEFAULT:
        y[0] = x0
        target_end = xb
        h = 0.5 * rtol**0.125
    else:
        y[0] = 0.0  # delta = 0 at contact start
        target_end = jkr.scaled_overlap(xb, g)
        h = SCALED_HERTZ_TIME / steps_per_hertz_time if method == METHOD_RK4 else PAPER_SCALED_STEP
    y[1] = 1.0
    f0[5] = x0
    evaluate(method, y, g, beta, law, f0)
    return target_end, h


@njit(cache=True)
def _trap_limits(g, beta, method, brk, rtol, adaptive):
    """(trap_test, E_break, w_small, x_settle, q_cut) of the sticking and creeping tests.

    Trapping: with a non-negative dissipation rate (pull-off break, either
    law) the energy E = w^2/2 + (5/4) Phi(x) never increases, so E < (5/4)
    Phi(x_b) means the break point can never be reached again.  An
    overdamped trapped pair creeps towards equilibrium without turning back:
    its maximum is reached once its speed is below w_small, relative to the
    well's speed scale sqrt(2|E_b|), which dwarfs v0 when g >> 1.  x_settle
    (within sqrt(rtol) of the equilibrium x^3 = 3g/2) is where the trap test
    starts in compression.  Without adhesion a heavily damped pair creeps
    out towards delta = 0 and reaches it only asymptotically; below q_cut
    the remaining change of w, (5/4)(beta x^6 + ...), is below the tolerance.
    """
    trap_test = brk == 0 and g > 0.0
    E_break = 1.25 * jkr.scaled_elastic_energy(jkr.scaled_break_point(g, brk), g)
    w_scale = max(1.0, math.sqrt(2.0 * abs(E_break)))
    w_small = (1e-3 * math.sqrt(rtol) if adaptive else 1e-10) * w_scale
    x_settle = jkr.scaled_equilibrium(g) * (1.0 - math.sqrt(rtol))
    x_cut = 0.0
    if g == 0.0:
        x_cut = min(1e-3, (1e-3 * (rtol if adaptive else 1e-13) / max(beta, 1e-300)) ** (1.0 / 6.0))
    q_cut = x_cut if method == METHOD_DEFAULT else x_cut**4
    return trap_test, E_break, w_small, x_settle, q_cut


@njit(cache=True)
def _copy(dst, src):
    for i in range(dst.shape[0]):
        dst[i] = src[i]


@njit(cache=True)
def _to_maximum_compression(meth, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt):
    """w changed sign inside the accepted step: move y, f0 onto w = 0; returns the steps taken."""
    _, nit = locate(meth, y, f0, h, 1, 0.0, g, beta, law, K, ynew, fnew, rtol, cnt)
    _copy(y, ynew)
    _copy(f0, fnew)
    y[1] = 0.0
    return nit


@njit(cache=True)
def _energy(w, x, g):
    """E = w^2/2 + (5/4) Phi(x) [F_H delta_H]."""
    return 0.5 * w * w + 1.25 * jkr.scaled_elastic_energy(x, g)


@njit(cache=True)
def _free_flight_exit(beta, y):
    """The rest of a gamma = 0 contact closed at x = y[0] <= x_cut, added to y (default formulation).

    Below x_cut the elastic force is negligible and the pair coasts to
    delta = 0, slowed only by the damping: with P(x) = x^6 = delta^(3/2) at
    g = 0 (either law), the speed at delta is W_end + d (delta/delta_s)^(3/2),
    d = (5/4) beta delta_s^(3/2).  The remaining time is
    int_0^delta_s d delta / |w| = (delta_s/W_end) (1 - (2/5) d/W_end + ...)
    and the exit speed W_end = |w_s| - d.  Closing the contact at the cut
    instead dropped delta_s/|w_s| from t_col: up to 2e-6 of t_col at
    beta ~ 65 (e ~ 4e-10, t_col ~ 1400), varying with where the last step
    landed below the cut.  Applied only while the coasting is free flight
    (d <= 1e-2 |w_s|, beta <~ 500); a creeping exit (|w| ~ (2/3) x^4/beta)
    keeps the cut.
    """
    delta = y[0] ** 4
    W = -y[1]
    d = 1.25 * beta * delta * math.sqrt(delta)
    if W > 0.0 and d <= 1e-2 * W:
        W_end = W - d
        y[1] = -W_end
        y[2] += delta / W_end * (1.0 - 0.4 * d / W_end)


@njit(cache=True)
def _recovery(meth, g, beta, law, y, f0, h, target_end, q_cut, K, ynew, fnew, rtol, cnt):
    """Events of an accepted recovery step: separation or turning back.

    Returns (status, steps taken); status _CONTINUE if the step is an
    ordinary one.  On an end y holds the final state.
    """
    n = NSTATE
    if 0.0 < ynew[0] <= q_cut and ynew[0] > target_end:
        _copy(y, ynew)
        if meth == METHOD_DEFAULT or meth == METHOD_STIFF:
            _free_flight_exit(beta, y)
        return STATUS_SEPARATED, 0
    nit = 0
    h_break = h if ynew[0] <= target_end else -1.0
    if h_break < 0.0 and ynew[1] > 0.0:
        if g == 0.0:
            # Without adhesion a pair cannot turn back in recovery (at w = 0
            # the only force, F_el = x^6, pushes apart); a sign change means
            # w ~ -(2/3) x^4/beta has fallen below the tolerance in a
            # creeping, overdamped exit: e = 0 to within rtol.
            for i in range(n):
                y[i] = ynew[i]
            y[1] = 0.0
            return STATUS_SEPARATED, 0
        # w changed sign inside the step.  Near the sticking threshold the
        # trajectory of the (smooth, polynomial) field can dip below x_b and
        # come back within one step: find the turning point and look at x
        # there before calling it stuck.
        h_w, nit = locate(meth, y, f0, h, 1, 0.0, g, beta, law, K, ynew, fnew, rtol, cnt)
        if ynew[0] > target_end:
            for i in range(n):
                y[i] = ynew[i]
            return STATUS_STUCK, nit
        h_break = h_w
    if h_break > 0.0:
        # the break point lies inside (0, h_break]; ynew holds the state at
        # h_break, beyond it
        _, nit2 = locate(meth, y, f0, h_break, 0, target_end, g, beta, law, K, ynew, fnew, rtol, cnt)
        for i in range(n):
            y[i] = ynew[i]
        y[0] = target_end
        return STATUS_SEPARATED, nit + nit2
    return _CONTINUE, nit


@njit(cache=True)
def _stiff(n_steps, h, g, beta, law, x):
    """True when the default method should continue with the L-stable Radau IIA.

    The damping eigenvalue -(5/4) beta F_el'(x) ~ -(15/2) beta x^5 holds the
    step near the explicit pair's stability limit, or a regular 30-70-step
    collision has taken STIFF_SWITCH_STEPS.
    """
    return n_steps >= STIFF_SWITCH_STEPS or (
        h * 1.25 * beta * abs(jkr.scaled_elastic_force_slope(x, g, law)) > STIFF_SWITCH_HLAMBDA
    )


@njit(cache=True)
def _next_step(h, err, err_exp, rejected):
    """Step-size controller after an accepted step."""
    factor = _MAX_FACTOR if err == 0.0 else min(_MAX_FACTOR, _SAFETY * err**err_exp)
    if rejected:
        factor = min(1.0, factor)
    return h * factor


@njit(cache=True)
def _outputs(g, beta, method, law, brk, status, y, q_turn, J_comp, n_steps, n_eval):
    """Output tuple of :func:`collide_scaled`, after the physical checks.

    A separated collision whose energy grew (E_end > E_start) gets
    STATUS_UNSTABLE; one with e outside [0, 1] or a negative cohesive
    impulse STATUS_UNPHYSICAL.  For every status < 0 all outputs are NaN.
    """
    x0 = jkr.scaled_contact_onset(g)
    xb = jkr.scaled_break_point(g, brk)
    if method == METHOD_DEFAULT:
        x_max = q_turn
        delta_max = jkr.scaled_overlap(q_turn, g)
        x_end = xb if status == STATUS_SEPARATED else y[0]
    else:
        delta_max = q_turn
        x_max = jkr.scaled_contact_x(q_turn, g, 0.0)
        x_end = xb if status == STATUS_SEPARATED else jkr.scaled_contact_x(y[0], g, 0.0)
    # impulse of F_dis = beta * integral of F_el'(x) dx: exact antiderivative
    J_dis = 1.25 * beta * (jkr.scaled_dissipation_potential(x_end, g, law) - jkr.scaled_dissipation_potential(x0, g, law))
    J = g * y[3]
    Jc = g * J_comp
    if status == STATUS_SEPARATED:
        E_start = 0.5 + 1.25 * jkr.scaled_elastic_energy(x0, g)
        E_end = 0.5 * y[1] * y[1] + 1.25 * jkr.scaled_elastic_energy(xb, g)
        e = -y[1]
        if not (E_end <= E_start + BOUND_TOL * (1.0 + abs(E_start))):
            status = STATUS_UNSTABLE
        elif not (-BOUND_TOL <= e <= 1.0 + BOUND_TOL and Jc >= 0.0 and J >= Jc * (1.0 - BOUND_TOL)):
            status = STATUS_UNPHYSICAL
    elif status == STATUS_STUCK and not (Jc >= 0.0 and math.isfinite(x_max) and math.isfinite(delta_max)):
        status = STATUS_UNPHYSICAL
    if status == STATUS_SEPARATED:
        return (J, Jc, e, y[2], x_max, delta_max, y[4], J_dis, status, n_steps, n_eval)
    if status == STATUS_STUCK:
        return (math.inf, Jc, 0.0, math.inf, x_max, delta_max, y[4], J_dis, status, n_steps, n_eval)
    nan = math.nan
    return (nan, nan, nan, nan, nan, nan, nan, nan, status, n_steps, n_eval)


@njit(cache=True)
def _judge_step(err, finite, adaptive, h, err_exp):
    """(verdict, h) of a step attempt: _ACCEPT, _RETRY with a smaller h, or _FAIL (non-finite)."""
    if not finite:
        if adaptive and h > 1e-12:
            return _RETRY, h * _MIN_FACTOR
        return _FAIL, h
    if adaptive and err > 1.0:
        return _RETRY, h * max(_MIN_FACTOR, _SAFETY * err**err_exp)
    return _ACCEPT, h


@njit(cache=True)
def _trap_verdict(trap_test, phase, trapped, adaptive, x_state, w, x, g, E_break, w_small, x_settle):
    """Trap test of an accepted step (scalars only): _FREE, _TRAPPED or _STUCK_NOW.

    Below E_break the pair can never reach the break point again
    (:func:`_trap_limits`).  In compression at speed >= w_small it is
    _TRAPPED: stuck, but a_max is still ahead, so the integration goes on
    to the maximum; otherwise it is _STUCK_NOW (in recovery, or creeping
    into the well with the maximum reached within w_small).
    """
    if not (trap_test and (phase == 1 or w < w_small or (adaptive and not trapped and x_state >= x_settle))):
        return _FREE
    if _energy(w, x, g) >= E_break:
        return _FREE
    return _TRAPPED if (phase == 0 and w >= w_small) else _STUCK_NOW


@njit(cache=True)
def _creep_maximum(adaptive, g, q, J_now):
    """(q_max, J_comp) of a trapped pair in compression whose speed fell below w_small at q.

    Below the equilibrium (F_el = 0 at x^3 = 3g/2) the net force drives the
    compression on (w' > 0 once w is small), so a speed below w_small there
    means the pair creeps up the slow manifold of an overdamped equilibrium:
    it approaches the equilibrium monotonically and reaches it only as
    t -> inf.  The maximum compression is then the equilibrium itself (a
    supremum, exact), and the adhesive impulse until it diverges: J_comp =
    inf.  Above the equilibrium the pair turns within w_small (w' < 0): its
    maximum is q to O(w_small^2), J_comp the impulse so far.  q is x for the
    adaptive method (state x = sqrt(a/a_H)), delta/delta_H otherwise.
    """
    x_eq = jkr.scaled_equilibrium(g)
    q_eq = x_eq if adaptive else jkr.scaled_overlap(x_eq, g)
    if q < q_eq:
        return q_eq, math.inf
    return q, J_now


@njit(cache=True)
def _integrate(meth, g, beta, law, rtol, max_steps, adaptive, h, target_end, limits, y, f0, K, ynew, fnew, cnt):
    """Step loop of one collision from contact start: compression, trap test, recovery, break.

    y, f0 hold the state and its derivatives at contact start and, on
    return, at the end.  limits is :func:`_trap_limits`'s tuple.  Returns
    (status, q_turn, J_comp, n_steps): q_turn is the first state variable at
    maximum compression, J_comp the scaled impulse j there.
    """
    trap_test, E_break, w_small, x_settle, q_cut = limits
    err_exp = _ERR_EXP
    n_steps = 0
    phase = 0  # 0 compression (w > 0), 1 recovery
    status = STATUS_MAX_STEPS
    J_comp = 0.0
    q_turn = y[0]
    rejected = False
    trapped = False  # proved stuck during compression, integrating on to the maximum
    while n_steps < max_steps:
        if meth == METHOD_DEFAULT and _stiff(n_steps, h, g, beta, law, y[0]):
            meth = METHOD_STIFF
            err_exp = ERR_EXP_STIFF
        err = step(meth, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt)
        n_steps += 1
        finite = math.isfinite(err)
        for i in range(NSTATE):
            finite = finite and math.isfinite(ynew[i])
        verdict, h = _judge_step(err, finite, adaptive, h, err_exp)
        if verdict == _RETRY:
            rejected = True
            continue
        if verdict == _FAIL:
            status = STATUS_NONFINITE
            break
        # accepted step: check events in order
        if phase == 0 and ynew[1] <= 0.0:  # maximum compression
            n_steps += _to_maximum_compression(meth, y, f0, h, g, beta, law, K, ynew, fnew, rtol, cnt)
            phase = 1
            q_turn = y[0]
            J_comp = y[3]
            if trapped:
                status = STATUS_STUCK
                break
            continue
        trap = _trap_verdict(trap_test, phase, trapped, adaptive, ynew[0], ynew[1],
                             ynew[0] if adaptive else fnew[NSTATE], g, E_break, w_small, x_settle)
        if trap == _STUCK_NOW and phase == 1 and (ynew[1] > 0.0 or ynew[0] <= target_end):
            # the step turned back (or passed the break point): it may have dipped below x_b,
            # where E grows again, and come back with E < E_break; _recovery looks at x there
            trap = _FREE
        if trap == _TRAPPED:
            trapped = True  # cannot separate any more; a_max is still ahead
        elif trap == _STUCK_NOW:
            _copy(y, ynew)
            if phase == 0:  # creeping into the well
                q_turn, J_comp = _creep_maximum(adaptive, g, ynew[0], ynew[3])
            status = STATUS_STUCK
            break
        if phase == 1 and (ynew[0] <= target_end or ynew[1] > 0.0 or ynew[0] <= q_cut):
            status, nit = _recovery(meth, g, beta, law, y, f0, h, target_end, q_cut, K, ynew, fnew, rtol, cnt)
            n_steps += nit
            if status != _CONTINUE:
                break
            status = STATUS_MAX_STEPS
        for i in range(NSTATE + 1):
            y[i] = ynew[i]
            f0[i] = fnew[i]
        if adaptive:
            h = _next_step(h, err, err_exp, rejected)
            rejected = False
    if status == STATUS_MAX_STEPS and trapped:
        status = STATUS_STUCK  # proved; the maximum so far is a lower bound of a_max
        q_turn = y[0]
        J_comp = y[3]
    return status, q_turn, J_comp, n_steps


# --------------------------------------------------------------------------
# one collision, scaled
# --------------------------------------------------------------------------
@njit(cache=True)
def collide_scaled(g, beta, method, law, brk, rtol, steps_per_hertz_time, max_steps):
    """One collision in Hertz-scaled variables.

    Phases: :func:`_contact_start`, :func:`_trap_limits`, the step loop
    :func:`_integrate` (compression, :func:`_to_maximum_compression`,
    :func:`_trap_verdict`, :func:`_recovery` with the break) and
    :func:`_outputs` (outputs and their physical checks).

    Parameters
    ----------
    g, beta : float
        Adhesion and damping parameters (:mod:`cohesive.physics.scaling`) [-].
    method : int
        METHOD_DEFAULT, METHOD_RK4 or METHOD_PAPER.
    law, brk : int
        Dissipation law and break-point codes (:mod:`cohesive.physics.jkr`).
    rtol : float
        Relative tolerance of the default method [-].
    steps_per_hertz_time : float
        RK4 steps per Hertz contact time (METHOD_RK4 only).
    max_steps : int
        Cap on step attempts; reaching it returns STATUS_MAX_STEPS.

    Returns
    -------
    tuple
        (J, J_comp, e, t_col, x_max, delta_max, J_el, J_dis, status,
        n_steps, n_eval), impulses in m* v0, time in delta_H/v0, x_max =
        sqrt(a_max/a_H), delta_max in delta_H; all NaN for status < 0.
    """
    # one spare slot: derivative vectors of the time formulation carry x
    K = np.zeros((N_STAGES + 1, NSTATE + 1))
    y, f0, ynew, fnew = np.zeros(NSTATE + 1), np.zeros(NSTATE + 1), np.zeros(NSTATE + 1), np.zeros(NSTATE + 1)
    target_end, h = _contact_start(g, beta, method, law, brk, rtol, steps_per_hertz_time, y, f0)
    adaptive = method == METHOD_DEFAULT
    limits = _trap_limits(g, beta, method, brk, rtol, adaptive)
    cnt = np.ones(1, dtype=np.int64)  # force evaluations
    meth = METHOD_TIME_U if (method != METHOD_DEFAULT and brk == 1) else method
    status, q_turn, J_comp, n_steps = _integrate(meth, g, beta, law, rtol, max_steps, adaptive, h, target_end,
                                                 limits, y, f0, K, ynew, fnew, cnt)
    return _outputs(g, beta, method, law, brk, status, y, q_turn, J_comp, n_steps, cnt[0])


@njit(cache=True)
def collide_kernel(R, m, E, gamma, A, v0, method, law, brk, rtol, steps_per_hertz_time, max_steps):
    """One collision in SI units (inputs assumed validated).

    Parameters
    ----------
    R, m, E : float
        R* [m], m* [kg], E* [Pa].
    gamma : float
        Surface energy per surface [J/m^2].
    A : float
        Dissipation constant [s].
    v0 : float
        Normal approach speed [m/s].
    method, law, brk, rtol, steps_per_hertz_time, max_steps
        See :func:`collide_scaled`.

    Returns
    -------
    tuple
        The fields :data:`cohesive.integrator.outputs.KERNEL_FIELDS` at the
        positions ``outputs.OUT_*``: (J_c [kg m/s], J_c_comp [kg m/s],
        J_c_rec [kg m/s], e [-], t_col [s], a_max [m], delta_max [m], stuck
        (0/1), status, n_steps, n_eval, J_el [kg m/s], J_dis [kg m/s]).
    """
    d_H = hertz.max_overlap(R, m, E, v0)
    a_H = math.sqrt(R * d_H)
    g = scaling.adhesion_parameter(R, m, E, gamma, v0)
    beta = scaling.damping_parameter(R, m, E, A, v0)
    J, Jc, e, t, xm, dm, Jel, Jdis, st, ns, ne = collide_scaled(
        g, beta, method, law, brk, rtol, steps_per_hertz_time, max_steps
    )
    p = m * v0
    stuck = 1.0 if st == STATUS_STUCK else 0.0
    # stuck: J_c = J_c_rec = inf (also for a creeping pair, whose J_c_comp is inf too: inf - inf)
    J_rec = math.inf if st == STATUS_STUCK else (J - Jc) * p
    return (J * p, Jc * p, J_rec, e, t * d_H / v0, xm * xm * a_H, dm * d_H, stuck, st, ns, ne, Jel * p, Jdis * p)
