"""Parity plots of the closures (Fig. 6 style): simulated vs fitted target/scale, PNG + PDF + CSV."""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.closures.model import Closure
from cohesive.closures.quantities import SCALE_LABELS
from cohesive.study.plotting.style import plt, save_figure, spans_decades


def parity_plot(table: pd.DataFrame, closure: Closure, png) -> None:
    """Fig. 6-style parity plot of simulated vs fitted target/scale (fitted points and CV predictions).

    Writes ``png``, the same stem as PDF, and the plotted points as CSV
    (``point, y_sim, y_fit, y_cv``, dimensionless).
    """
    t = table[table["used"]]
    fig, ax = plt.subplots(figsize=(4.6, 4.2), constrained_layout=True)
    ax.plot(t["y_sim"], t["y_cv"], ".", ms=2, alpha=0.4, color="0.6", label="k-fold CV")
    ax.plot(t["y_sim"], t["y_fit"], ".", ms=2.5, color="C0", label="fit")
    if spans_decades(t["y_sim"]):  # log axes only where the values span more than two decades
        ax.set_xscale("log")
        ax.set_yscale("log")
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
    save_figure(fig, png, t[["point", "y_sim", "y_fit", "y_cv"]])


__all__ = ["parity_plot"]
