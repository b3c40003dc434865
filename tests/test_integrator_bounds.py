"""Physical bounds of every result, for every method and break point (issue 11 items 2, 3)."""
import math

import numpy as np
import pytest

from cohesive.integrator import collide, collide_batch
from cohesive.integrator import kernels
from cohesive.integrator.outputs import STATUS_STUCK, STATUS_UNPHYSICAL
from cohesive.integrator.reference import collide_reference
from cohesive.study.performance import random_pi_sample

# the example (ice-like, R* = 0.02 m): RK4 in time returned e = 1e8..1e31 with status 0
SBE = dict(R_eff=0.02, m_eff=0.134, E_eff=3.73e9, A=1e-5, v0=0.002)


@pytest.mark.parametrize("method, kw, tol", [("rk4", {}, 1e-5), ("paper", {}, 1e-7)])
@pytest.mark.parametrize("gamma", [0.3, 1.0])
@pytest.mark.parametrize("law", ["consistent", "paper"])
def test_time_stepping_reaches_the_stable_branch_end(method, kw, tol, gamma, law):
    ref = collide(gamma=gamma, **SBE, dissipation=law, break_point="stable-branch-end", partner=False)
    r = collide(gamma=gamma, **SBE, method=method, dissipation=law, break_point="stable-branch-end", partner=False, **kw)
    assert ref.status == 0 and r.status == 0
    assert r.e == pytest.approx(ref.e, rel=tol)
    assert r.J_c == pytest.approx(ref.J_c, rel=tol)


def _assert_bounded(out, gamma):
    st = out["status"]
    bad = st < 0
    for k in ("J_c", "J_c_comp", "J_c_rec", "e", "t_col", "a_max", "delta_max", "J_el", "J_dis"):
        assert np.all(np.isnan(out[k][bad])), f"{k} is a number for a failed collision"
    ok = st == 0
    e = out["e"][ok]
    assert np.all((e >= 0.0) & (e <= 1.0 + 1e-6)), e[(e < 0) | (e > 1 + 1e-6)]
    pos = ok & (gamma > 0)
    for k in ("J_c", "J_c_comp", "J_c_rec"):
        assert np.all(out[k][pos] >= -1e-12 * np.abs(out["J_c"][pos])), k
    assert np.all(out["J_c_comp"][st == STATUS_STUCK] >= 0.0)


@pytest.mark.parametrize("brk", ["pull-off", "stable-branch-end"])
@pytest.mark.parametrize("method, kw", [("rk4", {"steps_per_hertz_time": 60.0}), ("rk4", {"steps_per_hertz_time": 250.0}),
                                        ("default", {"rtol": 1e-6})])
def test_no_number_outside_physical_bounds(brk, method, kw):
    # coarse RK4 on 2-4 decades around the paper's Pi box: many go unstable
    df = random_pi_sample(120, 3)
    args = [df[k].to_numpy() for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")]
    out = collide_batch(*args, method=method, break_point=brk, partner=False, **kw)
    _assert_bounded(out, args[3])
    assert np.any(out["status"] >= 0)


def test_negative_impulse_gets_a_status():
    # the output check itself, on a made-up end state with J_c < 0
    y = np.array([0.9, -0.5, 3.0, -1e-3, 1.0, 0.0])
    out = kernels._outputs(0.1, 0.0, kernels.METHOD_DEFAULT, 0, 0, 0, y, 1.0, 0.0, 10, 100)
    assert out[8] == STATUS_UNPHYSICAL and all(math.isnan(v) for v in out[:8])


# issue 11 item 3: heavily damped, proved trapped before the maximum compression
TRAPPED = (8.12e-3, 1.39e-2, 8.66e8, 0.787, 6.7e-5, 2.1e-3)


@pytest.mark.parametrize("law", ["paper", "consistent"])
def test_trapped_pair_records_the_true_maximum(law):
    r = collide(*TRAPPED, dissipation=law, partner=False)
    ref = collide_reference(*TRAPPED, dissipation=law, method="Radau")
    assert r.status == STATUS_STUCK and ref.stuck
    assert r.a_max == pytest.approx(ref.a_max, rel=1e-7)
    assert r.delta_max == pytest.approx(ref.delta_max, rel=1e-6)
    assert r.J_c_comp == pytest.approx(ref.J_c_comp, rel=1e-6)


# A trapped, overdamped pair that creeps up to the JKR equilibrium from below never reaches
# it: its maximum compression is the equilibrium itself (a supremum; F_el = 0 at x^3 = 3g/2,
# the zero-load JKR radius a0 = (9 pi gamma R*^2/E*)^(1/3) of jkr.equilibrium_radius), and the
# adhesive impulse up to it diverges.  Before, the integrator stopped at a speed below w_small
# and reported that state: a_max short by up to 7e-7 (rtol 1e-10) and J_c_comp 10-20 % apart
# between rtols.  (g, beta) from a scan of the stuck side: creeping points (the overshooting
# ones keep their true turning point, test_trapped_pair_records_the_true_maximum).
CREEPING = [(1e3, 0.178), (129.0, 1.0), (30.1, 3.16), (75.5, 100.0)]


@pytest.mark.parametrize("g, beta", CREEPING)
@pytest.mark.parametrize("law", ["consistent", "paper"])
def test_creeping_trapped_pair_has_the_equilibrium_as_its_maximum(g, beta, law):
    from cohesive.physics import jkr

    x_eq = (1.5 * g) ** (1.0 / 3.0)
    for rtol in (1e-10, 1e-12):
        r = kernels.collide_scaled(g, beta, kernels.METHOD_DEFAULT, jkr.dissipation_code(law), 0, rtol, 0.0, 200_000)
        assert r[8] == STATUS_STUCK
        assert r[4] == pytest.approx(x_eq, rel=1e-14)  # a_max/a_H = x_eq^2
        assert r[5] == pytest.approx(x_eq**4 - g * x_eq, rel=1e-14)  # delta_max/delta_H at x_eq
        assert r[1] == math.inf and r[0] == math.inf  # J_comp diverges, J = inf (stuck)


def test_creeping_trapped_pair_in_si_units():
    from cohesive.physics import jkr, scaling

    R, m, E, gamma, A, v0 = 2.5e-3, 2.6e-4, 3.7e9, 0.37, 2e-3, 1e-6  # g = 116, beta = 7.1
    g, beta = scaling.adhesion_parameter(R, m, E, gamma, v0), scaling.damping_parameter(R, m, E, A, v0)
    assert g > 50 and beta > 1  # deep in the creeping part of the stuck side
    r = collide(R, m, E, gamma, A, v0, partner=False)
    a0 = jkr.equilibrium_radius(R, E, gamma)
    assert r.stuck and r.a_max == pytest.approx(a0, rel=1e-12)
    assert r.delta_max == pytest.approx(jkr.overlap(a0, R, E, gamma), rel=1e-10)
    assert r.J_c == r.J_c_comp == r.J_c_rec == math.inf
    # a bounded pair with J_c_comp = inf is valid: every stuck pair has J_c = J_c_rec = inf
    out = collide_batch(*(np.array([v]) for v in (R, m, E, gamma, A, v0)))
    assert out["status"][0] == STATUS_STUCK and out["J_c_comp"][0] == math.inf and out["J_c_rec"][0] == math.inf
