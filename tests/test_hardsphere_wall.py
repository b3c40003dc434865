"""Particle-wall operator and its relation to the pair operator.

Tolerances as in test_hardsphere_pair.py (round-off, 1e-12 of the speed
scale).  The m2 -> infinity comparison uses m2 = 1e12 m1, so the pair
operator differs from the wall by O(m1/m2) = 1e-12 relative: 1e-9 leaves
room for that and for the huge radius r2 = 1e6 r1.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from cohesive.hardsphere import (
    AGGLOMERATED,
    FRICTION_LOADS,
    REBOUND_SLIDE,
    REBOUND_STICK,
    collide_pair_kernel,
    collide_wall,
    collide_wall_kernel,
)
from hardsphere_reference import hs_settings, kinetic_energy, sphere_mass, textbook_wall, unit_vectors, vectors

R = 5e-3
M = sphere_mass(R)
DOWN = np.array([0.0, -1.0, 0.0])  # from the particle into a wall below it


def _wall(v, w, e_m, f, Jc=0.0, Jr=0.0, n=DOWN, load="net", r=R, m=M):
    return collide_wall_kernel(np.asarray(v, float), np.asarray(w, float), r, m, n, e_m, f, Jc, Jr, FRICTION_LOADS[load])


def test_hand_computed_non_sliding_case():
    # slip at the contact 0.1 + r*1 = 0.105 along x: v_x = 0.1 - (2/7) 0.105
    v, w, regime = _wall([0.1, -1.0, 0.0], [0.0, 0.0, 1.0], 0.9, 0.15)
    assert regime == REBOUND_STICK
    np.testing.assert_allclose(v, [0.07, 0.9, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(w, [0.0, 0.0, -0.07 / R], rtol=0, atol=1e-12)


@hs_settings(300)
@given(vectors(1.0), vectors(1.0), st.floats(1e-3, 2.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_no_cohesion_is_textbook_model(v, w_r, speed, e, f):
    v = v.copy()
    v[1] = -speed
    w = w_r / R
    ref_v, ref_w, ref_sliding = textbook_wall(v, w, R, e, f)
    v2, w2, regime = _wall(v, w, e, f)
    assert regime != AGGLOMERATED
    assert (regime == REBOUND_SLIDE) == ref_sliding
    scale = max(np.abs(v).max(), R * np.abs(w).max())
    np.testing.assert_allclose(v2, ref_v, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(w2 * R, ref_w * R, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("vx, expected", [(0.05, REBOUND_STICK), (2.0, REBOUND_SLIDE)])
def test_no_cohesion_both_regimes_exercised(vx, expected):
    v0, w0 = np.array([vx, -0.5, 0.1]), np.array([3.0, 0.0, -2.0])
    ref_v, ref_w, _ = textbook_wall(v0, w0, R, 0.7, 0.2)
    v, w, regime = _wall(v0, w0, 0.7, 0.2)
    assert regime == expected
    np.testing.assert_allclose(v, ref_v, rtol=0, atol=1e-13)
    np.testing.assert_allclose(w, ref_w, rtol=0, atol=1e-10)


def test_rebound_speed_with_split_impulses():
    # compression adhesion raises the mechanical compression impulse to
    # m u + J_comp, of which e_m comes back: s = e_m u - (J_rec - e_m J_comp)/m
    u, e_m = 0.3, 0.8
    Jc, Jr = 0.05 * M * u, 0.2 * M * u
    v, w, regime = _wall([0.0, -u, 0.0], [0.0, 0.0, 0.0], e_m, 0.1, Jc, Jr)
    assert regime != AGGLOMERATED
    assert v[1] == pytest.approx(e_m * u - (Jr - e_m * Jc) / M, rel=1e-14)


@pytest.mark.parametrize("e_m", [0.2, 0.9])
def test_deposition_switches_at_eq5(e_m):
    # Eq. 5: deposit iff u <= (J_rec - e_m J_comp)/(e_m m)
    u, Jc = 0.3, 0.1 * M * 0.3
    Jr_thr = e_m * M * u + e_m * Jc
    _, _, r_at = _wall([0.01, -u, 0.0], [0.0, 5.0, 0.0], e_m, 0.1, Jc, Jr_thr)
    _, _, r_above = _wall([0.01, -u, 0.0], [0.0, 5.0, 0.0], e_m, 0.1, Jc, Jr_thr * (1 + 1e-12))
    v, w, r_below = _wall([0.01, -u, 0.0], [0.0, 5.0, 0.0], e_m, 0.1, Jc, Jr_thr * (1 - 1e-12))
    assert r_at == AGGLOMERATED and r_above == AGGLOMERATED
    assert r_below != AGGLOMERATED
    assert abs(v[1]) < 1e-12  # leaves at (almost) zero normal speed


def test_deposited_particle_is_at_rest():
    v, w, deposited = collide_wall([0.2, -0.1, 0.0], [1.0, 2.0, 3.0], R, M, [0, -1, 0], 0.5, 0.1, 0.0, np.inf)
    assert deposited is True
    assert not v.any() and not w.any()


def test_no_cohesion_zero_restitution_does_not_deposit():
    v, w, regime = _wall([1.0, -0.1, 0.0], [0.0, 0.0, 0.0], 0.0, 0.1)
    assert regime == REBOUND_SLIDE and v[0] > 0


def test_wrapper_normalises_the_normal():
    a = collide_wall([0.1, -1.0, 0.0], [0, 0, 1.0], R, M, [0, -3.0, 0], 0.9, 0.15)
    b = collide_wall([0.1, -1.0, 0.0], [0, 0, 1.0], R, M, [0, -1.0, 0], 0.9, 0.15)
    np.testing.assert_array_equal(a[0], b[0])


# ---------------------------------------------------------------- wall = limit of the pair
def _pair_against_wall(v, w, n, e_m, f, J_pair, load):
    m2, r2 = 1e12 * M, 1e6 * R
    x1 = np.array([0.3, -0.2, 0.1])
    x2 = x1 + (R + r2) * n
    return collide_pair_kernel(x1, v, w, R, M, x2, np.zeros(3), np.zeros(3), r2, m2, e_m, f, J_pair, FRICTION_LOADS[load])


@hs_settings(300)
@given(unit_vectors(), vectors(1.0), vectors(1.0), st.floats(1e-3, 2.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0),
       st.floats(0.0, 0.5), st.floats(-0.5, 1.5))
def test_pair_with_infinite_partner_is_the_wall(n, v_t, w_r, u, e_m, f, comp_frac, rec_frac):
    # the deposition threshold itself moves by O(m1/m2) between the two
    assume(abs(rec_frac - 1.0) > 1e-6)
    v = v_t - (v_t @ n) * n + u * n
    w = w_r / R
    Jc = comp_frac * M * u
    Jr = rec_frac * e_m * M * u + e_m * Jc
    if Jr - e_m * Jc < -(1 - e_m) * M * u:
        Jr = e_m * Jc - (1 - e_m) * M * u
    vw, ww, rw = _wall(v, w, e_m, f, Jc, Jr, n=n)
    # the pair model is the wall model with J_c = J_rec - e_m J_comp
    vp, wp, _, _, rp = _pair_against_wall(v, w, n, e_m, f, Jr - e_m * Jc, "net")
    if rw == AGGLOMERATED:
        assert rp == AGGLOMERATED
        # an agglomerate with an immovable partner does not move
        np.testing.assert_allclose(vp, 0.0, atol=1e-9 * max(np.abs(v).max(), R * np.abs(w).max()))
        return
    # (stick vs slide may differ where the slip is 0 up to round-off; the
    # velocities agree there anyway, which is what is checked)
    assert rp != AGGLOMERATED
    scale = max(np.abs(v).max(), R * np.abs(w).max())
    np.testing.assert_allclose(vp, vw, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(wp * R, ww * R, rtol=0, atol=1e-9 * scale)


def test_paper_friction_loads_of_pair_and_wall_disagree_in_the_limit():
    # paper defect: Eq. 4 (wall) loads friction with (1+e_m) m u + e_m J_comp + J_rec,
    # Eq. 10 (pair) with (1+e_m) m* u + J_c; no single J_c makes the two agree
    # when J_comp > 0 and the contact slides, unlike the net-load choice
    n, u, e_m, f = DOWN, 0.2, 0.8, 0.1
    v, w = np.array([1.0, -u, 0.0]), np.zeros(3)
    Jc, Jr = 0.1 * M * u, 0.3 * M * u
    vw, _, rw = _wall(v, w, e_m, f, Jc, Jr, load="paper")
    vp, _, _, _, rp = _pair_against_wall(v, w, n, e_m, f, Jr - e_m * Jc, "paper")
    assert rw == rp == REBOUND_SLIDE
    assert abs(vw[0] - vp[0]) > 1e-3
    vw, _, _ = _wall(v, w, e_m, f, Jc, Jr, load="net")
    vp, _, _, _, _ = _pair_against_wall(v, w, n, e_m, f, Jr - e_m * Jc, "net")
    np.testing.assert_allclose(vp, vw, rtol=0, atol=1e-9)


@hs_settings(300)
@given(unit_vectors(), vectors(1.0), vectors(1.0), st.floats(1e-3, 2.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0),
       st.floats(0.0, 0.5), st.floats(-0.5, 0.999), st.sampled_from(["net", "paper", "repulsive"]))
def test_kinetic_energy_never_increases(n, v_t, w_r, u, e_m, f, comp_frac, rec_frac, load):
    v = v_t - (v_t @ n) * n + u * n
    w = w_r / R
    Jc = comp_frac * M * u
    Jr = max(rec_frac * e_m * M * u, -(1 - e_m) * M * u) + e_m * Jc
    v2, w2, _ = _wall(v, w, e_m, f, Jc, Jr, n=n, load=load)
    assert kinetic_energy([v2], [w2], [R], [M]) <= kinetic_energy([v], [w], [R], [M]) * (1 + 1e-12)
