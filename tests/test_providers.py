"""Cohesion providers (cohesive.providers): every kind, both forms, the range
flag, and the hard-sphere model fed by the soft-sphere integrator (the
`direct` provider).

Tolerances: the providers pass the integrator's numbers through, so the
comparisons with :func:`cohesive.integrator.collide` are exact (same kernel,
same inputs).  The `consistent` identity e_m v0 - J_eff/m* = e v0 holds to
round-off of the subtraction m*(e_m - e) v0: 1e-12 relative to v0.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hardsphere_reference import sphere_mass
from numba import njit

from cohesive.hardsphere import AGGLOMERATED, collide_pair, collide_pair_kernel, collide_wall
from cohesive.integrator import collide
from cohesive.physics.properties import identical_pair
from cohesive.providers import (
    DirectIntegrator,
    NoCohesion,
    make_provider,
    provider_outcome,
)
from cohesive.physics.validation import InputError

# the paper's Section 8 particles: r = 5 mm, rho = 1000, E = 7 GPa, nu = 0.25, A = 1e-6 s
R_P, RHO, A = 5e-3, 1000.0, 1e-6
PAIR = identical_pair(R_P, RHO, 7e9, 0.25)
GAMMA = 0.37
SPEEDS = np.array([0.01, 0.047, 0.1, 1.0])


def _args(v0=SPEEDS, gamma=GAMMA):
    return PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, gamma, A, v0


def test_none_with_fixed_restitution():
    e_m, J, Jc, Jr = NoCohesion(restitution=0.8).outcome(*_args())
    np.testing.assert_array_equal(e_m, 0.8)
    for a in (J, Jc, Jr):
        np.testing.assert_array_equal(a, 0.0)


def test_none_takes_e_m_from_the_integrator_at_zero_gamma():
    e_m, J, _, _ = NoCohesion().outcome(*_args())
    np.testing.assert_array_equal(J, 0.0)
    for v, e in zip(SPEEDS, e_m):
        assert e == collide(*_args(v, 0.0), partner=False).e


@pytest.mark.parametrize("v0", SPEEDS)
def test_direct_paper_passes_the_integrator_through(v0):
    ref = collide(*_args(v0))
    e_m, J, Jc, Jr = DirectIntegrator().outcome(*_args(v0))
    assert (e_m, J, Jc, Jr) == (ref.e_m, ref.J_c, ref.J_c_comp, ref.J_c_rec)


def _pair_state(U):
    m = sphere_mass(R_P, RHO)
    return dict(x1=[0, 0, 0], v1=[U, 0.3 * U, 0], w1=[0, 0, 5.0], r1=R_P, m1=m,
                x2=[2 * R_P, 0, 0], v2=[-U, 0, 0], w2=[0, 0, 0], r2=R_P, m2=m)


@pytest.mark.parametrize("v0", SPEEDS)
def test_consistent_identity_pair(v0):
    # the hard-sphere normal rebound equals the soft-sphere rebound e v0 when
    # J_c := J_eff = m* (e_m - e) v0
    ref = collide(*_args(v0))
    e_m, J, _, _ = DirectIntegrator(impulse="consistent").outcome(*_args(v0))
    assert J == pytest.approx(PAIR.m_eff * (ref.e_m - ref.e) * v0, rel=1e-15)
    v1, _, v2, _, agg = collide_pair(**_pair_state(v0 / 2), e_m=e_m, f=0.15, J_c=J)
    assert not agg
    assert -(v1[0] - v2[0]) == pytest.approx(ref.e * v0, rel=1e-12)


@pytest.mark.parametrize("v0", SPEEDS)
def test_consistent_identity_wall(v0):
    # wall: m* = m, R* = r; J_eff enters as a recovery impulse
    m = sphere_mass(R_P, RHO)
    args = (R_P, m, 1.0 / (2 * (1 - 0.25**2) / 7e9), GAMMA, A, v0)
    ref = collide(*args)
    e_m, _, Jc, Jr = DirectIntegrator(impulse="consistent").outcome(*args)
    v, _, dep = collide_wall([0.2 * v0, -v0, 0], [0, 0, 0], R_P, m, [0, -1, 0], e_m, 0.15, Jc, Jr)
    assert not dep
    assert v[1] == pytest.approx(ref.e * v0, rel=1e-12)


def test_paper_model_disagrees_with_the_soft_sphere_rebound():
    # the known inconsistency of docs/model.md §7, with the paper's own particles: at
    # 0.01 m/s the soft-sphere pair rebounds with e ~ 0.94, but
    # J_c = int F_adh dt > e_m m* v0, so the paper's model agglomerates
    v0 = 0.01
    ref = collide(*_args(v0))
    assert ref.e > 0.9
    e_m, J, _, _ = DirectIntegrator().outcome(*_args(v0))
    assert collide_pair(**_pair_state(v0 / 2), e_m=e_m, f=0.15, J_c=J)[4] is True
    e_m, J, _, _ = DirectIntegrator(impulse="consistent").outcome(*_args(v0))
    assert collide_pair(**_pair_state(v0 / 2), e_m=e_m, f=0.15, J_c=J)[4] is False


@pytest.mark.parametrize("impulse", ["paper", "consistent"])
def test_stuck_contact_agglomerates(impulse):
    v0 = 1e-4  # below the sticking speed of these particles
    assert collide(*_args(v0)).stuck
    e_m, J, Jc, Jr = DirectIntegrator(impulse=impulse).outcome(*_args(v0))
    assert J == math.inf and Jr == math.inf and Jc == 0.0  # J_c_comp = 0 when stuck, as for the map kind
    assert collide_pair(**_pair_state(v0 / 2), e_m=e_m, f=0.15, J_c=J)[4] is True


def test_integrator_failure_is_reported():
    with pytest.raises(RuntimeError, match="step cap"):
        DirectIntegrator(max_steps=3).outcome(*_args(0.1))
    kind, ip, fp = DirectIntegrator(max_steps=3).kernel_arrays()
    assert all(math.isnan(x) for x in provider_outcome(kind, ip, fp, *_args(0.1)))


@njit
def _scene_like_kernel(kind, ip, fp, R, m, E, gamma, A, U, x1, x2, w, r, mass, f):
    # what a scene kernel does: provider -> hard-sphere operator, all in numba
    v1 = np.array([U, 0.0, 0.0])
    v2 = np.array([-U, 0.0, 0.0])
    e_m, J_c, _, _ = provider_outcome(kind, ip, fp, R, m, E, gamma, A, 2.0 * U)
    return collide_pair_kernel(x1, v1, w, r, mass, x2, v2, w, r, mass, e_m, f, J_c, 0)


def test_kernel_form_composes_with_the_operators():
    m = sphere_mass(R_P, RHO)
    kind, ip, fp = DirectIntegrator(impulse="consistent").kernel_arrays()
    v1, _, v2, _, regime = _scene_like_kernel(kind, ip, fp, PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, GAMMA, A, 0.05,
                                              np.zeros(3), np.array([2 * R_P, 0, 0]), np.zeros(3), R_P, m, 0.15)
    assert regime != AGGLOMERATED
    assert v2[0] - v1[0] == pytest.approx(collide(*_args(0.1)).e * 0.1, rel=1e-12)


def test_outcome_broadcasts_and_validates():
    e_m, *_ = NoCohesion(restitution=1.0).outcome(PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, GAMMA, A, np.ones((2, 3)))
    assert e_m.shape == (2, 3)
    with pytest.raises(InputError, match=r"v0\[1\]"):
        NoCohesion().outcome(*_args(np.array([0.1, -0.1])))
    with pytest.raises(InputError, match="gamma"):
        DirectIntegrator().outcome(*_args(0.1, -1.0))


def test_make_provider():
    assert make_provider({"kind": "none", "restitution": 1.0}) == NoCohesion(restitution=1.0)
    assert make_provider({"kind": "direct", "impulse": "consistent"}) == DirectIntegrator(impulse="consistent")
    for kind in ("paper", "consistent"):
        with pytest.raises(InputError, match="needs keys e_m, impulse"):
            make_provider({"kind": kind})
    with pytest.raises(InputError, match="unknown"):
        make_provider({"kind": "magic"})
    with pytest.raises(InputError, match="restitutoin"):
        make_provider({"kind": "none", "restitutoin": 1.0})
    with pytest.raises(InputError, match="restitution"):
        NoCohesion(restitution=1.5)
    with pytest.raises(InputError, match="impulse"):
        DirectIntegrator(impulse="gross")
    with pytest.raises(InputError, match="method"):
        DirectIntegrator(method="euler")


# ---------------------------------------------------------------- closure providers
def test_paper_provider_from_printed_closures_matches_the_closures():
    """kind paper: e_m and J_c are the closures' own predictions (J_c acts on recovery)."""
    import warnings

    from cohesive.closures import ClosureRangeWarning
    from cohesive.providers import ClosureProvider, load_closure

    prov = make_provider({"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B",
                          "on_out_of_range": "ignore"})
    assert isinstance(prov, ClosureProvider) and prov.model == "paper"
    v0 = np.array([0.01, 0.05, 0.2])
    e_m, J, Jc, Jr = prov.outcome(PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, GAMMA, A, v0)
    em_c = load_closure("printed:eq37_printed")
    jc_c = load_closure("printed:eq34_reading_B")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClosureRangeWarning)
        np.testing.assert_allclose(e_m, np.clip(em_c.predict(PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, GAMMA, A, v0), 0, 1),
                                   rtol=1e-12)
        np.testing.assert_allclose(J, jc_c.predict(PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, GAMMA, A, v0), rtol=1e-12)
    np.testing.assert_array_equal(Jc, 0.0)
    np.testing.assert_array_equal(Jr, J)
    # no cohesion at gamma = 0
    _, J0, _, _ = prov.outcome(PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, 0.0, A, v0)
    np.testing.assert_array_equal(J0, 0.0)


def test_closure_provider_warns_or_refuses_outside_the_fitted_range():
    from cohesive.closures import ClosureRangeError, ClosureRangeWarning

    spec = {"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B"}
    # the paper's ice particles are far outside the printed Eq. 34/37 boxes
    with pytest.warns(ClosureRangeWarning, match="outside its fitted range"):
        make_provider(spec).outcome(*_args(0.05))
    with pytest.raises(ClosureRangeError):
        make_provider({**spec, "on_out_of_range": "error"}).outcome(*_args(0.05))


def test_closure_provider_kind_checks_the_impulse_target():
    with pytest.raises(InputError, match="expected one of"):
        make_provider({"kind": "consistent", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B"})
    with pytest.raises(InputError, match="on_out_of_range"):
        make_provider({"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B",
                       "on_out_of_range": "sometimes"})
    with pytest.raises(InputError, match="unknown"):
        make_provider({"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B", "x": 1})


def test_closure_provider_kernel_form_equals_python_form():
    prov = make_provider({"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B",
                          "on_out_of_range": "ignore"})
    kind, ip, fp = prov.kernel_arrays()
    py = prov.outcome(*_args(0.07))
    nb = provider_outcome(kind, ip, fp, PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, GAMMA, A, 0.07)
    assert tuple(float(v) for v in py) == nb


# ---------------------------------------------------------------- fixed kind, sticking, range flag
def test_fixed_kind_and_none_with_restitution_are_one_mechanism():
    from cohesive.providers import KIND_FIXED, FixedOutcome

    k1, ip1, fp1 = FixedOutcome(0.8, 0.0).kernel_arrays()
    k2, ip2, fp2 = NoCohesion(restitution=0.8).kernel_arrays()
    assert k1 == k2 == KIND_FIXED and np.array_equal(fp1, fp2)
    assert provider_outcome(k1, ip1, fp1, *_args(0.1)) == (0.8, 0.0, 0.0, 0.0)
    assert FixedOutcome(0.5, 2e-6).outcome(*_args(0.1))[3] == 2e-6  # J_c acts on recovery
    assert make_provider({"kind": "fixed", "e_m": 0.5, "J_c": 2e-6}, name="f") == FixedOutcome(0.5, 2e-6)
    with pytest.raises(InputError, match="e_m"):
        FixedOutcome(1.2)


def test_closure_sticking_speed_gives_infinite_impulse(tmp_path):
    from cohesive.closures.model import Closure
    from cohesive.providers import closure_files

    # v_stick = C R*/A = 0.02 m/s for R* = 2.5 mm, A = 1 us
    vs = Closure(name="vs", target="v_stick", form="power", scale="R_over_A", inputs=("Pi1Pi3", "Pi2"),
                 parameters=(("C", 8e-6), ("a", 0.0), ("b", 0.0)),
                 validity=(("Pi1Pi3", 0.0, 1e30), ("Pi2", 0.0, 1e30)))
    path = tmp_path / "vs.json"
    vs.save(path)
    spec = {"kind": "closure", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B",
            "v_stick": str(path)}
    kind, ip, fp = make_provider(spec).kernel_arrays()
    assert provider_outcome(kind, ip, fp, *_args(0.019))[1] == np.inf
    assert np.isfinite(provider_outcome(kind, ip, fp, *_args(0.021))[1])
    # e_m never above 1 (Eq. 37 exceeds 1 at small Y)
    assert provider_outcome(kind, ip, fp, *_args(1e-7))[0] == 1.0
    assert closure_files(spec) == [str(path)]


def test_in_range_flag_of_the_kernel_form():
    from dataclasses import replace

    from cohesive.providers import provider_in_range
    from cohesive.providers.kernel import in_range_batch

    paper = make_provider({"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B"})
    kind, ip, fp = paper.kernel_arrays()
    # the Section 8 particles: outside Eq. 37's (X, Y) box already
    assert not provider_in_range(kind, ip, fp, *_args(0.05))
    for k in (DirectIntegrator(), NoCohesion(), NoCohesion(restitution=0.5)):
        assert provider_in_range(*k.kernel_arrays(), *_args(0.05))
    # widen the boxes one closure at a time: e_m always counts, the impulse only for gamma > 0
    wide_e = replace(paper.e_m, validity=tuple((n, 0.0, 1e30) for n, _, _ in paper.e_m.validity))
    wide_j = replace(paper.impulse, validity=tuple((n, 0.0, 1e30) for n, _, _ in paper.impulse.validity))
    half = replace(paper, e_m=wide_e)
    assert not provider_in_range(*half.kernel_arrays(), *_args(0.05))
    assert provider_in_range(*half.kernel_arrays(), *_args(0.05, 0.0))
    both = replace(half, impulse=wide_j)
    assert provider_in_range(*both.kernel_arrays(), *_args(0.05))
    # the batch form agrees with the Python form's mask
    v0 = np.geomspace(1e-3, 1.0, 7)
    flags = np.empty(v0.size, dtype=bool)
    flat = [np.full(v0.size, float(q)) for q in _args(0.0)[:5]] + [v0]
    in_range_batch(kind, ip, fp, *flat, flags)
    x = paper.e_m.input_matrix(*flat)
    np.testing.assert_array_equal(flags, ~paper.e_m.out_of_range(x) & ~paper.impulse.out_of_range(
        paper.impulse.input_matrix(*flat)))
