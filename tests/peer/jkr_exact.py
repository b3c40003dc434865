"""Exact (quadrature) outcome of an undamped JKR collision (docs/model.md §5).

Without dissipation (A = 0) the collision conserves m* d(delta)/dt^2/2 +
U(a) along the stable JKR branch, with the potential (integral of F_el
d delta, in the contact radius a [m])::

    U(a) = 8 E* a^5/(15 R*^2) - (8/(3 R*)) sqrt(pi gamma E*) a^(7/2) + 2 pi gamma a^2

(U' = F_el(a) d delta/da with F_el = 4E*a^3/(3R*) - sqrt(16 pi gamma E* a^3)
and d delta/da = 2a/R* - sqrt(pi gamma/(E* a))).  Contact starts at delta =
0 (a = a_1 = (4 pi gamma R*^2/E*)^(1/3)), reaches a_max where the kinetic
energy is used up and breaks at pull-off (a_c = a0/4^(1/3), delta_c), so

* e = sqrt(1 - v_c^2/v0^2),  m* v_c^2/2 = W = U(a_c) - U(a_1);
* t_col = int dt over a_1 -> a_max -> a_c with dt = (d delta/da) da/|v|;
* J_c = int F_adh dt over the same path.

The turning point is an inverse-square-root singularity in a, handled by
scipy's algebraic weight; U(a_max) - U(a) is evaluated in factored form so
that it keeps full relative accuracy next to a_max.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.integrate import quad
from scipy.optimize import brentq

from cohesive.physics import jkr


def potential(a, R_eff, E_eff, gamma):
    """U(a) [J]: integral of F_el d delta along the stable branch, up to a constant.

    Parameters
    ----------
    a : float
        Contact radius [m].
    R_eff, E_eff, gamma : float
        R* [m], E* [Pa], surface energy per surface [J/m^2].
    """
    return (8.0 * E_eff * a**5 / (15.0 * R_eff**2)
            - 8.0 / (3.0 * R_eff) * math.sqrt(math.pi * gamma * E_eff) * a**3.5
            + 2.0 * math.pi * gamma * a * a)


def _potential_drop(a, a_max, R_eff, E_eff, gamma):
    """(U(a_max) - U(a))/(a_max - a) [J/m], without cancellation for a -> a_max."""
    s, sm = math.sqrt(a), math.sqrt(a_max)
    p5 = sum(a_max ** (4 - k) * a**k for k in range(5))          # (am^5 - a^5)/(am - a)
    p7 = sum(sm ** (6 - k) * s**k for k in range(7)) / (sm + s)  # (am^3.5 - a^3.5)/(am - a)
    p2 = a_max + a
    return (8.0 * E_eff * p5 / (15.0 * R_eff**2)
            - 8.0 / (3.0 * R_eff) * math.sqrt(math.pi * gamma * E_eff) * p7
            + 2.0 * math.pi * gamma * p2)


@dataclass(frozen=True)
class ExactCollision:
    """Exact undamped JKR collision.

    Attributes
    ----------
    e : float
        Restitution coefficient [-] (0 if stuck).
    v_c : float
        Sticking speed sqrt(2 W/m*) [m/s].
    W : float
        Work of the tensile force between delta = 0 and delta_c [J].
    t_col : float
        Contact time [s] (inf if stuck).
    delta_max, a_max : float
        Maximum overlap and contact radius [m].
    J_c : float
        Cohesive impulse int F_adh dt [kg m/s] (inf if stuck).
    """

    e: float
    v_c: float
    W: float
    t_col: float
    delta_max: float
    a_max: float
    J_c: float


# This peer is deliberately independent of the integrator: its own potential and quadrature,
# only the closed-form JKR relations from cohesive.physics.jkr, and its own result type.  It
# restates the pair quantities R*, m*, E* with their own docstring lines, which `duplicates`
# reports as a repeat of cohesive/physics/properties.py: intended, keep it.
def exact_collision(R_eff, m_eff, E_eff, gamma, v0):
    """Exact outcome of an undamped JKR collision by quadrature.

    Parameters
    ----------
    R_eff : float
        R* [m].
    m_eff : float
        m* [kg].
    E_eff : float
        E* [Pa].
    gamma : float
        Surface energy per surface [J/m^2], > 0.
    v0 : float
        Approach speed [m/s], > 0.

    Returns
    -------
    ExactCollision
    """
    if not gamma > 0.0:
        raise ValueError("exact_collision needs gamma > 0 (gamma = 0 is the Hertz limit in cohesive.physics.hertz)")
    R, m, E = R_eff, m_eff, E_eff
    a1 = jkr.contact_onset_radius(R, E, gamma)
    ac = jkr.pull_off_radius(R, E, gamma)
    U1 = potential(a1, R, E, gamma)
    W = potential(ac, R, E, gamma) - U1
    v_c = math.sqrt(2.0 * W / m)
    # turning point: U(a_max) - U(a_1) = m* v0^2/2
    K = 0.5 * m * v0 * v0
    hi = 2.0 * a1
    while potential(hi, R, E, gamma) - U1 < K:
        hi *= 2.0
    a_max = brentq(lambda a: potential(a, R, E, gamma) - U1 - K, a1, hi, xtol=1e-15 * hi, rtol=1e-15, maxiter=500)
    delta_max = jkr.overlap(a_max, R, E, gamma)
    if v0 <= v_c:
        return ExactCollision(0.0, v_c, W, math.inf, delta_max, a_max, math.inf)
    e = math.sqrt(1.0 - (v_c / v0) ** 2)

    def dt_da_regular(a):
        # d delta/da / |v| * sqrt(a_max - a): smooth up to a_max
        drop = _potential_drop(a, a_max, R, E, gamma)
        return jkr.overlap_slope(a, R, E, gamma) / math.sqrt(2.0 * drop / m)

    def dt_da(a):
        return jkr.overlap_slope(a, R, E, gamma) / math.sqrt(v0 * v0 - 2.0 * (potential(a, R, E, gamma) - U1) / m)

    opts = dict(epsabs=0.0, epsrel=1e-12, limit=200)
    # t over a_1 -> a_max (loading) and a_max -> a_1 (unloading), singular at a_max
    t_branch, _ = quad(dt_da_regular, a1, a_max, weight="alg", wvar=(0.0, -0.5), **opts)
    # unloading on from a_1 (delta = 0) down to pull-off a_c: regular
    t_tail, _ = quad(dt_da, ac, a1, **opts)
    t_col = 2.0 * t_branch + t_tail

    def jc_regular(a):
        return jkr.adhesive_force(a, E, gamma) * dt_da_regular(a)

    def jc_tail(a):
        return jkr.adhesive_force(a, E, gamma) * dt_da(a)

    j_branch, _ = quad(jc_regular, a1, a_max, weight="alg", wvar=(0.0, -0.5), **opts)
    j_tail, _ = quad(jc_tail, ac, a1, **opts)
    return ExactCollision(e, v_c, W, t_col, delta_max, a_max, 2.0 * j_branch + j_tail)
