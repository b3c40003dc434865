"""One style for every figure: provider colours and markers, log axes, PNG + PDF (+ CSV) output.

Every figure is written as ``<stem>.png`` (raster, for the report and the docs)
and ``<stem>.pdf`` (vector, for print), and its plotted data as ``<stem>.csv``
where a figure has no table of its own beside it.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless workers
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the plotting modules)
import numpy as np  # noqa: E402

from cohesive.atomic import atomic_write  # noqa: E402

MARKERS = "osd^v<>P"
#: one colour and marker per provider in every scene and trade-off figure
PROVIDER_STYLE = {
    "paper": ("C0", "o"), "refit": ("C1", "s"), "consistent": ("C2", "d"), "direct": ("k", "^"),
    "direct_consistent": ("C3", "v"), "map": ("C4", "<"), "map_consistent": ("C5", ">"), "fitted": ("C6", "P"),
}
DPI = 130


def provider_style(name: str, k: int = 0) -> tuple:
    """(colour, marker) of a provider; unknown names cycle through colours C7-C9."""
    return PROVIDER_STYLE.get(name, (f"C{7 + k % 3}", MARKERS[k % len(MARKERS)]))


def spans_decades(values, decades: float = 2.0) -> bool:
    """True if the positive finite ``values`` span more than ``decades`` decades."""
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v) & (v > 0)]
    return v.size > 1 and np.log10(v.max() / v.min()) > decades


def auto_scale(ax, values, axis: str = "y", linthresh: float | None = None) -> str:
    """Log axis where the values span > 2 decades (symlog if some are <= 0); returns the scale set."""
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    if not spans_decades(v):
        return "linear"
    setter = ax.set_yscale if axis == "y" else ax.set_xscale
    if (v <= 0).any():
        pos = v[v > 0]
        setter("symlog", linthresh=linthresh or (float(pos.min()) if pos.size else 1.0))
        return "symlog"
    setter("log")
    return "log"


def ci_errorbars(ax, df, ycol, lo, hi, log=False):
    """Mean and CI bars vs gamma, one provider style each; ``log``: log y axis (values spanning decades)."""
    for k, (prov, grp) in enumerate(df.groupby("provider")):
        grp = grp.sort_values("gamma")
        y = grp[ycol].to_numpy()
        err = np.vstack([y - grp[lo].to_numpy(), grp[hi].to_numpy() - y])
        err = np.where(np.isfinite(err), np.maximum(err, 0.0), 0.0)
        if log:  # a bar reaching 0 cannot be drawn on a log axis: clip it at a tenth of the value
            err[0] = np.minimum(err[0], 0.9 * y)
        c, mk = provider_style(prov, k)
        ax.errorbar(grp.gamma, y, yerr=err, fmt=mk + "-", color=c, capsize=3, label=prov)
    if log:
        ax.set_yscale("log")
    ax.legend(fontsize=8)


def overlapping_tick_labels(fig) -> list:
    """Pairs of tick labels of one axis whose drawn boxes overlap: [(axes title or index, axis, text, text)].

    Draws the figure; labels of ticks outside the view limits and empty labels
    are not drawn and not counted.  Used by tests/test_plotting.py on every figure.
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    found = []
    for k, ax in enumerate(fig.axes):
        for name, axis, lim in (("x", ax.xaxis, ax.get_xlim()), ("y", ax.yaxis, ax.get_ylim())):
            lo, hi = min(lim), max(lim)
            labels = []
            for t in axis.get_ticklabels(which="both"):
                pos = t.get_position()[0 if name == "x" else 1]
                if t.get_visible() and t.get_text().strip() and lo <= pos <= hi:
                    labels.append((t.get_text(), t.get_window_extent(renderer)))
            for i in range(len(labels)):
                for j in range(i + 1, len(labels)):
                    a, b = labels[i][1], labels[j][1]
                    if min(a.x1, b.x1) - max(a.x0, b.x0) > 0.5 and min(a.y1, b.y1) - max(a.y0, b.y0) > 0.5:  # px
                        found.append((ax.get_title() or str(k), name, labels[i][0], labels[j][0]))
    return found


def pdf_path(png) -> Path:
    return Path(png).with_suffix(".pdf")


def csv_path(png) -> Path:
    return Path(png).with_suffix(".csv")


def save_figure(fig, png, data=None) -> None:
    """Write ``fig`` as PNG and PDF with the same stem (atomically); ``data`` (a DataFrame) as CSV beside."""
    atomic_write(png, lambda t: fig.savefig(t, dpi=DPI, format="png"))
    atomic_write(pdf_path(png), lambda t: fig.savefig(t, format="pdf"))
    if data is not None:
        atomic_write(csv_path(png), lambda t: data.to_csv(t, index=False, float_format="%.10g"))
    plt.close(fig)
