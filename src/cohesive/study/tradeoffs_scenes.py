"""Scene trade-offs: time step (``scene_dt.csv``) and closure-fed providers against ``direct``
(``scene_providers.csv``, ``.png``)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.atomic import atomic_write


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

    oc = SW.provider(cfg, spec["provider"])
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


def scene_provider_comparison(pair: pd.DataFrame, thresholds: pd.DataFrame, efficiencies: dict,
                              reference: str = "direct") -> pd.DataFrame:
    """Closure-fed providers against the ``direct`` soft-sphere reference in the scenes.

    Parameters
    ----------
    pair, thresholds : pandas.DataFrame
        The pair scene's ``pair.csv`` and ``thresholds.csv``.
    efficiencies : dict
        Scene name -> its ``efficiency.csv`` table (clouds, channel).
    reference : str
        The reference provider.

    Returns
    -------
    pandas.DataFrame
        ``scene, gamma, provider, impact_parameter, outcome_agreement``
        (pair: fraction of U_init with the reference's agglomerated/rebound
        outcome), ``U_threshold`` [m/s], ``efficiency``,
        ``efficiency_reference``, ``wall_time_s``, ``wall_time_reference_s``.
    """
    rows = []
    for (g, b), grp in pair[pair["gamma"] > 0].groupby(["gamma", "impact_parameter"]):
        ref = grp[grp["provider"] == reference].set_index("U_init")["agglomerated"]
        for prov, gp in grp.groupby("provider"):
            if prov == reference or ref.empty:
                continue
            a = gp.set_index("U_init")["agglomerated"].reindex(ref.index)
            th = thresholds[(thresholds["gamma"] == g) & (thresholds["impact_parameter"] == b)
                            & (thresholds["provider"] == prov)]["U_threshold"]
            th_ref = thresholds[(thresholds["gamma"] == g) & (thresholds["impact_parameter"] == b)
                                & (thresholds["provider"] == reference)]["U_threshold"]
            rows.append({"scene": "pair", "gamma": g, "provider": prov, "impact_parameter": b,
                         "outcome_agreement": float((a == ref).mean()),
                         "U_threshold": float(th.iloc[0]) if len(th) else np.nan,
                         "U_threshold_reference": float(th_ref.iloc[0]) if len(th_ref) else np.nan})
    for scene, eff in efficiencies.items():
        for g, grp in eff.groupby("gamma"):
            ref = grp[grp["provider"] == reference]
            for _, r in grp.iterrows():
                if r["provider"] == reference:
                    continue
                rows.append({"scene": scene, "gamma": g, "provider": r["provider"], "efficiency": r["efficiency"],
                             "efficiency_reference": float(ref["efficiency"].iloc[0]) if len(ref) else np.nan,
                             "wall_time_s": r.get("mean_wall_time", np.nan),
                             "wall_time_reference_s": float(ref["mean_wall_time"].iloc[0]) if len(ref) else np.nan})
    return pd.DataFrame(rows)


def plot_scene_provider_comparison(t: pd.DataFrame, efficiencies: dict, path) -> None:
    """Collision efficiency vs gamma per provider (clouds, channel) and the pair thresholds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    for ax, (scene, eff) in zip(axes[:2], efficiencies.items()):
        for prov, g in eff.groupby("provider", sort=True):
            g = g.sort_values("gamma")
            ax.errorbar(g["gamma"], g["efficiency"], yerr=[(g["efficiency"] - g["ci_low"]).clip(lower=0).fillna(0),
                                                           (g["ci_high"] - g["efficiency"]).clip(lower=0).fillna(0)],
                        marker="o", capsize=3, label=prov)  # fmt: skip
        ax.set_xlabel("gamma [J/m^2]")
        ax.set_ylabel("collision efficiency")
        ax.set_title(scene)
        ax.legend(fontsize=7)
    pair = t[t["scene"] == "pair"]
    ax = axes[2]
    for b, g in pair.groupby("impact_parameter"):
        ax.bar([f"{p}\nb={b:g}" for p in g["provider"]], g["U_threshold"], alpha=0.7)
        ax.axhline(float(g["U_threshold_reference"].iloc[0]), ls="--", lw=0.8, color="k")
    ax.set_yscale("log")
    ax.set_ylabel("largest agglomerating U_init [m/s] (dashed: direct)")
    ax.set_title("pair, gamma > 0")
    ax.tick_params(axis="x", labelsize=7)
    from cohesive.study.plotting.style import save_figure

    save_figure(fig, path)
