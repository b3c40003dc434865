"""Particle-particle operator of the extended hard-sphere model.

Tolerances: every outcome is a handful of floating-point operations on
O(1) quantities, so agreement is to round-off; 1e-12 relative to the
problem's own scale (speeds |v|, momenta m|v|, angular momenta m|x||v|)
leaves a margin of ~1e3 ulp for the cancellations in G0 = v1 - v2.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from cohesive.hardsphere import (
    AGGLOMERATED,
    FRICTION_LOADS,
    REBOUND_SLIDE,
    REBOUND_STICK,
    collide_pair,
    collide_pair_kernel,
)
from hardsphere_reference import angular_momentum, hs_settings, kinetic_energy, pairs, sphere_mass, textbook_pair

RTOL = 1e-12


def _close(a, b, scale, rtol=RTOL):
    np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale)


def _scale_v(p):
    return max(np.abs(p["v1"]).max(), np.abs(p["v2"]).max(), p["r1"] * np.abs(p["w1"]).max(), p["r2"] * np.abs(p["w2"]).max())


def _run(p, e_m, f, J_c, load="net"):
    return collide_pair_kernel(
        p["x1"], p["v1"], p["w1"], p["r1"], p["m1"], p["x2"], p["v2"], p["w2"], p["r2"], p["m2"],
        e_m, f, J_c, FRICTION_LOADS[load],
    )


def _head_on(U=0.1, r=5e-3, tang=0.0, spin=0.0):
    m = sphere_mass(r)
    return dict(
        x1=np.zeros(3), v1=np.array([U, tang, 0.0]), w1=np.array([0.0, 0.0, spin]), r1=r, m1=m,
        x2=np.array([2 * r, 0.0, 0.0]), v2=np.array([-U, 0.0, 0.0]), w2=np.zeros(3), r2=r, m2=m,
    )


# ---------------------------------------------------------------- textbook
def test_hand_computed_non_sliding_case():
    # equal spheres, m* = m/2, u = 0.2, slip 0.02 + r*1 = 0.025 along y;
    # J_t = -(2/7)(m/2)(0.025) y, J_n = -(1.9)(m/2)(0.2) x  (worked by hand)
    p = _head_on(U=0.1, tang=0.02, spin=1.0)
    v1, w1, v2, w2, regime = _run(p, 0.9, 0.15, 0.0)
    assert regime == REBOUND_STICK
    _close(v1, [0.1 - 0.19, 0.02 - 0.025 / 7, 0.0], 0.1)
    _close(v2, [-0.1 + 0.19, 0.025 / 7, 0.0], 0.1)
    # dw = (5/(2 m r)) n x J_t = (5/(2 r)) (-(1/7) 0.025) z for both spheres
    _close(w1, [0.0, 0.0, 1.0 - 2.5 / 5e-3 * 0.025 / 7], 1.0)
    _close(w2, [0.0, 0.0, -2.5 / 5e-3 * 0.025 / 7], 1.0)


@hs_settings(300)
@given(pairs(), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_no_cohesion_is_textbook_model(case, e, f):
    p, n, _ = case
    ref = textbook_pair(p["v1"], p["w1"], p["r1"], p["m1"], p["v2"], p["w2"], p["r2"], p["m2"], n, e, f)
    v1, w1, v2, w2, regime = _run(p, e, f, 0.0)
    assert regime != AGGLOMERATED
    assert (regime == REBOUND_SLIDE) == ref[4]
    s = _scale_v(p)
    _close(v1, ref[0], s)
    _close(v2, ref[2], s)
    _close(w1 * p["r1"], ref[1] * p["r1"], s)
    _close(w2 * p["r2"], ref[3] * p["r2"], s)


@pytest.mark.parametrize("tang, expected", [(0.005, REBOUND_STICK), (0.5, REBOUND_SLIDE)])
def test_no_cohesion_both_regimes_exercised(tang, expected):
    p = _head_on(U=0.1, tang=tang)
    n = np.array([1.0, 0, 0])
    ref = textbook_pair(p["v1"], p["w1"], p["r1"], p["m1"], p["v2"], p["w2"], p["r2"], p["m2"], n, 0.8, 0.15)
    v1, w1, v2, w2, regime = _run(p, 0.8, 0.15, 0.0)
    assert regime == expected
    _close(v1, ref[0], 0.5)
    _close(w2, ref[3], 0.5 / p["r1"])


def test_no_cohesion_zero_restitution_does_not_agglomerate():
    # e = 0 without cohesion is the textbook plastic impact, not an agglomerate
    p = _head_on(U=0.1, tang=0.3)
    *_, regime = _run(p, 0.0, 0.1, 0.0)
    assert regime == REBOUND_SLIDE


# ---------------------------------------------------------------- cohesion
@hs_settings(200)
@given(pairs(), st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(-1.0, 0.999))
def test_normal_outcome(case, e_m, f, frac):
    # J_c from -(1 - e_m) m* u (superelastic edge) to just below agglomeration
    p, n, u = case
    m_eff = p["m1"] * p["m2"] / (p["m1"] + p["m2"])
    J_c = frac * (e_m if frac > 0 else 1 - e_m) * m_eff * u
    v1, w1, v2, w2, regime = _run(p, e_m, f, J_c)
    assert regime != AGGLOMERATED
    _close(n @ (v1 - v2), -e_m * u + J_c / m_eff, _scale_v(p))


@pytest.mark.parametrize("load", ["net", "paper", "repulsive"])
def test_cohesive_sliding_impulse_uses_the_chosen_load(load):
    p = _head_on(U=0.1, tang=0.5)
    m_eff = p["m1"] / 2
    e_m, f, J_c = 0.9, 0.15, 0.3 * 0.9 * m_eff * 0.2
    v1, *_, regime = _run(p, e_m, f, J_c, load)
    assert regime == REBOUND_SLIDE
    sign = {"net": -1.0, "paper": 1.0, "repulsive": 0.0}[load]
    N = (1 + e_m) * m_eff * 0.2 + sign * J_c
    _close(v1[1], 0.5 - f * N / p["m1"], 0.5)
    # the normal impulse is the net one whatever bounds the friction
    _close(v1[0], 0.1 - ((1 + e_m) * m_eff * 0.2 - J_c) / p["m1"], 0.5)


def test_paper_eq7_reproduced_with_paper_load():
    # Eq. 7a (the printed sliding solution, labelled case i in the paper):
    # v1 = v1 + (J_c/m1)(n - f t) - m2/(m1+m2) (1+e_m) n.G0 (n + f t)
    p = _head_on(U=0.1, tang=0.5)
    p["m2"] = 3 * p["m1"]
    n, t = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    e_m, f, J_c = 0.7, 0.2, 1e-5
    v1, *_ = _run(p, e_m, f, J_c, "paper")
    eq7a = p["v1"] + J_c / p["m1"] * (n - f * t) - 0.75 * (1 + e_m) * 0.2 * (n + f * t)
    _close(v1, eq7a, 0.5)


# ---------------------------------------------------------------- agglomeration
@pytest.mark.parametrize("e_m", [0.3, 0.9])
def test_agglomeration_switches_exactly_at_eq12(e_m):
    p = _head_on(U=0.1, tang=0.05, spin=3.0)
    m_eff = p["m1"] * p["m2"] / (p["m1"] + p["m2"])
    J_thr = e_m * m_eff * 0.2
    below = np.nextafter(J_thr, 0.0)
    *_, r_at = _run(p, e_m, 0.15, J_thr)
    *_, r_above = _run(p, e_m, 0.15, np.nextafter(J_thr, 1.0))
    v1, w1, v2, w2, r_below = _run(p, e_m, 0.15, below)
    assert r_at == AGGLOMERATED and r_above == AGGLOMERATED
    assert r_below != AGGLOMERATED
    # just below the threshold the pair separates at (almost) zero normal speed,
    # which is what the agglomerate does: the normal outcome is continuous
    assert abs(v1[0] - v2[0]) < 1e-12


def test_agglomerate_moves_rigidly():
    p = _head_on(U=0.1, tang=0.05, spin=3.0)
    v1, w1, v2, w2, regime = _run(p, 0.5, 0.15, np.inf)
    assert regime == AGGLOMERATED
    np.testing.assert_array_equal(w1, w2)
    # rigid body: v2 - v1 = w x (x2 - x1)
    _close(v2 - v1, np.cross(w1, p["x2"] - p["x1"]), 0.1)


def test_wrapper_returns_flag():
    p = _head_on(U=0.1)
    out = collide_pair(**p, e_m=0.5, f=0.1, J_c=1.0)
    assert out[4] is True
    out = collide_pair(**p, e_m=0.5, f=0.1, J_c=0.0)
    assert out[4] is False


# ---------------------------------------------------------------- invariants
def _invariant_case():
    return st.tuples(pairs(), st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(-1.0, 1.5),
                     st.sampled_from(["net", "paper", "repulsive"]))


def _J_c(p, u, e_m, frac):
    m_eff = p["m1"] * p["m2"] / (p["m1"] + p["m2"])
    return frac * (e_m if frac > 0 else 1 - e_m) * m_eff * u


@hs_settings(300)
@given(_invariant_case(), st.lists(st.floats(-1, 1), min_size=3, max_size=3))
def test_momentum_and_angular_momentum_conserved(case, point):
    (p, n, u), e_m, f, frac, load = case
    v1, w1, v2, w2, _ = _run(p, e_m, f, _J_c(p, u, e_m, frac), load)
    P0 = p["m1"] * p["v1"] + p["m2"] * p["v2"]
    P1 = p["m1"] * v1 + p["m2"] * v2
    _close(P1, P0, (p["m1"] + p["m2"]) * _scale_v(p))
    o = np.array(point)
    xs, rs, ms = (p["x1"], p["x2"]), (p["r1"], p["r2"]), (p["m1"], p["m2"])
    L0 = angular_momentum(o, xs, (p["v1"], p["v2"]), (p["w1"], p["w2"]), rs, ms)
    L1 = angular_momentum(o, xs, (v1, v2), (w1, w2), rs, ms)
    arm = max(np.linalg.norm(p["x1"] - o), np.linalg.norm(p["x2"] - o), p["r1"] + p["r2"])
    _close(L1, L0, (p["m1"] + p["m2"]) * arm * _scale_v(p))


@hs_settings(300)
@given(_invariant_case())
def test_kinetic_energy_never_increases(case):
    # holds for every J_c >= -(1 - e_m) m* u (no superelastic normal rebound),
    # including agglomeration; see docs/hardsphere.md section 6
    (p, n, u), e_m, f, frac, load = case
    v1, w1, v2, w2, _ = _run(p, e_m, f, _J_c(p, u, e_m, frac), load)
    rs, ms = (p["r1"], p["r2"]), (p["m1"], p["m2"])
    T0 = kinetic_energy((p["v1"], p["v2"]), (p["w1"], p["w2"]), rs, ms)
    T1 = kinetic_energy((v1, v2), (w1, w2), rs, ms)
    assert T1 <= T0 * (1 + 1e-12)


def test_kinetic_energy_can_increase_only_beyond_the_superelastic_bound():
    # J_c < -(1 - e_m) m* u would rebound faster than the approach; the
    # kernel does what it is told (the wrapper refuses such input)
    p = _head_on(U=0.1)
    m_eff = p["m1"] / 2
    v1, w1, v2, w2, _ = _run(p, 0.5, 0.0, -0.6 * m_eff * 0.2)
    rs, ms = (p["r1"], p["r2"]), (p["m1"], p["m2"])
    assert kinetic_energy((v1, v2), (w1, w2), rs, ms) > kinetic_energy((p["v1"], p["v2"]), (p["w1"], p["w2"]), rs, ms)


@hs_settings(200)
@given(_invariant_case())
def test_relabelling_mirrors_the_result(case):
    (p, n, u), e_m, f, frac, load = case
    J_c = _J_c(p, u, e_m, frac)
    a = _run(p, e_m, f, J_c, load)
    q = dict(x1=p["x2"], v1=p["v2"], w1=p["w2"], r1=p["r2"], m1=p["m2"],
             x2=p["x1"], v2=p["v1"], w2=p["w1"], r2=p["r1"], m2=p["m1"])
    b = _run(q, e_m, f, J_c, load)
    assert a[4] == b[4]
    s = _scale_v(p)
    _close(a[0], b[2], s)
    _close(a[2], b[0], s)
    _close(a[1] * p["r1"], b[3] * p["r1"], s)
    _close(a[3] * p["r2"], b[1] * p["r2"], s)


@pytest.mark.parametrize("load", ["net", "paper"])
@pytest.mark.parametrize("J_frac", [0.0, 0.5])
def test_continuous_across_sliding_boundary(load, J_frac):
    p = _head_on(U=0.1, tang=0.2, spin=-4.0)
    p["m2"] = 2.5 * p["m1"]
    m_eff = p["m1"] * p["m2"] / (p["m1"] + p["m2"])
    e_m = 0.8
    u = 0.2
    J_c = J_frac * e_m * m_eff * u
    n = np.array([1.0, 0.0, 0.0])
    G0 = p["v1"] - p["v2"]
    slip = np.linalg.norm(G0 - (G0 @ n) * n + p["r1"] * np.cross(p["w1"], n))
    N = (1 + e_m) * m_eff * u + (-J_c if load == "net" else J_c)
    f_crit = 2.0 / 7.0 * m_eff * slip / N
    eps = 1e-9
    lo = _run(p, e_m, f_crit * (1 - eps), J_c, load)
    hi = _run(p, e_m, f_crit * (1 + eps), J_c, load)
    assert lo[4] == REBOUND_SLIDE and hi[4] == REBOUND_STICK
    for a, b in zip(lo[:4], hi[:4]):
        # the jump is O(eps) times the tangential change, not O(1)
        assert np.max(np.abs(a - b)) < 10 * eps * max(np.abs(a).max(), 1.0)
