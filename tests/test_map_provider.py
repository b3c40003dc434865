"""Providers of kind map (issue 10, item 7): the collision map in the scenes.

The map provider's numba form must return exactly what
:meth:`CollisionMap.evaluate` returns (same kernel, flattened arrays), agree
with the ``direct`` provider it stands for to the map's accuracy (the test map
is built at tol 1e-6 on a reduced domain, so impulses to ~1e-5 relative and
the stuck flag everywhere except within 1e-6 of the sticking boundary), fall
back to that provider outside its domain and count the fall-backs in the
scene record like out-of-range closure collisions.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from cohesive.collision_map import MapSpec, make
from cohesive.physics import scaling
from cohesive.physics.properties import identical_pair
from cohesive.physics.validation import InputError
from cohesive.providers import MapProvider, make_provider, provider_files, provider_in_range, provider_outcome
from cohesive.providers.kernel import outcome_batch

# the paper's Section 8 particles (r = 5 mm ice), A = 1e-6 s
PAIR = identical_pair(5e-3, 1000.0, 7e9, 0.25)
A = 1e-6
#: reduced domain around the Section 8 collisions (g of 0.0074 ... 0.37 J/m^2 at 1e-5 ... 1 m/s: 4e-3 ... 29,
#: beta 6e-3 ... 0.06)
MAP_SPEC = MapSpec(g_min=1e-3, g_max=100.0, beta_min=1e-3, beta_max=1.0, degree=8, tol=1e-6, rtol=1e-13)


@pytest.fixture(scope="module")
def map_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("map") / "consistent_pull-off.npz"
    make(MAP_SPEC, log=lambda *_: None).save(path)
    return str(path)


@pytest.fixture(scope="module")
def providers(map_file):
    return {imp: make_provider({"kind": "map", "file": map_file, "impulse": imp}, name=f"map_{imp}")
            for imp in ("paper", "consistent")}


def _sample(n, seed, gammas=(0.0, 0.0074, 0.037, 0.37)):
    """Collisions of the Section 8 particles: log-uniform speeds, a few gammas."""
    rng = np.random.default_rng(seed)
    v = np.exp(rng.uniform(np.log(1e-5), np.log(1.0), n))
    g = rng.choice(np.asarray(gammas), n)
    return [np.full(n, PAIR.R_eff), np.full(n, PAIR.m_eff), np.full(n, PAIR.E_eff), g, np.full(n, A), v]


def _batch(provider, flat):
    out = np.empty((flat[0].size, 4))
    outcome_batch(*provider.kernel_arrays(), *flat, out)
    return out


@njit
def _user_kernel(kind, ip, fp, R, m, E, gamma, A, v):
    """A kernel of one's own calling the provider dispatcher (as the scene engine does)."""
    out = np.empty((v.shape[0], 4))
    for i in range(v.shape[0]):
        out[i] = provider_outcome(kind, ip, fp, R[i], m[i], E[i], gamma[i], A[i], v[i])
    return out


def test_kernel_form_equals_collision_map_evaluate(providers):
    flat = _sample(400, 1)
    cm = providers["paper"].map
    ref = cm.evaluate(*flat)
    assert ref["stuck"].any() and (~ref["stuck"]).any() and not ref["fallback"].any()
    for imp, p in providers.items():
        out = _user_kernel(*p.kernel_arrays(), *flat)
        np.testing.assert_array_equal(out[:, 0], ref["e_m"])
        sep = ~ref["stuck"]
        J = ref["J_c"] if imp == "paper" else ref["J_eff"]
        np.testing.assert_array_equal(out[sep, 1], J[sep])
        if imp == "paper":
            np.testing.assert_array_equal(out[sep, 2], ref["J_c_comp"][sep])
            np.testing.assert_array_equal(out[sep, 3], ref["J_c_rec"][sep])
        else:
            assert (out[sep, 2] == 0).all() and (out[sep, 3] == out[sep, 1]).all()
        assert (out[ref["stuck"], 1] == math.inf).all() and (out[ref["stuck"], 2] == 0).all()
        # the Python form is the same kernel
        e_m, J_c, _, _ = p.outcome(*flat)
        np.testing.assert_array_equal(e_m, out[:, 0])
        np.testing.assert_array_equal(J_c, out[:, 1])


@pytest.mark.parametrize("impulse", ["paper", "consistent"])
def test_map_provider_agrees_with_direct(providers, impulse):
    flat = _sample(300, 2)
    p = providers[impulse]
    assert p.reference == make_provider({"kind": "direct", "impulse": impulse})
    a, b = _batch(p, flat), _batch(p.reference, flat)
    g = scaling.adhesion_parameter(*flat[:4], flat[5])
    beta = scaling.damping_parameter(*flat[:3], flat[4], flat[5])
    with np.errstate(divide="ignore"):
        near = np.abs(np.log(g) - p.map.boundary_ln_g(beta)) < 1e-6
    stuck_a, stuck_b = np.isinf(a[:, 1]), np.isinf(b[:, 1])
    assert stuck_b.sum() > 20 and (~stuck_b & (flat[3] > 0)).sum() > 20
    np.testing.assert_array_equal(stuck_a[~near], stuck_b[~near])
    sep = ~stuck_a & ~stuck_b & (flat[3] > 0)
    assert np.max(np.abs(a[:, 0] / b[:, 0] - 1)) < 1e-5  # e_m
    if impulse == "paper":
        assert np.max(np.abs(a[sep, 1] / b[sep, 1] - 1)) < 1e-4
    # J_eff = m*(e_m - e) v0 is a difference: its error is absolute, in units of m* v0
    assert np.max(np.abs(a[sep, 1] - b[sep, 1]) / (flat[1] * flat[5])[sep]) < 1e-5
    np.testing.assert_array_equal(a[flat[3] == 0, 1], 0.0)
    # the scene outcome (Eq. 12: agglomerates iff J_c > 0 and J_c >= e_m m* v0)
    agg = [(x[:, 1] > 0) & (x[:, 1] >= x[:, 0] * flat[1] * flat[5]) for x in (a, b)]
    np.testing.assert_array_equal(agg[0][~near], agg[1][~near])


def test_outside_the_domain_falls_back_to_direct_and_is_counted(providers):
    from cohesive.scenes.common import Material
    from cohesive.scenes.pair import PairScene, run_pair

    p = providers["paper"]
    # 1e-7 m/s: g = 460 > g_max = 100 at 0.37 J/m^2; 0.5 m/s: inside
    for v0, inside in ((1e-7, False), (0.5, True)):
        args = (PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, 0.37, A, v0)
        assert provider_in_range(*p.kernel_arrays(), *args) is inside
        if not inside:
            assert provider_outcome(*p.kernel_arrays(), *args) == provider_outcome(*p.reference.kernel_arrays(), *args)
    # the engine records the fall-back where closure kinds record out-of-range collisions
    mat = Material.from_config({"radius": 5e-3, "density": 1000.0, "youngs_modulus": 7e9, "poisson_ratio": 0.25,
                                "A": A})
    scene = PairScene.from_config({"friction": 0.15}, mat)
    assert run_pair(scene, p, 0.37, 0.5e-7, 0.0)["out_of_range_fraction"] == 1.0
    assert run_pair(scene, p, 0.37, 0.25, 0.0)["out_of_range_fraction"] == 0.0
    # on_out_of_range: error refuses in the Python form
    from cohesive.closures import ClosureRangeError

    strict = MapProvider(file=p.file, on_out_of_range="error", name="strict")
    with pytest.raises(ClosureRangeError, match="outside the collision map's domain"):
        strict.outcome(PAIR.R_eff, PAIR.m_eff, PAIR.E_eff, 0.37, A, [0.5, 1e-7])


def test_config_names_the_missing_map_file(tmp_path, map_file):
    from cohesive.study.snakefile import ConfigError, check_map_files

    missing = str(tmp_path / "nope.npz")
    with pytest.raises(InputError, match="nope.npz.*does not exist"):
        make_provider({"kind": "map", "file": missing})
    with pytest.raises(InputError, match="unknown: \\['impuls'\\]"):
        make_provider({"kind": "map", "file": map_file, "impuls": "paper"})
    with pytest.raises(InputError, match="impulse = 'jeff'"):
        make_provider({"kind": "map", "file": map_file, "impulse": "jeff"})
    assert provider_files({"kind": "map", "file": map_file}) == [map_file]
    built = {"maps": [{"dissipation": "consistent", "break_point": "pull-off"}]}
    ok = {"collision_map": built, "scenes": {"providers": {
        "map": {"kind": "map", "file": "results/collision_map/consistent_pull-off.npz"},
        "mine": {"kind": "map", "file": map_file}}}}
    check_map_files(ok)  # built by the pipeline, or an existing file
    bad = {"collision_map": built, "scenes": {"providers": {"map": {"kind": "map", "file": missing}}}}
    with pytest.raises(ConfigError, match="scenes.providers.map.file = .*nope.npz.*no such file"):
        check_map_files(bad)


def test_agreement_and_coverage_tables_replay_recorded_collisions(tmp_path, providers):
    """The tables of cohesive.study.map_scenes on a record written like a scene run's (two seeds, one
    wall collision that must be skipped, one collision outside the map's domain)."""
    import json

    from cohesive.scenes.common import Material
    from cohesive.study import map_scenes as MS

    mat = Material.from_config({"radius": 5e-3, "density": 1000.0, "youngs_modulus": 7e9, "poisson_ratio": 0.25,
                                "A": A})
    vn = {1: np.array([1e-4, 0.03, 0.2, 1e-7]), 2: np.array([0.05, 0.5])}
    arrays = {}
    for s, v in vn.items():
        arrays.update({f"s{s}_vn": v, f"s{s}_R_eff": np.full(v.size, PAIR.R_eff),
                       f"s{s}_m_eff": np.full(v.size, PAIR.m_eff), f"s{s}_j": np.arange(v.size)})
    arrays["s2_j"] = np.array([-1, 1])  # a wall collision: no provider
    runs = tmp_path / "clouds" / "runs"
    runs.mkdir(parents=True)
    np.savez(runs / "direct_g0.npz", **arrays)
    (runs / "direct_g0.json").write_text(json.dumps({"provider": "direct", "gamma": 0.37,
                                                     "runs": [{"seed": 1}, {"seed": 2}]}))
    col = MS.scene_collisions(mat, None, MS.runs_by_scene([runs / "direct_g0.json"], [runs / "direct_g0.npz"]))
    assert [(s, p, g, c["vn"].size) for s, p, g, c in col] == [("clouds", "direct", 0.37, 5)]
    p = providers["paper"]
    cov = MS.coverage_table({"consistent_pull-off": p.map}, mat, col)
    assert cov["collisions"].tolist() == [5] and cov["inside_fraction"].tolist() == [0.8]
    tab = MS.agreement_table({"map": p, "direct": p.reference}, {"clouds": [("map", "direct")]}, mat, col)
    row = tab.iloc[0]
    assert row["collisions"] == 5 and row["fallback_fraction"] == 0.2
    assert row["outcome_agreement"] == 1.0 and row["stuck_agreement"] == 1.0
    assert row["stuck_reference"] == 2 and row["agglomerations_reference"] == 3  # 1e-7, 1e-4 (+ 0.03) m/s
    assert 0 < row["max_rel_diff_J_c"] < 1e-4 and row["max_rel_diff_e_m"] < 1e-5
    assert row["us_per_collision"] > 0 and row["us_per_collision_reference"] > 0
    # a provider that is not the reference's is not replayed
    assert MS.agreement_table({"map": p}, {"clouds": [("map", "direct_consistent")]}, mat, col).empty


def test_study_option_e_m_from_map(providers):
    """studies.<name>.e_m_from: map (issue 10, item 8): the config names the map of the integrator's law,
    and the chunk simulation takes e_m from it."""
    from cohesive.study.simulation import point_outputs
    from cohesive.study.snakefile import ConfigError, e_m_map

    cfg = {"studies": {"s": {"e_m_from": "map"}, "t": {}},
           "collision_map": {"maps": [{"dissipation": "consistent", "break_point": "pull-off"}]}}
    assert e_m_map(cfg, "s") == "results/collision_map/consistent_pull-off.npz"
    assert e_m_map(cfg, "t") is None
    with pytest.raises(ConfigError, match="e_m_from = 'map' needs results/collision_map/paper_pull-off.npz"):
        e_m_map(dict(cfg, integrator={"dissipation": "paper"}), "s")
    cm = providers["paper"].map
    flat = _sample(50, 3, gammas=(0.0074, 0.37))
    inputs = dict(zip(("R_eff", "m_eff", "E_eff", "gamma", "A", "v0"), flat))
    a = point_outputs(inputs, {}, e_m_from=cm)
    b = point_outputs(inputs, {})
    beta = scaling.damping_parameter(*flat[:3], flat[4], flat[5])
    np.testing.assert_array_equal(a["e_m"], cm.e_m_scaled(beta))
    np.testing.assert_allclose(a["e_m"], b["e_m"], rtol=1e-5)
    np.testing.assert_array_equal(a["J_c"], b["J_c"])  # the collision itself is still integrated
