"""Speed-accuracy trade-offs and the extremes stress study (issue 6).

Library functions behind the pipeline's ``tradeoffs`` rules:

* :func:`integrator_tradeoff` -- error in J_c, e and t_col against cost for
  every method and its knob, on a design sample
  (``results/tradeoffs/integrator.csv``);
* :func:`extremes_study` -- Pi sampled over many decades beyond the
  paper's ranges; every point must end physically (status 0 or 1);
  outcome table against a tight reference;
* :func:`pareto_front` / :func:`plot_integrator_tradeoff` -- the figure.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.physics.groups import from_impulse_groups
from cohesive.integrator import collide_batch
from cohesive.study.performance import MethodSetting, measure

#: the Eq. 34 box as printed (SPEC section 6)
PAPER_BOX = {"Pi1": (1.67e5, 1.167e6), "Pi2": (5.4e12, 2.76e13), "Pi3": (162.0, 1620.0)}
INPUTS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def default_settings(rk4_steps=(250, 1000, 4000), rtols=(1e-6, 1e-8, 1e-10, 1e-12), paper=True, options=None):
    """The method/knob grid of the trade-off study.

    ``options`` (e.g. dissipation, break_point) are passed to every setting.
    """
    o = tuple(sorted((options or {}).items()))
    s = [MethodSetting("paper", "dt=t_est/1e4", o)] if paper else []
    s += [MethodSetting("rk4", f"N={n:g}", (("steps_per_hertz_time", float(n)),) + o) for n in rk4_steps]
    s += [MethodSetting("default", f"rtol={r:g}", (("rtol", float(r)),) + o) for r in rtols]
    return s


def integrator_tradeoff(df: pd.DataFrame, settings=None, reference_rtol: float = 1e-13, repeats: int = 3,
                        options=None) -> pd.DataFrame:
    """Cost and error of each method setting on the inputs ``df``.

    Parameters
    ----------
    df : pandas.DataFrame
        Columns R_eff [m], m_eff [kg], E_eff [Pa], gamma [J/m^2], A [s], v0 [m/s].
    settings : list of MethodSetting, optional
        Default :func:`default_settings`.
    reference_rtol : float
        Tolerance of the default-method reference.
    repeats : int
        Timing repeats (best of).
    options : dict, optional
        Integrator options (dissipation, break_point) of the reference.

    Returns
    -------
    pandas.DataFrame
        ``method, setting, us_per_collision, max_rel_err_J, max_rel_err_e,
        max_rel_err_t, evals_per_collision, stuck_mismatch, failed, n``.
    """
    settings = default_settings(options=options) if settings is None else settings
    o = tuple(sorted((options or {}).items()))
    ref = MethodSetting("default", f"rtol={reference_rtol:g}", (("rtol", reference_rtol),) + o)
    t = measure(df, settings, ref, repeats=repeats)
    cols = ["method", "setting", "us_per_collision", "max_rel_err_J", "max_rel_err_e", "max_rel_err_t",
            "evals_per_collision", "stuck_mismatch", "failed", "n"]  # fmt: skip
    return t[cols]


def pareto_front(t: pd.DataFrame, err: str = "max_rel_err_J") -> pd.Series:
    """Boolean mask of the settings not dominated in (cost, error)."""
    c = t["us_per_collision"].to_numpy()
    e = t[err].fillna(np.inf).to_numpy()
    e = np.where(t["failed"].to_numpy() > 0, np.inf, e)
    keep = np.ones(len(t), dtype=bool)
    for i in range(len(t)):
        dominated = (c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i]))
        keep[i] = not dominated.any()
    return pd.Series(keep, index=t.index)


def plot_integrator_tradeoff(t: pd.DataFrame, path) -> None:
    """Error vs cost per method (log-log), Pareto front marked; saved to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    front = pareto_front(t)
    for ax, err, label in ((axes[0], "max_rel_err_J", "max rel. error of J_c"), (axes[1], "max_rel_err_e", "max rel. error of e")):
        for method, g in t.groupby("method", sort=False):
            y = g[err].clip(lower=1e-16)
            ax.loglog(g["us_per_collision"], y, "o-", label=method)
            for _, r in g.iterrows():
                ax.annotate(r["setting"] + (f" ({r['failed']} failed)" if r["failed"] else ""),
                            (r["us_per_collision"], max(r[err], 1e-16)), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")  # fmt: skip
        f = t[front]
        ax.loglog(f["us_per_collision"], f[err].clip(lower=1e-16), "k--", lw=0.8, label="Pareto front (J_c)")
        ax.set_xlabel("cost [µs per collision, one core]")
        ax.set_ylabel(label)
        ax.grid(True, which="both", lw=0.3)
    axes[0].legend(fontsize=7)
    fig.savefig(path, dpi=130, format="png")
    plt.close(fig)


def extremes_sample(n: int, decades: float, seed: int, box=PAPER_BOX) -> pd.DataFrame:
    """Log-uniform Pi over ``decades`` beyond ``box`` on each side, as dimensional inputs.

    Mapping: R* = 0.01 m, v0 = 0.05 m/s, gamma = 0.3 J/m^2 chosen freely
    (outputs depend on the Pi groups only).
    """
    rng = np.random.default_rng(seed)
    lo = np.log10([box[k][0] for k in ("Pi1", "Pi2", "Pi3")]) - decades
    hi = np.log10([box[k][1] for k in ("Pi1", "Pi2", "Pi3")]) + decades
    P = 10 ** rng.uniform(lo, hi, (n, 3))
    d = from_impulse_groups(P[:, 0], P[:, 1], P[:, 2], 0.01, 0.05, 0.3)
    out = pd.DataFrame({k: np.broadcast_to(d[k], (n,)).astype(float) for k in INPUTS})
    out["Pi1"], out["Pi2"], out["Pi3"] = P[:, 0], P[:, 1], P[:, 2]
    return out


def extremes_study(df: pd.DataFrame, rtol: float = 1e-10, reference_rtol: float = 1e-12, threads=None, options=None):
    """Run every point at ``rtol`` and at ``reference_rtol``; summarise outcomes.

    Returns
    -------
    points : pandas.DataFrame
        Inputs, Pi groups, status, stuck, n_steps, n_eval, rel_err_J, rel_err_e.
    summary : pandas.DataFrame
        One row per status: ``status, message, n, fraction, max_rel_err_J,
        max_rel_err_e, max_steps, mean_steps, max_evals``, plus an ``all`` row;
        ``status_agreement`` with the reference.
    """
    from cohesive.integrator import status_message

    args = [df[k].to_numpy(dtype=float) for k in INPUTS]
    o = options or {}
    out = collide_batch(*args, rtol=rtol, threads=threads, **o)
    ref = collide_batch(*args, rtol=reference_rtol, threads=threads, **o)
    pts = df.copy()
    for k in ("status", "stuck", "n_steps", "n_eval", "J_c", "e", "e_m"):
        pts[k] = out[k]
    both = (out["status"] == 0) & (ref["status"] == 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        pts["rel_err_J"] = np.where(both & (ref["J_c"] > 0), np.abs(out["J_c"] / ref["J_c"] - 1), np.nan)
        pts["rel_err_e"] = np.where(both & (ref["e"] > 0), np.abs(out["e"] / ref["e"] - 1), np.nan)
        pts["abs_err_e"] = np.where(both, np.abs(out["e"] - ref["e"]), np.nan)
    pts["status_agrees"] = out["status"] == ref["status"]
    rows = []
    for st, g in list(pts.groupby("status")) + [("all", pts)]:
        rows.append({
            "status": st, "message": status_message(st) if st != "all" else "all points", "n": len(g),
            "fraction": len(g) / len(pts), "max_rel_err_J": g["rel_err_J"].max(), "max_rel_err_e": g["rel_err_e"].max(),
            "max_abs_err_e": g["abs_err_e"].max(), "max_steps": int(g["n_steps"].max()),
            "mean_steps": float(g["n_steps"].mean()), "max_evals": int(g["n_eval"].max()),
            "status_agreement": float(g["status_agrees"].mean()),
        })  # fmt: skip
    return pts, pd.DataFrame(rows)


def learning_curve(points: pd.DataFrame, specs, sizes, seed: int, holdout: float = 0.2) -> pd.DataFrame:
    """Each closure's error against the number of design points it is fitted on.

    A fixed, seeded hold-out set (``holdout`` of the usable points) is kept
    out of every fit; the closure is refitted (no bootstrap) on the first n
    points of a seeded permutation of the rest, for each n in ``sizes``.

    Returns
    -------
    pandas.DataFrame
        ``closure, target, form, n, n_holdout, cv_rms_rel, holdout_rms_rel,
        holdout_max_rel`` (relative errors in the closure's own target).
    """
    from dataclasses import replace

    from cohesive.closures.fit import fit, select

    rows = []
    for spec in specs:
        x, y, mask, _ = select(points, spec)
        perm = np.random.default_rng(seed).permutation(np.flatnonzero(mask))
        n_test = max(1, int(round(holdout * perm.size)))
        test, pool = perm[:n_test], perm[n_test:]
        for n in sizes:
            if n > pool.size:
                continue
            closure, _ = fit(replace(spec, bootstrap=0), points.iloc[np.sort(pool[:n])])
            rel = closure.dimensionless(x[test]) / y[test] - 1.0
            rows.append({
                "closure": spec.name, "target": spec.target, "form": spec.form, "n": int(n), "n_holdout": int(n_test),
                "cv_rms_rel": closure.metrics["cv_rms_rel"], "holdout_rms_rel": float(np.sqrt(np.mean(rel**2))),
                "holdout_max_rel": float(np.max(np.abs(rel))),
            })  # fmt: skip
    return pd.DataFrame(rows)


def plot_learning_curve(t: pd.DataFrame, path) -> None:
    """Hold-out RMS relative error vs design size, one line per closure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for name, g in t.groupby("closure", sort=True):
        ax.loglog(g["n"], g["holdout_rms_rel"], "o-", label=f"{name} (hold-out)")
        ax.loglog(g["n"], g["cv_rms_rel"], ":", color=ax.lines[-1].get_color(), lw=0.8)
    ax.set_xlabel("design points fitted")
    ax.set_ylabel("RMS relative error (solid: hold-out, dotted: k-fold CV)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    fig.savefig(path, dpi=130, format="png")
    plt.close(fig)


def scene_dt_study(cfg: dict, spec: dict) -> pd.DataFrame:
    """Collision counts and efficiency of the clouds and channel scenes against dt.

    Parameters
    ----------
    cfg : dict
        The ``scenes`` config.
    spec : dict
        ``dts`` (list [s]), ``provider``, ``gamma_index``, ``seed`` and the
        reduced sizes ``clouds_particles`` (per cloud) and
        ``channel_particles``, ``channel_t_end`` [s].

    Returns
    -------
    pandas.DataFrame
        ``scene, dt, collisions, agglomerations, efficiency, cpu_s,
        same_collisions_as_smallest_dt`` (pair lists equal and times within
        1e-9 s of the smallest dt's run).
    """
    import time

    from cohesive.scenes import workflow as SW
    from cohesive.scenes.channel import run_channel, spun_up_flow
    from cohesive.scenes.clouds import run_clouds

    oc = SW.outcome(cfg, spec["provider"])
    rows = []
    for scene in ("clouds", "channel"):
        c = {k: v for k, v in cfg.items()}
        if scene == "clouds":
            c["clouds"] = dict(cfg["clouds"], n_per_cloud=int(spec["clouds_particles"]))
        else:
            c["channel"] = dict(cfg["channel"], n_particles=int(spec["channel_particles"]),
                                t_end=float(spec["channel_t_end"]))
        g = SW.gammas(c, scene)[int(spec["gamma_index"])]
        ref = None
        u0 = None
        dts = sorted(float(d) for d in spec["dts"])
        # the first run of a process compiles or loads the kernels: time none of that
        for k, dt in enumerate([dts[-1]] + dts):
            c[scene] = dict(c[scene], dt=dt)
            t0 = time.process_time()
            if scene == "clouds":
                out = run_clouds(SW.clouds_scene(c), oc, g, int(spec["seed"]))
            else:
                sc = SW.channel_scene(c)
                if u0 is None:
                    u0, _ = spun_up_flow(sc)
                out = run_channel(sc, oc, g, int(spec["seed"]), u0=u0)
            cpu = time.process_time() - t0
            if k == 0:
                continue
            rec = out["record"]
            key = (rec.i, rec.j, rec.t)
            if ref is None:
                ref = key
            same = (len(key[0]) == len(ref[0]) and bool(np.all(key[0] == ref[0])) and bool(np.all(key[1] == ref[1]))
                    and bool(np.all(np.abs(key[2] - ref[2]) <= 1e-9)))
            pp = rec.j >= 0
            rows.append({"scene": scene, "gamma": g, "provider": spec["provider"], "dt": dt,
                         "collisions": int(pp.sum()), "agglomerations": int(rec.agglomerated[pp].sum()),
                         "efficiency": float(rec.agglomerated[pp].mean()) if pp.any() else float("nan"),
                         "cpu_s": cpu, "same_collisions_as_smallest_dt": same})
    return pd.DataFrame(rows)


#: like with like: each closure-fed provider against the direct model of the same impulse
#: definition (issue 12); direct_consistent against direct measures the impulse model itself
REFERENCES = {"paper": "direct", "refit": "direct", "map": "direct", "consistent": "direct_consistent",
              "map_consistent": "direct_consistent", "direct_consistent": "direct"}
#: the three sources of difference of issue 16: (source, provider, reference)
DIFFERENCE_SOURCES = (("printed vs refitted coefficients", "paper", "refit"),
                      ("form vs exact", "refit", "direct"),
                      ("impulse model", "direct_consistent", "direct"))
DIRECT = ("direct", "direct_consistent")


def comparison_pairs(providers, spec=None):
    """(provider, reference) pairs of the scene comparison: ``spec['references']`` over
    :data:`REFERENCES`; any other non-direct provider against ``spec['reference']`` (default direct)."""
    spec = spec or {}
    refs = dict(REFERENCES, **spec.get("references", {}))
    default = spec.get("reference", "direct")
    out = []
    for p in sorted(providers):
        r = refs.get(p, None if p in DIRECT else default)
        if r is not None and r in providers and r != p:
            out.append((p, r))
    return out


def seed_runs(run_jsons):
    """{(scene, provider, gamma): {seed: run summary}} from the scenes' run files."""
    import json
    from pathlib import Path

    out = {}
    for path in run_jsons:
        d = json.loads(Path(path).read_text())
        scene = Path(path).parent.parent.name
        out[(scene, d["provider"], float(d["gamma"]))] = {int(r["seed"]): r for r in d["runs"]}
    return out


def _paired(runs, key):
    """Per-seed values of ``key`` of two ensembles over their common seeds."""
    a, b = runs
    seeds = sorted(set(a) & set(b))
    return (np.array([a[s][key] for s in seeds], dtype=float), np.array([b[s][key] for s in seeds], dtype=float))


def _us_per_collision(runs):
    cost = [r["wall_time"] / max(1, r["collisions"] + r.get("wall_collisions", 0)) for r in runs.values()]
    return 1e6 * float(np.mean(cost)) if cost else np.nan


def scene_provider_comparison(pair: pd.DataFrame, thresholds: pd.DataFrame, runs: dict, pairs) -> pd.DataFrame:
    """Closure-fed providers against their reference providers in the scenes.

    Parameters
    ----------
    pair, thresholds : pandas.DataFrame
        The pair scene's ``pair.csv`` and ``thresholds.csv``.
    runs : dict
        :func:`seed_runs` of the clouds and channel ensembles.
    pairs : list of (provider, reference)
        :func:`comparison_pairs` or :data:`DIFFERENCE_SOURCES`.

    Returns
    -------
    pandas.DataFrame
        ``scene, gamma, provider, reference, impact_parameter, outcome_agreement``
        (pair: fraction of U_init with the reference's agglomerated/rebound
        outcome), ``U_threshold``, ``U_threshold_reference`` [m/s],
        ``efficiency``, ``efficiency_reference``, ``efficiency_difference``
        (provider - reference, mean over paired seeds) with its 95 % Student-t
        ``difference_ci_low``, ``difference_ci_high``, ``seeds``,
        ``us_per_collision``, ``us_per_collision_reference`` (engine wall time per
        collision [µs], one core), ``wall_time_s``, ``wall_time_reference_s``.
    """
    from cohesive.scenes.common import mean_ci

    rows = []
    for (g, b), grp in pair[pair["gamma"] > 0].groupby(["gamma", "impact_parameter"]):
        th = thresholds[(thresholds["gamma"] == g) & (thresholds["impact_parameter"] == b)].set_index("provider")
        for prov, ref in pairs:
            a = grp[grp["provider"] == prov].set_index("U_init")["agglomerated"]
            r = grp[grp["provider"] == ref].set_index("U_init")["agglomerated"]
            if a.empty or r.empty:
                continue
            rows.append({"scene": "pair", "gamma": g, "provider": prov, "reference": ref, "impact_parameter": b,
                         "outcome_agreement": float((a.reindex(r.index) == r).mean()),
                         "U_threshold": float(th["U_threshold"].get(prov, np.nan)),
                         "U_threshold_reference": float(th["U_threshold"].get(ref, np.nan))})
    for (scene, prov, g), ens in sorted(runs.items()):
        for p, ref in pairs:
            other = runs.get((scene, ref, g))
            if p != prov or other is None:
                continue
            x, y = _paired((ens, other), "efficiency")
            d, lo, hi = mean_ci(x - y)
            rows.append({"scene": scene, "gamma": g, "provider": prov, "reference": ref,
                         "efficiency": float(np.mean(x)), "efficiency_reference": float(np.mean(y)),
                         "efficiency_difference": d, "difference_ci_low": lo, "difference_ci_high": hi,
                         "seeds": int(x.size), "us_per_collision": _us_per_collision(ens),
                         "us_per_collision_reference": _us_per_collision(other),
                         "wall_time_s": float(np.mean([r["wall_time"] for r in ens.values()])),
                         "wall_time_reference_s": float(np.mean([r["wall_time"] for r in other.values()]))})
    cols = ["scene", "gamma", "provider", "reference", "impact_parameter", "outcome_agreement", "U_threshold",
            "U_threshold_reference", "efficiency", "efficiency_reference", "efficiency_difference",
            "difference_ci_low", "difference_ci_high", "seeds", "us_per_collision", "us_per_collision_reference",
            "wall_time_s", "wall_time_reference_s"]
    return pd.DataFrame(rows, columns=cols)


def difference_sources(table_pairs: pd.DataFrame) -> pd.DataFrame:
    """The comparison rows of :data:`DIFFERENCE_SOURCES`, labelled by ``source``."""
    label = {(p, r): s for s, p, r in DIFFERENCE_SOURCES}
    t = table_pairs.copy()
    t.insert(0, "source", [label.get((p, r)) for p, r in zip(t["provider"], t["reference"])])
    return t[t["source"].notna()].reset_index(drop=True)


def plot_scene_provider_comparison(t: pd.DataFrame, efficiencies: dict, path) -> None:
    """Efficiency vs gamma per provider (clouds, channel; log axis) and the pair thresholds (log axis)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from cohesive.scenes.figures import _errorbars, provider_style

    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
    for ax, (scene, eff) in zip(axes[:2], efficiencies.items()):
        _errorbars(ax, eff[eff["efficiency"] > 0], "efficiency", "ci_low", "ci_high", log=True)
        ax.set_xlabel("gamma [J/m^2]")
        ax.set_ylabel("collision efficiency (zero not shown)")
        ax.set_title(scene)
    ax = axes[2]
    pair = t[t["scene"] == "pair"]
    th = pd.concat([pair[["impact_parameter", "provider", "U_threshold"]],
                    pair[["impact_parameter", "reference", "U_threshold_reference"]].set_axis(
                        ["impact_parameter", "provider", "U_threshold"], axis=1)]).drop_duplicates()
    provs = sorted(th["provider"].unique())
    bs = sorted(th["impact_parameter"].unique())
    width = 0.8 / max(1, len(provs))
    for k, prov in enumerate(provs):
        g = th[th["provider"] == prov].set_index("impact_parameter")["U_threshold"].reindex(bs)
        c, _ = provider_style(prov, k)
        ax.bar(np.arange(len(bs)) + k * width, g.to_numpy(), width, color=c, label=prov)
    ax.set_xticks(np.arange(len(bs)) + 0.4 - width / 2, [f"b/(2r) = {b:g}" for b in bs])
    ax.set_yscale("log")
    ax.set_ylabel("largest agglomerating U_init [m/s]")
    ax.set_title("pair, gamma > 0")
    ax.legend(fontsize=7)
    fig.savefig(path, dpi=130, format="png")
    plt.close(fig)
