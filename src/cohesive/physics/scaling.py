"""Non-dimensionalisation of one collision by its Hertz scales.

Lengths (overlap) are measured in delta_H, contact radii in a_H =
sqrt(R* delta_H), forces in F_H, time in delta_H/v0, velocities in v0 and
impulses in m* v0 (see :mod:`cohesive.physics.hertz`).  Then m* delta'' = -F becomes

    w' = -(5/4) F/F_H,         (because F_H delta_H = (5/4) m* v0^2)

and the whole collision depends on two numbers only:

* adhesion  g    = sqrt(4 pi gamma a_H/E*)/delta_H
                 = sqrt(4 pi gamma/E*) R*^(1/4) delta_H^(-3/4)   [-]
* damping   beta = A v0/delta_H                                   [-]

With x = sqrt(a/a_H) the JKR relations become polynomials in x
(:mod:`cohesive.physics.jkr`, "scaled" functions).  This is why nanoparticles and
boulders are equally well conditioned, and it is the reason for
Pi-invariance: the three Pi groups of the paper enter only through (g, beta)
and the normalisation of the outputs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cohesive.physics import hertz
from cohesive.physics.formula import formula

@dataclass(frozen=True)
class Scales:
    """Hertz scales of one collision.

    Attributes
    ----------
    delta : float
        delta_H [m].
    radius : float
        a_H [m].
    time : float
        delta_H/v0 [s].
    force : float
        F_H [N].
    impulse : float
        m* v0 [kg m/s].
    """

    delta: float
    radius: float
    time: float
    force: float
    impulse: float


def scales(R_eff: float, m_eff: float, E_eff: float, v0: float) -> Scales:
    """Hertz scales for R* [m], m* [kg], E* [Pa], v0 [m/s]."""
    d = hertz.max_overlap(R_eff, m_eff, E_eff, v0)
    return Scales(
        delta=d,
        radius=math.sqrt(R_eff * d),
        time=d / v0,
        force=4.0 / 3.0 * E_eff * math.sqrt(R_eff) * d**1.5,
        impulse=m_eff * v0,
    )


@formula
def adhesion_parameter(R_eff, m_eff, E_eff, gamma, v0):
    """g = sqrt(4 pi gamma/E*) R*^(1/4) delta_H^(-3/4) [-]; gamma [J/m^2] per surface (numpy and numba kernels: formula)."""
    return np.sqrt(4.0 * np.pi * gamma / E_eff) * R_eff**0.25 * hertz.max_overlap(R_eff, m_eff, E_eff, v0) ** -0.75


@formula
def damping_parameter(R_eff, m_eff, E_eff, A, v0):
    """beta = A v0/delta_H [-]; A [s] (numpy and numba kernels: formula)."""
    return A * v0 / hertz.max_overlap(R_eff, m_eff, E_eff, v0)


@formula
def surface_energy(R_eff, m_eff, E_eff, g, v0):
    """gamma [J/m^2] per surface whose adhesion parameter is g (the inverse of :func:`adhesion_parameter`):
    gamma = g^2 E* delta_H^(3/2)/(4 pi sqrt(R*))."""
    return g * g * E_eff * hertz.max_overlap(R_eff, m_eff, E_eff, v0) ** 1.5 / (4.0 * np.pi * np.sqrt(R_eff))


@formula
def damping_time(R_eff, m_eff, E_eff, beta, v0):
    """A [s] whose damping parameter is beta (the inverse of :func:`damping_parameter`): A = beta delta_H/v0."""
    return beta * hertz.max_overlap(R_eff, m_eff, E_eff, v0) / v0


@formula
def viscoelastic_kappa(R_eff, m_eff, E_eff, A, v0):
    """kappa = (3/2) A ((4/3) E* sqrt(R*)/m*)^(2/5) v0^(1/5) [-], the small parameter of
    the viscoelastic restitution series (docs/model.md §5); kappa = (3/2)(5/4)^(2/5) beta."""
    return 1.5 * A * (4.0 / 3.0 * E_eff * np.sqrt(R_eff) / m_eff) ** 0.4 * v0**0.2
