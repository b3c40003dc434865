"""Numerical properties of the integrator: invariance, convergence, extremes."""
import math

import numpy as np
import pytest

from cohesive.physics import groups, hertz
from cohesive.integrator import collide, collide_batch
from cohesive.integrator.kernels import SCALED_HERTZ_TIME, collide_scaled
from cohesive.integrator.reference import collide_reference
from cohesive.physics.validation import InputError


def dimensionless(r, R, m, E, gamma, A, v0):
    """Outputs made dimensionless with the units of Eq. 33 (v0 gamma A^2 etc.)."""
    return np.array([r.J_c / (v0 * gamma * A * A), r.J_c_comp / (v0 * gamma * A * A), r.e, r.e_m,
                     r.t_col / A, r.a_max / (v0 * A), r.delta_max / (v0 * A)])


@pytest.mark.parametrize("pis", [(5e5, 1e13, 500.0), (2e4, 3e9, 50.0), (1e7, 1e15, 1e4)])
def test_pi_invariance_over_twelve_decades(pis):
    """One Pi point realised from nanoparticles to boulders: identical dimensionless outputs."""
    Pi1, Pi2, Pi3 = pis
    ref = None
    for scale in [1e-9, 1e-6, 1e-3, 1.0, 1e3]:  # length scale: 12 decades
        R = 0.01 * scale
        v0 = 0.05 * scale**0.5
        gamma = 0.3 * scale**-0.7
        d = groups.from_impulse_groups(Pi1, Pi2, Pi3, R, v0, gamma)
        args = [float(d[k]) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")]
        p = groups.impulse_groups(*args)
        assert np.allclose(p, pis, rtol=1e-13)
        r = collide(*args)
        assert r.status in (0, 1)
        out = dimensionless(r, *args)
        if ref is None:
            ref = out
            continue
        finite = np.isfinite(ref)
        assert np.array_equal(finite, np.isfinite(out))
        np.testing.assert_allclose(out[finite], ref[finite], rtol=1e-10, atol=0)


def _rk4_errors(g, beta, Ns):
    exact = collide_scaled(g, beta, 0, 0, 0, 1e-14, 1.0, 10**7)
    errs = []
    for N in Ns:
        r = collide_scaled(g, beta, 1, 0, 0, 1e-10, float(N), 10**8)
        errs.append([abs(r[i] - exact[i]) for i in (0, 2, 3)])  # J, e, t_col
    return np.array(errs)


def test_rk4_observed_order_is_four():
    """With adhesion the time formulation is smooth: RK4 converges at order 4.

    (Without adhesion it is not: the Hertz force ~ delta^(3/2) and the
    viscoelastic force ~ delta^(1/2) are singular at both ends of the
    contact, which limits RK4 in time to order ~1.5-2.5; docs/integrator.md.)
    """
    Ns = [100, 200, 400]
    errs = _rk4_errors(0.3, 0.02, Ns)
    orders = np.log2(errs[:-1] / errs[1:])
    assert np.all(orders > 3.8) and np.all(orders < 4.2), orders


def test_default_converges_without_adhesion():
    """The regularised default keeps converging where RK4 in time degrades."""
    exact = collide_scaled(0.0, 0.02, 0, 0, 0, 1e-14, 1.0, 10**7)
    errs = [abs(collide_scaled(0.0, 0.02, 0, 0, 0, rt, 1.0, 10**7)[2] - exact[2]) for rt in (1e-6, 1e-8, 1e-10, 1e-12)]
    assert errs[-1] < 1e-12 and all(b < a for a, b in zip(errs, errs[1:]))


@pytest.mark.parametrize("gamma, A, v0", [(0.37, 1e-6, 0.1), (0.1, 1e-5, 0.02), (0.0, 1e-5, 0.1), (0.37, 1e-5, 0.5)])
def test_paper_and_default_agree(ice_pair, gamma, A, v0):
    p = ice_pair
    a = collide(p.R_eff, p.m_eff, p.E_eff, gamma, A, v0, method="paper")
    b = collide(p.R_eff, p.m_eff, p.E_eff, gamma, A, v0)
    for k in ("J_c", "J_c_comp", "e", "e_m", "t_col", "a_max", "delta_max"):
        va, vb = getattr(a, k), getattr(b, k)
        assert va == pytest.approx(vb, rel=1e-7, abs=1e-300), k
    # the baseline costs ~10^5 steps, the default ~40
    assert a.n_eval > 1000 * b.n_eval / 3


@pytest.mark.parametrize("gamma, A, v0", [(0.37, 1e-6, 0.1), (0.37, 0.0, 0.02), (0.0, 1e-5, 0.1), (0.8, 3e-6, 0.3)])
def test_default_agrees_with_independent_solve_ivp(ice_pair, gamma, A, v0):
    """solve_ivp (DOP853, rtol 1e-12) in dimensional time through different code paths."""
    p = ice_pair
    ref = collide_reference(p.R_eff, p.m_eff, p.E_eff, gamma, A, v0)
    r = collide(p.R_eff, p.m_eff, p.E_eff, gamma, A, v0)
    assert not ref.stuck and not r.stuck
    for k in ("e", "t_col", "a_max", "delta_max"):
        assert getattr(r, k) == pytest.approx(getattr(ref, k), rel=1e-9), k
    if gamma > 0:
        assert r.J_c == pytest.approx(ref.J_c, rel=1e-9)


def test_batch_equals_single(ice_pair):
    p = ice_pair
    rng = np.random.default_rng(3)
    v0 = 10 ** rng.uniform(-4, 0, 40)
    gamma = rng.uniform(0, 1, 40)
    A = 10 ** rng.uniform(-7, -4, 40)
    out = collide_batch(p.R_eff, p.m_eff, p.E_eff, gamma, A, v0, threads=2)
    for i in range(40):
        r = collide(p.R_eff, p.m_eff, p.E_eff, gamma[i], A[i], v0[i])
        for k in ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max"):
            assert out[k][i] == getattr(r, k) or (math.isnan(out[k][i]) and math.isnan(getattr(r, k)))
        assert out["stuck"][i] == r.stuck and out["status"][i] == r.status


def test_batch_is_thread_count_independent(ice_pair):
    p = ice_pair
    v0 = np.geomspace(1e-4, 1, 64)
    a = collide_batch(p.R_eff, p.m_eff, p.E_eff, 0.37, 1e-6, v0, threads=1)
    b = collide_batch(p.R_eff, p.m_eff, p.E_eff, 0.37, 1e-6, v0, threads=2)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


def test_gamma_to_zero_is_continuous(ice_pair):
    p = ice_pair
    r0 = collide(p.R_eff, p.m_eff, p.E_eff, 0.0, 1e-5, 0.1)
    for gamma in [1e-12, 1e-16, 1e-20]:
        r = collide(p.R_eff, p.m_eff, p.E_eff, gamma, 1e-5, 0.1)
        assert r.status == 0
        # J_c ~ gamma^(1/2) -> 0, e -> e_m with an O(g) ~ sqrt(gamma) deviation
        assert r.e == pytest.approx(r0.e, abs=1e-3 * math.sqrt(gamma / 1e-12) + 1e-12)
        assert r.J_c < 1e-4 * p.m_eff * 0.1 * math.sqrt(gamma / 1e-12)


@pytest.mark.parametrize("E_eff", [1e5, 1e7, 1e9, 1e12])
@pytest.mark.parametrize("gamma, A", [(0.0, 0.0), (0.37, 0.0), (0.37, 1e-5), (0.0, 1e-3), (1.0, 1e-3), (1.0, 1e-1)])
def test_extremes_terminate_with_a_status(E_eff, gamma, A):
    for v0 in [1e-4, 1e-2, 1.0, 30.0]:
        r = collide(0.005, 1e-3, E_eff, gamma, A, v0)
        assert r.status in (0, 1), (r.status, r.message)
        assert math.isfinite(r.a_max) and math.isfinite(r.delta_max)
        if r.status == 0:
            assert 0.0 <= r.e <= 1.0 + 1e-9 and math.isfinite(r.J_c) and r.J_c >= 0


@pytest.mark.parametrize("factor", [100.0, 1e5])
def test_pi_far_outside_paper_ranges(factor):
    """Pi values 100x (and 1e5x) outside the printed ranges, corners of the box."""
    lo = np.array([1.67e5, 5.4e12, 162.0]) / factor
    hi = np.array([1.167e6, 2.76e13, 1620.0]) * factor
    corners = np.array(np.meshgrid(*zip(lo, hi), indexing="ij")).reshape(3, -1).T
    d = groups.from_impulse_groups(corners[:, 0], corners[:, 1], corners[:, 2], 0.01, 0.05, 0.3)
    out = collide_batch(d["R_eff"], d["m_eff"], d["E_eff"], d["gamma"], d["A"], d["v0"])
    assert np.all(np.isin(out["status"], (0, 1)))
    assert np.all(np.isfinite(out["e_m"]))


def test_heavy_damping_gamma_zero_creeps_out():
    """beta >> 1 without adhesion: e_m -> 0, the collision still ends (x cut-off),
    in a bounded number of steps (the default switches to Radau IIA when stiff)."""
    for beta in [10.0, 100.0, 1000.0, 1e4, 1e6]:
        r = collide_scaled(0.0, beta, 0, 0, 0, 1e-10, 1.0, 10**6)
        assert r[8] == 0 and 0 <= r[2] < 1e-4
        assert r[3] > SCALED_HERTZ_TIME
        assert r[9] < 5000


def test_gamma_zero_coasting_exit_time_is_converged():
    """beta >~ 50 without adhesion: e ~ 1e-10, and below x_cut = 1e-3 the pair coasts
    out over delta/e ~ 1e-2 of t_col ~ 2000.  t_col includes that free-flight
    remainder, so it agrees with scipy's Radau (integrated to delta = 0) to 1e-9 and
    does not depend on rtol; closing the contact at the cut lost up to 3.5e-6 of
    t_col (and 6e-7 of e), varying with where the last step landed."""
    R, m, E, v0 = 1e-3, 1e-5, 1e9, 0.1
    beta = 99.0
    A = beta * hertz.max_overlap(R, m, E, v0) / v0
    ref = collide_reference(R, m, E, 0.0, A, v0, method="Radau", rtol=1e-13, atol_scale=1e-20, t_max_hertz=1e4)
    for rtol in (1e-12, 1e-14):
        r = collide(R, m, E, 0.0, A, v0, rtol=rtol)
        assert r.status == 0 and not ref.stuck
        assert r.t_col == pytest.approx(ref.t_col, rel=1e-9)
        assert r.e == pytest.approx(ref.e, rel=1e-8)  # e ~ 4.6e-11
    for beta in (52.4, 65.6, 81.3):
        t = [collide_scaled(0.0, beta, 0, 0, 0, rtol, 1.0, 10**6)[3] for rtol in (1e-11, 1e-12, 1e-13, 1e-14)]
        assert max(t) / min(t) - 1.0 <= 1e-10, (beta, t)


@pytest.mark.parametrize("A, v0", [(3e-4, 0.1), (1e-3, 0.3)])
def test_stiff_path_agrees_with_scipy_radau(ice_pair, A, v0):
    """Heavily damped (beta ~ 10-50): the implicit continuation against scipy's Radau in time."""
    p = ice_pair
    r = collide(p.R_eff, p.m_eff, p.E_eff, 0.0, A, v0)
    ref = collide_reference(p.R_eff, p.m_eff, p.E_eff, 0.0, A, v0, method="Radau", rtol=1e-11, t_max_hertz=1e5)
    assert r.status == 0 and not ref.stuck
    assert r.t_col == pytest.approx(ref.t_col, rel=1e-7)
    # e ~ 1e-6 ... 1e-9 here: compare on the scale of v0
    assert r.e == pytest.approx(ref.e, abs=1e-12)


def test_strong_overdamped_adhesion_sticks():
    """Large g and beta: an overdamped approach to equilibrium is detected as stuck."""
    r = collide_scaled(8.07, 6.96, 0, 0, 0, 1e-10, 1.0, 10**6)
    assert r[8] == 1
    assert r[4] == pytest.approx((1.5 * 8.07) ** (1 / 3), rel=1e-4)  # a_max -> equilibrium


def test_step_cap_returns_status():
    r = collide(0.0025, 2.6e-4, 3.7e9, 0.37, 1e-6, 0.1, max_steps=5)
    assert r.status == -1 and not r.success and "cap" in r.message


@pytest.mark.parametrize("brk", ["pull-off", "stable-branch-end"])
def test_break_options_ordering(ice_pair, brk):
    p = ice_pair
    r = collide(p.R_eff, p.m_eff, p.E_eff, 0.37, 1e-6, 0.1, break_point=brk)
    assert r.status == 0


def test_stable_branch_end_breaks_later(ice_pair):
    """Breaking at the end of the stable branch: longer contact, more cohesive impulse."""
    p = ice_pair
    a = collide(p.R_eff, p.m_eff, p.E_eff, 0.37, 0.0, 0.05)
    b = collide(p.R_eff, p.m_eff, p.E_eff, 0.37, 0.0, 0.05, break_point="stable-branch-end")
    assert b.t_col > a.t_col and b.J_c > a.J_c and b.e < a.e


@pytest.mark.parametrize(
    "kwargs, key",
    [
        (dict(R_eff=0.0), "R_eff"), (dict(m_eff=-1.0), "m_eff"), (dict(E_eff=float("nan")), "E_eff"),
        (dict(gamma=-0.1), "gamma"), (dict(A=-1e-6), "A"), (dict(v0=0.0), "v0"), (dict(v0=float("inf")), "v0"),
        (dict(method="euler"), "method"), (dict(dissipation="x"), "dissipation"), (dict(break_point="x"), "break"),
        (dict(rtol=0.5), "rtol"), (dict(steps_per_hertz_time=-3), "steps_per_hertz_time"),
    ],
)  # fmt: skip
def test_bad_inputs(kwargs, key):
    base = dict(R_eff=0.0025, m_eff=2.6e-4, E_eff=3.7e9, gamma=0.37, A=1e-6, v0=0.1)
    base.update(kwargs)
    args = [base.pop(k) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")]
    with pytest.raises(InputError, match=key):
        collide(*args, **base)


def test_bad_batch_input_names_index():
    with pytest.raises(InputError, match=r"v0\[2\]"):
        collide_batch(0.0025, 2.6e-4, 3.7e9, 0.37, 1e-6, [0.1, 0.2, -0.3])


def test_stress_ten_decades_beyond_paper_ranges():
    """Log-uniform Pi over 10 decades beyond the printed box on every side:
    every point ends physically (separated or stuck) in a bounded number of steps."""
    rng = np.random.default_rng(5)
    lo = np.log10([1.67e5, 5.4e12, 162.0]) - 10
    hi = np.log10([1.167e6, 2.76e13, 1620.0]) + 10
    P = 10 ** rng.uniform(lo, hi, (1500, 3))
    d = groups.from_impulse_groups(P[:, 0], P[:, 1], P[:, 2], 0.01, 0.05, 0.3)
    out = collide_batch(d["R_eff"], d["m_eff"], d["E_eff"], d["gamma"], d["A"], d["v0"], threads=2)
    assert np.all(np.isin(out["status"], (0, 1)))
    assert out["n_steps"].max() < 2000
    ok = out["status"] == 0
    assert np.all((out["e"][ok] >= 0) & (out["e"][ok] <= 1 + 1e-9)) and np.all(np.isfinite(out["J_c"][ok]))
    assert np.all((out["e_m"] >= 0) & (out["e_m"] <= 1 + 1e-9))
