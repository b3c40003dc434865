"""Scene engine: collision detection against the O(N^2) reference, conservation,
step-size independence, reproducibility (docs/scenes.md, section 6)."""
import numpy as np
import pytest
from hardsphere_reference import angular_momentum, sphere_mass

from cohesive.scenes.clouds import CloudsScene, initial_state, run_clouds
from cohesive.providers import FixedOutcome
from cohesive.scenes.common import Material
from cohesive.scenes.engine import contact_time
from cohesive.scenes.placement import random_spheres
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem
from cohesive.physics.validation import InputError

R = 0.01
RHO = 1000.0
MASS = sphere_mass(R, RHO)


def gas(seed, n=60, L=0.3, speed=0.1, converge=0.0):
    """n spheres in an L-cube, Gaussian velocities (+ converge * (centre - x))."""
    rng = np.random.default_rng(seed)
    pos = random_spheres(n, R, (0.0, 0.0, 0.0), (L, L, L), seed, gap=1e-3)
    vel = rng.normal(0.0, speed, (n, 3)) + converge * (0.5 * L - pos)
    return pos, vel


def box(L=0.3):
    return Domain(lo=(0.0, 0.0, 0.0), hi=(L, L, L), periodic=(True, False, True), walls=((1, "lo"), (1, "hi")))


def pair_of_systems(pos, vel, domain, model, radius=R):
    a = ParticleSystem(pos.copy(), vel.copy(), radius, RHO, domain, model)
    b = ParticleSystem(pos.copy(), vel.copy(), radius, RHO, domain, model)
    return a, b


@pytest.mark.parametrize(
    "seed, domain, model",
    [
        (1, box(), CollisionModel.fixed(0.9, 0.0, friction=0.2, e_wall=0.8, f_wall=0.1)),
        (2, box(), CollisionModel.fixed(1.0, 0.0)),
        # open space, with merges: J_c = 0.9 m* (0.1 m/s) agglomerates the slow half
        (3, Domain(), CollisionModel.fixed(0.9, 0.9 * 0.5 * MASS * 0.1, friction=0.1)),
    ],
)
def test_collision_list_matches_brute_force(seed, domain, model):
    # in open space the gas is sent towards its centre so that it collides
    pos, vel = gas(seed, converge=0.0 if domain.walls else 1.0)
    eng, ref = pair_of_systems(pos, vel, domain, model)
    eng.run(3.0, 0.05)
    ref.run_reference(3.0, 0.05)
    re, rr = eng.record, ref.record
    assert len(re) > 20
    assert len(re) == len(rr)
    np.testing.assert_array_equal(re.i, rr.i)
    np.testing.assert_array_equal(re.j, rr.j)
    np.testing.assert_array_equal(re.agglomerated, rr.agglomerated)
    np.testing.assert_allclose(re.t, rr.t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(eng.pos, ref.pos, rtol=0, atol=1e-12)
    # no missed collision: nothing overlaps at the end
    assert eng.min_gap() > -1e-12


def test_merges_happen_in_the_merge_case():
    pos, vel = gas(3, converge=1.0)
    model = CollisionModel.fixed(0.9, 0.9 * 0.5 * MASS * 0.3)
    s = ParticleSystem(pos, vel, R, RHO, Domain(), model)
    s.run(3.0, 0.05)
    rec = s.record
    assert rec.agglomerated.sum() > 5
    assert s.n_alive == 60 - rec.agglomerated.sum()
    # merged spheres carry the summed volume
    np.testing.assert_allclose((s.radius[s.alive] ** 3).sum(), 60 * R**3, rtol=1e-12)


def test_collision_list_independent_of_step():
    """Exact contact times within a step: the step size only re-bases x0."""
    pos, vel = gas(4)
    model = CollisionModel.fixed(0.95, 0.0, friction=0.1)
    lists = []
    for dt in (0.01, 0.04, 0.12):
        s = ParticleSystem(pos.copy(), vel.copy(), R, RHO, box(), model)
        s.run(1.0, dt)
        lists.append(s.record)
    for rec in lists[1:]:
        assert len(rec) == len(lists[0])
        np.testing.assert_array_equal(rec.i, lists[0].i)
        np.testing.assert_array_equal(rec.j, lists[0].j)
        np.testing.assert_allclose(rec.t, lists[0].t, rtol=0, atol=1e-9)


def test_too_large_step_on_a_periodic_axis_is_refused():
    pos, vel = gas(4)
    s = ParticleSystem(pos, vel, R, RHO, box(), CollisionModel.fixed(0.95, 0.0))
    with pytest.raises(InputError, match="step too large"):
        s.run(1.0, 1.0)


def test_event_cap_stops_at_the_event_without_overlaps():
    pos, vel = gas(6)
    model = CollisionModel.fixed(0.9, 0.0, max_events_per_step=3)
    s = ParticleSystem(pos, vel, R, RHO, box(), model)
    with pytest.raises(RuntimeError, match="event cap"):
        s.run(1.0, 0.1)
    assert len(s.record) >= 3
    assert s.min_gap() > -1e-12


def test_no_doubled_collisions():
    pos, vel = gas(5)
    s = ParticleSystem(pos, vel, R, RHO, box(), CollisionModel.fixed(0.8, 0.0, friction=0.3))
    s.run(3.0, 0.2)
    rec = s.record
    pp = rec.j >= 0
    key = np.stack([rec.i[pp], rec.j[pp]], axis=1)
    t = rec.t[pp]
    # the same pair never collides twice at the same instant
    same = (key[1:] == key[:-1]).all(axis=1) & (np.abs(t[1:] - t[:-1]) < 1e-12)
    assert not same.any()
    assert np.all(np.diff(rec.t) >= 0)
    assert np.all(rec.vn > 0)


def test_contact_time_roots():
    # head-on, gap 1 at closing speed 2: contact at t = 0.5
    assert contact_time(3.0, 0.0, 0.0, -2.0, 0.0, 0.0, 2.0, 0.0, 1.0) == pytest.approx(0.5, rel=1e-15)
    # separating pair: none
    assert contact_time(3.0, 0.0, 0.0, 2.0, 0.0, 0.0, 2.0, 0.0, 1.0) == np.inf
    # contact after the end of the step: none
    assert contact_time(3.0, 0.0, 0.0, -2.0, 0.0, 0.0, 2.0, 0.0, 0.4) == np.inf
    # miss: impact parameter larger than the contact distance
    assert contact_time(3.0, 2.5, 0.0, -2.0, 0.0, 0.0, 2.0, 0.0, 10.0) == np.inf
    # overlapping and approaching: now
    assert contact_time(1.5, 0.0, 0.0, -1.0, 0.0, 0.0, 2.0, 0.3, 1.0) == 0.3
    # overlapping and separating: none
    assert contact_time(1.5, 0.0, 0.0, 1.0, 0.0, 0.0, 2.0, 0.3, 1.0) == np.inf


def small_clouds(n=400, gap=0.05):
    mat = Material()
    return CloudsScene(material=mat, n_per_cloud=n, size=(0.2, 0.15, 0.15), speed=0.05, gap=gap,
                       t_end=6.0, t_efficiency=5.0, snapshots=(3.0,), dt=0.1)


def test_clouds_conserve_momentum_mass_and_angular_momentum():
    sc = small_clouds()
    m_star = 0.5 * sc.material.mass
    # J_c = e_m m* (0.05 m/s): the slower collisions agglomerate
    oc = FixedOutcome(0.9, 0.9 * m_star * 0.05)
    pos, vel = initial_state(sc, 7)
    s = ParticleSystem(pos, vel, sc.material.radius, sc.material.density, Domain(),
                       CollisionModel.for_material(oc, sc.material, 0.37, 0.05))
    p0, M0 = s.momentum(), s.total_mass()
    L0 = angular_momentum(np.zeros(3), *(q[s.alive] for q in (s.pos, s.vel, s.omega, s.radius, s.mass)))
    s.run(sc.t_end, sc.dt)
    rec = s.record
    assert rec.agglomerated.sum() > 10 and (~rec.agglomerated).sum() > 10
    scale = M0 * sc.speed
    assert np.abs(s.momentum() - p0).max() < 1e-13 * scale
    assert abs(s.total_mass() - M0) < 1e-13 * M0
    L_scale = M0 * sc.speed * 0.5
    L1 = angular_momentum(np.zeros(3), *(q[s.alive] for q in (s.pos, s.vel, s.omega, s.radius, s.mass)))
    assert np.abs(L1 - L0).max() < 1e-12 * L_scale


def test_elastic_frictionless_clouds_conserve_kinetic_energy():
    sc = small_clouds()
    oc = FixedOutcome(1.0, 0.0)
    pos, vel = initial_state(sc, 8)
    s = ParticleSystem(pos, vel, sc.material.radius, sc.material.density, Domain(),
                       CollisionModel.for_material(oc, sc.material, 0.0, 0.0))
    ke0 = s.kinetic_energy()
    s.run(sc.t_end, sc.dt)
    assert len(s.record) > 100
    assert abs(s.kinetic_energy() / ke0 - 1.0) < 1e-12
    # and with friction or e_m < 1 energy is lost (the check can fail)
    s2 = ParticleSystem(pos, vel, sc.material.radius, sc.material.density, Domain(),
                        CollisionModel.for_material(FixedOutcome(0.9, 0.0), sc.material, 0.0, 0.05))
    s2.run(sc.t_end, sc.dt)
    assert s2.kinetic_energy() < 0.999 * ke0


def test_seed_reproduces_its_run_exactly():
    sc = small_clouds(n=300)
    oc = FixedOutcome(0.9, 0.9 * 0.5 * sc.material.mass * 0.05)
    a = run_clouds(sc, oc, 0.37, 11)
    b = run_clouds(sc, oc, 0.37, 11)
    c = run_clouds(sc, oc, 0.37, 12)
    for k in ("t", "i", "j", "vn", "e_m", "J_c", "agglomerated", "in_range"):
        np.testing.assert_array_equal(getattr(a["record"], k), getattr(b["record"], k))
    np.testing.assert_array_equal(a["snapshots"][3.0][0], b["snapshots"][3.0][0])
    assert len(c["record"]) != len(a["record"]) or not np.array_equal(c["record"].t, a["record"].t)


def test_placement_is_non_overlapping_inside_and_seeded():
    p = random_spheres(2000, 5e-3, (1.0, 0.0, -1.0), (0.4, 0.3, 0.3), 3)
    q = random_spheres(2000, 5e-3, (1.0, 0.0, -1.0), (0.4, 0.3, 0.3), 3)
    np.testing.assert_array_equal(p, q)
    assert p.min(axis=0)[0] >= 1.005 and p.max(axis=0)[0] <= 1.395
    d = np.sqrt(((p[:, None] - p[None]) ** 2).sum(-1))
    np.fill_diagonal(d, np.inf)
    assert d.min() >= 0.01
