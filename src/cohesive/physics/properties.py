"""Pair properties: particle (or wall) inputs -> R*, m*, E*.

docs/model.md §1.  R* = r1 r2/(r1 + r2) [m], m* = m1 m2/(m1 + m2) [kg],
E* = [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]^-1 [Pa].  A wall is the limit
r2, m2 -> infinity (R* = r1, m* = m1); its own E and nu still enter E*.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from cohesive.physics.validation import check_poisson, check_positive


@dataclass(frozen=True)
class Particle:
    """A homogeneous elastic sphere.

    Attributes
    ----------
    radius : float
        r [m], > 0.
    density : float
        rho [kg/m^3], > 0.
    youngs_modulus : float
        E [Pa], > 0.
    poisson_ratio : float
        nu [-], 0 <= nu < 0.5.
    """

    radius: float
    density: float
    youngs_modulus: float
    poisson_ratio: float

    def __post_init__(self):
        check_positive("radius", self.radius)
        check_positive("density", self.density)
        check_positive("youngs_modulus", self.youngs_modulus)
        check_poisson("poisson_ratio", self.poisson_ratio)

    @property
    def mass(self) -> float:
        """m = (4/3) pi rho r^3 [kg]."""
        return sphere_mass(self.radius, self.density)

    @property
    def moment_of_inertia(self) -> float:
        """I = (2/5) m r^2 [kg m^2]."""
        return 0.4 * self.mass * self.radius**2


@dataclass(frozen=True)
class Wall:
    """A flat rigid-body wall (infinite radius and mass) with elastic constants.

    Attributes
    ----------
    youngs_modulus : float
        E [Pa], > 0.
    poisson_ratio : float
        nu [-], 0 <= nu < 0.5.
    """

    youngs_modulus: float
    poisson_ratio: float

    def __post_init__(self):
        check_positive("wall youngs_modulus", self.youngs_modulus)
        check_poisson("wall poisson_ratio", self.poisson_ratio)


@dataclass(frozen=True)
class PairProperties:
    """Effective properties of a colliding pair.

    Attributes
    ----------
    R_eff : float
        R* [m].
    m_eff : float
        m* [kg].
    E_eff : float
        E* [Pa].
    """

    R_eff: float
    m_eff: float
    E_eff: float

    def __post_init__(self):
        check_positive("R_eff", self.R_eff)
        check_positive("m_eff", self.m_eff)
        check_positive("E_eff", self.E_eff)


def sphere_mass(radius: float, density: float) -> float:
    """m = (4/3) pi rho r^3 [kg] for radius [m] and density [kg/m^3]."""
    return 4.0 / 3.0 * math.pi * density * radius**3


@njit(cache=True)
def reduced(x1: float, x2: float) -> float:
    """x1 x2/(x1 + x2), with x2 = inf giving x1 (the wall limit): R* [m] of two radii, m* [kg] of two
    masses.  The one place for it; numba form, so that the scene engine's kernels call it too."""
    if math.isinf(x2):
        return x1
    return x1 * x2 / (x1 + x2)


def effective_modulus(E1: float, nu1: float, E2: float, nu2: float) -> float:
    """E* = [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]^-1 [Pa]."""
    check_positive("E1", E1)
    check_poisson("nu1", nu1)
    check_positive("E2", E2)
    check_poisson("nu2", nu2)
    return 1.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)


def pair_properties(p1: Particle, p2: Particle | Wall) -> PairProperties:
    """Effective radius, mass and modulus of particle ``p1`` hitting ``p2``.

    Parameters
    ----------
    p1 : Particle
    p2 : Particle or Wall
        A :class:`Wall` gives R* = r1 and m* = m1.

    Returns
    -------
    PairProperties
    """
    if isinstance(p2, Wall):
        R, m = p1.radius, p1.mass
    else:
        R = reduced(p1.radius, p2.radius)
        m = reduced(p1.mass, p2.mass)
    E = effective_modulus(p1.youngs_modulus, p1.poisson_ratio, p2.youngs_modulus, p2.poisson_ratio)
    return PairProperties(R_eff=R, m_eff=m, E_eff=E)


def identical_pair(radius: float, density: float, youngs_modulus: float, poisson_ratio: float) -> PairProperties:
    """Two identical spheres: R* = r/2, m* = m/2, E* = E/(2(1 - nu^2))."""
    p = Particle(radius, density, youngs_modulus, poisson_ratio)
    return pair_properties(p, p)
