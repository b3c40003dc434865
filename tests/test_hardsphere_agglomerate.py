"""Rigid two-sphere agglomerate and the merged sphere.

Tolerances: round-off, 1e-12 of the problem's scale (see
test_hardsphere_pair.py).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

from cohesive.hardsphere import agglomerate, agglomerate_kernel, merge, merge_kernel
from hardsphere_reference import angular_momentum, hs_settings, kinetic_energy, pairs, sphere_mass, vectors


def _args(p):
    return (p["x1"], p["v1"], p["w1"], p["r1"], p["m1"], p["x2"], p["v2"], p["w2"], p["r2"], p["m2"])


def _scales(p, point):
    v = max(np.abs(p["v1"]).max(), np.abs(p["v2"]).max(), p["r1"] * np.abs(p["w1"]).max(), p["r2"] * np.abs(p["w2"]).max())
    arm = max(np.linalg.norm(p["x1"] - point), np.linalg.norm(p["x2"] - point), p["r1"] + p["r2"])
    M = p["m1"] + p["m2"]
    return M * v, M * v * arm


@hs_settings(300)
@given(pairs(), vectors(1.0))
def test_merge_conserves_mass_volume_momentum_angular_momentum(case, point):
    p, _, _ = case
    x, v, w, r, m = merge_kernel(*_args(p))
    assert m == pytest.approx(p["m1"] + p["m2"], rel=1e-15)
    assert r**3 == pytest.approx(p["r1"] ** 3 + p["r2"] ** 3, rel=1e-14)
    Ps, Ls = _scales(p, point)
    np.testing.assert_allclose(m * v, p["m1"] * p["v1"] + p["m2"] * p["v2"], rtol=0, atol=1e-12 * Ps)
    L0 = angular_momentum(point, (p["x1"], p["x2"]), (p["v1"], p["v2"]), (p["w1"], p["w2"]),
                          (p["r1"], p["r2"]), (p["m1"], p["m2"]))
    L1 = angular_momentum(point, (x,), (v,), (w,), (r,), (m,))
    np.testing.assert_allclose(L1, L0, rtol=0, atol=1e-12 * Ls)
    np.testing.assert_allclose(x, (p["m1"] * p["x1"] + p["m2"] * p["x2"]) / m, rtol=0, atol=1e-14)


def test_merge_keeps_a_common_density():
    r1, r2 = 5e-3, 3e-3
    x, v, w, r, m = merge([0, 0, 0], [0, 0, 0], [0, 0, 0], r1, sphere_mass(r1),
                          [r1 + r2, 0, 0], [0, 0, 0], [0, 0, 0], r2, sphere_mass(r2))
    assert m / (4 / 3 * np.pi * r**3) == pytest.approx(1000.0, rel=1e-13)


@hs_settings(200)
@given(pairs(), vectors(1.0))
def test_rigid_agglomerate_conserves_momenta_and_loses_energy(case, point):
    p, _, _ = case
    xc, vc, w, v1, v2 = agglomerate_kernel(*_args(p))
    Ps, Ls = _scales(p, point)
    np.testing.assert_allclose(p["m1"] * v1 + p["m2"] * v2, (p["m1"] + p["m2"]) * vc, rtol=0, atol=1e-12 * Ps)
    np.testing.assert_allclose((p["m1"] + p["m2"]) * vc, p["m1"] * p["v1"] + p["m2"] * p["v2"], rtol=0, atol=1e-12 * Ps)
    xs, rs, ms = (p["x1"], p["x2"]), (p["r1"], p["r2"]), (p["m1"], p["m2"])
    L0 = angular_momentum(point, xs, (p["v1"], p["v2"]), (p["w1"], p["w2"]), rs, ms)
    L1 = angular_momentum(point, xs, (v1, v2), (w, w), rs, ms)
    np.testing.assert_allclose(L1, L0, rtol=0, atol=1e-12 * Ls)
    # rigid motion is the least-energy motion with the given momenta
    T0 = kinetic_energy((p["v1"], p["v2"]), (p["w1"], p["w2"]), rs, ms)
    assert kinetic_energy((v1, v2), (w, w), rs, ms) <= T0 * (1 + 1e-12)


def _eq15_17(p):
    """The paper's Eqs. 15-17 literally: moments about the contact point,
    scalar I_agg of Eq. 16."""
    n = (p["x2"] - p["x1"]) / np.linalg.norm(p["x2"] - p["x1"])
    r1, r2, m1, m2 = p["r1"], p["r2"], p["m1"], p["m2"]
    I_agg = 0.4 * (r1**2 * m1 + r2**2 * m2) + m1 * m2 / (m1 + m2) * (r1 + r2) ** 2
    M1 = np.cross(-r1 * n, m1 * p["v1"]) + 0.4 * m1 * r1**2 * p["w1"]
    M2 = np.cross(r2 * n, m2 * p["v2"]) + 0.4 * m2 * r2**2 * p["w2"]
    return (M1 + M2) / I_agg


def _unequal_pair(rho2):
    r1, r2 = 5e-3, 2.5e-3
    return dict(x1=np.zeros(3), v1=np.array([0.1, 0.3, 0.0]), w1=np.array([0.0, 0.0, 7.0]), r1=r1, m1=sphere_mass(r1),
                x2=np.array([r1 + r2, 0, 0]), v2=np.array([-0.1, 0.2, 0.0]), w2=np.array([0.0, 0.0, -3.0]), r2=r2,
                m2=sphere_mass(r2, rho2))


def test_eq17_is_right_when_m1r1_equals_m2r2():
    # r2 = r1/2 and rho2 = 16 rho1 give m2 = 2 m1, so m1 r1 = m2 r2: the
    # contact point is the centre of mass.  Planar motion: L is normal to n.
    p = _unequal_pair(16000.0)
    assert p["m1"] * p["r1"] == pytest.approx(p["m2"] * p["r2"], rel=1e-14)
    _, _, w = agglomerate(*_args(p))
    np.testing.assert_allclose(w, _eq15_17(p), rtol=1e-13, atol=1e-12)


def test_eq17_is_wrong_otherwise():
    p = _unequal_pair(1000.0)  # m1 r1 = 16 m2 r2
    _, vc, w = agglomerate(*_args(p))
    # the error is (x_cm - x_contact) x M v_c / I_agg, here O(1) rad/s
    assert abs(w[2] - _eq15_17(p)[2]) > 1.0


def test_merge_speeds_up_tumbling_and_slows_down_spinning():
    # rotation normal to the line of centres: I_sphere < I_perp, rotational
    # energy L^2/(2I) grows; rotation about it: I_sphere > I_par, it shrinks
    r = 5e-3
    m = sphere_mass(r)
    base = dict(x1=np.zeros(3), r1=r, m1=m, x2=np.array([2 * r, 0, 0]), r2=r, m2=m)
    for axis, grows in ((np.array([0, 0, 1.0]), True), (np.array([1.0, 0, 0]), False)):
        w0 = 10.0 * axis
        p = dict(base, v1=np.cross(w0, base["x1"] - [r, 0, 0]), v2=np.cross(w0, base["x2"] - [r, 0, 0]), w1=w0, w2=w0)
        T_rigid = kinetic_energy((p["v1"], p["v2"]), (w0, w0), (r, r), (m, m))
        x, v, w, rn, mn = merge(*_args(p))
        T_merged = kinetic_energy((v,), (w,), (rn,), (mn,))
        assert (T_merged > T_rigid * 1.01) == grows
        assert (T_merged < T_rigid * 0.99) == (not grows)
