"""Buckingham-Pi groups of the paper (docs/model.md §6): the one place they are defined.

Cohesive impulse (Eq. 33)::

    J_c/(v0 gamma A^2) = f(Pi1, Pi2, Pi3)
    Pi1 = R*/(v0 A),  Pi2 = m*/(gamma A^2),  Pi3 = E* v0 A/gamma

Mechanical restitution (Eq. 36)::

    e_m = f(X, Y),  X = R* E* A^2/m*,  Y = v0 A/R*

Units: R* [m], m* [kg], E* [Pa], gamma [J/m^2], A [s], v0 [m/s].  All
functions broadcast over numpy arrays.
"""
from __future__ import annotations

import numpy as np


def impulse_groups(R_eff, m_eff, E_eff, gamma, A, v0):
    """(Pi1, Pi2, Pi3) of Eq. 33."""
    R, m, E, g, A, v = (np.asarray(q, dtype=float) for q in (R_eff, m_eff, E_eff, gamma, A, v0))
    return R / (v * A), m / (g * A * A), E * v * A / g


def impulse_scale(gamma, A, v0):
    """v0 gamma A^2 [kg m/s], the unit of J_c in Eq. 33."""
    return np.asarray(v0, dtype=float) * np.asarray(gamma, dtype=float) * np.asarray(A, dtype=float) ** 2


def restitution_groups(R_eff, m_eff, E_eff, A, v0):
    """(X, Y) of Eq. 36."""
    R, m, E, A, v = (np.asarray(q, dtype=float) for q in (R_eff, m_eff, E_eff, A, v0))
    return R * E * A * A / m, v * A / R


def from_impulse_groups(Pi1, Pi2, Pi3, R_eff, v0, gamma):
    """Dimensional inputs realising (Pi1, Pi2, Pi3) for freely chosen R*, v0, gamma.

    Returns
    -------
    dict
        R_eff, m_eff, E_eff, gamma, A, v0 with A = R*/(v0 Pi1),
        m* = Pi2 gamma A^2, E* = Pi3 gamma/(v0 A).
    """
    Pi1, Pi2, Pi3, R, v, g = (np.asarray(q, dtype=float) for q in (Pi1, Pi2, Pi3, R_eff, v0, gamma))
    A = R / (v * Pi1)
    return {"R_eff": R, "m_eff": Pi2 * g * A * A, "E_eff": Pi3 * g / (v * A), "gamma": g, "A": A, "v0": v}


def from_restitution_groups(X, Y, R_eff, m_eff, A):
    """Dimensional inputs realising (X, Y) for freely chosen R*, m*, A.

    Returns
    -------
    dict
        R_eff, m_eff, E_eff, A, v0 with v0 = Y R*/A, E* = X m*/(R* A^2).
    """
    X, Y, R, m, A = (np.asarray(q, dtype=float) for q in (X, Y, R_eff, m_eff, A))
    return {"R_eff": R, "m_eff": m, "E_eff": X * m / (R * A * A), "A": A, "v0": Y * R / A}
