"""Scene study (issues 12 and 16): model options of the engine (rotation off, constant e_m),
the energy bookkeeping against exact rigid-body values, channel insertion modes, the
sensitivity table's paired statistics and the like-with-like provider comparison."""
import json

import numpy as np
import pandas as pd
import pytest

from cohesive.scenes.analysis import energy_table, histogram_rows, impact_parameter
from cohesive.scenes.channel import ChannelScene, initial_state as channel_state
from cohesive.scenes.clouds import CloudsScene, initial_state, run_clouds
from cohesive.providers import FixedOutcome
from cohesive.scenes.common import Material
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem
from cohesive.physics.validation import InputError
from cohesive.study import sensitivity as S
from cohesive.study import tradeoffs_scenes as T

MAT = Material()  # Section 8 particles: r = 5 mm


def small_clouds(**kw):
    return CloudsScene(material=MAT, n_per_cloud=300, size=(0.2, 0.15, 0.15), speed=0.05, gap=0.05,
                       t_end=6.0, t_efficiency=5.0, snapshots=(3.0,), dt=0.1, **kw)


def sticky(m_star=0.5 * MAT.mass):
    # J_c = e_m m* (0.05 m/s): the slower collisions agglomerate
    return FixedOutcome(0.9, 0.9 * m_star * 0.05)


# ------------------------------------------------------------------ energy
def test_merge_of_a_tumbling_equal_pair_injects_the_rigid_to_sphere_energy():
    """Two equal spheres stick at impact parameter b: the rigid dumbbell spins with
    L = m* 2r |dv| b; the merged sphere with the same L has I = (2/5)(2m)(2^(1/3) r)^2
    instead of 2.8 m r^2, so its rotational energy is 2.8/(0.8 * 2^(2/3)) = 2.205 times larger."""
    r, m, U, b = MAT.radius, MAT.mass, 0.01, 0.5
    offset = b * 2 * r
    dx = np.sqrt((2 * r + 1e-4) ** 2 - offset**2)
    pos = np.array([[-0.5 * dx, 0, 0], [0.5 * dx, offset, 0]])
    vel = np.array([[U, 0, 0], [-U, 0, 0]])
    s = ParticleSystem(pos, vel, r, MAT.density, Domain(), CollisionModel.fixed(0.5, 1.0, friction=0.3))  # J_c >> e_m m* v0: sticks
    s.run(1.0, 1.0)
    rec = s.record
    assert len(rec) == 1 and rec.agglomerated[0]
    L = 0.5 * m * 2 * r * (2 * U) * b  # m* |d x dv| at contact, d = 2r
    I_rigid = 2 * 0.4 * m * r**2 + 0.5 * m * (2 * r) ** 2
    I_merged = 0.4 * 2 * m * (2 ** (1 / 3) * r) ** 2
    assert I_rigid / I_merged == pytest.approx(2.2049, abs=1e-4)
    e_rigid, e_merged = L**2 / (2 * I_rigid), L**2 / (2 * I_merged)
    ke0 = m * U**2  # two spheres at U; the centre of mass is at rest
    np.testing.assert_allclose(rec.dKE[0], e_rigid - ke0, rtol=1e-10)
    np.testing.assert_allclose(rec.dKE_merge[0], e_merged - e_rigid, rtol=1e-10)
    np.testing.assert_allclose(s.kinetic_energy(), e_merged, rtol=1e-10)
    np.testing.assert_allclose(rec.vt[0], 2 * U * b, rtol=1e-10)
    np.testing.assert_allclose(impact_parameter(rec.vn, rec.vt), b, rtol=1e-10)


def test_clouds_energy_budget_closes_without_drag():
    sc = small_clouds()
    out = run_clouds(sc, sticky(), 0.37, 5)
    s, rec = out["summary"], out["record"]
    assert rec.agglomerated.sum() > 10 and (~rec.agglomerated).sum() > 10
    # every term is accounted for: what is left is round-off
    assert abs(s["other_work"]) < 1e-12 * s["ke_start"]
    assert s["dissipated_collisions"] > 0 and s["injected_merges"] > 0
    assert s["max_collision_gain"] <= 1e-15 * s["ke_start"]
    np.testing.assert_allclose(s["ke_end"], s["ke_start"] - s["dissipated_collisions"] + s["injected_merges"]
                               - s["removed_merges"], rtol=1e-12)


def test_energy_table_averages_the_seeds(tmp_path):
    keys = ("ke_start", "ke_end", "dissipated_collisions", "dissipated_walls", "injected_merges",
            "removed_merges", "max_collision_gain", "other_work")
    runs = [dict({k: 1.0 for k in keys}, seed=1, dissipated_collisions=2.0),
            dict({k: 1.0 for k in keys}, seed=2, dissipated_collisions=4.0)]
    p = tmp_path / "r.json"
    p.write_text(json.dumps({"provider": "x", "gamma": 0.1, "runs": runs}))
    t = energy_table([p])
    assert t["dissipated_collisions"].item() == 3.0 and t["merge_to_dissipation"].item() == pytest.approx(1 / 3)


# ----------------------------------------------------------------- options
def test_rotation_off_leaves_every_particle_without_spin():
    on = run_clouds(small_clouds(friction=0.3), sticky(), 0.37, 3)
    off_sc = small_clouds(friction=0.3, rotation=False)
    pos, vel = initial_state(off_sc, 3)
    s = ParticleSystem(pos, vel, MAT.radius, MAT.density, Domain(),
                       CollisionModel.for_material(sticky(), MAT, 0.37, 0.3, rotation=False))
    s.run(off_sc.t_end, off_sc.dt)
    assert np.all(s.omega == 0.0)
    assert s.record.dKE_merge.max() <= 0.0  # a merge without spin only removes the rigid body's rotation
    assert on["summary"]["injected_merges"] > 0


def test_constant_e_m_replaces_the_providers():
    sc = small_clouds(e_m_fixed=0.42)
    out = run_clouds(sc, FixedOutcome(0.9, 0.0), 0.0, 4)
    pp = out["record"].particle_mask()
    assert pp.sum() > 20 and np.all(out["record"].e_m[pp] == 0.42)
    with pytest.raises(InputError, match="e_m_fixed"):
        CollisionModel.fixed(0.9, e_m_fixed=1.5)


def test_channel_insertion_modes_keep_the_positions():
    u = np.linspace(0.0, 0.02, 33)
    base = dict(material=MAT, n_particles=64, n_cells=32)
    x_f, v_f = channel_state(ChannelScene(**base), u, 9)
    x_r, v_r = channel_state(ChannelScene(**base, insertion="rest"), u, 9)
    x_n, v_n = channel_state(ChannelScene(**base, insertion="random", insertion_sigma=1e-3), u, 9)
    np.testing.assert_array_equal(x_f, x_r)
    np.testing.assert_array_equal(x_f, x_n)
    assert np.all(v_r == 0.0) and np.all(v_f[:, 1:] == 0.0) and v_f[:, 0].max() > 0
    assert 0.5e-3 < (v_n - v_f).std() < 2e-3
    with pytest.raises(InputError, match="insertion"):
        ChannelScene(insertion="thrown")


def test_histogram_rows_count_every_collision():
    vn = np.array([1e-9, 1e-4, 2e-4, 0.05, 100.0])
    rows = pd.DataFrame(histogram_rows("p", 0.1, vn, np.array([0.0, 0.2, 0.5, 0.99, 1.0])))
    for q in ("vn", "impact_parameter"):
        assert rows[rows.quantity == q]["count"].sum() == vn.size


# ------------------------------------------------------------- sensitivity
SCENES_CFG = {
    "material": {"radius": 0.005, "density": 1000.0, "youngs_modulus": 7e9, "poisson_ratio": 0.25, "A": 1e-6},
    "providers": {"direct": {"kind": "direct", "impulse": "paper"}},
    "pair": {"gammas": [0.0, 0.37]},
    "clouds": {"gammas": [0.092, 0.37], "friction": 0.05},
    "channel": {"gammas": [0.0, 0.0074], "n_particles": 100, "fluid": {"bulk_velocity": 0.01}},
    "sensitivity": {"provider": "direct", "channel": {"gamma_index": 1, "seeds": 2}},
}


@pytest.mark.parametrize("name, check", [
    ("break-stable", lambda c, p, g: p["break_point"] == "stable-branch-end"),
    ("dissipation-paper", lambda c, p, g: p["dissipation"] == "paper"),
    ("gamma-half", lambda c, p, g: g == 0.0037),
    ("impulse-consistent", lambda c, p, g: p["impulse"] == "consistent"),
    ("fload-repulsive", lambda c, p, g: c["friction_load"] == "repulsive"),
    ("friction-off", lambda c, p, g: c["channel"]["friction"] == 0 and c["channel"]["wall_friction"] == 0),
    ("rotation-off", lambda c, p, g: c["channel"]["rotation"] is False),
    ("coupling-twoway", lambda c, p, g: c["channel"]["fluid"] == {"bulk_velocity": 0.01, "two_way": True}),
    ("insertion-random", lambda c, p, g: c["channel"]["insertion"] == {"mode": "random", "sigma": 0.001}),
    ("length-double", lambda c, p, g: c["channel"]["size"][0] == 0.512 and c["channel"]["n_particles"] == 200),
    ("modulus-tenth", lambda c, p, g: c["material"]["youngs_modulus"] == pytest.approx(7e8)),
])
def test_each_variant_changes_one_factor(name, check):
    c, p, g = S.scene_setup(SCENES_CFG, "channel", name)
    assert check(c, p, g)
    c0, p0, g0 = S.scene_setup(SCENES_CFG, "channel", S.BASELINE)
    assert c0["channel"]["seeds"] == 2 and g0 == 0.0074 and p0 == SCENES_CFG["providers"]["direct"]
    assert SCENES_CFG["channel"].get("seeds") is None  # the config itself is untouched


def test_variants_apply_only_to_their_scenes():
    assert "coupling-twoway" in S.variants(SCENES_CFG, "channel")
    assert "coupling-twoway" not in S.variants(SCENES_CFG, "clouds")
    assert "friction-off" not in S.variants(SCENES_CFG, "pair")  # Eq. 12 has no friction in it
    with pytest.raises(InputError, match="unknown"):
        S.variants(dict(SCENES_CFG, sensitivity={"factors": ["nonsense"]}), "pair")


def _run_file(tmp_path, scene, variant, values, name=None):
    v = S.VARIANTS.get(variant)
    d = {"scene": scene, "variant": variant, "factor": v.factor if v else "baseline",
         "level": v.level if v else "baseline", "baseline_level": v.baseline_level if v else "baseline",
         "gamma": 0.37, "provider": "direct",
         "runs": [{"seed": k, "efficiency": e, "mean_e_m_first": 0.5, "wall_time": 1.0} for k, e in enumerate(values)]}
    p = tmp_path / f"{scene}_{name or variant}.json"
    p.write_text(json.dumps(d))
    return p


def test_sensitivity_table_pairs_the_seeds(tmp_path):
    base = _run_file(tmp_path, "clouds", S.BASELINE, [0.50, 0.60, 0.70])
    # a shift of 0.01 on every seed: small against the seed scatter, but paired it is significant
    shifted = _run_file(tmp_path, "clouds", "rotation-off", [0.51, 0.61, 0.71])
    noisy = _run_file(tmp_path, "clouds", "friction-off", [0.60, 0.50, 0.70])
    t = S.sensitivity_table([base, shifted, noisy])
    assert list(t.columns[:11]) == ["scene", "factor", "level", "baseline_level", "metric", "value", "ci_low",
                                    "ci_high", "baseline_value", "effect", "significant"]
    eff = t[t.metric == "efficiency"].set_index("factor")
    assert eff.loc["rotation", "effect"] == pytest.approx(0.01) and eff.loc["rotation", "significant"]
    assert eff.loc["friction", "effect"] == pytest.approx(0.0) and not eff.loc["friction", "significant"]
    # the value's own CI is the variant ensemble's (wide: the seed scatter)
    assert eff.loc["rotation", "ci_low"] < 0.51 - 0.1
    em = t[t.metric == "mean_e_m_first"]
    assert not em["significant"].any()


def test_sensitivity_table_reads_one_file_per_scene(tmp_path):
    """The pipeline writes one file per scene (``variants``: the baseline first); the table is the same."""
    files = [_run_file(tmp_path, "clouds", S.BASELINE, [0.50, 0.60, 0.70]),
             _run_file(tmp_path, "clouds", "rotation-off", [0.51, 0.61, 0.71])]
    scene = tmp_path / "clouds.json"
    scene.write_text(json.dumps({"scene": "clouds", "variants": [json.loads(p.read_text()) for p in files]}))
    pd.testing.assert_frame_equal(S.sensitivity_table([scene]), S.sensitivity_table(files))
    assert len(S.load_runs([scene])) == 2


def test_run_scene_runs_the_baseline_first_and_hands_it_on(monkeypatch):
    calls = []

    def fake(cfg, scene, name, flow_npz=None, baseline_json=None):
        calls.append((name, baseline_json))
        return {"variant": name, "runs": [{"mean_e_m": 0.5}]}

    monkeypatch.setattr(S, "run_variant", fake)
    out = S.run_scene(SCENES_CFG, "clouds")
    assert calls[0] == (S.BASELINE, None) and [c[0] for c in calls[1:]] == S.variants(SCENES_CFG, "clouds")
    assert all(b is out["variants"][0] for _, b in calls[1:])  # em-constant needs the baseline's mean e_m
    assert [v["variant"] for v in out["variants"]] == [c[0] for c in calls]


def test_sensitivity_table_needs_the_baseline(tmp_path):
    with pytest.raises(InputError, match="baseline"):
        S.sensitivity_table([_run_file(tmp_path, "clouds", "rotation-off", [0.5, 0.6])])


# -------------------------------------------------------------- like with like
def test_comparison_pairs_are_like_with_like():
    provs = {"paper", "refit", "consistent", "direct", "direct_consistent", "fitted"}
    pairs = dict(T.comparison_pairs(provs))
    assert pairs == {"paper": "direct", "refit": "direct", "consistent": "direct_consistent",
                     "direct_consistent": "direct", "fitted": "direct"}
    assert dict(T.comparison_pairs({"consistent", "direct"})) == {}  # its reference is not run
    assert dict(T.comparison_pairs(provs, {"references": {"consistent": "direct"}}))["consistent"] == "direct"


def test_efficiency_difference_is_paired_over_seeds():
    runs = {("clouds", "paper", 0.37): {s: {"efficiency": 0.9 + 0.01 * s, "collisions": 100, "wall_time": 1e-3}
                                        for s in range(4)},
            ("clouds", "direct", 0.37): {s: {"efficiency": 0.5 + 0.01 * s, "collisions": 50, "wall_time": 2e-3}
                                         for s in range(4)}}
    empty = pd.DataFrame(columns=["gamma", "impact_parameter", "provider", "U_init", "agglomerated"])
    t = T.scene_provider_comparison(empty, pd.DataFrame(columns=["gamma", "impact_parameter", "provider"]), runs,
                                    [("paper", "direct")])
    r = t.iloc[0]
    assert r["reference"] == "direct" and r["seeds"] == 4
    assert r["efficiency_difference"] == pytest.approx(0.4)
    assert r["difference_ci_low"] == pytest.approx(0.4) and r["difference_ci_high"] == pytest.approx(0.4)
    assert r["us_per_collision"] == pytest.approx(10.0) and r["us_per_collision_reference"] == pytest.approx(40.0)


def test_em_constant_without_baseline_collisions_is_the_baseline(tmp_path, monkeypatch):
    base = tmp_path / "baseline.json"
    base.write_text(json.dumps({"runs": [{"seed": 0, "mean_e_m": float("nan")}]}))
    seen = {}

    def fake_clouds(scene, oc, gamma, seed):
        seen["e_m_fixed"] = scene.e_m_fixed
        raise RuntimeError("stop")

    monkeypatch.setattr("cohesive.scenes.clouds.run_clouds", fake_clouds)
    cfg = dict(SCENES_CFG, sensitivity={"provider": "direct", "clouds": {"seeds": 1, "gamma_index": 1}})
    with pytest.raises(RuntimeError, match="stop"):
        S.run_variant(cfg, "clouds", "em-constant", baseline_json=base)
    assert seen["e_m_fixed"] is None
