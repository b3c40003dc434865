"""The three scenes at small size: pair outcomes and threshold, channel runs,
the config layer and the efficiency statistics."""
import json

import numpy as np
import pytest

from cohesive.scenes import workflow
from cohesive.scenes.channel import ChannelScene, run_channel, spun_up_flow
from cohesive.providers import FixedOutcome, make_provider
from cohesive.scenes.common import Material, mean_ci
from cohesive.scenes.pair import PairScene, agglomeration_threshold, pair_table, run_pair

MAT = Material()


def test_head_on_pair_without_cohesion_rebounds_with_e_m():
    sc = PairScene(gammas=(0.0,), n_speeds=5)
    for U in sc.speeds():
        r = run_pair(sc, FixedOutcome(0.8, 0.0), 0.0, U, 0.0)
        assert r["U_end"] == pytest.approx(0.8 * U, rel=1e-12)
        assert r["omega_end"] < 1e-9 * U / MAT.radius
        assert not r["agglomerated"]
        assert r["vn"] == pytest.approx(2 * U, rel=1e-12)


def test_oblique_pair_spins_up_by_friction():
    sc = PairScene(friction=0.15)
    r0 = run_pair(sc, FixedOutcome(0.9, 0.0), 0.0, 0.1, 0.5)
    assert r0["omega_end"] > 0.1 * 0.1 / MAT.radius
    r_frictionless = run_pair(PairScene(friction=0.0), FixedOutcome(0.9, 0.0), 0.0, 0.1, 0.5)
    assert r_frictionless["omega_end"] < 1e-9
    # oblique: the normal approach speed is 2 U cos(asin b)
    assert r0["vn"] == pytest.approx(2 * 0.1 * np.sqrt(1 - 0.25), rel=1e-9)


def test_threshold_of_a_constant_impulse():
    """J_c >= e_m m* 2U agglomerates: U* = J_c/(2 e_m m*)."""
    m_star = 0.5 * MAT.mass
    J_c = 0.9 * m_star * 2 * 0.047
    oc = FixedOutcome(0.9, J_c)
    sc = PairScene(gammas=(0.37,), n_speeds=21)
    assert agglomeration_threshold(sc, oc, 0.37) == pytest.approx(0.047, rel=1e-8)
    df = pair_table(sc, [oc])
    head = df[df.impact_parameter == 0]
    np.testing.assert_array_equal(head.agglomerated.to_numpy(), head.U_init.to_numpy() <= 0.047)
    # agglomerated head-on pair comes to rest; momentum stays zero throughout
    assert np.all(head.U_end[head.agglomerated] < 1e-15)
    assert df.momentum_error.max() < 1e-18


def test_direct_provider_threshold_is_consistent_with_the_table():
    oc = make_provider(name="direct", config={"kind": "direct", "impulse": "paper"})
    sc = PairScene(gammas=(0.37,), n_speeds=9, impact_parameters=(0.0,))
    U = agglomeration_threshold(sc, oc, 0.37)
    assert 1e-3 < U < 0.2
    below = run_pair(sc, oc, 0.37, 0.99 * U, 0.0)
    above = run_pair(sc, oc, 0.37, 1.01 * U, 0.0)
    assert below["agglomerated"] and not above["agglomerated"]


def small_channel(**kw):
    base = dict(n_particles=300, t_end=200.0, dt=0.5, spin_up=300.0, spin_up_dt=1.0, n_cells=32)
    base.update(kw)
    return ChannelScene(**base)


def test_channel_run_keeps_particles_inside_and_mass():
    sc = small_channel()
    u0, _ = spun_up_flow(sc)
    oc = FixedOutcome(0.9, 0.0)
    out = run_channel(sc, oc, 0.0, 3, u0=u0)
    s = out["summary"]
    assert s["collisions"] > 0
    assert s["mass_error"] < 1e-14
    rec = out["record"]
    assert np.all(rec.vn > 0)
    # one-way coupling: the fluid only evolves by itself
    u_free = u0.copy()
    from cohesive.scenes.fluid import spin_up

    spin_up(u_free, int(sc.t_end / sc.dt), sc.dt, sc.size[1], sc.fluid_viscosity, sc.bulk_velocity)
    np.testing.assert_allclose(out["u"], u_free, rtol=0, atol=1e-15)


def test_two_way_coupling_feeds_the_drag_back():
    sc = small_channel(two_way=True, t_end=50.0)
    u0, _ = spun_up_flow(sc)
    out = run_channel(sc, FixedOutcome(0.9, 0.0), 0.0, 3, u0=u0)
    one = run_channel(small_channel(t_end=50.0), FixedOutcome(0.9, 0.0), 0.0, 3, u0=u0)
    assert np.abs(out["u"] - one["u"]).max() > 1e-9
    # the flow rate is still held
    assert np.mean(0.5 * (out["u"][1:] + out["u"][:-1])) == pytest.approx(sc.bulk_velocity, rel=1e-12)


def test_mean_ci_covers_and_shrinks():
    rng = np.random.default_rng(0)
    x = rng.normal(0.5, 0.1, 50)
    m, lo, hi = mean_ci(x)
    assert lo < 0.5 < hi and lo < m < hi
    m2, lo2, hi2 = mean_ci(x[:10])
    assert hi2 - lo2 > hi - lo
    assert np.isnan(mean_ci([0.3])[1])


def test_efficiency_table_from_run_files(tmp_path):
    runs = [{"efficiency": e, "mean_e_m_first": 0.9, "n_first": 7, "collisions": 10, "particles_end": 5,
             "wall_time": 1.0, "agglomerations_at_t_eff": int(10 * e), "collisions_at_t_eff": 10, "out_of_range": k}
            for e, k in ((0.2, 0), (0.4, 3), (0.3, 6))]
    p = tmp_path / "a.json"
    p.write_text(json.dumps({"provider": "x", "gamma": 0.1, "runs": runs}))
    t = workflow.efficiency_table([p])
    assert t.loc[0, "efficiency"] == pytest.approx(0.3)
    assert t.loc[0, "seeds"] == 3
    assert 0.0 <= t.loc[0, "ci_low"] < 0.3 < t.loc[0, "ci_high"] <= 1.0
    assert t.loc[0, "pooled_efficiency"] == pytest.approx(0.3)
    assert t.loc[0, "out_of_range_fraction"] == pytest.approx(9 / 30)
    # issue 11 item 9: the e_m column is named for what it is, the count is its own column
    assert t.loc[0, "mean_e_m_first"] == pytest.approx(0.9) and t.loc[0, "n_first"] == 7
    assert not [c for c in t.columns if c.startswith("mean_e_m_first") and c != "mean_e_m_first"]
    assert "mean_e_m_first" not in workflow.efficiency_table([p], e_m_first=False).columns


def test_printed_reading_b_threshold_near_the_papers():
    """The paper reports agglomeration near U_init = 0.047 m/s; Eq. 34 reading B
    with Eq. 37 gives ~0.040 m/s, reading A an order of magnitude less."""
    sc = PairScene(gammas=(0.37,))
    b = make_provider(name="b", config={"kind": "closure", "e_m": "printed:eq37_printed",
                                  "impulse": "printed:eq34_reading_B"})
    a = make_provider(name="a", config={"kind": "closure", "e_m": "printed:eq37_printed",
                                  "impulse": "printed:eq34_reading_A"})
    Ub = agglomeration_threshold(sc, b, 0.37)
    Ua = agglomeration_threshold(sc, a, 0.37)
    assert 0.03 < Ub < 0.05
    assert Ua < 0.2 * Ub


def test_oblique_threshold_scales_with_the_normal_speed():
    m_star = 0.5 * MAT.mass
    oc = FixedOutcome(0.9, 0.9 * m_star * 0.05)  # sticks for v0 <= 0.05 m/s
    sc = PairScene(gammas=(0.37,))
    assert agglomeration_threshold(sc, oc, 0.37, 0.0) == pytest.approx(0.025, rel=1e-8)
    assert agglomeration_threshold(sc, oc, 0.37, 0.5) == pytest.approx(0.025 / np.sqrt(0.75), rel=1e-8)
    df = pair_table(PairScene(gammas=(0.37,), n_speeds=31), [oc])
    obl = df[df.impact_parameter == 0.5]
    np.testing.assert_array_equal(obl.agglomerated.to_numpy(), obl.U_init.to_numpy() <= 0.025 / np.sqrt(0.75))


# ---------------------------------------------------------------- closures out of range in the scenes
PAPER = {"kind": "paper", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B"}
WIDE = {"Pi1": (1e-30, 1e30), "Pi2": (1e-30, 1e30), "Pi3": (1e-30, 1e30), "X": (1e-30, 1e30), "Y": (1e-30, 1e30)}


def _widened(name):
    """The printed closure with a validity box that covers everything."""
    from dataclasses import replace

    from cohesive.closures.printed import printed_closure

    c = printed_closure(name)
    return replace(c, validity=tuple((n, *WIDE[n]) for n, _, _ in c.validity))


def test_scenes_record_and_report_collisions_outside_the_fitted_range():
    """The paper's Section 8 particles lie far outside the printed Eq. 34/37 boxes (issue 11 item 6)."""
    from cohesive.closures import ClosureRangeWarning
    from cohesive.providers import ClosureProvider

    sc = PairScene(gammas=(0.37,), n_speeds=3, impact_parameters=(0.0,))
    with pytest.warns(ClosureRangeWarning, match="outside its closures' fitted region"):
        df = pair_table(sc, [make_provider(PAPER, name="paper")])
    np.testing.assert_array_equal(df.out_of_range_fraction, 1.0)
    inside = ClosureProvider(e_m=_widened("eq37_printed"), impulse=_widened("eq34_reading_B"), name="wide")
    df_in = pair_table(sc, [inside])
    np.testing.assert_array_equal(df_in.out_of_range_fraction, 0.0)
    # same closures, same numbers: only the flag differs
    np.testing.assert_array_equal(df_in.e_m, df.e_m)
    assert (pair_table(sc, [FixedOutcome(0.9, 0.0, name="f")]).out_of_range_fraction == 0.0).all()
    run = run_channel(small_channel(), make_provider({**PAPER, "on_out_of_range": "ignore"}, name="paper"), 0.037, 3)
    s = run["summary"]
    assert s["collisions"] > 0 and s["out_of_range"] == s["collisions"] and s["out_of_range_fraction"] == 1.0
    assert run["record"].in_range[run["record"].j < 0].all()  # walls are no provider's business


def test_scenes_refuse_closures_outside_the_fitted_range():
    from cohesive.closures import ClosureRangeError

    sc = PairScene(gammas=(0.37,), n_speeds=3, impact_parameters=(0.0,))
    with pytest.raises(ClosureRangeError, match="'strict'"):
        pair_table(sc, [make_provider({**PAPER, "on_out_of_range": "error"}, name="strict")])

