"""Rigid two-sphere agglomerates (``agglomerate = 'rigid'``): the body-contact impulse, the
free rotation, the contact times and the engine against its brute-force reference."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from cohesive.hardsphere import collide_pair_kernel
from cohesive.hardsphere.rigid import (
    axial_inverse_inertia, collide_bodies_kernel, contact_matrix, rotate_about, sphere_inverse_inertia,
)
from cohesive.physics.validation import InputError
from cohesive.scenes import engine
from cohesive.scenes.system import ChannelFluid, CollisionModel, Domain, ParticleSystem

R = 0.005
RHO = 1000.0


def _random_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


@pytest.mark.parametrize("fload", [0, 1, 2])
def test_body_impulse_of_two_spheres_is_the_sphere_operator(fload):
    """For two spheres K = (1/m*)(nn + 7/2 (1 - nn)): the body operator must give collide_pair_kernel's result."""
    rng = np.random.default_rng(fload)
    for _ in range(200):
        r1, r2 = rng.uniform(0.5, 2.0, 2) * R
        m1, m2 = rng.uniform(0.2, 5.0, 2) * 1e-3
        n = _random_unit(rng)
        x1 = np.zeros(3)
        x2 = (r1 + r2) * n
        v1, v2, w1, w2 = (rng.normal(size=3) * s for s in (0.1, 0.1, 20.0, 20.0))
        v1 += 0.3 * n  # approaching
        e_m = rng.uniform(0, 1)
        f = rng.choice([0.0, 0.05, 0.5, 5.0])
        m_eff = m1 * m2 / (m1 + m2)
        J_c = rng.uniform(0, 0.9) * e_m * m_eff * np.dot(v1 - v2, n)
        v1s, w1s, v2s, w2s, regime_s = collide_pair_kernel(x1, v1, w1, r1, m1, x2, v2, w2, r2, m2, e_m, f, J_c, fload)
        rho1, rho2 = r1 * n, -r2 * n
        K = contact_matrix(rho1, m1, sphere_inverse_inertia(m1, r1), rho2, m2, sphere_inverse_inertia(m2, r2))
        g0 = (v1 + np.cross(w1, rho1)) - (v2 + np.cross(w2, rho2))
        J, m_n, regime = collide_bodies_kernel(n, g0, K, e_m, f, J_c, fload)
        assert regime == regime_s
        assert m_n == pytest.approx(m_eff, rel=1e-13)
        scale = m1 * np.linalg.norm(v1 - v2) + m1 * r1 * np.linalg.norm(w1)
        np.testing.assert_allclose(v1 + J / m1, v1s, atol=1e-12 * scale / m1)
        np.testing.assert_allclose(w1 + np.cross(rho1, J) / (0.4 * m1 * r1 ** 2), w1s, atol=1e-12 * scale / (m1 * r1))
        np.testing.assert_allclose(v2 - J / m2, v2s, atol=1e-12 * scale / m2)


def _random_body(rng):
    """Mass [kg], inverse inertia of a random two-sphere-like axisymmetric body, lever arm [m]."""
    m = rng.uniform(0.5, 3.0) * 1e-3
    I_par = 0.4 * m * R ** 2 * rng.uniform(0.5, 1.5)
    I_perp = I_par + m * R ** 2 * rng.uniform(0.1, 2.0)
    return m, axial_inverse_inertia(_random_unit(rng), I_perp, I_par), _random_unit(rng) * rng.uniform(0.5, 2.0) * R


def test_body_impulse_conserves_momenta_and_never_adds_energy():
    rng = np.random.default_rng(7)
    for _ in range(500):
        (m1, W1, rho1), (m2, W2, rho2) = _random_body(rng), _random_body(rng)
        n = _random_unit(rng)
        v1, v2, w1, w2 = (rng.normal(size=3) * s for s in (0.1, 0.1, 20.0, 20.0))
        K = contact_matrix(rho1, m1, W1, rho2, m2, W2)
        g0 = (v1 + np.cross(w1, rho1)) - (v2 + np.cross(w2, rho2))
        if np.dot(n, g0) <= 0:
            v1 = v1 + (0.1 - np.dot(n, g0)) * n
            g0 = (v1 + np.cross(w1, rho1)) - (v2 + np.cross(w2, rho2))
        u = np.dot(n, g0)
        m_n = 1.0 / (n @ K @ n)
        e_m = rng.uniform(0, 1)
        J_c = rng.uniform(0, 0.99) * e_m * m_n * u
        J, m_n2, regime = collide_bodies_kernel(n, g0, K, e_m, rng.choice([0.0, 0.1, 1.0, 10.0]), J_c, 0)
        assert regime != 2
        I1, I2 = np.linalg.inv(W1), np.linalg.inv(W2)
        ke = lambda m, v, I, w: 0.5 * m * v @ v + 0.5 * w @ I @ w  # noqa: E731
        w1n = w1 + W1 @ np.cross(rho1, J)
        w2n = w2 - W2 @ np.cross(rho2, J)
        before = ke(m1, v1, I1, w1) + ke(m2, v2, I2, w2)
        after = ke(m1, v1 + J / m1, I1, w1n) + ke(m2, v2 - J / m2, I2, w2n)
        assert after <= before * (1 + 1e-12)
        # angular momentum about the contact point c (bodies at c - rho_i) is kept
        L = lambda m, rho, v, I, w: -m * np.cross(rho, v) + I @ w  # noqa: E731
        L0 = L(m1, rho1, v1, I1, w1) + L(m2, rho2, v2, I2, w2)
        L1 = L(m1, rho1, v1 + J / m1, I1, w1n) + L(m2, rho2, v2 - J / m2, I2, w2n)
        np.testing.assert_allclose(L1, L0, atol=1e-12 * np.abs(L0).max() + 1e-20)
        # the normal velocity change is the one of N (the law acts on the normal impulse)
        assert -np.dot(J, n) == pytest.approx((1 + e_m) * m_n * u - J_c, rel=1e-12)


def test_free_rotation_of_a_two_sphere_body_against_solve_ivp():
    """da/dt = w x a with w = I(a)^-1 L (torque-free), integrated independently, against the closed form."""
    rng = np.random.default_rng(2)
    a0 = _random_unit(rng)
    L = rng.normal(size=3) * 1e-7
    I_par, I_perp = 2.0e-9, 1.3e-8

    def rhs(t, a):
        w = axial_inverse_inertia(a / np.linalg.norm(a), I_perp, I_par) @ L
        return np.cross(w, a)

    T = 3.0
    sol = solve_ivp(rhs, (0, T), a0, rtol=1e-12, atol=1e-14, dense_output=True)
    k = L / np.linalg.norm(L)
    for t in np.linspace(0, T, 7):
        np.testing.assert_allclose(rotate_about(a0, k, np.linalg.norm(L) / I_perp * t), sol.sol(t), atol=1e-9)


def _dumbbell_and_sphere(b_offset):
    """A spinning two-sphere body at the origin (formed by a sticking collision) and a sphere coming at it."""
    pos = [[0.0, 0.0, 0.0], [2.02 * R, 0.4 * R, 0.0]]
    vel = [[0.02, 0.0, 0.0], [-0.02, 0.0, 0.0]]
    model = CollisionModel.fixed(0.6, J_c=1.0, friction=0.2, agglomerate="rigid")
    s = ParticleSystem(pos + [[0.06, b_offset, 0.001]], vel + [[-0.01, 0.0, 0.0]], R, RHO, Domain(), model)
    s.run(0.05, 0.01)  # the first pair sticks into a body
    assert s.pair_bodies[0] and not s.alive[1]
    return s


def _numpy_gap(s, t):
    """Smallest surface gap [m] between the body's spheres and sphere 2 at time t after now (numpy)."""
    row = s.bdy[0]
    L = row[engine.BD_L:engine.BD_L + 3]
    k = L / np.linalg.norm(L)
    a0 = row[engine.BD_AX:engine.BD_AX + 3]
    ang = np.linalg.norm(L) / row[engine.BD_IPERP] * t
    a = a0 * np.cos(ang) + np.cross(k, a0) * np.sin(ang) + k * (k @ a0) * (1 - np.cos(ang))
    X = s.pos[0] + s.vel[0] * t
    y = s.pos[2] + s.vel[2] * t
    c = [X - row[engine.BD_D1] * a, X + row[engine.BD_D2] * a]
    return min(np.linalg.norm(ci - y) - 2 * R for ci in c)


@pytest.mark.parametrize("b_offset", [0.0, 0.6 * R, 1.5 * R])
def test_contact_time_with_a_spinning_body_is_the_first_root_of_the_gap(b_offset):
    s = _dumbbell_and_sphere(b_offset)
    t_now = s.t
    ts = np.linspace(0, 10.0, 200001)
    gaps = np.array([_numpy_gap(s, t) for t in ts])
    hit = np.flatnonzero(gaps <= 0)
    assert hit.size, "the test geometry must produce a contact"
    t_ref = brentq(lambda t: _numpy_gap(s, t), ts[hit[0] - 1], ts[hit[0]], xtol=1e-15)
    n0 = len(s.record.t)
    s.run(t_now + 10.0, 0.01)
    t_eng = s.record.t[n0] - t_now
    # the contact is declared at a gap <= 1e-10 (r_k + r_l) of an approach at >= ~1e-3 m/s
    assert t_eng == pytest.approx(t_ref, abs=1e-9)
    # a sphere m on a body 2m: m_n <= 2m/3 (the translational m*), below it off the line of the centres
    assert s.record.m_eff[n0] <= 2.0 / 3.0 * s.mass[2] * (1 + 1e-12)


def _cloud(n=60, seed=3):
    rng = np.random.default_rng(seed)
    pos = []
    while len(pos) < n:
        x = rng.uniform(-0.05, 0.05, 3)
        if all(np.linalg.norm(x - p) > 2.2 * R for p in pos):
            pos.append(x)
    pos = np.array(pos)
    return pos, -0.5 * pos + rng.normal(0, 0.01, (n, 3))


def _angular_momentum(s):
    a, body = s.alive, s.pair_bodies
    sph = a & ~body
    L = (s.mass[a, None] * np.cross(s.pos[a], s.vel[a])).sum(0)
    L += (0.4 * s.mass[sph, None] * s.radius[sph, None] ** 2 * s.omega[sph]).sum(0)
    return L + s.bdy[body, engine.BD_L:engine.BD_L + 3].sum(0)


@pytest.mark.parametrize("J_c", [3e-6, 1.0])
def test_cloud_with_rigid_bodies_matches_the_brute_force_reference_and_conserves(J_c):
    pos, vel = _cloud()
    model = CollisionModel.fixed(0.6, J_c=J_c, friction=0.3, agglomerate="rigid")
    s = ParticleSystem(pos, vel, R, RHO, Domain(), model)
    ref = ParticleSystem(pos, vel, R, RHO, Domain(), model)
    P0, L0, E0 = s.momentum(), _angular_momentum(s), s.kinetic_energy()
    s.run(2.0, 0.01)
    ref.run_reference(2.0, 0.01)
    rec, rr = s.record, ref.record
    assert rec.agglomerated.sum() > 5
    assert s.pair_bodies.sum() >= 2 and (rec.m_eff < 0.99 * rec.m_eff.max()).any()  # body contacts happened
    np.testing.assert_array_equal(rec.i, rr.i)
    np.testing.assert_array_equal(rec.j, rr.j)
    np.testing.assert_array_equal(rec.agglomerated, rr.agglomerated)
    # contact times by conservative advancement: to its gap tolerance, not bitwise
    np.testing.assert_allclose(rec.t, rr.t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(s.pos[s.alive], ref.pos[ref.alive], atol=1e-9)
    np.testing.assert_allclose(s.momentum(), P0, atol=1e-13 * np.abs(P0).max())
    np.testing.assert_allclose(_angular_momentum(s), L0, atol=1e-12 * np.abs(L0).max())
    assert s.kinetic_energy() - E0 == pytest.approx((rec.dKE + rec.dKE_merge).sum(), rel=1e-9)
    assert (rec.dKE <= 1e-18).all()


def test_no_sphere_passes_through_a_body():
    """Scan the state finely: no sphere of the original size overlaps one of a two-sphere body.

    (Merged spheres are left out: one grown into a neighbour overlaps it by
    construction, also when it later joins a body.)"""
    pos, vel = _cloud()
    s = ParticleSystem(pos, vel, R, RHO, Domain(), CollisionModel.fixed(0.6, J_c=3e-6, friction=0.3, agglomerate="rigid"))
    worst = np.inf
    for k in range(300):
        s.run((k + 1) * 0.005, 0.01)
        x, r, slot = s.spheres()
        body = s.pair_bodies[slot]
        orig = r < 1.01 * R
        d = np.linalg.norm(x[:, None] - x[None], axis=-1) - (r[:, None] + r[None])
        mask = (body[:, None] & orig[:, None] & orig[None]) & (slot[:, None] != slot[None])
        if mask.any():
            worst = min(worst, d[mask].min())
    assert s.pair_bodies.sum() >= 2
    assert worst > -1e-9 * R


def test_rigid_model_input_checks():
    with pytest.raises(InputError, match="agglomerate = 'glued'"):
        CollisionModel.fixed(0.5, agglomerate="glued")
    with pytest.raises(InputError, match="needs rotation"):
        CollisionModel.fixed(0.5, agglomerate="rigid", rotation=False)


def _walled_box(n=40, seed=5):
    """Spheres in a 0.08 m box with walls normal to y and z, periodic in x."""
    rng = np.random.default_rng(seed)
    pos = []
    while len(pos) < n:
        x = rng.uniform(0.006, 0.074, 3)
        if all(np.linalg.norm(x - p) > 2.2 * R for p in pos):
            pos.append(x)
    dom = Domain(lo=(0.0, 0.0, 0.0), hi=(0.08, 0.08, 0.08), periodic=(True, False, False),
                 walls=((1, "lo"), (1, "hi"), (2, "lo"), (2, "hi")))
    return np.array(pos), rng.normal(0, 0.03, (n, 3)), dom


def test_walled_box_with_rigid_bodies_matches_the_reference_and_keeps_the_energy_books():
    pos, vel, dom = _walled_box()
    model = CollisionModel.fixed(0.7, J_c=4e-6, friction=0.3, e_wall=0.8, f_wall=0.2, agglomerate="rigid")
    s = ParticleSystem(pos, vel, R, RHO, dom, model)
    ref = ParticleSystem(pos, vel, R, RHO, dom, model)
    E0 = s.kinetic_energy()
    s.run(3.0, 0.02)
    ref.run_reference(3.0, 0.02)
    rec, rr = s.record, ref.record
    wall = rec.j < 0
    body_wall = wall & (rec.m_eff < 0.999 * s.mass.max())
    assert s.pair_bodies.sum() >= 2 and body_wall.sum() >= 3  # bodies formed and hit the walls
    np.testing.assert_array_equal(rec.i, rr.i)
    np.testing.assert_array_equal(rec.j, rr.j)
    np.testing.assert_allclose(rec.t, rr.t, rtol=0, atol=1e-9)
    assert s.kinetic_energy() - E0 == pytest.approx((rec.dKE + rec.dKE_merge).sum(), rel=1e-9)
    assert (rec.dKE <= 1e-18).all()
    # no sphere of a body is ever beyond a wall
    x, r, slot = s.spheres()
    for ax in (1, 2):
        assert (x[:, ax] - r >= -1e-9 * R).all() and (x[:, ax] + r <= 0.08 + 1e-9 * R).all()


def test_wall_contact_time_of_a_spinning_body_is_the_first_root():
    """A spinning body drifting to the wall z = 0: its first sphere-wall contact against a fine scan and brentq."""
    dom = Domain(lo=(-1.0, -1.0, 0.0), hi=(1.0, 1.0, 1.0), walls=((2, "lo"),))
    model = CollisionModel.fixed(0.6, J_c=1.0, friction=0.2, agglomerate="rigid")
    s = ParticleSystem([[0.0, 0.0, 0.05], [0.0102, 0.004, 0.05]], [[0.02, 0.0, -0.003], [-0.02, 0.0, -0.003]],
                       R, RHO, dom, model)
    s.run(0.05, 0.01)
    assert s.pair_bodies[0]
    row = s.bdy[0]
    L = row[engine.BD_L:engine.BD_L + 3]
    k = L / np.linalg.norm(L)
    a0 = row[engine.BD_AX:engine.BD_AX + 3]
    rate = np.linalg.norm(L) / row[engine.BD_IPERP]

    def gap(t):
        ang = rate * t
        a = a0 * np.cos(ang) + np.cross(k, a0) * np.sin(ang) + k * (k @ a0) * (1 - np.cos(ang))
        z = s.pos[0, 2] + s.vel[0, 2] * t
        return min(z - row[engine.BD_D1] * a[2], z + row[engine.BD_D2] * a[2]) - R

    ts = np.linspace(0, 20.0, 400001)
    g = np.array([gap(t) for t in ts])
    hit = np.flatnonzero(g <= 0)[0]
    t_ref = brentq(gap, ts[hit - 1], ts[hit], xtol=1e-15)
    t_now, n0 = s.t, len(s.record.t)
    s.run(t_now + 20.0, 0.01)
    assert s.record.j[n0] == -1
    assert s.record.t[n0] - t_now == pytest.approx(t_ref, abs=1e-9)


def test_drag_of_a_body_is_the_doublets_stokes_resistance():
    """At Re -> 0 the drag kick relaxes a body's velocity with tau = M/(3 pi mu d), d = 0.6907 (2 r1 + 2 r2)."""
    from cohesive.scenes.engine.coupling import drag_kick_ordered
    from cohesive.scenes.engine.rigid import DOUBLET_DRAG

    assert DOUBLET_DRAG == pytest.approx(0.6907, abs=1e-4)
    fl = ChannelFluid(H=1.0, nu=1e-5, rho=1.0, U_bulk=0.0, Lx=1.0, Lz=1.0).array()
    M = 2 * 5.236e-4
    bdy = np.zeros((1, engine.N_BD))
    bdy[0, engine.BD_KIND] = engine.BODY_PAIR
    bdy[0, engine.BD_R1] = bdy[0, engine.BD_R2] = R
    vel = np.array([[0.0, 1e-9, 0.0]])
    h = 100.0
    drag_kick_ordered(h, np.arange(1), np.array([[0.0, 0.5, 0.0]]), vel, np.array([2 * R]), np.array([M]),
                      np.ones(1, dtype=bool), bdy, np.zeros(129), fl, np.zeros(3), np.zeros(129))
    tau = M / (3 * np.pi * 1e-5 * DOUBLET_DRAG * 4 * R)
    assert vel[0, 1] == pytest.approx(1e-9 * np.exp(-h / tau), rel=1e-6)  # Schiller-Naumann 0.15 Re^0.687 ~ 1e-7
