"""Figures of the collision map: its error map against the integrator and its parity plot beside the closures."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator

from cohesive.study.collision_map import ERROR_OUTPUTS, MAP_TARGETS
from cohesive.study.plotting.style import plt, save_figure, spans_decades


def error_figure(cm, grid: pd.DataFrame, boxes: pd.DataFrame, png) -> None:
    """errors.png/.pdf: the largest error of J_c, t_col, a_max, delta_max (relative) and e
    (absolute) per bin (on the stuck side a_max and delta_max), the sticking boundary and
    each study's (g, beta) box."""
    err = grid[list(ERROR_OUTPUTS)].max(axis=1).clip(lower=1e-13)
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    x0, x1 = grid["log10_beta_low"].to_numpy(), grid["log10_beta_high"].to_numpy()
    y0, y1 = grid["log10_g_low"].to_numpy(), grid["log10_g_high"].to_numpy()
    norm = LogNorm(vmin=1e-12, vmax=1e-6)
    cmap = plt.get_cmap("viridis")
    for a, b, c, d, v in zip(x0, x1, y0, y1, err.to_numpy()):
        ax.add_patch(Rectangle((a, c), b - a, d - c, color=cmap(norm(v)), lw=0))
    dom = cm.header["domain"]
    beta = np.logspace(math.log10(dom["beta_min"]), math.log10(dom["beta_end"]), 400)
    ax.plot(np.log10(beta), cm.boundary_ln_g(beta) / math.log(10), "r-", lw=1.5, label="sticking boundary $g_s(\\beta)$")
    bt = np.logspace(math.log10(dom.get("beta_comp", dom["beta_max"])), math.log10(dom["beta_max"]), 200)
    ax.plot(np.log10(bt), cm.transition_ln_g(bt) / math.log(10), "m--", lw=1.2,
            label="creep transition $g_t(\\beta)$ (stuck side)")
    for k, r in enumerate(boxes.itertuples()):
        ax.add_patch(Rectangle((math.log10(r.beta_min), math.log10(r.g_min)), math.log10(r.beta_max / r.beta_min),
                               math.log10(r.g_max / r.g_min), fill=False, ec=f"C{k + 1}", lw=1.2, label=f"study {r.study}"))
    ax.set_xlim(math.log10(dom["beta_min"]), math.log10(dom["beta_max"]))
    ax.set_ylim(math.log10(dom["g_min"]), math.log10(dom["g_max"]))
    ax.set_xlabel(r"$\log_{10}\beta$")
    ax.set_ylabel(r"$\log_{10} g$")
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label="largest error per bin (J_c, t_col, a_max, delta_max rel.; e abs.)")
    b_comp = cm.header["domain"].get("beta_comp")
    stuck = (f"a_max, delta_max (creep transition from beta = {b_comp:.3g})" if b_comp else "flag only")
    ax.set_title(f"collision map {cm.dissipation}/{cm.break_point}: error vs the integrator (rtol 1e-12)\n"
                 f"stuck side (above the boundary): {stuck}", fontsize=8)
    ax.legend(fontsize=7, loc="lower left")
    save_figure(fig, png)


def map_parity_plot(study: str, points: pd.DataFrame, mapped: pd.DataFrame, used: dict, metrics: pd.DataFrame,
                    png) -> None:
    """Parity plot of the map: simulated vs map value of each target on the closures' points (PNG + PDF)."""
    targets = [t for t in MAP_TARGETS if t in used and len(used[t])]
    fig, axes = plt.subplots(1, max(1, len(targets)), figsize=(3.0 * max(1, len(targets)), 3.2),
                             constrained_layout=True, squeeze=False)
    sim = points.set_index("point")
    if "J_eff" not in sim:
        sim = sim.assign(J_eff=sim["m_eff"] * (sim["e_m"] - sim["e"]) * sim["v0"])
    got = mapped.set_index("point")
    for ax, t in zip(axes[0], targets):
        y = np.abs(sim.loc[used[t], t].to_numpy(float))
        p = np.abs(got.loc[used[t], f"{t}_map"].to_numpy(float))
        ax.plot(y, p, ".", ms=2.5, color="C2")
        if spans_decades(y, 1.0):  # log axes where the values span decades (J_c, t_col; not e, e_m)
            ax.set_xscale("log")
            ax.set_yscale("log")
        else:  # few ticks: long labels of narrow panels would overlap
            ax.xaxis.set_major_locator(MaxNLocator(4))
            ax.yaxis.set_major_locator(MaxNLocator(4))
        lo, hi = np.nanmin(y), np.nanmax(y)
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.8)
        m = metrics.set_index("target").loc[t]
        ax.set_title(f"{study}/map: {t}\nn={m['n']}, rms={m['rms_rel']:.2g}, max={m['max_rel']:.2g}", fontsize=8)
        ax.set_xlabel(f"simulated |{t}|")
        ax.set_ylabel(f"collision map |{t}|")
    save_figure(fig, png)
