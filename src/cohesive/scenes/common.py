"""Shared pieces of the scenes: the material of the particles, statistics."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cohesive.physics.properties import Particle, pair_properties
from cohesive.physics.validation import InputError, check_nonnegative

#: the paper's Section 8 particles: r = 5 mm, rho = 1000 kg/m^3, E = 7 GPa, nu = 0.25
SECTION8_PARTICLE = Particle(radius=5e-3, density=1000.0, youngs_modulus=7e9, poisson_ratio=0.25)


@dataclass(frozen=True)
class Material:
    """Particle material of a scene (all particles alike): a particle and its dissipation constant.

    Attributes
    ----------
    particle : cohesive.physics.properties.Particle
        Radius [m], density [kg/m^3], E [Pa], nu [-] of a primary particle.
    A : float
        Viscoelastic dissipation constant [s].
    """

    particle: Particle = SECTION8_PARTICLE
    A: float = 1e-6

    def __post_init__(self):
        if not isinstance(self.particle, Particle):
            raise InputError(f"particle = {self.particle!r} is not a cohesive.physics.properties.Particle")
        check_nonnegative("A", self.A)

    @classmethod
    def from_config(cls, cfg):
        """From ``scenes.material``: {radius, density, youngs_modulus, poisson_ratio, A} (defaults: Section 8)."""
        c = {k: float(v) for k, v in cfg.items()}
        A = c.pop("A", cls.A)
        fields = ("radius", "density", "youngs_modulus", "poisson_ratio")
        unknown = sorted(set(c) - set(fields))
        if unknown:
            raise InputError(f"scenes.material: unknown key(s) {unknown}; allowed: {sorted(fields) + ['A']}")
        p = SECTION8_PARTICLE
        return cls(Particle(**{k: c.get(k, getattr(p, k)) for k in fields}), A)

    @property
    def radius(self):
        """Radius of a primary particle [m]."""
        return self.particle.radius

    @property
    def density(self):
        """Density [kg/m^3]."""
        return self.particle.density

    @property
    def mass(self):
        """Mass of a primary particle [kg]."""
        return self.particle.mass

    @property
    def E_eff(self):
        """E* of a particle pair [Pa] (E/(2(1 - nu^2)))."""
        return pair_properties(self.particle, self.particle).E_eff


def energy_budget(rec, ke_start, ke_end):
    """Kinetic-energy bookkeeping of one run (docs/scenes.md, section 4).

    Parameters
    ----------
    rec : CollisionRecord
    ke_start, ke_end : float
        Kinetic energy (translation + rotation) of all particles at the start
        and at the end [J].

    Returns
    -------
    dict
        ``ke_start, ke_end`` [J]; ``dissipated_collisions`` (lost in
        particle-particle collisions, an agglomeration counted up to the rigid
        two-sphere body), ``dissipated_walls``, ``injected_merges`` and
        ``removed_merges`` (kinetic energy the rigid body -> merged sphere
        replacement adds / removes), all [J] and >= 0 up to round-off;
        ``max_collision_gain`` [J] (largest kinetic-energy gain of a single
        collision: > 0 would be a superelastic collision); ``other_work`` =
        ke_end - ke_start - (sum of the collision and merge changes) [J]: the
        work of drag and body forces (round-off without them).
    """
    pp = rec.j >= 0
    merge = rec.dKE_merge
    d_total = float(rec.dKE.sum() + merge.sum())
    return {
        "ke_start": float(ke_start),
        "ke_end": float(ke_end),
        "dissipated_collisions": float(-rec.dKE[pp].sum()),
        "dissipated_walls": float(-rec.dKE[~pp].sum()),
        "injected_merges": float(merge[merge > 0].sum()),
        "removed_merges": float(-merge[merge < 0].sum()),
        "max_collision_gain": float(rec.dKE.max()) if len(rec) else 0.0,
        "other_work": float(ke_end - ke_start - d_total),
    }


def mean_ci(values, level=0.95):
    """Mean and two-sided Student-t confidence interval of independent replicates.

    Returns (mean, low, high); with one finite value the interval is (nan, nan).
    """
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = x.size
    if n == 0:
        return float("nan"), float("nan"), float("nan")
    m = float(x.mean())
    if n < 2:
        return m, float("nan"), float("nan")
    from scipy import stats  # lazily: ~0.5 s of import for every scene job that never needs a CI

    half = float(stats.t.ppf(0.5 + 0.5 * level, n - 1) * x.std(ddof=1) / math.sqrt(n))
    return m, m - half, m + half


def seed_list(cfg):
    """Seeds of an ensemble: cfg['seeds'] (an int count or a list) from cfg['seed_base']."""
    s = cfg.get("seeds", 5)
    if isinstance(s, int):
        if s < 1:
            raise InputError(f"seeds = {s}; allowed >= 1")
        base = int(cfg.get("seed_base", 0))
        return [base + k for k in range(s)]
    return [int(v) for v in s]
