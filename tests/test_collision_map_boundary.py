"""The sticking boundary g_s(beta) against an independent high-precision
reference (tests/boundary_reference.py: double-double Taylor series of the
same scaled equations, g_s as the root of the smooth energy residual)."""
import math

import numpy as np
import pytest
from boundary_reference import TOL, reference_boundary, reference_collision, residual

from cohesive.collision_map.sampling import sticking_boundary
from cohesive.integrator import collide_scaled

#: reference ln g_s (consistent law, pull-off break), computed by tests/boundary_reference.py;
#: the test recomputes them (a change of the reference shows up here)
LN_G_S = {1e-8: 0.354304046289705, 0.03: 0.216425118563546, 1.0: -1.326805569701800,
          10.0: -7.645558426592615, 80.0: -13.883883051632122}


def _scaled(g, beta, rtol):
    return collide_scaled(g, beta, 0, 0, 0, rtol, 2000.0, 200_000)


@pytest.mark.parametrize("g, beta", [(0.5, 0.1), (1e-3, 3.0), (0.01, 1.0), (1e-5, 30.0)])
def test_reference_reproduces_the_integrator_away_from_the_boundary(g, beta):
    # same equations: at rtol 1e-14 the integrator agrees with the reference to ~1e-13
    ref = reference_collision(g, beta)
    assert ref["n_steps"] > 0 and ref["R"] > 0.0
    r = _scaled(g, beta, 1e-14)
    assert r[8] == 0
    assert abs(r[2] - ref["e"]) <= 1e-13 * ref["e"] + 1e-15
    for k, i in (("t_col", 3), ("J", 0), ("J_comp", 1), ("x_max", 4)):
        assert abs(r[i] / ref[k] - 1.0) <= 1e-12, k
    # the reference's own convergence: a 10^4 times looser tolerance changes nothing visible
    loose = reference_collision(g, beta, tol=1e4 * TOL)
    assert abs(loose["e"] - ref["e"]) <= 1e-15 * ref["e"] + 1e-20


def test_reference_boundary_is_a_sign_change_of_the_residual():
    beta = 1.0
    L = reference_boundary(beta, LN_G_S[beta] + 3e-6)
    assert abs(L - LN_G_S[beta]) <= 1e-13
    assert residual(L - 1e-12, beta) > 0.0 > residual(L + 1e-12, beta)
    # R = E - E_break is smooth through the root: equal slopes on both sides
    s_lo = (residual(L - 2e-7, beta) - residual(L - 1e-7, beta)) / 1e-7
    s_hi = (residual(L + 1e-7, beta) - residual(L + 2e-7, beta)) / 1e-7
    assert s_lo > 0.0 and abs(s_hi / s_lo - 1.0) < 1e-3


@pytest.mark.parametrize("beta", [0.03, 1.0, 10.0])
def test_integrator_separates_just_below_the_boundary(beta):
    # before the fix in _integrate a recovery step that dipped below x_b and came back
    # with E < E_break was called stuck: the integrator stuck from 1e-8 (beta 0.03)
    # to 3e-7 (beta 1) below g_s
    L = reference_boundary(beta, LN_G_S[beta])
    for rtol in (1e-12, 1e-13, 1e-14):
        for d in (1e-9, 1e-8, 1e-7):
            assert _scaled(math.exp(L - d), beta, rtol)[8] == 0, (rtol, d)
            assert _scaled(math.exp(L + d), beta, rtol)[8] == 1, (rtol, d)


def test_bisection_locates_the_true_boundary():
    # issue 10: g_s to <= 1e-9 relative (measured: <= 1.1e-11 at rtol 1e-13, the map's)
    beta = np.array(sorted(LN_G_S))
    ref = np.array([reference_boundary(b, LN_G_S[b]) for b in beta])
    assert np.abs(ref - np.array([LN_G_S[b] for b in beta])).max() <= 1e-13
    for rtol, bound in ((1e-12, 2e-10), (1e-13, 5e-11)):
        err = np.abs(sticking_boundary(beta, 0, 0, rtol) - ref)
        assert err.max() <= bound, (rtol, err)


@pytest.mark.slow
def test_bisection_on_the_whole_boundary_range():
    beta = np.exp(np.linspace(math.log(1e-8), math.log(84.0), 12))
    guess = sticking_boundary(beta, 0, 0, 1e-13)
    ref = np.array([reference_boundary(b, L) for b, L in zip(beta, guess)])
    assert np.abs(guess - ref).max() <= 5e-11
    assert np.abs(sticking_boundary(beta, 0, 0, 1e-14) - ref).max() <= 1e-11
