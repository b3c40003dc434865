"""JKR contact relations (docs/model.md §2-3; paper Eqs. 18-25, 30).

One place for every JKR formula.  Two forms of each relation are given:

* dimensional (R* [m], E* [Pa], gamma [J/m^2] per surface, a [m], delta [m],
  forces [N]) for users, tests and the hard-sphere model;
* scaled, in the variables of :mod:`cohesive.physics.scaling`: x = sqrt(a/a_H),
  overlap in delta_H, forces in F_H, adhesion parameter g.  In x every
  relation is a polynomial, which is what the integrator uses::

      overlap            delta(x) = x^4 - g x
      d delta/dx                  = 4 x^3 - g
      repulsive force        F1   = x^6
      adhesive force       F_adh  = (3/2) g x^3
      elastic force         F_el  = x^6 - (3/2) g x^3
      d F_el/dx                   = 6 x^5 - (9/2) c g x^2

  where c = 1 for the consistent dissipation law and c = 1/sqrt(2) for the
  literal printed Eq. 25 (which reads gamma as the work of adhesion).
  Special points: contact start (delta = 0) x = g^(1/3); pull-off (minimum
  of F_el, Eq. 30) x = (3g/4)^(1/3); end of the stable branch (minimum of
  delta) x = (g/4)^(1/3).

All functions are numba-compiled and callable from other kernels.
"""
from __future__ import annotations

import math

from numba import njit

#: dissipation-law codes passed into kernels
DISSIPATION_LAWS = {"consistent": 0, "paper": 1}
#: break-point codes passed into kernels
BREAK_POINTS = {"pull-off": 0, "stable-branch-end": 1}

_SQRT_HALF = math.sqrt(0.5)


def dissipation_code(name: str) -> int:
    """Kernel code of a dissipation law name ('consistent' or 'paper')."""
    try:
        return DISSIPATION_LAWS[name]
    except KeyError:
        raise ValueError(f"dissipation = {name!r} is unknown; allowed: {sorted(DISSIPATION_LAWS)}") from None


def break_code(name: str) -> int:
    """Kernel code of a break-point name ('pull-off' or 'stable-branch-end')."""
    try:
        return BREAK_POINTS[name]
    except KeyError:
        raise ValueError(f"break = {name!r} is unknown; allowed: {sorted(BREAK_POINTS)}") from None


# --------------------------------------------------------------------------
# dimensional relations
# --------------------------------------------------------------------------
@njit(cache=True)
def equilibrium_radius(R_eff, E_eff, gamma):
    """a0 = (9 pi gamma R*^2/E*)^(1/3) [m], contact radius at zero load (Eq. 23)."""
    return (9.0 * math.pi * gamma * R_eff * R_eff / E_eff) ** (1.0 / 3.0)


@njit(cache=True)
def overlap(a, R_eff, E_eff, gamma):
    """delta(a) = a^2/R* - sqrt(4 pi gamma a/E*) [m] (Eq. 22)."""
    return a * a / R_eff - math.sqrt(4.0 * math.pi * gamma * a / E_eff)


@njit(cache=True)
def overlap_slope(a, R_eff, E_eff, gamma):
    """d delta/da = 2a/R* - sqrt(pi gamma/(E* a)) [-]."""
    if gamma == 0.0:
        return 2.0 * a / R_eff
    return 2.0 * a / R_eff - math.sqrt(math.pi * gamma / (E_eff * a))


@njit(cache=True)
def contact_radius(delta, R_eff, E_eff, gamma):
    """Contact radius a [m] on the stable (large-a) JKR branch for overlap delta [m].

    Solves x^4/R* - c x = delta for x = sqrt(a), c = sqrt(4 pi gamma/E*), by
    Newton's method from an upper bound: the quartic is convex for x > 0,
    so the iterates decrease monotonically to the largest root.  Returns
    NaN below the end of the stable branch, where no contact exists.
    """
    c = math.sqrt(4.0 * math.pi * gamma / E_eff)
    if c == 0.0:  # Hertz: a = sqrt(R* delta)
        return math.sqrt(R_eff * delta) if delta > 0.0 else (0.0 if delta == 0.0 else math.nan)
    # x_c = c R*^(1/3)... largest root bound: (|delta| R*)^(1/4) + (c R*)^(1/3)
    xs = (c * R_eff) ** (1.0 / 3.0)
    x = xs + (abs(delta) * R_eff) ** 0.25 if delta > 0.0 else xs
    x_min = (c * R_eff / 4.0) ** (1.0 / 3.0)  # end of stable branch
    if delta < x_min**4 / R_eff - c * x_min:
        return math.nan
    for _ in range(200):
        f = x**4 / R_eff - c * x - delta
        fp = 4.0 * x**3 / R_eff - c
        if fp <= 0.0:
            break
        dx = f / fp
        x -= dx
        if abs(dx) <= 1e-16 * x:
            break
    return x * x


@njit(cache=True)
def contact_onset_radius(R_eff, E_eff, gamma):
    """Contact radius at delta = 0 on approach, (4 pi gamma R*^2/E*)^(1/3) [m]."""
    return (4.0 * math.pi * gamma * R_eff * R_eff / E_eff) ** (1.0 / 3.0)


@njit(cache=True)
def repulsive_force(a, R_eff, E_eff):
    """F1 = 4 E* a^3/(3 R*) [N] (Eq. 19)."""
    return 4.0 * E_eff * a**3 / (3.0 * R_eff)


@njit(cache=True)
def adhesive_force(a, E_eff, gamma):
    """F_adh = sqrt(16 pi gamma E* a^3) [N] (Eq. 21)."""
    return math.sqrt(16.0 * math.pi * gamma * E_eff * a**3)


@njit(cache=True)
def elastic_force(a, R_eff, E_eff, gamma):
    """F_el = F1 - F_adh [N]; positive repels."""
    return repulsive_force(a, R_eff, E_eff) - adhesive_force(a, E_eff, gamma)


@njit(cache=True)
def elastic_force_slope(a, R_eff, E_eff, gamma, law):
    """dF_el/da [N/m] entering the dissipation; law 0 consistent, 1 paper.

    consistent: 4 E* a^2/R* - 6 sqrt(pi gamma E* a)
    paper:      4 E* a^2/R* - (3/2) sqrt(8 pi gamma E* a)   (Eq. 25 as printed)
    """
    k = 1.0 if law == 0 else _SQRT_HALF
    return 4.0 * E_eff * a * a / R_eff - 6.0 * k * math.sqrt(math.pi * gamma * E_eff * a)


@njit(cache=True)
def dissipative_force(a, delta_dot, R_eff, E_eff, gamma, A, law):
    """F_dis = A (dF_el/da)(da/dt), da/dt = delta_dot/(d delta/da) [N] (Eq. 25)."""
    return A * elastic_force_slope(a, R_eff, E_eff, gamma, law) * delta_dot / overlap_slope(a, R_eff, E_eff, gamma)


@njit(cache=True)
def pull_off_radius(R_eff, E_eff, gamma):
    """a at pull-off (Eq. 30), a0/4^(1/3) [m]."""
    return equilibrium_radius(R_eff, E_eff, gamma) / 4.0 ** (1.0 / 3.0)


@njit(cache=True)
def pull_off_overlap(R_eff, E_eff, gamma):
    """delta_c = -(3 pi^2 gamma^2 R*/(16 E*^2))^(1/3) [m] (Eq. 30)."""
    return -((3.0 * math.pi**2 * gamma**2 * R_eff / (16.0 * E_eff**2)) ** (1.0 / 3.0))


@njit(cache=True)
def pull_off_force(R_eff, gamma):
    """F_el at pull-off, -3 pi gamma R* [N] (the minimum of F_el)."""
    return -3.0 * math.pi * gamma * R_eff


@njit(cache=True)
def stable_branch_end_radius(R_eff, E_eff, gamma):
    """a at the minimum of delta(a), a0/6^(2/3) [m]."""
    return equilibrium_radius(R_eff, E_eff, gamma) / 6.0 ** (2.0 / 3.0)


@njit(cache=True)
def stable_branch_end_overlap(R_eff, E_eff, gamma):
    """delta_min = -a0^2/(2 6^(1/3) R*) [m]."""
    a0 = equilibrium_radius(R_eff, E_eff, gamma)
    return -a0 * a0 / (2.0 * 6.0 ** (1.0 / 3.0) * R_eff)


#: W / (gamma^(5/3) R*^(4/3) E*^(-2/3)) = (4/3)(4 pi)^(5/3) (9/40 - (3/20)(3/4)^(4/3))
HYSTERESIS_WORK_FACTOR = 4.0 / 3.0 * (4.0 * math.pi) ** (5.0 / 3.0) * (9.0 / 40.0 - 0.15 * 0.75 ** (4.0 / 3.0))


@njit(cache=True)
def hysteresis_work(R_eff, E_eff, gamma):
    """Work of the tensile force from delta = 0 to pull-off on unloading [J].

    W = 11.12 gamma^(5/3) R*^(4/3) E*^(-2/3): the energy an undamped JKR
    collision loses (derivation: docs/integrator.md).
    """
    return HYSTERESIS_WORK_FACTOR * gamma ** (5.0 / 3.0) * R_eff ** (4.0 / 3.0) * E_eff ** (-2.0 / 3.0)


# --------------------------------------------------------------------------
# scaled relations (x = sqrt(a/a_H); see module docstring)
# --------------------------------------------------------------------------
@njit(cache=True)
def scaled_equilibrium(g):
    """x_eq = (3g/2)^(1/3): the zero-load equilibrium, F_el(x_eq) = 0 (a = a0 of equilibrium_radius)."""
    return (1.5 * g) ** (1.0 / 3.0)


@njit(cache=True)
def scaled_overlap(x, g):
    """delta/delta_H = x^4 - g x."""
    x2 = x * x
    return x2 * x2 - g * x


@njit(cache=True)
def scaled_overlap_slope(x, g):
    """d(delta/delta_H)/dx = 4 x^3 - g."""
    return 4.0 * x * x * x - g


@njit(cache=True)
def scaled_adhesive_force(x, g):
    """F_adh/F_H = (3/2) g x^3."""
    return 1.5 * g * x * x * x


@njit(cache=True)
def scaled_elastic_force(x, g):
    """F_el/F_H = x^6 - (3/2) g x^3."""
    x3 = x * x * x
    return x3 * (x3 - 1.5 * g)


@njit(cache=True)
def scaled_elastic_force_slope(x, g, law):
    """d(F_el/F_H)/dx = 6 x^5 - (9/2) c g x^2, c = 1 (law 0) or 1/sqrt(2) (law 1)."""
    c = 1.0 if law == 0 else _SQRT_HALF
    x2 = x * x
    return x2 * (6.0 * x2 * x - 4.5 * c * g)


@njit(cache=True)
def scaled_elastic_force_curvature(x, g, law):
    """d^2(F_el/F_H)/dx^2 of the law's slope: 30 x^4 - 9 c g x (c as in :func:`scaled_elastic_force_slope`)."""
    c = 1.0 if law == 0 else _SQRT_HALF
    x2 = x * x
    return 30.0 * x2 * x2 - 9.0 * c * g * x


@njit(cache=True)
def scaled_overlap_curvature(x):
    """d^2(delta/delta_H)/dx^2 = 12 x^2."""
    return 12.0 * x * x


@njit(cache=True)
def scaled_dissipation_potential(x, g, law):
    """P(x) = x^6 - (3/2) c g x^3, the antiderivative of :func:`scaled_elastic_force_slope`.

    The dissipative force is beta dP/dt (in F_H), so its impulse over any
    stretch of the contact is exactly (5/4) beta [P(x_end) - P(x_start)] m* v0.
    """
    c = 1.0 if law == 0 else _SQRT_HALF
    x3 = x * x * x
    return x3 * x3 - 1.5 * c * g * x3


@njit(cache=True)
def scaled_elastic_energy(x, g):
    """Elastic potential int F_el d delta from x = 0, in F_H delta_H:
    (2/5) x^10 - g x^7 + (3/8) g^2 x^4 (the antiderivative of F_el (4x^3 - g))."""
    x3 = x * x * x
    return x3 * x * (0.4 * x3 * x3 - g * x3 + 0.375 * g * g)


@njit(cache=True)
def scaled_contact_onset(g):
    """x at delta = 0 on the stable branch, g^(1/3)."""
    return g ** (1.0 / 3.0)


@njit(cache=True)
def scaled_break_point(g, brk):
    """x where contact breaks: pull-off (3g/4)^(1/3) (brk 0) or stable-branch end (g/4)^(1/3) (brk 1)."""
    if brk == 0:
        return (0.75 * g) ** (1.0 / 3.0)
    return (0.25 * g) ** (1.0 / 3.0)


@njit(cache=True)
def scaled_contact_x(delta, g, guess=0.0):
    """x on the stable branch for scaled overlap delta, optionally warm-started.

    f(x) = x^4 - g x - delta is convex for x > 0, so Newton from any point
    with f'(x) > 0 lands at or above the largest root after one step and then
    decreases monotonically.  A guess on the unstable side (or none) falls
    back to the upper bound g^(1/3) + delta^(1/4).  Below the end of the
    stable branch there is no contact: returns the branch end (g/4)^(1/3)
    (callers check the break point first).
    """
    if g == 0.0:
        return delta**0.25 if delta > 0.0 else 0.0
    x_end = (0.25 * g) ** (1.0 / 3.0)
    x = guess
    if not (x > x_end * (1.0 + 1e-12)):
        x = g ** (1.0 / 3.0) + (delta**0.25 if delta > 0.0 else 0.0)
    for _ in range(60):
        fp = 4.0 * x**3 - g
        if fp <= 0.0:
            return x_end
        dx = (x**4 - g * x - delta) / fp
        x -= dx
        if abs(dx) <= 4e-16 * x:
            break
    if x < x_end:
        return x_end
    return x
