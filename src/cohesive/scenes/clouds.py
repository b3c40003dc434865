"""Clouds scene (paper Section 8.2, Figs. 10-13).

Two clouds of randomly placed, non-overlapping particles (no fluid, no
gravity, no walls: open space) approach each other along x.  Cloud 1
occupies x in [-gap/2 - Lx, -gap/2] and moves at +U, cloud 2 occupies
[gap/2, gap/2 + Lx] and moves at -U; both span [0, Ly] x [0, Lz].  They
meet at t = gap/(2U).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from cohesive.physics.validation import InputError
from cohesive.providers import Provider
from cohesive.scenes.common import Material, energy_budget
from cohesive.scenes.placement import random_spheres
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem


@dataclass(frozen=True)
class CloudsScene:
    """Configuration of the clouds scene.

    Attributes
    ----------
    material : Material
    n_per_cloud : int
    size : 3 floats
        Edge lengths of each cloud [m].
    speed : float
        Speed of each cloud towards the other [m/s].
    gap : float
        Initial distance between the clouds' facing edges [m].
    friction : float
        Coulomb friction coefficient [-].
    gammas : tuple of float
        Surface energies [J/m^2].
    t_end, t_efficiency : float
        End of the run and time of the efficiency [s].
    snapshots : tuple of float
        Times of the x-z snapshots [s].
    dt : float
        Engine step [s].
    n_first : int
        Number of first collisions of the mean e_m.
    friction_load : int
        ``cohesive.hardsphere.FRICTION_LOADS`` code.
    rotation : bool
        False: no rotational degree of freedom (no tangential impulse,
        agglomerates do not spin).
    e_m_fixed : float or None
        Constant e_m [-] instead of the provider's e_m(v) (sensitivity study).
    agglomerate : str
        ``"merged"`` (an agglomerate is one sphere of the summed volume, the
        paper's model) or ``"rigid"`` (two sticking spheres stay a rigid
        two-sphere body; :class:`cohesive.scenes.system.CollisionModel`).
    """

    material: Material = Material()
    n_per_cloud: int = 4096
    size: tuple = (0.853, 0.64, 0.64)
    speed: float = 0.05
    gap: float = 0.3
    friction: float = 0.05
    gammas: tuple = (0.092, 0.185, 0.37)
    t_end: float = 28.0
    t_efficiency: float = 20.0
    snapshots: tuple = (10.0, 28.0)
    dt: float = 0.1
    n_first: int = 200
    friction_load: int = 0
    rotation: bool = True
    e_m_fixed: float | None = None
    agglomerate: str = "merged"

    def __post_init__(self):
        if self.n_per_cloud < 1:
            raise InputError(f"n_per_cloud = {self.n_per_cloud}; allowed >= 1")
        if not (self.gap >= 0 and self.speed > 0 and self.dt > 0):
            raise InputError("need gap >= 0 [m], speed > 0 [m/s], dt > 0 [s]")
        if not 0 < self.t_efficiency <= self.t_end:
            raise InputError(f"need 0 < t_efficiency <= t_end; got {self.t_efficiency}, {self.t_end}")
        if any(not 0 <= s <= self.t_end for s in self.snapshots):
            raise InputError(f"snapshots {self.snapshots} must lie in [0, t_end = {self.t_end}] s")

    @classmethod
    def from_config(cls, cfg, material):
        keys = {"n_per_cloud": int, "speed": float, "gap": float, "friction": float, "t_end": float,
                "t_efficiency": float, "dt": float, "n_first": int, "friction_load": int, "rotation": bool,
                "agglomerate": str}
        kw = {k: f(cfg[k]) for k, f in keys.items() if k in cfg}
        if "size" in cfg:
            kw["size"] = tuple(float(s) for s in cfg["size"])
        if "gammas" in cfg:
            kw["gammas"] = tuple(float(g) for g in cfg["gammas"])
        if "snapshots" in cfg:
            kw["snapshots"] = tuple(float(s) for s in cfg["snapshots"])
        if cfg.get("e_m_fixed") is not None:
            kw["e_m_fixed"] = float(cfg["e_m_fixed"])
        return cls(material=material, **kw)

    @property
    def meeting_time(self):
        """Time at which the clouds first touch [s]."""
        return self.gap / (2.0 * self.speed)


def initial_state(scene: CloudsScene, seed):
    """Positions [m] and velocities [m/s] of both clouds for one seed."""
    ss = np.random.SeedSequence(int(seed))
    s1, s2 = ss.spawn(2)
    Lx, Ly, Lz = scene.size
    r = scene.material.radius
    p1 = random_spheres(scene.n_per_cloud, r, (-0.5 * scene.gap - Lx, 0.0, 0.0), scene.size, s1)
    p2 = random_spheres(scene.n_per_cloud, r, (0.5 * scene.gap, 0.0, 0.0), scene.size, s2)
    pos = np.vstack([p1, p2])
    vel = np.zeros_like(pos)
    vel[: scene.n_per_cloud, 0] = scene.speed
    vel[scene.n_per_cloud:, 0] = -scene.speed
    return pos, vel


def run_clouds(scene: CloudsScene, provider: Provider, gamma, seed, progress=None):
    """One clouds run (``progress``: a callback of the simulated time, see ``ParticleSystem.run``).

    Returns
    -------
    dict
        ``summary`` (efficiency at t_efficiency, collisions, mean e_m of the
        first n_first, conservation errors, timings), ``record``
        (CollisionRecord), ``snapshots`` {time: (positions, radii)}.
    """
    pos, vel = initial_state(scene, seed)
    model = CollisionModel.for_material(provider, scene.material, gamma, scene.friction,
                                        friction_load=scene.friction_load, rotation=scene.rotation,
                                        e_m_fixed=scene.e_m_fixed, agglomerate=scene.agglomerate)
    sys_ = ParticleSystem(pos, vel, scene.material.radius, scene.material.density, Domain(), model)
    p0 = sys_.momentum()
    m0 = sys_.total_mass()
    ke0 = sys_.kinetic_energy()
    snaps = {}
    stops = sorted(set(scene.snapshots) | {scene.t_end})
    wall, cpu = time.perf_counter(), time.process_time()
    for ts in stops:
        sys_.run(ts, scene.dt, progress=progress)
        if ts in scene.snapshots:
            a = sys_.alive
            snaps[ts] = (sys_.pos[a].copy(), sys_.radius[a].copy())
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    rec = sys_.record
    pp = rec.particle_mask()
    first = rec.e_m[pp][: scene.n_first]
    p_scale = m0 * scene.speed
    summary = {
        "gamma": float(gamma),
        "provider": provider.name,
        "seed": int(seed),
        "efficiency": rec.efficiency(scene.t_efficiency),
        "collisions_at_t_eff": int(rec.particle_mask(scene.t_efficiency).sum()),
        "agglomerations_at_t_eff": int((rec.agglomerated & rec.particle_mask(scene.t_efficiency)).sum()),
        "collisions": int(pp.sum()),
        "out_of_range": rec.out_of_range_count(),
        "out_of_range_fraction": rec.out_of_range_fraction(),
        "mean_e_m_first": float(first.mean()) if first.size else float("nan"),
        "n_first": int(first.size),
        "mean_vn_first": float(rec.vn[pp][: scene.n_first].mean()) if first.size else float("nan"),
        "particles_end": sys_.n_alive,
        "momentum_error": float(np.linalg.norm(sys_.momentum() - p0) / p_scale),
        "mass_error": float(abs(sys_.total_mass() - m0) / m0),
        "kinetic_energy_ratio": sys_.kinetic_energy() / ke0,
        **energy_budget(rec, ke0, sys_.kinetic_energy()),
        "wall_time": wall,
        "cpu_time": cpu,
        "events": sys_.n_events,
    }
    return {"summary": summary, "record": rec, "snapshots": snaps}
