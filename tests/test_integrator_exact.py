"""The integrator against exact limits (docs/model.md §5).

Tolerances: the default method runs at rtol = 1e-10 (or tighter where a
test says so); its measured global error on these quantities is ~1e-11, so
1e-9 leaves two decades of margin.  Where a test compares with an
asymptotic series the tolerance comes from the series' remainder instead.
"""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import beta as beta_fn
from scipy.special import gamma as gamma_fn

from cohesive.physics import hertz, jkr, scaling
from cohesive.integrator import collide
from cohesive.integrator.kernels import collide_scaled

METHODS = ["default", "rk4", "paper"]
C1 = math.sqrt(math.pi) * gamma_fn(0.6) / (2**0.2 * 5**0.4 * gamma_fn(2.1))
C2 = 0.6 * C1**2


def kappa(R, m, E, A, v0):
    """Small parameter of the viscoelastic series (docs/model.md §5)."""
    return 1.5 * A * (4.0 / 3.0 * E * math.sqrt(R) / m) ** 0.4 * v0**0.2


def test_series_constants():
    assert C1 == pytest.approx(1.15345, abs=1e-5)
    assert C2 == pytest.approx(0.79827, abs=1e-5)


@pytest.mark.parametrize("method", METHODS)
def test_hertz_limit(ice_pair, method):
    p = ice_pair
    v0 = 0.3
    r = collide(p.R_eff, p.m_eff, p.E_eff, 0.0, 0.0, v0, method=method)
    assert r.status == 0 and not r.stuck
    assert r.e == pytest.approx(1.0, abs=1e-9)
    assert r.e_m == r.e
    assert r.t_col == pytest.approx(hertz.contact_time(p.R_eff, p.m_eff, p.E_eff, v0), rel=1e-9)
    d_H = (15 * p.m_eff * v0**2 / (16 * p.E_eff * math.sqrt(p.R_eff))) ** 0.4
    # rk4/paper in time: the t^(3/2) onset limits them to order 3.5; 2000
    # steps per t_H give ~1e-9
    assert r.delta_max == pytest.approx(d_H, rel=1e-9 if method != "rk4" else 5e-9)
    assert r.a_max == pytest.approx(math.sqrt(p.R_eff * d_H), rel=1e-9 if method != "rk4" else 5e-9)
    assert r.J_c == 0.0


def test_hertz_time_prefactor():
    assert hertz.HERTZ_TIME_PREFACTOR == pytest.approx(2.868, abs=5e-4)


def test_viscoelastic_series_remainder_is_cubic(ice_pair):
    """e = 1 - C1 k + C2 k^2 + O(k^3): (e - series)/k^3 must tend to a constant.

    The remainder's coefficient C3 is not known in closed form; the test
    demands that (e - 1 + C1 k - C2 k^2)/k^3 varies by less than 2 % per
    factor two in k over k = 0.0025 ... 0.02 and that its extrapolation is
    O(1).  A wrong C1 or C2 would make the ratio diverge like 1/k^2 or 1/k.
    """
    p = ice_pair
    v0 = 0.1
    ratios = []
    for k in [0.0025, 0.005, 0.01, 0.02]:
        A = k / kappa(p.R_eff, p.m_eff, p.E_eff, 1.0, v0)
        r = collide(p.R_eff, p.m_eff, p.E_eff, 0.0, A, v0, rtol=1e-13)
        assert r.status == 0
        assert kappa(p.R_eff, p.m_eff, p.E_eff, A, v0) == pytest.approx(k, rel=1e-12)
        ratios.append((r.e - 1 + C1 * k - C2 * k**2) / k**3)
    ratios = np.array(ratios)
    assert np.all(np.abs(np.diff(ratios)) < 0.02 * np.abs(ratios[:-1]))
    assert 0.1 < abs(ratios[0]) < 10


@pytest.mark.parametrize("dissipation", ["consistent", "paper"])
def test_viscoelastic_limit_is_independent_of_gamma_law(ice_pair, dissipation):
    # the two dissipation laws differ only in the adhesive term
    p = ice_pair
    a = collide(p.R_eff, p.m_eff, p.E_eff, 0.0, 1e-5, 0.1, dissipation=dissipation)
    b = collide(p.R_eff, p.m_eff, p.E_eff, 0.0, 1e-5, 0.1)
    assert a.e == pytest.approx(b.e, rel=1e-12)


def hysteresis_work(R, E, gamma):
    """W = work of the tensile force from delta = 0 to delta_c on unloading [J], by quadrature."""
    d_c = jkr.pull_off_overlap(R, E, gamma)

    def tensile(delta):
        return -jkr.elastic_force(jkr.contact_radius(delta, R, E, gamma), R, E, gamma)

    return quad(tensile, d_c, 0.0, epsabs=0.0, epsrel=1e-13, limit=200)[0]


def test_hysteresis_work_closed_form():
    for R, E, gamma in [(1e-3, 1e9, 0.1), (0.0025, 3.73e9, 0.37), (1e-8, 1e11, 2.0)]:
        assert jkr.hysteresis_work(R, E, gamma) == pytest.approx(hysteresis_work(R, E, gamma), rel=1e-10)
    assert jkr.HYSTERESIS_WORK_FACTOR == pytest.approx(11.12, abs=0.01)


def test_hysteresis_work_scaling():
    # W ~ gamma^(5/3) R*^(4/3) E*^(-2/3)
    W1 = hysteresis_work(1e-3, 1e9, 0.1)
    assert hysteresis_work(1e-3, 1e9, 0.8) / W1 == pytest.approx(8 ** (5 / 3), rel=1e-9)
    assert hysteresis_work(8e-3, 1e9, 0.1) / W1 == pytest.approx(8 ** (4 / 3), rel=1e-9)
    assert hysteresis_work(1e-3, 8e9, 0.1) / W1 == pytest.approx(8 ** (-2 / 3), rel=1e-9)


@pytest.mark.parametrize("method", METHODS)
def test_jkr_hysteresis_restitution(ice_pair, method):
    p = ice_pair
    gamma = 0.37
    v_c = math.sqrt(2 * hysteresis_work(p.R_eff, p.E_eff, gamma) / p.m_eff)
    for v0 in [1.5 * v_c, 4 * v_c, 30 * v_c]:
        r = collide(p.R_eff, p.m_eff, p.E_eff, gamma, 0.0, v0, method=method)
        assert r.status == 0
        assert r.e == pytest.approx(math.sqrt(1 - (v_c / v0) ** 2), rel=1e-9)
    r = collide(p.R_eff, p.m_eff, p.E_eff, gamma, 0.0, 0.7 * v_c, method=method)
    assert r.stuck and r.status == 1 and math.isinf(r.J_c) and r.e == 0.0


def test_sticking_threshold_sharp(ice_pair):
    """v0 within 1e-6 relative of v_c: sticks below, rebounds above with e ~ sqrt(2e-6)."""
    p = ice_pair
    gamma = 0.37
    v_c = math.sqrt(2 * hysteresis_work(p.R_eff, p.E_eff, gamma) / p.m_eff)
    below = collide(p.R_eff, p.m_eff, p.E_eff, gamma, 0.0, v_c * (1 - 1e-6))
    above = collide(p.R_eff, p.m_eff, p.E_eff, gamma, 0.0, v_c * (1 + 1e-6))
    assert below.stuck and below.status == 1
    assert not above.stuck and above.status == 0
    # e = sqrt(1 - (v_c/v0)^2) ~ sqrt(2e-6); the absolute error of e^2 is
    # that of the energy balance, ~rtol: 1 % in e here
    assert above.e == pytest.approx(math.sqrt(1 - (1 + 1e-6) ** -2), rel=1e-2)


@pytest.mark.parametrize("dissipation", ["consistent", "paper"])
@pytest.mark.parametrize("gamma, A, v0", [(0.37, 1e-6, 0.1), (0.37, 1e-5, 0.05), (0.0, 1e-5, 0.1), (1.0, 1e-5, 0.5)])
def test_impulse_balance(ice_pair, dissipation, gamma, A, v0):
    p = ice_pair
    r = collide(p.R_eff, p.m_eff, p.E_eff, gamma, A, v0, dissipation=dissipation)
    assert r.status == 0
    assert p.m_eff * v0 * (1 + r.e) == pytest.approx(r.J_el + r.J_dis, rel=1e-9)
    assert r.J_c == pytest.approx(r.J_c_comp + r.J_c_rec, rel=1e-14)
    if gamma > 0:
        assert 0 < r.J_c_comp < r.J_c
    else:
        assert r.J_c == 0.0


def test_weak_adhesion_limit():
    """J_c over the Hertz history: J_c = (3/2) B(7/10, 1/2) g m* v0 (docs/integrator.md).

    At beta = 0 the ratio J_c/(g m* v0) must converge to the limit linearly
    in g (the first correction, O(g), comes from the adhesive force acting
    on the trajectory and from the onset at x = g^(1/3)).
    """
    lim = 1.5 * beta_fn(0.7, 0.5)
    gs = np.array([1e-3, 1e-4, 1e-5, 1e-6])
    dev = np.array([collide_scaled(g, 0.0, 0, 0, 0, 1e-13, 1000.0, 10**6)[0] / g / lim - 1 for g in gs])
    assert np.all(dev > 0)
    slope = dev / gs
    assert np.all(np.abs(slope / slope[-1] - 1) < 2e-3)  # first order in g
    assert abs(dev[-1]) < 2e-6


def test_weak_adhesion_limit_dimensional(ice_pair):
    # the same limit through the dimensional API: J_c ~ Pi1^0.4 Pi2^0.7 Pi3^-0.2
    p = ice_pair
    gamma, v0 = 1e-9, 0.1
    r = collide(p.R_eff, p.m_eff, p.E_eff, gamma, 0.0, v0, rtol=1e-12)
    g = scaling.adhesion_parameter(p.R_eff, p.m_eff, p.E_eff, gamma, v0)
    assert r.J_c == pytest.approx(1.5 * beta_fn(0.7, 0.5) * g * p.m_eff * v0, rel=1e-4)
