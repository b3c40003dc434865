"""Integrator trade-offs and the extremes stress study (``workflow/rules/50_tradeoffs.smk``).

* :func:`integrator_tradeoff` -- error in J_c, e and t_col against cost for
  every method and its knob, on a design sample
  (``results/tradeoffs/integrator.csv``);
* :func:`pareto_front` -- the cost-error Pareto front (the figure: :func:`cohesive.study.plotting.tradeoffs.plot_integrator_tradeoff`);
* :func:`extremes_study` -- Pi sampled over many decades beyond the
  paper's ranges; every point must end physically (status 0 or 1);
  outcome table against a tight reference.

The closure and scene trade-offs are in :mod:`cohesive.study.tradeoffs_closures`
and :mod:`cohesive.study.tradeoffs_scenes` (one module per topic, so that
each trade-off rule reruns only when its own topic's code changes).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from cohesive.integrator import collide_batch
from cohesive.physics.groups import PRINTED_RANGES_34
from cohesive.study.designs import random_pi_sample
from cohesive.study.performance import MethodSetting, measure

#: the Eq. 34 box as printed (docs/model.md §6)
PAPER_BOX = {name: (lo, hi) for name, lo, hi in PRINTED_RANGES_34}
INPUTS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def default_settings(rk4_steps=(250, 1000, 4000), rtols=(1e-6, 1e-8, 1e-10, 1e-12), paper=True, options=None):
    """The method/knob grid of the trade-off study.

    ``options`` (e.g. dissipation, break_point) are passed to every setting.
    """
    o = tuple(sorted((options or {}).items()))
    s = [MethodSetting("paper", "dt=t_est/1e4", o)] if paper else []
    s += [MethodSetting("rk4", f"N={n:g}", (("steps_per_hertz_time", float(n)),) + o) for n in rk4_steps]
    s += [MethodSetting("default", f"rtol={r:g}", (("rtol", float(r)),) + o) for r in rtols]
    return s


def integrator_tradeoff(df: pd.DataFrame, settings=None, reference_rtol: float = 1e-13, repeats: int = 3,
                        options=None) -> pd.DataFrame:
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
    options : dict, optional
        Integrator options (dissipation, break_point) of the reference.

    Returns
    -------
    pandas.DataFrame
        ``method, setting, us_per_collision, max_rel_err_J, max_rel_err_e,
        max_rel_err_t, evals_per_collision, stuck_mismatch, failed, n``.
    """
    settings = default_settings(options=options) if settings is None else settings
    o = tuple(sorted((options or {}).items()))
    ref = MethodSetting("default", f"rtol={reference_rtol:g}", (("rtol", reference_rtol),) + o)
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


def extremes_sample(n: int, decades: float, seed: int, box=PAPER_BOX) -> pd.DataFrame:
    """Log-uniform Pi over ``decades`` beyond ``box`` on each side, as dimensional inputs.

    Mapping: R* = 0.01 m, v0 = 0.05 m/s, gamma = 0.3 J/m^2 chosen freely
    (outputs depend on the Pi groups only).
    """
    lo = np.log10([box[k][0] for k in ("Pi1", "Pi2", "Pi3")]) - decades
    hi = np.log10([box[k][1] for k in ("Pi1", "Pi2", "Pi3")]) + decades
    return random_pi_sample(n, seed, lo, hi)


def extremes_study(df: pd.DataFrame, rtol: float = 1e-10, reference_rtol: float = 1e-12, threads=None, options=None):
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
    from cohesive.integrator import status_message

    args = [df[k].to_numpy(dtype=float) for k in INPUTS]
    o = options or {}
    out = collide_batch(*args, rtol=rtol, threads=threads, **o)
    ref = collide_batch(*args, rtol=reference_rtol, threads=threads, **o)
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
