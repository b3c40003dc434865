"""The paper's Figs. 3-5 from the Section 6 grid (PNG + PDF, data as CSV beside)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.atomic import atomic_write
from cohesive.study.plotting.style import plt, save_figure, spans_decades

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

    Log y axis where the values span more than two decades.  Solid lines A = 1e-5 s, dashed A = 1e-4 s (as in the paper); a thin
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
    data = pd.DataFrame(rows)
    for ax, (panel, _, qty) in zip(axes, spec["panels"]):
        y = data.loc[(data.panel == panel) & ~data.stuck, "value"]
        if spans_decades(y):
            ax.set_yscale("log")
    save_figure(f, png)
    atomic_write(csv, lambda p: data.to_csv(p, index=False, float_format="%.10g"))
    return data


__all__ = ["section6_figure"]
