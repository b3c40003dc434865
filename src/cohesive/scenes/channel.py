"""Channel scene (paper Section 8.3, Fig. 14).

Box 0 <= x < Lx (periodic), 0 <= y <= H (no-slip, standard hard-sphere
walls), 0 <= z < Lz (periodic).  The fluid is the 1-D fixed-flow-rate
channel flow u(y, t) of :mod:`cohesive.scenes.fluid`, spun up from rest
for ``spin_up`` seconds; then particles are placed at random (seeded,
non-overlapping) and given the local fluid velocity; drag (Schiller-Naumann)
is the only fluid force, one-way coupled unless ``two_way``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from cohesive.physics.validation import InputError
from cohesive.providers import Provider
from cohesive.scenes.common import Material, energy_budget
from cohesive.scenes.placement import random_spheres
from cohesive.scenes.system import ChannelFluid, CollisionModel, Domain, ParticleSystem

#: particle velocity at insertion (``ChannelScene.insertion``)
INSERTIONS = ("fluid", "rest", "random")


@dataclass(frozen=True)
class ChannelScene:
    """Configuration of the channel scene.

    Attributes
    ----------
    material : Material
    size : 3 floats
        (Lx, H, Lz) [m].
    fluid_density, fluid_viscosity, bulk_velocity : float
        rho_f [kg/m^3], nu [m^2/s], U [m/s].
    n_cells : int
        Fluid grid cells across H.
    two_way : bool
    spin_up, spin_up_dt : float
        Particle-free start-up duration and step [s].
    n_particles : int
    friction : float
        Particle-particle friction [-].
    wall_restitution, wall_friction : float
        Standard hard-sphere walls [-].
    gammas : tuple of float
        Surface energies [J/m^2].
    t_end, dt : float
        Duration after insertion and engine step [s].
    gravity : 3 floats
        Body acceleration [m/s^2] (default none, docs/scenes.md).
    friction_load : int
        ``cohesive.hardsphere.FRICTION_LOADS`` code.
    rotation : bool
        False: no rotational degree of freedom.
    e_m_fixed : float or None
        Constant e_m [-] instead of the provider's e_m(v).
    insertion : {"fluid", "rest", "random"}
        Particle velocity at insertion: the local fluid velocity, zero, or
        the local fluid velocity plus a Gaussian component of standard
        deviation ``insertion_sigma`` [m/s] in each direction.
    insertion_sigma : float
        [m/s], used by ``insertion="random"``.
    agglomerate : str
        ``"merged"`` (default) or ``"rigid"`` (two sticking spheres stay a rigid
        two-sphere body; :class:`cohesive.scenes.system.CollisionModel`).
    """

    material: Material = Material()
    size: tuple = (0.256, 0.64, 0.64)
    fluid_density: float = 1.0
    fluid_viscosity: float = 1e-5
    bulk_velocity: float = 0.015625
    n_cells: int = 128
    two_way: bool = False
    spin_up: float = 2000.0
    spin_up_dt: float = 0.5
    n_particles: int = 2048
    friction: float = 0.05
    wall_restitution: float = 1.0
    wall_friction: float = 0.05
    gammas: tuple = (0.0, 0.0074, 0.0148, 0.0222, 0.0296, 0.037)
    t_end: float = 3000.0
    dt: float = 0.25
    gravity: tuple = (0.0, 0.0, 0.0)
    friction_load: int = 0
    rotation: bool = True
    e_m_fixed: float | None = None
    agglomerate: str = "merged"
    insertion: str = "fluid"
    insertion_sigma: float = 0.0

    def __post_init__(self):
        if self.insertion not in INSERTIONS:
            raise InputError(f"insertion = {self.insertion!r}; allowed: {list(INSERTIONS)}")
        if not self.insertion_sigma >= 0.0:
            raise InputError(f"insertion_sigma = {self.insertion_sigma}; allowed >= 0 [m/s]")
        if self.n_particles < 1:
            raise InputError(f"n_particles = {self.n_particles}; allowed >= 1")
        if not (self.t_end > 0 and self.dt > 0 and self.spin_up >= 0 and self.spin_up_dt > 0):
            raise InputError("need t_end > 0, dt > 0, spin_up >= 0, spin_up_dt > 0 [s]")

    @classmethod
    def from_config(cls, cfg, material):
        fl = cfg.get("fluid", {})
        kw = {}
        for k, f in {"n_particles": int, "friction": float, "wall_restitution": float, "wall_friction": float,
                     "t_end": float, "dt": float, "spin_up": float, "spin_up_dt": float,
                     "friction_load": int, "rotation": bool,
                     "agglomerate": str}.items():
            if k in cfg:
                kw[k] = f(cfg[k])
        for k, key in {"fluid_density": "density", "fluid_viscosity": "viscosity",
                       "bulk_velocity": "bulk_velocity"}.items():
            if key in fl:
                kw[k] = float(fl[key])
        if "n_cells" in fl:
            kw["n_cells"] = int(fl["n_cells"])
        if "two_way" in fl:
            kw["two_way"] = bool(fl["two_way"])
        for k in ("size", "gammas", "gravity"):
            if k in cfg:
                kw[k] = tuple(float(v) for v in cfg[k])
        if cfg.get("e_m_fixed") is not None:
            kw["e_m_fixed"] = float(cfg["e_m_fixed"])
        ins = cfg.get("insertion", {})
        if "mode" in ins:
            kw["insertion"] = str(ins["mode"])
        if "sigma" in ins:
            kw["insertion_sigma"] = float(ins["sigma"])
        return cls(material=material, **kw)

    @property
    def fluid(self):
        Lx, H, Lz = self.size
        return ChannelFluid(H=H, nu=self.fluid_viscosity, rho=self.fluid_density, U_bulk=self.bulk_velocity,
                            Lx=Lx, Lz=Lz, n_cells=self.n_cells, two_way=self.two_way)

    @property
    def domain(self):
        Lx, H, Lz = self.size
        return Domain(lo=(0.0, 0.0, 0.0), hi=(Lx, H, Lz), periodic=(True, False, True),
                      walls=((1, "lo"), (1, "hi")))

    @property
    def reynolds(self):
        """Bulk Reynolds number U H/nu [-]."""
        return self.bulk_velocity * self.size[1] / self.fluid_viscosity

    @property
    def stokes_time(self):
        """Particle relaxation time rho_p d^2/(18 rho_f nu) [s] (Stokes limit)."""
        d = 2 * self.material.radius
        return self.material.density * d * d / (18.0 * self.fluid_density * self.fluid_viscosity)


def spun_up_flow(scene: ChannelScene):
    """Nodal velocity [m/s] after the particle-free spin-up, and the last G [m/s^2]."""
    from cohesive.scenes.fluid import spin_up

    f = scene.fluid
    u = np.zeros(f.n_cells + 1)
    n = int(round(scene.spin_up / scene.spin_up_dt))
    G = spin_up(u, n, scene.spin_up_dt, f.H, f.nu, f.U_bulk) if n > 0 else 0.0
    return u, G


def initial_state(scene: ChannelScene, u, seed):
    """Random non-overlapping positions [m] and insertion velocities [m/s] (``scene.insertion``)."""
    r = scene.material.radius
    pos = random_spheres(scene.n_particles, r, (0.0, 0.0, 0.0), scene.size, np.random.SeedSequence(int(seed)))
    y = scene.fluid.nodes()
    vel = np.zeros_like(pos)
    if scene.insertion != "rest":
        vel[:, 0] = np.interp(pos[:, 1], y, u)
    if scene.insertion == "random":
        # its own stream: the positions stay those of the other modes
        vel += np.random.default_rng([int(seed), 1]).normal(0.0, scene.insertion_sigma, vel.shape)
    return pos, vel


def run_channel(scene: ChannelScene, provider: Provider, gamma, seed, u0=None, progress=None):
    """One channel run: spin-up (or the given u0), insertion, t_end seconds.

    ``progress``: a callback of the simulated time (see ``ParticleSystem.run``).

    Returns
    -------
    dict
        ``summary`` (efficiency, collisions, wall collisions, timings),
        ``record``, ``u`` (final fluid profile), ``u0`` (at insertion).
    """
    if u0 is None:
        u0, _ = spun_up_flow(scene)
    pos, vel = initial_state(scene, u0, seed)
    model = CollisionModel.for_material(provider, scene.material, gamma, scene.friction,
                                        e_wall=scene.wall_restitution, f_wall=scene.wall_friction,
                                        friction_load=scene.friction_load, rotation=scene.rotation,
                                        e_m_fixed=scene.e_m_fixed, agglomerate=scene.agglomerate)
    sys_ = ParticleSystem(pos, vel, scene.material.radius, scene.material.density, scene.domain, model,
                          fluid=scene.fluid, gravity=scene.gravity, u=u0.copy())
    m0 = sys_.total_mass()
    ke0 = sys_.kinetic_energy()
    wall, cpu = time.perf_counter(), time.process_time()
    sys_.run(scene.t_end, scene.dt, progress=progress)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    rec = sys_.record
    pp = rec.particle_mask()
    summary = {
        "gamma": float(gamma),
        "provider": provider.name,
        "seed": int(seed),
        "efficiency": rec.efficiency(),
        "collisions": int(pp.sum()),
        "out_of_range": rec.out_of_range_count(),
        "out_of_range_fraction": rec.out_of_range_fraction(),
        "agglomerations": int(rec.agglomerated[pp].sum()),
        "wall_collisions": int((rec.j < 0).sum()),
        "mean_vn": float(rec.vn[pp].mean()) if pp.any() else float("nan"),
        "particles_end": sys_.n_alive,
        "mass_error": float(abs(sys_.total_mass() - m0) / m0),
        **energy_budget(rec, ke0, sys_.kinetic_energy()),
        "wall_time": wall,
        "cpu_time": cpu,
        "events": sys_.n_events,
    }
    return {"summary": summary, "record": rec, "u": sys_.u.copy(), "u0": u0}
