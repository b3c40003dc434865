"""Shared pieces of the scenes: material, collision-outcome choice, statistics."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from cohesive.physics.properties import effective_modulus, sphere_mass
from cohesive.physics.validation import InputError, check_poisson, check_positive, check_nonnegative
from cohesive.providers import PRINTED, load_closure, make_provider
from cohesive.scenes.outcome import FIXED, collision_outcome
from cohesive.scenes.system import CollisionModel


@dataclass(frozen=True)
class Material:
    """Particle material of a scene (all particles alike).

    Attributes
    ----------
    radius : float
        Radius of a primary particle [m].
    density : float
        Density [kg/m^3].
    youngs_modulus : float
        E [Pa].
    poisson_ratio : float
        nu [-].
    A : float
        Viscoelastic dissipation constant [s].
    """

    radius: float = 5e-3
    density: float = 1000.0
    youngs_modulus: float = 7e9
    poisson_ratio: float = 0.25
    A: float = 1e-6

    def __post_init__(self):
        check_positive("radius", self.radius)
        check_positive("density", self.density)
        check_positive("youngs_modulus", self.youngs_modulus)
        check_poisson("poisson_ratio", self.poisson_ratio)
        check_nonnegative("A", self.A)

    @classmethod
    def from_config(cls, cfg):
        return cls(**{k: float(v) for k, v in cfg.items()})

    @property
    def E_eff(self):
        """E* of a particle pair [Pa] (E/(2(1 - nu^2)))."""
        return effective_modulus(self.youngs_modulus, self.poisson_ratio, self.youngs_modulus, self.poisson_ratio)

    @property
    def mass(self):
        """Mass of a primary particle [kg]."""
        return sphere_mass(self.radius, self.density)


def closure_files(spec):
    """The JSON files a closure provider reads (its rule inputs)."""
    if spec.get("kind") not in ("closure", "paper", "consistent"):
        return []
    return [str(spec[k]) for k in ("e_m", "impulse", "v_stick") if spec.get(k) and not str(spec[k]).startswith(PRINTED)]


@dataclass(frozen=True)
class Outcome:
    """The collision-outcome choice: a provider name and its kernel arrays.

    Attributes
    ----------
    name : str
        Provider name (``"fixed"`` for constant e_m, J_c).
    kind : int
        Kernel code.
    iparams, fparams : tuple
        Kernel parameters.
    """

    name: str
    kind: int
    iparams: tuple = ()
    fparams: tuple = ()

    @classmethod
    def fixed(cls, e_m, J_c=0.0):
        """Constant e_m [-] and J_c [kg m/s] (tests; not a provider)."""
        return cls("fixed", FIXED, (), (float(e_m), float(J_c)))

    @classmethod
    def from_config(cls, name, spec):
        """A named provider from its :func:`cohesive.providers.make_provider` mapping.

        ``spec`` = ``{"kind": "fixed", "e_m": 1.0, "J_c": 0.0}`` is the
        constant outcome; every other mapping goes to ``make_provider``.
        """
        spec = dict(spec)
        if spec.get("kind") == "fixed":
            return cls(name, FIXED, (), (float(spec.get("e_m", 1.0)), float(spec.get("J_c", 0.0))))
        kind, ip, fp = make_provider(spec).kernel_arrays()
        return cls(name, int(kind), tuple(int(v) for v in ip), tuple(float(v) for v in fp))

    def model(self, material: Material, gamma, friction, e_wall=1.0, f_wall=0.0, friction_load=0,
              rotation=True, e_m_fixed=None):
        """The :class:`CollisionModel` of this outcome for a material and gamma [J/m^2]."""
        return CollisionModel(
            kind=self.kind, iparams=self.iparams, fparams=self.fparams, E_eff=material.E_eff,
            gamma=float(gamma), A=material.A, friction=float(friction), e_wall=float(e_wall),
            f_wall=float(f_wall), friction_load=int(friction_load), rotation=bool(rotation),
            e_m_fixed=None if e_m_fixed is None else float(e_m_fixed),
        )

    def evaluate(self, R_eff, m_eff, E_eff, gamma, A, v0):
        """(e_m, J_c, J_c_comp, J_c_rec) of one collision, from Python."""
        ip = np.array(self.iparams, dtype=np.int64).reshape(-1)
        fp = np.array(self.fparams, dtype=float).reshape(-1)
        if ip.size == 0:
            ip = np.zeros(1, dtype=np.int64)
        if fp.size == 0:
            fp = np.zeros(1)
        return collision_outcome(self.kind, ip, fp, float(R_eff), float(m_eff), float(E_eff),
                                 float(gamma), float(A), float(v0))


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
