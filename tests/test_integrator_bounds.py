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
