"""Figures of the trade-off studies (integrator, closures, scenes): PNG + PDF in the common style.

The tables behind them are computed by ``cohesive.study.tradeoffs_*``; these
functions only draw, so that a figure of each kind is drawn in one place
and a trade-off rule imports no other topic's code for its figure.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.study.plotting.style import ci_errorbars, plt, provider_style, save_figure

#: floor of the error axes (an error of exactly 0 cannot be drawn on a log axis)
ERROR_FLOOR = 1e-16


def plot_integrator_tradeoff(t: pd.DataFrame, front: pd.Series, path) -> None:
    """Error vs cost per method (log-log), the Pareto front ``front`` (bool per row) marked; PNG + PDF."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for ax, err, label in ((axes[0], "max_rel_err_J", "max rel. error of J_c"), (axes[1], "max_rel_err_e", "max rel. error of e")):
        for method, g in t.groupby("method", sort=False):
            y = g[err].clip(lower=ERROR_FLOOR)
            ax.loglog(g["us_per_collision"], y, "o-", label=method)
            for _, r in g.iterrows():
                ax.annotate(r["setting"] + (f" ({r['failed']} failed)" if r["failed"] else ""),
                            (r["us_per_collision"], max(r[err], ERROR_FLOOR)), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")  # fmt: skip
        f = t[front]
        ax.loglog(f["us_per_collision"], f[err].clip(lower=ERROR_FLOOR), "k--", lw=0.8, label="Pareto front (J_c)")
        ax.set_xlabel("cost [µs per collision, one core]")
        ax.set_ylabel(label)
        ax.grid(True, which="both", lw=0.3)
    axes[0].legend(fontsize=7)
    save_figure(fig, path)


def plot_learning_curve(t: pd.DataFrame, path) -> None:
    """Hold-out RMS relative error vs design size, one line per closure; PNG + PDF."""
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for name, g in t.groupby("closure", sort=True):
        ax.loglog(g["n"], g["holdout_rms_rel"], "o-", label=f"{name} (hold-out)")
        ax.loglog(g["n"], g["cv_rms_rel"], ":", color=ax.lines[-1].get_color(), lw=0.8)
    ax.set_xlabel("design points fitted")
    ax.set_ylabel("RMS relative error (solid: hold-out, dotted: k-fold CV)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    save_figure(fig, path)


def plot_scene_provider_comparison(t: pd.DataFrame, efficiencies: dict, path) -> None:
    """Efficiency vs gamma per provider (clouds, channel; log axis) and the pair thresholds (log axis); PNG + PDF."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
    for ax, (scene, eff) in zip(axes[:2], efficiencies.items()):
        ci_errorbars(ax, eff[eff["efficiency"] > 0], "efficiency", "ci_low", "ci_high", log=True)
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
    ax.tick_params(axis="x", labelsize=7)
    save_figure(fig, path)
