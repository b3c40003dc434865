"""Every figure function of cohesive.study.plotting draws on representative data without overlapping
tick labels (bounding boxes of the drawn labels, checked at the moment each figure is saved)."""
from types import SimpleNamespace

import matplotlib.figure
import numpy as np
import pandas as pd
import pytest

from cohesive.study.plotting import collision_map, parity, scenes, section6, style, tradeoffs


@pytest.fixture
def saved(monkeypatch):
    """Overlapping tick labels of every figure saved during a test, by file name."""
    found = {}
    original = matplotlib.figure.Figure.savefig

    def savefig(fig, fname, *args, **kwargs):
        if kwargs.get("format") == "png":
            found[str(fname)] = style.overlapping_tick_labels(fig)
        return original(fig, fname, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    return found


def _no_overlaps(found, n):
    assert len(found) == n, found
    bad = {k: v for k, v in found.items() if v}
    assert not bad, bad


def test_the_check_sees_overlapping_labels():
    fig = style.plt.figure(figsize=(2, 2))
    ax = fig.add_subplot()
    ax.set_xticks([0.0, 0.01], ["a long tick label", "another long label"])
    assert style.overlapping_tick_labels(fig)
    style.plt.close(fig)


def _pair_table():
    rows = []
    for prov in ("paper", "direct"):
        for g in (0.0, 0.37):
            for b in (0.0, 0.5):
                for U in np.logspace(-4, 0, 41):
                    agg = g > 0 and U < 0.01
                    rows.append({"provider": prov, "gamma": g, "impact_parameter": b, "U_init": U,
                                 "U_end": 0.0 if agg else 0.8 * U, "agglomerated": agg,
                                 "omega_end": 0.0 if agg else 30 * U * b + 1e-6})
    return pd.DataFrame(rows)


def test_scene_figures(tmp_path, saved):
    df = _pair_table()
    thr = pd.DataFrame({"provider": ["paper", "direct"] * 2, "gamma": [0.37] * 4, "impact_parameter": [0.0, 0.0, 0.5, 0.5],
                        "U_threshold": [0.01, 0.012, 0.008, 0.009]})
    scenes.fig8(df, thr, tmp_path / "fig8.png")
    scenes.fig9(df, tmp_path / "fig9.png")
    rng = np.random.default_rng(0)
    snaps = [(t, rng.uniform(0, 0.8, (500, 3)), 0.005 * (1 + (rng.random(500) < 0.1))) for t in (10.0, 28.0)]
    scenes.fig11(snaps, "Clouds", tmp_path / "fig11.png")
    gam = np.array([0.092, 0.185, 0.37])
    eff = pd.DataFrame([{"provider": p, "gamma": g, "efficiency": e, "ci_low": 0.5 * e, "ci_high": min(1.0, 1.5 * e),
                         "mean_e_m_first": 0.9 - g, "e_m_ci_low": 0.88 - g, "e_m_ci_high": 0.92 - g}
                        for p, f in (("paper", 1.0), ("direct", 0.3)) for g, e in zip(gam, f * np.array([1e-3, 0.05, 0.9]))])
    scenes.fig12(eff, tmp_path / "fig12.png", 20.0)
    scenes.fig13(eff, tmp_path / "fig13.png", 200)
    y = np.linspace(0, 0.64, 129)
    u = 6 * 0.015625 * (y / 0.64) * (1 - y / 0.64)
    scenes.fig14(eff, {"y": y, "u": u, "u_analytic": u, "u_poiseuille": u}, tmp_path / "fig14.png", 3000.0)
    edges = np.logspace(-4, 0, 30)
    table = pd.DataFrame([{"provider": p, "quantity": q, "gamma": g, "bin_low": b, "count": int(1000 * np.exp(-k / 5))}
                          for p in ("paper", "direct") for g in gam for q, bins in (("vn", edges), ("impact_parameter", np.linspace(0, 1, 20)))
                          for k, b in enumerate(bins)])
    sticking = pd.DataFrame({"provider": ["paper"] * 3 + ["direct"] * 3, "gamma": list(gam) * 2, "v_stick": [1e-3, 3e-3, 1e-2] * 2})
    scenes.impact_figure(table, sticking, tmp_path / "impacts.png", "Clouds: impacts")
    _no_overlaps(saved, 7)


def test_parity_and_section6_figures(tmp_path, saved):
    rng = np.random.default_rng(1)
    ys = 10 ** rng.uniform(-3, 2, 300)
    table = pd.DataFrame({"point": np.arange(300), "used": True, "y_sim": ys, "y_fit": ys * (1 + 0.01 * rng.standard_normal(300)),
                          "y_cv": ys * (1 + 0.02 * rng.standard_normal(300))})
    closure = SimpleNamespace(metrics={"n": 300, "rms_rel": 0.01, "max_rel": 0.03, "cv_rms_rel": 0.02}, metadata={"study": "paper"},
                              name="jc_power", target="J_c", form="power", inputs=("Pi1", "Pi2", "Pi3"), scale="paper")
    parity.parity_plot(table, closure, tmp_path / "parity.png")
    rows = []
    for R in (0.01, 0.02):
        for v0 in (0.002, 0.05):
            for A in (1e-5, 1e-4):
                for g in np.linspace(0.0, 1.0, 101):
                    stuck = v0 < 0.01 and g > 0.6
                    rows.append({"R_eff": R, "v0": v0, "A": A, "gamma": g, "status": int(stuck),
                                 "J_c": np.inf if stuck else 1e-9 + 1e-7 * g, "t_col": np.inf if stuck else 1e-4 * (1 + g),
                                 "a_max": 1e-4 * (1 + 0.5 * g)})
    grid = pd.DataFrame(rows)
    for fig in section6.FIGS:
        section6.section6_figure(grid, fig, tmp_path / f"{fig}.png", tmp_path / f"{fig}.csv")
    _no_overlaps(saved, 1 + len(section6.FIGS))


def test_tradeoff_figures(tmp_path, saved):
    t = pd.DataFrame([{"method": m, "setting": s, "us_per_collision": c, "max_rel_err_J": e, "max_rel_err_e": 0.5 * e, "failed": 0}
                      for m, s, c, e in (("paper", "dt=t_est/1e4", 17000.0, 1e-4), ("rk4", "N=250", 50.0, 1e-5),
                                         ("rk4", "N=1000", 200.0, 1e-7), ("default", "rtol=1e-8", 6.0, 1e-7),
                                         ("default", "rtol=1e-10", 8.0, 1e-9), ("default", "rtol=1e-12", 12.0, 1e-11))])
    front = pd.Series([False, False, False, True, True, True], index=t.index)
    tradeoffs.plot_integrator_tradeoff(t, front, tmp_path / "integrator.png")
    lc = pd.DataFrame([{"closure": c, "n": n, "holdout_rms_rel": f / np.sqrt(n), "cv_rms_rel": 0.9 * f / np.sqrt(n)}
                       for c, f in (("jc_power", 1.0), ("em_exp", 0.1)) for n in (16, 64, 256, 1024)])
    tradeoffs.plot_learning_curve(lc, tmp_path / "learning_curve.png")
    comp = pd.DataFrame([{"scene": "pair", "impact_parameter": b, "provider": p, "U_threshold": u, "reference": "direct",
                          "U_threshold_reference": 0.012} for b in (0.0, 0.5) for p, u in (("paper", 0.01), ("refit", 0.011))])
    eff = pd.DataFrame([{"provider": p, "gamma": g, "efficiency": e, "ci_low": 0.5 * e, "ci_high": min(1.0, 1.5 * e)}
                        for p in ("paper", "direct") for g, e in ((0.0074, 1e-3), (0.037, 0.2))])
    tradeoffs.plot_scene_provider_comparison(comp, {"clouds": eff, "channel": eff}, tmp_path / "scene_providers.png")
    _no_overlaps(saved, 3)


def test_collision_map_figures(tmp_path, saved):
    lg, lb = np.linspace(-3, 3, 21), np.linspace(-4, 1.5, 21)
    G, B = np.meshgrid(lg[:-1], lb[:-1], indexing="ij")
    grid = pd.DataFrame({"log10_g_low": G.ravel(), "log10_g_high": G.ravel() + 0.3, "log10_beta_low": B.ravel(),
                         "log10_beta_high": B.ravel() + 0.275})
    for k in ("J_c", "e", "t_col", "a_max", "delta_max", "a_max_stuck", "delta_max_stuck"):
        grid[k] = 10 ** (-11 + 0.5 * np.sin(G.ravel() + B.ravel()))
    cm = SimpleNamespace(header={"domain": {"g_min": 1e-3, "g_max": 1e3, "beta_min": 1e-4, "beta_max": 30.0, "beta_end": 30.0,
                                            "beta_comp": 0.1}},
                         boundary_ln_g=lambda beta: np.log(2.0 + beta), transition_ln_g=lambda beta: np.log(5.0 / beta),
                         dissipation="consistent", break_point="pull-off")
    boxes = pd.DataFrame({"study": ["paper"], "g_min": [0.1], "g_max": [10.0], "beta_min": [1e-3], "beta_max": [0.1]})
    collision_map.error_figure(cm, grid, boxes, tmp_path / "errors.png")
    rng = np.random.default_rng(2)
    n = 200
    points = pd.DataFrame({"point": np.arange(n), "J_c": 10 ** rng.uniform(-9, -5, n), "e": rng.uniform(0.1, 0.9, n),
                           "e_m": rng.uniform(0.5, 0.95, n), "t_col": 10 ** rng.uniform(-5, -3, n),
                           "a_max": 10 ** rng.uniform(-5, -3, n), "m_eff": 1e-3, "v0": 0.01})
    mapped = pd.DataFrame({"point": np.arange(n), **{f"{t}_map": points[t] * (1 + 1e-9) for t in ("J_c", "e", "t_col", "a_max", "e_m")}})
    mapped["J_eff_map"] = points["m_eff"] * (points["e_m"] - points["e"]) * points["v0"]
    used = {t: list(range(n)) for t in ("J_c", "e", "t_col", "a_max", "e_m")}
    metrics = pd.DataFrame({"target": list(used), "n": n, "rms_rel": 1e-9, "max_rel": 3e-9})
    collision_map.map_parity_plot("paper", points, mapped, used, metrics, tmp_path / "map.png")
    assert (tmp_path / "map.pdf").exists() and (tmp_path / "errors.pdf").exists()
    _no_overlaps(saved, 2)
