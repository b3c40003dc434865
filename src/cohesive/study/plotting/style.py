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
