"""Python API of the scene engine: frozen descriptions in, arrays out.

>>> sys = ParticleSystem(pos, vel, radius, density, domain, model)
>>> sys.run(t_end=28.0, dt=0.1)
>>> rec = sys.record          # CollisionRecord of every collision so far

The kernels are in :mod:`cohesive.scenes.engine`; see docs/scenes.md.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from cohesive.closures import ClosureRangeError, ClosureRangeWarning
from cohesive.physics.properties import sphere_mass
from cohesive.physics.validation import InputError, check_nonnegative, check_positive
from cohesive.providers import FixedOutcome, Provider
from cohesive.scenes import engine
from cohesive.scenes.fluid import spin_up
from cohesive.scenes.record import CollisionRecord


@dataclass(frozen=True)
class Domain:
    """Box, periodic axes and walls.

    Attributes
    ----------
    lo, hi : tuple of 3 floats
        Box bounds [m]; -inf / +inf along open axes (no wall, not periodic).
    periodic : tuple of 3 bools
        Periodic axes (need finite bounds).
    walls : tuple of (axis, side) pairs
        Flat walls at lo[axis] (side "lo") or hi[axis] (side "hi").
    """

    lo: tuple = (-np.inf, -np.inf, -np.inf)
    hi: tuple = (np.inf, np.inf, np.inf)
    periodic: tuple = (False, False, False)
    walls: tuple = ()

    def __post_init__(self):
        for ax in range(3):
            if self.periodic[ax] and not (np.isfinite(self.lo[ax]) and np.isfinite(self.hi[ax])):
                raise InputError(f"periodic axis {ax} needs finite lo, hi; got {self.lo[ax]}, {self.hi[ax]}")
            if not self.hi[ax] > self.lo[ax]:
                raise InputError(f"hi[{ax}] = {self.hi[ax]} must exceed lo[{ax}] = {self.lo[ax]}")
        for axis, side in self.walls:
            if side not in ("lo", "hi"):
                raise InputError(f"wall side {side!r}; allowed: 'lo', 'hi'")
            bound = self.lo[axis] if side == "lo" else self.hi[axis]
            if not np.isfinite(bound) or self.periodic[axis]:
                raise InputError(f"wall on axis {axis} needs a finite, non-periodic bound")

    def arrays(self):
        """(lo, hi, periodic, walls) as kernel arrays."""
        lo = np.array(self.lo, dtype=float)
        hi = np.array(self.hi, dtype=float)
        per = np.array([1 if p else 0 for p in self.periodic], dtype=np.int64)
        walls = np.array(
            [[ax, lo[ax] if s == "lo" else hi[ax], 1.0 if s == "lo" else -1.0] for ax, s in self.walls],
            dtype=float,
        ).reshape(-1, 3)
        return lo, hi, per, walls


#: agglomerate models of :class:`CollisionModel`
AGGLOMERATES = ("merged", "rigid")


@dataclass(frozen=True)
class CollisionModel:
    """Particle-particle and particle-wall collision model.

    Attributes
    ----------
    provider : cohesive.providers.Provider
        The particle-particle collision outcome (its ``on_out_of_range``:
        ``error`` stops a run at the first collision outside the fitted
        region, ``warn`` warns after the run, ``ignore`` only records).
    E_eff : float
        E* of a particle pair of the (single) material [Pa].
    gamma : float
        Surface energy per surface [J/m^2].
    A : float
        Viscoelastic dissipation constant [s].
    friction : float
        Particle-particle Coulomb friction coefficient [-].
    e_wall, f_wall : float
        Restitution [-] and friction [-] of the standard hard-sphere walls.
    friction_load : int
        :data:`cohesive.hardsphere.FRICTION_LOADS` code (0 "net").
    max_events_per_step : int
        Safety cap on events within one step (inelastic collapse guard).
    rotation : bool
        False: no rotational degree of freedom (no tangential impulse at
        particle or wall contacts, merged agglomerates do not spin).
    e_m_fixed : float or None
        A constant e_m [-] used instead of the provider's at particle
        contacts (the provider still gives J_c); None: the provider's e_m(v).
    agglomerate : str
        ``"merged"``: a sticking pair becomes one sphere of the summed volume
        (the paper's model); ``"rigid"``: two sticking spheres stay a rigid
        two-sphere body (exact free rotation, contacts on its spheres; an
        agglomeration involving such a body is merged into one sphere).
        ``"rigid"`` needs rotation.
    """

    provider: Provider
    E_eff: float = 1.0
    gamma: float = 0.0
    A: float = 0.0
    friction: float = 0.0
    e_wall: float = 1.0
    f_wall: float = 0.0
    friction_load: int = 0
    max_events_per_step: int = 10_000_000
    rotation: bool = True
    e_m_fixed: float | None = None
    agglomerate: str = "merged"

    def __post_init__(self):
        check_positive("E_eff", self.E_eff)
        check_nonnegative("gamma", self.gamma)
        check_nonnegative("A", self.A)
        check_nonnegative("friction", self.friction)
        check_nonnegative("f_wall", self.f_wall)
        if not 0.0 <= self.e_wall <= 1.0:
            raise InputError(f"e_wall = {self.e_wall}; allowed 0 <= e_wall <= 1")
        if self.e_m_fixed is not None and not 0.0 <= self.e_m_fixed <= 1.0:
            raise InputError(f"e_m_fixed = {self.e_m_fixed}; allowed 0 <= e_m_fixed <= 1 or None")
        if self.agglomerate not in AGGLOMERATES:
            raise InputError(f"agglomerate = {self.agglomerate!r}; allowed: {', '.join(AGGLOMERATES)}")
        if self.agglomerate == "rigid" and not self.rotation:
            raise InputError("agglomerate = 'rigid' needs rotation (a two-sphere body without rotation is not a rigid body)")
        if not isinstance(self.provider, Provider):
            raise InputError(f"provider = {self.provider!r} is not a cohesive.providers provider")

    @classmethod
    def fixed(cls, e_m, J_c=0.0, **kw):
        """Constant e_m [-] and J_c [kg m/s] at every contact."""
        return cls(provider=FixedOutcome(e_m, J_c, name="fixed"), **kw)

    @classmethod
    def for_material(cls, provider, material, gamma, friction, e_wall=1.0, f_wall=0.0, friction_load=0,
                     rotation=True, e_m_fixed=None, agglomerate="merged"):
        """The model of ``provider`` for a scene material (E*, A) and gamma [J/m^2]."""
        return cls(provider=provider, E_eff=material.E_eff, gamma=float(gamma), A=material.A,
                   friction=float(friction), e_wall=float(e_wall), f_wall=float(f_wall),
                   friction_load=int(friction_load), rotation=bool(rotation),
                   e_m_fixed=None if e_m_fixed is None else float(e_m_fixed), agglomerate=str(agglomerate))

    def arrays(self, gravity=(0.0, 0.0, 0.0)):
        """(matf, mati, iparams, fparams) of :func:`cohesive.scenes.engine.advance`."""
        matf = np.zeros(engine.N_MATF)
        matf[engine.MF_ESTAR] = self.E_eff
        matf[engine.MF_GAMMA] = self.gamma
        matf[engine.MF_A] = self.A
        matf[engine.MF_F] = self.friction
        matf[engine.MF_EWALL] = self.e_wall
        matf[engine.MF_FWALL] = self.f_wall
        matf[engine.MF_GX:engine.MF_GZ + 1] = gravity
        mati = np.zeros(engine.N_MATI, dtype=np.int64)
        kind, ip, fp = self.provider.kernel_arrays()
        mati[engine.MI_KIND] = kind
        mati[engine.MI_FLOAD] = self.friction_load
        mati[engine.MI_MAXEV] = self.max_events_per_step
        mati[engine.MI_REFUSE] = 1 if self.provider.on_out_of_range == "error" else 0
        mati[engine.MI_NOROT] = 0 if self.rotation else 1
        mati[engine.MI_RIGID] = 1 if self.agglomerate == "rigid" else 0
        if self.e_m_fixed is not None:
            mati[engine.MI_EMFIX] = 1
            matf[engine.MF_EMFIX] = self.e_m_fixed
        # numba needs non-empty arrays of a fixed dtype
        ip = np.asarray(ip, dtype=np.int64) if len(ip) else np.zeros(1, dtype=np.int64)
        fp = np.asarray(fp, dtype=np.float64) if len(fp) else np.zeros(1)
        return matf, mati, ip, fp


@dataclass(frozen=True)
class ChannelFluid:
    """1-D fixed-flow-rate channel flow along x between walls normal to y.

    Attributes
    ----------
    H : float
        Height (wall distance) [m].
    nu : float
        Kinematic viscosity [m^2/s].
    rho : float
        Density [kg/m^3].
    U_bulk : float
        Bulk velocity held fixed [m/s].
    Lx, Lz : float
        Periodic lengths [m] (for the two-way source per unit volume).
    n_cells : int
        Grid cells across the height.
    two_way : bool
        Feed the plane-averaged drag back into the flow.
    """

    H: float
    nu: float
    rho: float
    U_bulk: float
    Lx: float
    Lz: float
    n_cells: int = 128
    two_way: bool = False

    def __post_init__(self):
        for name in ("H", "nu", "rho", "Lx", "Lz"):
            check_positive(name, getattr(self, name))
        check_nonnegative("U_bulk", self.U_bulk)
        if self.n_cells < 4:
            raise InputError(f"n_cells = {self.n_cells}; allowed >= 4")

    def array(self):
        fl = np.zeros(engine.N_FLUID)
        fl[engine.FL_ON] = 1.0
        fl[engine.FL_H] = self.H
        fl[engine.FL_NU] = self.nu
        fl[engine.FL_RHO] = self.rho
        fl[engine.FL_UBULK] = self.U_bulk
        fl[engine.FL_TWOWAY] = 1.0 if self.two_way else 0.0
        fl[engine.FL_LX] = self.Lx
        fl[engine.FL_LZ] = self.Lz
        return fl

    def nodes(self):
        """Node positions y_k [m]."""
        return np.linspace(0.0, self.H, self.n_cells + 1)




@dataclass
class ParticleSystem:
    """Mutable particle state advanced by the engine.

    Parameters
    ----------
    pos, vel : array_like, shape (N, 3)
        Positions [m] and velocities [m/s].
    radius : array_like, shape (N,) or float
        Radii [m].
    density : float
        Particle density [kg/m^3] (one material).
    domain : Domain
    model : CollisionModel
    fluid : ChannelFluid or None
    gravity : 3 floats
        Body acceleration [m/s^2].
    omega : array_like, shape (N, 3), optional
        Angular velocities [rad/s] (default zero).
    """

    pos: np.ndarray
    vel: np.ndarray
    radius: np.ndarray
    density: float
    domain: Domain
    model: CollisionModel
    fluid: ChannelFluid | None = None
    gravity: tuple = (0.0, 0.0, 0.0)
    omega: np.ndarray | None = None
    t: float = 0.0
    u: np.ndarray | None = None
    n_events: int = 0
    _rec: list = field(default_factory=list, repr=False)

    def __post_init__(self):
        self.pos = np.array(self.pos, dtype=float).reshape(-1, 3)
        n = self.pos.shape[0]
        self.vel = np.array(self.vel, dtype=float).reshape(n, 3)
        self.radius = np.broadcast_to(np.asarray(self.radius, dtype=float), (n,)).copy()
        if not np.all(self.radius > 0):
            raise InputError("radius must be > 0 [m]")
        check_positive("density", self.density)
        self.omega = np.zeros((n, 3)) if self.omega is None else np.array(self.omega, dtype=float).reshape(n, 3)
        self.mass = sphere_mass(self.radius, self.density)
        self.alive = np.ones(n, dtype=bool)
        self.cnt = np.zeros(n, dtype=np.int64)
        self.bdy = np.zeros((n, engine.N_BD))
        lo, hi, per, walls = self.domain.arrays()
        self._dom = (lo, hi, per, walls)
        self._mod = self.model.arrays(self.gravity)
        if self.fluid is not None:
            self._fl = self.fluid.array()
            if self.u is None:
                self.u = np.zeros(self.fluid.n_cells + 1)
        else:
            self._fl = np.zeros(engine.N_FLUID)
            self.u = np.zeros(2)
        self._rec_f = np.empty((1024, engine.N_RF))
        self._rec_i = np.empty((1024, engine.N_RI), dtype=np.int64)
        self._n_rec = 0
        self.status = engine.STATUS_OK

    # ------------------------------------------------------------------
    def spin_up_fluid(self, duration, dt):
        """Advance the particle-free fluid from its current state by duration [s]."""
        if self.fluid is None:
            raise InputError("spin_up_fluid needs a fluid")
        n = int(round(duration / dt))
        f = self.fluid
        return spin_up(self.u, n, dt, f.H, f.nu, f.U_bulk)

    def run(self, t_end, dt, progress=None):
        """Advance to t_end [s] with steps of (at most) dt [s].

        The number of steps is ceil((t_end - t)/dt - 1e-9); the step used is
        (t_end - t)/steps, so t_end is reached exactly.

        ``progress``, if given, is called with the time reached [s] after
        every block of about 1 % of the steps (the engine then runs block by
        block: the same steps and states; a recorded collision time may
        differ in the last bit, as the block's start time is rounded).
        """
        check_positive("dt", dt)
        span = t_end - self.t
        if span <= 0:
            return
        nsteps = max(1, int(np.ceil(span / dt - 1e-9)))
        h = span / nsteps
        block = nsteps if progress is None else max(1, -(-nsteps // 100))
        t0 = self.t
        n0 = self._n_rec
        done = 0
        while done < nsteps:
            k = min(block, nsteps - done)
            self._advance(t0 + done * h, h, k)
            done += k
            if self.status != engine.STATUS_OK:
                break
            if progress is not None:
                progress(t0 + done * h)
        self.t = t_end
        self._raise_status(t_end)
        self._warn_range(n0)

    def _advance(self, t0, h, nsteps):
        lo, hi, per, walls = self._dom
        matf, mati, ip, fp = self._mod
        with engine.engine_threads(self.pos.shape[0]):
            out = engine.advance(
                self.pos, self.vel, self.omega, self.radius, self.mass, self.alive, self.cnt, self.bdy,
                lo, hi, per, walls, matf, mati, ip, fp, self.u, self._fl,
                t0, h, nsteps, self._rec_f, self._rec_i, self._n_rec,
            )
        self._rec_f, self._rec_i, self._n_rec, self.status, nev = out
        self.n_events += int(nev)

    def _warn_range(self, n0):
        """ClosureRangeWarning for the collisions since row n0 outside the fitted region (policy "warn")."""
        if self.model.provider.on_out_of_range != "warn":
            return
        ri = self._rec_i[n0:self._n_rec]
        pp = ri[:, engine.RI_J] >= 0
        bad = int((ri[pp, engine.RI_INRANGE] == 0).sum())
        if bad:
            warnings.warn(f"provider {self.model.provider.name!r}: {bad} of {int(pp.sum())} collisions up to "
                          f"t = {self.t:g} s outside its closures' fitted region", ClosureRangeWarning, stacklevel=3)

    def _raise_status(self, t_end):
        if self.status == engine.STATUS_EVENT_CAP:
            raise RuntimeError(f"event cap exceeded in a step before t = {t_end} s (inelastic collapse?)")
        if self.status == engine.STATUS_STEP_TOO_LARGE:
            raise InputError(f"step too large before t = {t_end} s: need 2 r_max + 2 v_max dt < L/2 "
                             "along every periodic axis")
        if self.status == engine.STATUS_PROVIDER_FAILED:
            raise RuntimeError(f"the collision provider failed (NaN outcome) in a step before t = {t_end} s")
        if self.status == engine.STATUS_OUT_OF_RANGE:
            raise ClosureRangeError(f"provider {self.model.provider.name!r} (on_out_of_range: error): a collision "
                                    f"in a step before t = {t_end} s lies outside its closures' fitted region")

    def run_reference(self, t_end, dt):
        """Advance with the O(N^2) brute-force reference (no fluid, no gravity)."""
        if self.fluid is not None or any(self.gravity):
            raise InputError("the reference has no fluid and no body force")
        span = t_end - self.t
        nsteps = max(1, int(np.ceil(span / dt - 1e-9)))
        h = span / nsteps
        lo, hi, per, walls = self._dom
        matf, mati, ip, fp = self._mod
        out = engine.advance_reference(
            self.pos, self.vel, self.omega, self.radius, self.mass, self.alive, self.bdy,
            lo, hi, per, walls, matf, mati, ip, fp,
            self.t, h, nsteps, self._rec_f, self._rec_i, self._n_rec,
        )
        self._rec_f, self._rec_i, self._n_rec, self.status = out
        self.t = t_end
        self._raise_status(t_end)

    # ------------------------------------------------------------------
    @property
    def record(self) -> CollisionRecord:
        return CollisionRecord.from_arrays(self._rec_f, self._rec_i, self._n_rec)

    @property
    def n_alive(self):
        return int(self.alive.sum())

    def momentum(self):
        """Total linear momentum [kg m/s] of the live particles."""
        a = self.alive
        return (self.mass[a, None] * self.vel[a]).sum(axis=0)

    def total_mass(self):
        return float(self.mass[self.alive].sum())

    @property
    def pair_bodies(self):
        """Boolean mask of the slots that are rigid two-sphere bodies (``agglomerate = 'rigid'``)."""
        return self.alive & (self.bdy[:, engine.BD_KIND] == engine.BODY_PAIR)

    def kinetic_energy(self):
        """Translational + rotational kinetic energy [J] (a two-sphere body's rotation: (1/2) w.L)."""
        a = self.alive
        body = self.pair_bodies
        sph = a & ~body
        m = self.mass[a]
        I = 0.4 * self.mass[sph] * self.radius[sph] ** 2
        L = self.bdy[body, engine.BD_L:engine.BD_L + 3]
        return float(0.5 * (m * (self.vel[a] ** 2).sum(axis=1)).sum() + 0.5 * (I * (self.omega[sph] ** 2).sum(axis=1)).sum()
                     + 0.5 * (self.omega[body] * L).sum())

    def spheres(self):
        """Centres [m] (k, 3), radii [m] (k,) and slot (k,) of every live sphere, the two
        spheres of a rigid two-sphere body included."""
        a = self.alive & ~self.pair_bodies
        body = np.flatnonzero(self.pair_bodies)
        b = self.bdy[body]
        axis = b[:, engine.BD_AX:engine.BD_AX + 3]
        x = np.concatenate([self.pos[a], self.pos[body] - b[:, [engine.BD_D1]] * axis,
                            self.pos[body] + b[:, [engine.BD_D2]] * axis])
        r = np.concatenate([self.radius[a], b[:, engine.BD_R1], b[:, engine.BD_R2]])
        slot = np.concatenate([np.flatnonzero(a), body, body])
        return x, r, slot

    def min_gap(self):
        """Smallest surface gap [m] between live spheres of different slots (O(N^2); for tests)."""
        x, r, slot = self.spheres()
        d = x[:, None, :] - x[None, :, :]
        lo, hi, per, _ = self._dom
        for ax in range(3):
            if per[ax]:
                L = hi[ax] - lo[ax]
                d[..., ax] -= L * np.rint(d[..., ax] / L)
        dist = np.sqrt((d**2).sum(axis=-1))
        g = dist - (r[:, None] + r[None, :])
        g[slot[:, None] == slot[None, :]] = np.inf
        return float(g.min()) if g.size else float("inf")
