"""Pair scene (paper Section 8.1, Figs. 8-9).

Two identical particles approach along x, each at U_init; a head-on variant
(impact parameter 0) and an oblique one (the second particle displaced by
b (r1 + r2) along y) run through the scene engine, one collision each.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from cohesive.physics.validation import InputError
from cohesive.providers import Provider, provider_outcome
from cohesive.scenes.common import Material
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem


@dataclass(frozen=True)
class PairScene:
    """Configuration of the pair scene.

    Attributes
    ----------
    material : Material
    friction : float
        Coulomb friction coefficient [-].
    gammas : tuple of float
        Surface energies [J/m^2].
    U_min, U_max : float
        Range of U_init [m/s] (log-spaced).
    n_speeds : int
    impact_parameters : tuple of float
        b/(r1 + r2) of the variants (0: head-on).
    initial_gap : float
        Surface gap at t = 0 [m].
    """

    material: Material = Material()
    friction: float = 0.15
    gammas: tuple = (0.0, 0.37)
    U_min: float = 1e-4
    U_max: float = 1.0
    n_speeds: int = 41
    impact_parameters: tuple = (0.0, 0.5)
    initial_gap: float = 1e-3
    friction_load: int = 0

    def __post_init__(self):
        if not 0 < self.U_min < self.U_max:
            raise InputError(f"need 0 < U_min < U_max; got {self.U_min}, {self.U_max}")
        for b in self.impact_parameters:
            if not 0.0 <= b < 1.0:
                raise InputError(f"impact parameter {b}; allowed 0 <= b/(r1 + r2) < 1")

    @classmethod
    def from_config(cls, cfg, material):
        u = cfg.get("U_init", {})
        return cls(
            material=material,
            friction=float(cfg.get("friction", 0.15)),
            gammas=tuple(float(g) for g in cfg.get("gammas", (0.0, 0.37))),
            U_min=float(u.get("min", 1e-4)), U_max=float(u.get("max", 1.0)), n_speeds=int(u.get("n", 41)),
            impact_parameters=tuple(float(b) for b in cfg.get("impact_parameters", (0.0, 0.5))),
            initial_gap=float(cfg.get("initial_gap", 1e-3)),
            friction_load=int(cfg.get("friction_load", 0)),
        )

    def speeds(self):
        return np.geomspace(self.U_min, self.U_max, self.n_speeds)


def run_pair(scene: PairScene, provider: Provider, gamma, U, b):
    """One pair collision through the engine.

    Returns a dict: U_end [m/s] and omega_end [rad/s] of particle 1 (of the
    agglomerate if merged), agglomerated, the recorded vn, e_m, J_c, the
    momentum balance and out_of_range_fraction (1 if the collision's inputs
    lie outside the provider's fitted region, else 0).
    """
    mat = scene.material
    r = mat.radius
    sep = 2.0 * r + scene.initial_gap
    offset = b * 2.0 * r
    dx = np.sqrt(sep**2 - offset**2)
    pos = np.array([[-0.5 * dx, 0.0, 0.0], [0.5 * dx, offset, 0.0]])
    vel = np.array([[U, 0.0, 0.0], [-U, 0.0, 0.0]])
    model = CollisionModel.for_material(provider, mat, gamma, scene.friction, friction_load=scene.friction_load)
    sys_ = ParticleSystem(pos, vel, r, mat.density, Domain(), model)
    # contact when the x-distance has closed to sqrt((2r)^2 - offset^2)
    t_contact = (dx - np.sqrt((2 * r) ** 2 - offset**2)) / (2.0 * U)
    t_end = 2.0 * t_contact
    sys_.run(t_end, t_end)
    rec = sys_.record
    if len(rec) != 1:
        raise RuntimeError(f"pair scene: expected one collision, got {len(rec)} (U = {U}, b = {b})")
    ke0 = 0.5 * float(sys_.mass.sum()) * U * U
    a = np.flatnonzero(sys_.alive)
    v = sys_.vel[a[0]]
    w = sys_.omega[a[0]]
    return {
        "U_end": float(np.linalg.norm(v)),
        "omega_end": float(np.linalg.norm(w)),
        "agglomerated": bool(rec.agglomerated[0]),
        "vn": float(rec.vn[0]),
        "e_m": float(rec.e_m[0]),
        "J_c": float(rec.J_c[0]),
        "momentum_error": float(np.linalg.norm(sys_.momentum())),
        "out_of_range_fraction": rec.out_of_range_fraction(),
        "vt": float(rec.vt[0]),
        "ke_start": ke0,
        "dKE": float(rec.dKE[0]),
        "dKE_merge": float(rec.dKE_merge[0]),
    }


#: the columns of ``pair.csv``; :func:`pair_table` adds the energy columns of ``energy.csv``
PAIR_COLUMNS = ["gamma", "provider", "impact_parameter", "U_init", "U_end", "omega_end", "agglomerated",
                "vn", "e_m", "J_c", "momentum_error", "out_of_range_fraction"]
PAIR_ENERGY_COLUMNS = ["vt", "ke_start", "dKE", "dKE_merge"]


def pair_table(scene: PairScene, providers):
    """The pair-scene table: one row per (gamma, provider, impact parameter, U_init);
    columns :data:`PAIR_COLUMNS` + :data:`PAIR_ENERGY_COLUMNS`."""
    rows = []
    for oc in providers:
        for g in scene.gammas:
            for b in scene.impact_parameters:
                for U in scene.speeds():
                    res = run_pair(scene, oc, g, U, b)
                    rows.append({"gamma": g, "provider": oc.name, "impact_parameter": b, "U_init": U, **res})
    return pd.DataFrame(rows)[PAIR_COLUMNS + PAIR_ENERGY_COLUMNS]


def agglomeration_threshold(scene: PairScene, provider: Provider, gamma, b=0.0, e_m_fixed=None):
    """Largest U_init [m/s] in [U_min, U_max] that agglomerates.

    Agglomeration iff J_c >= e_m m* v0 (Eq. 12) with the normal approach
    speed v0 = 2 U_init sqrt(1 - b^2) at impact parameter b = b/(r1 + r2)
    (0: head-on).  Returns
    nan if no speed in the range agglomerates, U_max if all do; otherwise the
    root of J_c - e_m m* v0 bracketed on the scene's grid and refined by
    Brent's method.  The provider's numba form is evaluated (no range
    check: the pair table reports out_of_range_fraction for the same speeds).
    ``e_m_fixed`` [-] replaces the provider's e_m (J_c still the provider's), as
    :attr:`cohesive.scenes.system.CollisionModel.e_m_fixed` does in the engine.
    """
    mat = scene.material
    R = 0.5 * mat.radius
    m = 0.5 * mat.mass
    E = mat.E_eff

    c = 2.0 * np.sqrt(1.0 - b * b)
    kind, ip, fp = provider.kernel_arrays()

    def margin(U):
        e_m, J_c, _, _ = provider_outcome(kind, ip, fp, R, m, E, float(gamma), mat.A, float(c * U))
        if e_m_fixed is not None:
            e_m = float(e_m_fixed)
        return J_c - e_m * m * c * U if np.isfinite(J_c) else 1.0

    if gamma <= 0:
        return float("nan")
    return largest_sticking(margin, np.geomspace(scene.U_min, scene.U_max, 4 * scene.n_speeds))


def largest_sticking(margin, grid, xtol=1e-12):
    """Largest x in the sorted ``grid``'s range with margin(x) >= 0 (Eq. 12's J_c - e_m m* v0).

    nan if margin < 0 on the whole grid, grid[-1] if the last point sticks;
    otherwise the root between the last sticking grid point and the next one,
    by Brent's method (rtol 1e-10).
    """
    stick = np.array([margin(x) >= 0 for x in grid])
    if not stick.any():
        return float("nan")
    k = int(np.flatnonzero(stick)[-1])
    if k + 1 >= grid.size:
        return float(grid[-1])
    from scipy.optimize import brentq  # lazily: scipy.optimize costs every scene job ~0.3 s of import

    return float(brentq(margin, grid[k], grid[k + 1], xtol=xtol, rtol=1e-10))
