"""Figures of the scenes (paper Figs. 8, 9, 11-14): PNG + PDF, the plotted data as CSV beside."""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.study.plotting.style import ci_errorbars, plt, provider_style, save_figure

_MARKERS = "osd^v<>"


#: substrings of the timing columns (they differ between runs)
TIMING = ("wall_time", "cpu_time", "us_per_collision")


def _save(fig, path, data=None):
    """PNG + PDF, and the plotted data as CSV without timing columns."""
    if data is not None:
        data = data.drop(columns=[c for c in data.columns if any(k in c for k in TIMING)])
    save_figure(fig, path, data)


def fig8(df, thresholds, path):
    """|v| after vs U_init of the head-on pair (U_end/U_init on the right)."""
    d = df[df.impact_parameter == 0.0]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for k, ((prov, g), grp) in enumerate(d.groupby(["provider", "gamma"])):
        reb = grp[~grp.agglomerated]
        agg = grp[grp.agglomerated]
        lab = f"{prov}, $\\gamma$ = {g:g} J/m$^2$"
        c, mk = provider_style(prov, k)
        ls = "-" if g > 0 else ":"
        a.loglog(reb.U_init, reb.U_end, mk + ls, color=c, ms=3, label=lab)
        if len(agg):
            a.plot(agg.U_init, np.full(len(agg), 1e-5), mk, mfc="none", color=c, ms=4)
        b.semilogx(grp.U_init, grp.U_end / grp.U_init, mk + ls, ms=3, color=c, label=lab)
    for _, r in thresholds[thresholds.impact_parameter == 0.0].iterrows():
        if np.isfinite(r.U_threshold) and r.gamma > 0:
            b.axvline(r.U_threshold, ls=":", lw=0.8, color="grey")
    a.set_xlabel("$U_{init}$ [m/s]")
    a.set_ylabel("$U_{end}$ [m/s]")
    a.set_title("open markers at 1e-5 m/s: agglomerated ($U_{end}$ = 0)", fontsize=8)
    b.set_xlabel("$U_{init}$ [m/s]")
    b.set_ylabel("$U_{end}/U_{init}$ [-]")
    b.set_title("dotted: agglomeration threshold", fontsize=8)
    a.legend(fontsize=7)
    fig.suptitle("Pair scene, head-on (paper Fig. 8)")
    fig.tight_layout()
    _save(fig, path, d)


def fig9(df, path):
    """|omega| after vs U_init of the oblique pair."""
    d = df[df.impact_parameter > 0.0]
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, ((prov, g, b), grp) in enumerate(d.groupby(["provider", "gamma", "impact_parameter"])):
        c, mk = provider_style(prov, k)
        ax.loglog(grp.U_init, grp.omega_end, mk + ("-" if g > 0 else ":"), color=c, ms=3,
                  label=f"{prov}, $\\gamma$ = {g:g}, b/(2r) = {b:g}")
        agg = grp[grp.agglomerated]
        if len(agg):
            ax.plot(agg.U_init, agg.omega_end, "k.", ms=2)
    ax.set_xlabel("$U_{init}$ [m/s]")
    ax.set_ylabel("$|\\omega_{end}|$ [rad/s] (black dots: agglomerate)")
    ax.set_title("Pair scene, oblique (paper Fig. 9)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, path, d)


def fig11(snaps, title, path):
    """x-z snapshots; ``snaps`` = [(time, positions, radii)]."""
    fig, axes = plt.subplots(len(snaps), 1, figsize=(9, 2.6 * len(snaps)), squeeze=False)
    for ax, (t, x, r) in zip(axes[:, 0], snaps):
        s = (r / r.min()) ** 2 * 1.5
        ax.scatter(x[:, 0], x[:, 2], s=s, c=np.where(r > r.min() * 1.01, "C3", "C0"), lw=0)
        ax.set_aspect("equal")
        ax.set_ylabel("z [m]")
        ax.set_title(f"t = {t:g} s ({len(r)} particles; red: agglomerates)", fontsize=9)
    axes[-1, 0].set_xlabel("x [m]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path, pd.concat([pd.DataFrame({"t": t, "x": x[:, 0], "y": x[:, 1], "z": x[:, 2], "radius": r})
                                for t, x, r in snaps], ignore_index=True))


def impact_figure(table, sticking, path, title):
    """Histograms of the normal approach speed (one panel per provider, one line per gamma) with
    each provider's sticking speed (dashed), and of the impact parameter."""
    provs = sorted(table.provider.unique())
    fig, axes = plt.subplots(1, len(provs) + 1, figsize=(3.2 * (len(provs) + 1), 3.4), squeeze=False)
    for ax, prov in zip(axes[0], provs):
        t = table[(table.provider == prov) & (table.quantity == "vn")]
        for k, (g, grp) in enumerate(t.groupby("gamma")):
            ax.step(grp.bin_low, grp["count"], where="post", color=f"C{k}", label=f"$\\gamma$ = {g:g}")
            th = sticking[(sticking.provider == prov) & (sticking.gamma == g)].v_stick
            if len(th) and np.isfinite(th.iloc[0]):
                ax.axvline(th.iloc[0], color=f"C{k}", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=1)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("$v_n$ [m/s]")
        ax.set_title(f"{prov} (dashed: sticking $v_n$)", fontsize=8)
        ax.legend(fontsize=6)
    axes[0, 0].set_ylabel("collisions (all seeds)")
    ax = axes[0, -1]
    b = table[table.quantity == "impact_parameter"].groupby(["provider", "bin_low"], as_index=False)["count"].sum()
    for k, (prov, grp) in enumerate(b.groupby("provider")):
        c, _ = provider_style(prov, k)
        ax.step(grp.bin_low, grp["count"] / max(1, grp["count"].sum()), where="post", color=c, label=prov)
    ax.set_xlabel("impact parameter $b/(r_i + r_j)$")
    ax.set_ylabel("fraction (all $\\gamma$)")
    ax.legend(fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def _clouds_panel(eff, path, cols, ylabel, paper_fig, log=False):
    """One clouds ensemble quantity against gamma with its 95 % CI bars (Figs. 12, 13)."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ci_errorbars(ax, eff, *cols, log=log)
    ax.set_xlabel("$\\gamma$ [J/m$^2$]")
    ax.set_ylabel(ylabel)
    ax.set_title(f"Clouds (paper Fig. {paper_fig}); bars: 95 % CI over seeds", fontsize=9)
    fig.tight_layout()
    _save(fig, path, eff)


def fig12(eff, path, t_eff):
    _clouds_panel(eff, path, ("efficiency", "ci_low", "ci_high"), f"collision efficiency at t = {t_eff:g} s [-]",
                  12, log=True)


def fig13(eff, path, n_first):
    _clouds_panel(eff, path, ("mean_e_m_first", "e_m_ci_low", "e_m_ci_high"),
                  f"mean $e_m$ of the first {n_first} collisions [-]", 13)


def fig14(eff, flow, path, t_end):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    ci_errorbars(a, eff, "efficiency", "ci_low", "ci_high", log=True)
    a.set_xlabel("$\\gamma$ [J/m$^2$]")
    a.set_ylabel(f"collision efficiency after {t_end:g} s [-]")
    a.set_title("Channel (paper Fig. 14); bars: 95 % CI over seeds", fontsize=9)
    y = flow["y"]
    b.plot(flow["u"], y, "C0-", label="finite differences")
    b.plot(flow["u_analytic"], y, "k:", label="series (constant flow rate)")
    b.plot(flow["u_poiseuille"], y, "C1--", lw=0.8, label="Poiseuille")
    b.set_xlabel("u [m/s]")
    b.set_ylabel("y [m]")
    b.set_title("fluid at particle insertion", fontsize=9)
    b.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path, pd.concat([eff.assign(series="efficiency"),
                                pd.DataFrame({k: flow[k] for k in ("y", "u", "u_analytic", "u_poiseuille")}).assign(series="fluid")],
                               ignore_index=True))
