"""Vector fields of the collision integrator (Hertz-scaled; :mod:`cohesive.integrator.kernels`).

State layout (all methods): y = [q, w, t, j, J_el] with q = x = sqrt(a/a_H)
(default, independent variable s) or q = delta/delta_H (time-stepping
methods, independent variable t/(delta_H/v0)).  Derivative vectors have one
spare slot, 5, holding the contact x they were evaluated at.  Every JKR
relation comes from :mod:`cohesive.physics.jkr`.
"""
from __future__ import annotations

from numba import njit

from cohesive.physics import jkr

METHOD_DEFAULT = 0
METHOD_RK4 = 1
METHOD_PAPER = 2
METHODS = {"default": METHOD_DEFAULT, "rk4": METHOD_RK4, "paper": METHOD_PAPER}
METHOD_STIFF = 3  # internal: Radau IIA, entered by the default method, never chosen
#: internal: RK4 in time on (delta, u), u = w + (5/4) beta P(x), for the
#: stable-branch-end break (see :func:`rhs_time_u`); never chosen
METHOD_TIME_U = 4
NSTATE = 5


@njit(cache=True)
def rhs_s(x, w, g, beta, law):
    """Vector field of the default formulation (independent variable s, dt = S(x) ds).

    Depends on (x, w) only: t, j and J_el are quadratures.
    Returns (dx, dw, dt, dj, dJ_el)/ds.
    """
    S = jkr.scaled_overlap_slope(x, g)
    Fel = jkr.scaled_elastic_force(x, g)
    dw = -1.25 * (Fel * S + beta * jkr.scaled_elastic_force_slope(x, g, law) * w)
    return w, dw, S, 1.875 * x * x * x * S, 1.25 * Fel * S


@njit(cache=True)
def _time_field(x, w, g, beta, law):
    """(d delta, dw, dt, dj, dJ_el)/dt at contact x and speed w, and x.

    F_dis = beta F_el'(x) dx/dt with dx/dt = w/S.  S -> 0 only at the end of
    the stable branch, where dw/dt diverges (integrably); RK4 on (delta, w)
    is used only where S stays positive (the pull-off break), and
    :func:`rhs_time_u` integrates past the singularity.  Here the term is
    dropped at S <= 0, where only the event location reads dw/dt.
    """
    S = jkr.scaled_overlap_slope(x, g)
    Fel = jkr.scaled_elastic_force(x, g)
    ratio = jkr.scaled_elastic_force_slope(x, g, law) / S if S > 0.0 else 0.0
    return w, -1.25 * (Fel + beta * ratio * w), 1.0, 1.875 * x * x * x, 1.25 * Fel, x


@njit(cache=True)
def rhs_t(delta, w, g, beta, law, xg):
    """Vector field in time at (delta, w); the contact x by Newton from the warm start xg.

    Returns (d delta, dw, dt, dj, dJ_el)/dt and the contact x it used
    (the warm start of the next evaluation).
    """
    return _time_field(jkr.scaled_contact_x(delta, g, xg), w, g, beta, law)


@njit(cache=True)
def rhs_time_u(delta, u, g, beta, law, xg):
    """Vector field in time at (delta, u), u = w + (5/4) beta P(x).

    P is :func:`cohesive.physics.jkr.scaled_dissipation_potential`: F_dis =
    beta dP/dt, so du/dt = -(5/4) F_el(x) has no 1/S singularity at the end
    of the stable branch, and the dissipative impulse is exact.  Returns the
    same tuple as :func:`rhs_t` (first entry w = d delta/dt).
    """
    x = jkr.scaled_contact_x(delta, g, xg)
    w = u - 1.25 * beta * jkr.scaled_dissipation_potential(x, g, law)
    return _time_field(x, w, g, beta, law)


@njit(cache=True)
def jac_s(x, w, g, beta, law):
    """d(dw/ds)/dx and d(dw/ds)/dw of the default field (d(dx/ds)/dw = 1)."""
    S = jkr.scaled_overlap_slope(x, g)
    Fel = jkr.scaled_elastic_force(x, g)
    dFel = jkr.scaled_elastic_force_slope(x, g, 0)  # law 0: the exact derivative of F_el
    D = jkr.scaled_elastic_force_slope(x, g, law)
    dD = jkr.scaled_elastic_force_curvature(x, g, law)
    return -1.25 * (dFel * S + Fel * jkr.scaled_overlap_curvature(x) + beta * dD * w), -1.25 * beta * D


@njit(cache=True)
def put_row(K, s, f):
    """K[s, :5] <- f[:5]."""
    K[s, 0] = f[0]
    K[s, 1] = f[1]
    K[s, 2] = f[2]
    K[s, 3] = f[3]
    K[s, 4] = f[4]


@njit(cache=True)
def put_vec(out, f):
    """out[:5] <- f[:5]."""
    out[0] = f[0]
    out[1] = f[1]
    out[2] = f[2]
    out[3] = f[3]
    out[4] = f[4]


@njit(cache=True)
def evaluate(method, y, g, beta, law, out):
    """f(y) into out (slot 5: the contact x of the time formulation)."""
    if method == METHOD_DEFAULT:
        f = rhs_s(y[0], y[1], g, beta, law)
        put_vec(out, f)
        out[5] = y[0]
    else:
        f6 = rhs_t(y[0], y[1], g, beta, law, out[5] if out[5] > 0.0 else 0.0)
        put_vec(out, f6)
        out[5] = f6[5]
