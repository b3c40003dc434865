"""JKR relations: internal consistency and the special points of docs/model.md §2."""
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from cohesive.physics import jkr, scaling

R, E, GAMMA = 0.0025, 3.733e9, 0.37


def test_contact_radius_inverts_overlap_on_stable_branch():
    a_end = jkr.stable_branch_end_radius(R, E, GAMMA)
    for a in np.geomspace(a_end * 1.001, 1e3 * a_end, 50):
        d = jkr.overlap(a, R, E, GAMMA)
        assert jkr.contact_radius(d, R, E, GAMMA) == pytest.approx(a, rel=1e-13)


def test_no_contact_below_stable_branch_end():
    d_min = jkr.stable_branch_end_overlap(R, E, GAMMA)
    assert math.isnan(jkr.contact_radius(1.01 * d_min, R, E, GAMMA))


def test_onset_is_the_large_root_at_zero_overlap():
    a_on = jkr.contact_onset_radius(R, E, GAMMA)
    assert jkr.overlap(a_on, R, E, GAMMA) == pytest.approx(0.0, abs=1e-12 * a_on**2 / R)
    assert jkr.contact_radius(0.0, R, E, GAMMA) == pytest.approx(a_on, rel=1e-14)


def test_pull_off_is_minimum_of_elastic_force():
    a0 = jkr.equilibrium_radius(R, E, GAMMA)
    res = minimize_scalar(lambda a: jkr.elastic_force(a, R, E, GAMMA), bounds=(0.1 * a0, a0), method="bounded",
                          options={"xatol": 1e-14 * a0})
    assert res.x == pytest.approx(jkr.pull_off_radius(R, E, GAMMA), rel=1e-6)
    assert res.fun == pytest.approx(jkr.pull_off_force(R, GAMMA), rel=1e-12)
    a_po = jkr.pull_off_radius(R, E, GAMMA)
    assert jkr.overlap(a_po, R, E, GAMMA) == pytest.approx(jkr.pull_off_overlap(R, E, GAMMA), rel=1e-13)


def test_stable_branch_end_is_minimum_of_overlap():
    a0 = jkr.equilibrium_radius(R, E, GAMMA)
    res = minimize_scalar(lambda a: jkr.overlap(a, R, E, GAMMA), bounds=(0.01 * a0, a0), method="bounded",
                          options={"xatol": 1e-14 * a0})
    assert res.x == pytest.approx(jkr.stable_branch_end_radius(R, E, GAMMA), rel=1e-6)
    assert res.fun == pytest.approx(jkr.stable_branch_end_overlap(R, E, GAMMA), rel=1e-12)
    assert jkr.overlap_slope(jkr.stable_branch_end_radius(R, E, GAMMA), R, E, GAMMA) == pytest.approx(0.0, abs=1e-12)


def test_zero_load_radius_is_a0():
    a0 = jkr.equilibrium_radius(R, E, GAMMA)
    assert jkr.elastic_force(a0, R, E, GAMMA) == pytest.approx(0.0, abs=1e-12 * jkr.repulsive_force(a0, R, E))


@pytest.mark.parametrize("law", [0, 1])
def test_scaled_relations_match_dimensional(law):
    m, v0 = 1e-3, 0.1
    sc = scaling.scales(R, m, E, v0)
    g = scaling.adhesion_parameter(R, m, E, GAMMA, v0)
    for a in np.geomspace(jkr.stable_branch_end_radius(R, E, GAMMA) * 1.01, 3 * sc.radius, 20):
        x = math.sqrt(a / sc.radius)
        assert jkr.scaled_overlap(x, g) * sc.delta == pytest.approx(jkr.overlap(a, R, E, GAMMA), rel=1e-12, abs=1e-14 * sc.delta)
        assert jkr.scaled_elastic_force(x, g) * sc.force == pytest.approx(
            jkr.elastic_force(a, R, E, GAMMA), rel=1e-12, abs=1e-13 * sc.force)
        assert jkr.scaled_adhesive_force(x, g) * sc.force == pytest.approx(jkr.adhesive_force(a, E, GAMMA), rel=1e-12)
        # dF/dx = dF/da * da/dx = dF/da * 2 x a_H
        assert jkr.scaled_elastic_force_slope(x, g, law) * sc.force == pytest.approx(
            jkr.elastic_force_slope(a, R, E, GAMMA, law) * 2 * x * sc.radius, rel=1e-11, abs=1e-12 * sc.force)
    x_po = jkr.scaled_break_point(g, 0)
    assert x_po**2 * sc.radius == pytest.approx(jkr.pull_off_radius(R, E, GAMMA), rel=1e-13)
    x_se = jkr.scaled_break_point(g, 1)
    assert x_se**2 * sc.radius == pytest.approx(jkr.stable_branch_end_radius(R, E, GAMMA), rel=1e-13)
    assert jkr.scaled_contact_onset(g) ** 2 * sc.radius == pytest.approx(jkr.contact_onset_radius(R, E, GAMMA), rel=1e-13)


def test_surface_energy_and_damping_time_invert_g_and_beta():
    """The inverses of the adhesion and damping parameters, from particles of 10 nm to 1 m."""
    for R_eff, m_eff, v0 in ((5e-9, 1e-21, 1e-3), (0.0025, 2.6e-4, 0.1), (0.5, 500.0, 3.0)):
        g = np.geomspace(1e-6, 1e3, 7)
        beta = np.geomspace(1e-8, 1e2, 7)
        gamma = scaling.surface_energy(R_eff, m_eff, E, g, v0)
        A = scaling.damping_time(R_eff, m_eff, E, beta, v0)
        assert scaling.adhesion_parameter(R_eff, m_eff, E, gamma, v0) == pytest.approx(g, rel=1e-14)
        assert scaling.damping_parameter(R_eff, m_eff, E, A, v0) == pytest.approx(beta, rel=1e-14)


def test_scaled_energy_is_antiderivative():
    from scipy.integrate import quad

    g = 0.3
    x0, x1 = 0.2, 1.3
    num = quad(lambda x: jkr.scaled_elastic_force(x, g) * jkr.scaled_overlap_slope(x, g), x0, x1, epsabs=0, epsrel=1e-13)[0]
    assert jkr.scaled_elastic_energy(x1, g) - jkr.scaled_elastic_energy(x0, g) == pytest.approx(num, rel=1e-12)


def test_dissipation_consistent_law_is_time_derivative_of_elastic_force():
    # F_dis = A dF_el/dt: finite-difference check along a = a(t)
    A, law = 1e-6, 0
    a, adot = 2e-4, 0.3
    delta_dot = adot * jkr.overlap_slope(a, R, E, GAMMA)
    h = 1e-9
    dF = (jkr.elastic_force(a + adot * h, R, E, GAMMA) - jkr.elastic_force(a - adot * h, R, E, GAMMA)) / (2 * h)
    assert jkr.dissipative_force(a, delta_dot, R, E, GAMMA, A, law) == pytest.approx(A * dF, rel=1e-6)


def test_gamma_zero_dissipation_is_viscoelastic_hertz():
    # docs/model.md §3: at gamma = 0, F_dis = 2 A E* sqrt(R* delta) d delta/dt
    A = 1e-5
    delta, ddot = 1e-6, 0.2
    a = math.sqrt(R * delta)
    assert jkr.dissipative_force(a, ddot, R, E, 0.0, A, 0) == pytest.approx(2 * A * E * math.sqrt(R * delta) * ddot, rel=1e-14)


def test_unknown_option_names():
    with pytest.raises(ValueError, match="dissipation"):
        jkr.dissipation_code("viscous")
    with pytest.raises(ValueError, match="break"):
        jkr.break_code("never")


def test_contact_radius_hertz_limit():
    assert jkr.contact_radius(1e-6, R, E, 0.0) == pytest.approx(math.sqrt(R * 1e-6), rel=1e-15)
    assert math.isnan(jkr.contact_radius(-1e-9, R, E, 0.0))


def test_scaled_contact_x_warm_and_cold_agree():
    g = 0.7
    x_end = jkr.scaled_break_point(g, 1)
    for x in np.linspace(x_end * 1.01, 3.0, 40):
        d = jkr.scaled_overlap(x, g)
        assert jkr.scaled_contact_x(d, g) == pytest.approx(x, rel=1e-14)
        for guess in (x_end * 1.001, 0.5 * x, 2 * x + 1):  # either side of the root
            assert jkr.scaled_contact_x(d, g, guess) == pytest.approx(x, rel=1e-14)
