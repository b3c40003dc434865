"""Figures: parity plots (Fig. 6 style) and the paper's Figs. 3-5 (PNG + CSV)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # headless workers
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from cohesive.closures.model import Closure  # noqa: E402
from cohesive.closures.quantities import SCALE_LABELS  # noqa: E402
from cohesive.atomic import atomic_write  # noqa: E402

# ------------------------------------------------------------------ parity
def parity_plot(table: pd.DataFrame, closure: Closure, png) -> None:
    """Fig. 6-style parity plot of simulated vs fitted target/scale (fitted points and CV predictions)."""
    t = table[table["used"]]
    fig, ax = plt.subplots(figsize=(4.6, 4.2), constrained_layout=True)
    ax.loglog(t["y_sim"], t["y_cv"], ".", ms=2, alpha=0.4, color="0.6", label="k-fold CV")
    ax.loglog(t["y_sim"], t["y_fit"], ".", ms=2.5, color="C0", label="fit")
    lo, hi = np.nanmin(t[["y_sim", "y_fit"]].to_numpy()), np.nanmax(t[["y_sim", "y_fit"]].to_numpy())
    xx = np.array([lo, hi])
    ax.plot(xx, xx, "k-", lw=0.8)
    for f in (0.9, 1.1):
        ax.plot(xx, f * xx, "k:", lw=0.6)
    m = closure.metrics
    ax.set_title(f"{closure.metadata.get('study', '')}/{closure.name}: {closure.target} ({closure.form}"
                 f" in {', '.join(closure.inputs)})\nn={m['n']}, rms={m['rms_rel']:.3g}, max={m['max_rel']:.3g},"
                 f" cv={m['cv_rms_rel']:.3g}", fontsize=8)
    lab = closure.target + SCALE_LABELS[closure.scale]
    ax.set_xlabel(f"simulated {lab}")
    ax.set_ylabel(f"closure {lab}")
    ax.legend(fontsize=7, loc="upper left")
    atomic_write(png, lambda p: fig.savefig(p, dpi=130, format="png"))
    plt.close(fig)


# ---------------------------------------------------------------- Figs 3-5
FIGS = {
    "fig3": {"R_eff": 0.01, "panels": (("a", 0.002, "J_c"), ("b", 0.05, "J_c"))},
    "fig4": {"R_eff": 0.02, "panels": (("a", 0.002, "J_c"), ("b", 0.05, "J_c"))},
    "fig5": {"R_eff": 0.02, "panels": (("a", 0.002, "t_col"), ("b", 0.002, "a_max"))},
}
LABELS = {"J_c": "cohesive impulse $J_c$ [kg m/s]", "t_col": "collision duration $t_{col}$ [s]",
          "a_max": "max. contact radius $a_{max}$ [m]"}


def section6_figure(grid: pd.DataFrame, fig: str, png, csv) -> pd.DataFrame:
    """One of the paper's Figs. 3-5 from the Section 6 grid table; writes PNG and its CSV data.

    Solid lines A = 1e-5 s, dashed A = 1e-4 s (as in the paper); a thin
    vertical line marks the smallest gamma at which the pair sticks
    (J_c and t_col infinite there, not drawn).
    """
    spec = FIGS[fig]
    rows = []
    f, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, (panel, v0, qty) in zip(axes, spec["panels"]):
        for A, ls in ((1e-5, "-"), (1e-4, "--")):
            sel = grid[np.isclose(grid["R_eff"], spec["R_eff"]) & np.isclose(grid["v0"], v0)
                       & np.isclose(grid["A"], A)].sort_values("gamma")
            y = sel[qty].to_numpy(float)
            stuck = sel["status"].to_numpy() == 1
            ax.plot(sel["gamma"][~stuck], y[~stuck], ls, color="k", lw=1.2, label=f"A = {A:g} s")
            if stuck.any():
                g_stick = float(sel["gamma"].to_numpy()[stuck].min())
                ax.axvline(g_stick, color="k", lw=0.5, ls=ls)
                ax.annotate("sticks", (g_stick, 0.5), xycoords=("data", "axes fraction"), rotation=90,
                            fontsize=7, ha="right")
            for _, r in sel.iterrows():
                rows.append({"figure": fig, "panel": panel, "quantity": qty, "R_eff": r["R_eff"], "v0": v0,
                             "A": A, "gamma": r["gamma"], "value": r[qty], "status": int(r["status"]),
                             "stuck": bool(r["status"] == 1)})
        ax.set_xlabel(r"surface energy $\gamma$ [J/m$^2$]")
        ax.set_ylabel(LABELS[qty])
        ax.set_title(f"({panel}) R* = {spec['R_eff']} m, v0 = {v0} m/s", fontsize=9)
        ax.legend(fontsize=8)
    atomic_write(png, lambda p: f.savefig(p, dpi=130, format="png"))
    plt.close(f)
    data = pd.DataFrame(rows)
    atomic_write(csv, lambda p: data.to_csv(p, index=False, float_format="%.10g"))
    return data


__all__ = ["parity_plot", "section6_figure"]
