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

from .groups import from_impulse_groups
from .integrator import collide_batch
from .performance import MethodSetting, measure

#: the Eq. 34 box as printed (SPEC section 6)
PAPER_BOX = {"Pi1": (1.67e5, 1.167e6), "Pi2": (5.4e12, 2.76e13), "Pi3": (162.0, 1620.0)}
INPUTS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def default_settings(rk4_steps=(250, 1000, 4000), rtols=(1e-6, 1e-8, 1e-10, 1e-12), paper=True):
    """The method/knob grid of the trade-off study."""
    s = [MethodSetting("paper", "dt=t_est/1e4")] if paper else []
    s += [MethodSetting("rk4", f"N={n:g}", (("steps_per_hertz_time", float(n)),)) for n in rk4_steps]
    s += [MethodSetting("default", f"rtol={r:g}", (("rtol", float(r)),)) for r in rtols]
    return s


def integrator_tradeoff(df: pd.DataFrame, settings=None, reference_rtol: float = 1e-14, repeats: int = 3) -> pd.DataFrame:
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

    Returns
    -------
    pandas.DataFrame
        ``method, setting, us_per_collision, max_rel_err_J, max_rel_err_e,
        max_rel_err_t, evals_per_collision, stuck_mismatch, failed, n``.
    """
    settings = default_settings() if settings is None else settings
    ref = MethodSetting("default", f"rtol={reference_rtol:g}", (("rtol", reference_rtol),))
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
    fig.savefig(path, dpi=130)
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


def extremes_study(df: pd.DataFrame, rtol: float = 1e-10, reference_rtol: float = 1e-12, threads=None):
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
    from .integrator import status_message

    args = [df[k].to_numpy(dtype=float) for k in INPUTS]
    out = collide_batch(*args, rtol=rtol, threads=threads)
    ref = collide_batch(*args, rtol=reference_rtol, threads=threads)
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
