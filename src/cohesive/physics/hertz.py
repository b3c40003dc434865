"""Hertz contact of elastic spheres: the scales everything is measured in.

For a pair with effective radius R* [m], mass m* [kg] and modulus E* [Pa]
hitting at normal speed v0 [m/s] without adhesion or damping:

* maximum overlap  delta_H = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5)  [m]
* contact radius   a_H = sqrt(R* delta_H)                           [m]
* force scale      F_H = (4/3) E* sqrt(R*) delta_H^(3/2)            [N]
* contact time     t_H = HERTZ_TIME_FACTOR * delta_H / v0           [s]

``HERTZ_TIME_FACTOR = 2 * (2/5) B(2/5, 1/2) = 2.94328...`` is the exact
value of 2 * int_0^1 (1 - xi^(5/2))^(-1/2) dxi; written in the usual form
t_H = 2.868 (m*^2/(R* E*^2 v0))^(1/5) (docs/model.md §4).
"""
from __future__ import annotations

import math

import numpy as np

from cohesive.physics.formula import formula

#: t_H / (delta_H / v0), exact: 2 (2/5) B(2/5, 1/2), B(a, b) = Gamma(a) Gamma(b)/Gamma(a + b)
#: (math.gamma, not scipy.special: importing scipy.special costs every simulation job ~0.15 s)
HERTZ_TIME_FACTOR = 2.0 * 0.4 * math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9)
#: t_H / (m*^2/(R* E*^2 v0))^(1/5) = HERTZ_TIME_FACTOR (15/16)^(2/5) = 2.8682...
HERTZ_TIME_PREFACTOR = HERTZ_TIME_FACTOR * (15.0 / 16.0) ** 0.4
#: Prefactor of the paper's Eq. 29 time-step estimate (not a contact time).
PAPER_TIME_ESTIMATE_PREFACTOR = 0.238


@formula
def max_overlap(R_eff, m_eff, E_eff, v0):
    """delta_H = (15 m* v0^2/(16 E* sqrt(R*)))^(2/5) [m].

    Scalars, arrays, and callable from numba kernels (:func:`~cohesive.physics.formula.formula`).
    """
    return (15.0 * m_eff * v0 * v0 / (16.0 * E_eff * np.sqrt(R_eff))) ** 0.4


def contact_time(R_eff: float, m_eff: float, E_eff: float, v0: float) -> float:
    """Hertz contact time t_H [s] (exact prefactor)."""
    return HERTZ_TIME_FACTOR * max_overlap(R_eff, m_eff, E_eff, v0) / v0


def force(R_eff: float, E_eff: float, delta: float) -> float:
    """Hertz force (4/3) E* sqrt(R*) delta^(3/2) [N] for overlap delta >= 0 [m]."""
    return 4.0 / 3.0 * E_eff * math.sqrt(R_eff) * max(delta, 0.0) ** 1.5

