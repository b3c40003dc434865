"""Inputs and targets a closure may use, with their codes for the numba kernel.

Inputs are dimensionless groups of (R* [m], m* [kg], E* [Pa], gamma [J/m^2],
A [s], v0 [m/s]):

=========  ==============================  ==========================
name       definition                      source
=========  ==============================  ==========================
Pi1        R*/(v0 A)                       Eq. 33
Pi2        m*/(gamma A^2)                  Eq. 33
Pi3        E* v0 A/gamma                   Eq. 33
X          R* E* A^2/m*                    Eq. 36
Y          v0 A/R*                         Eq. 36
g          sqrt(4 pi gamma/E*) R*^(1/4) delta_H^(-3/4)   integrator adhesion
beta       A v0/delta_H                    integrator damping
kappa      (3/2) A ((4/3)E* sqrt(R*)/m*)^(2/5) v0^(1/5)  viscoelastic series
Pi1Pi3     R* E*/gamma                     v0-free, for v_stick
=========  ==============================  ==========================

A target is stored dimensionless, ``target / scale``; the closure returns
SI units by multiplying back.  Scales:

=========  ==========================  =====================
scale      value                        used by
=========  ==========================  =====================
none       1                            e, e_m
paper      v0 gamma A^2 [kg m/s]        J_c, J_eff (Eq. 33)
momentum   m* v0 [kg m/s]               J_c, J_eff ((g, beta) form)
A          A [s]                        t_col
hertz_time delta_H/v0 [s]               t_col
R          R* [m]                       a_max
hertz_radius sqrt(R* delta_H) [m]       a_max
R_over_A   R*/A [m/s]                   v_stick
=========  ==========================  =====================
"""
from __future__ import annotations

import numpy as np

from cohesive.physics import groups
from cohesive.physics.hertz import max_overlap
from cohesive.physics.scaling import adhesion_parameter, damping_parameter, viscoelastic_kappa

#: what a closure file states about its inputs: name -> (definition, unit); the dimensional
#: inputs and delta_H (which g and beta need) included, so that a file describes itself
DEFINITIONS = {
    "R_eff": ("effective radius R* = r1 r2/(r1 + r2) (r2 -> inf for a wall)", "m"),
    "m_eff": ("effective mass m* = m1 m2/(m1 + m2) (m2 -> inf for a wall)", "kg"),
    "E_eff": ("effective modulus E*, 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2", "Pa"),
    "gamma": ("surface energy per surface (work of adhesion 2 gamma)", "J/m^2"),
    "A": ("viscoelastic dissipation constant", "s"),
    "v0": ("normal approach speed", "m/s"),
    "delta_H": ("Hertz maximum overlap (15 m* v0^2/(16 E* sqrt(R*)))^(2/5)", "m"),
    "Pi1": ("R*/(v0 A)", "-"),
    "Pi2": ("m*/(gamma A^2)", "-"),
    "Pi3": ("E* v0 A/gamma", "-"),
    "X": ("R* E* A^2/m*", "-"),
    "Y": ("v0 A/R*", "-"),
    "g": ("sqrt(4 pi gamma/E*) R*^(1/4) delta_H^(-3/4)", "-"),
    "beta": ("A v0/delta_H", "-"),
    "kappa": ("(3/2) A ((4/3) E* sqrt(R*)/m*)^(2/5) v0^(1/5)", "-"),
    "Pi1Pi3": ("R* E*/gamma", "-"),
}
#: the SI value each scale stands for (the target is scale * dimensionless closure)
#: (in the names of DEFINITIONS, operators explicit)
SCALE_FORMULAS = {"none": "1", "paper": "v0 * gamma * A^2", "momentum": "m_eff * v0", "A": "A",
                  "hertz_time": "delta_H / v0", "R": "R_eff", "hertz_radius": "sqrt(R_eff * delta_H)",
                  "R_over_A": "R_eff / A"}

INPUTS = ("Pi1", "Pi2", "Pi3", "X", "Y", "g", "beta", "kappa", "Pi1Pi3")
INPUT_CODES = {n: i for i, n in enumerate(INPUTS)}
#: inputs that do not depend on v0 (the only ones allowed for v_stick)
V0_FREE_INPUTS = ("Pi2", "X", "Pi1Pi3")

SCALES = ("none", "paper", "momentum", "A", "hertz_time", "R", "hertz_radius", "R_over_A")
SCALE_CODES = {n: i for i, n in enumerate(SCALES)}
#: how a target/scale is written on plots
SCALE_LABELS = {"none": "", "paper": "/(v0 γ A²)", "momentum": "/(m* v0)", "A": "/A", "hertz_time": "/(δ_H/v0)",
                "R": "/R*", "hertz_radius": "/√(R* δ_H)", "R_over_A": "/(R*/A)"}

#: target -> (allowed scales, default scale, SI unit)
TARGETS = {
    "J_c": (("paper", "momentum"), "paper", "kg m/s"),
    "J_eff": (("paper", "momentum"), "paper", "kg m/s"),
    "e": (("none",), "none", "-"),
    "e_m": (("none",), "none", "-"),
    "t_col": (("hertz_time", "A"), "hertz_time", "s"),
    "a_max": (("hertz_radius", "R"), "hertz_radius", "m"),
    "v_stick": (("R_over_A",), "R_over_A", "m/s"),
}


#: input name -> its value from (R*, m*, E*, gamma, A, v0): the groups of cohesive.physics.groups
#: and cohesive.physics.scaling, never re-derived here
_INPUT_FUNCTIONS = {
    "Pi1": lambda R, m, E, gamma, A, v0: groups.pi1(R, A, v0),
    "Pi2": lambda R, m, E, gamma, A, v0: groups.pi2(m, gamma, A),
    "Pi3": lambda R, m, E, gamma, A, v0: groups.pi3(E, gamma, A, v0),
    "X": lambda R, m, E, gamma, A, v0: groups.restitution_x(R, m, E, A),
    "Y": lambda R, m, E, gamma, A, v0: groups.restitution_y(R, A, v0),
    "g": lambda R, m, E, gamma, A, v0: adhesion_parameter(R, m, E, gamma, v0),
    "beta": lambda R, m, E, gamma, A, v0: damping_parameter(R, m, E, A, v0),
    "kappa": lambda R, m, E, gamma, A, v0: viscoelastic_kappa(R, m, E, A, v0),
    "Pi1Pi3": lambda R, m, E, gamma, A, v0: groups.pi1_pi3(R, E, gamma),
}


def input_values(name: str, R, m, E, gamma, A, v0) -> np.ndarray:
    """Value of input ``name`` (see module table), broadcast over arrays."""
    try:
        func = _INPUT_FUNCTIONS[name]
    except KeyError:
        raise ValueError(f"input {name!r} is unknown; allowed: {INPUTS}") from None
    with np.errstate(divide="ignore", invalid="ignore"):
        return func(*(np.asarray(q, dtype=float) for q in (R, m, E, gamma, A, v0)))


def scale_values(scale: str, R, m, E, gamma, A, v0) -> np.ndarray:
    """The SI value of ``scale`` (module table)."""
    R, m, E, gamma, A, v0 = (np.asarray(q, dtype=float) for q in (R, m, E, gamma, A, v0))
    if scale == "none":
        return np.ones(np.broadcast(R, m, E, gamma, A, v0).shape)
    if scale == "paper":
        return groups.impulse_scale(gamma, A, v0)
    if scale == "momentum":
        return m * v0
    if scale == "A":
        return A * np.ones_like(R)
    if scale == "hertz_time":
        return max_overlap(R, m, E, v0) / v0
    if scale == "R":
        return R * np.ones_like(A)
    if scale == "hertz_radius":
        return np.sqrt(R * max_overlap(R, m, E, v0))
    if scale == "R_over_A":
        return R / A
    raise ValueError(f"scale {scale!r} is unknown; allowed: {SCALES}")
