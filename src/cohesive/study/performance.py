"""Cost and accuracy of the integrator's methods, measured in one run.

Used by ``benchmarks/bench_collision.py`` and by the pipeline's trade-off
study.  Timings are wall-clock on one thread, the best of several repeats
(the minimum is the least noisy estimator of the cost on a shared machine);
errors are relative to a tight reference computed in the same run.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from cohesive.integrator import collide_batch
from cohesive.integrator.reference import collide_reference
from cohesive.study import designs

INPUTS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


@dataclass(frozen=True)
class MethodSetting:
    """One integrator configuration: a method and its knob.

    Attributes
    ----------
    method : str
        "default", "rk4", "paper" or "solve_ivp".
    setting : str
        Human-readable knob, e.g. "rtol=1e-10" or "N=2000".
    kwargs : tuple
        (name, value) pairs passed to :func:`collide_batch`.
    """

    method: str
    setting: str
    kwargs: tuple = ()


def paper_section6_grid(n_gamma: int = 11) -> pd.DataFrame:
    """The paper's Section 6 grid (:func:`cohesive.study.designs.section6_grid`), gamma on [0, 1] J/m^2
    in ``n_gamma`` steps: the dimensional inputs only."""
    return designs.section6_grid(np.linspace(0.0, 1.0, n_gamma))[list(INPUTS)]


def random_pi_sample(n: int, seed: int, lo=(1.67e3, 5.4e8, 1.62), hi=(1.167e8, 2.76e15, 1.62e5)) -> pd.DataFrame:
    """Log-uniform random (Pi1, Pi2, Pi3), 2-4 decades around the paper's box
    (:func:`cohesive.study.designs.random_pi_sample`): the dimensional inputs only."""
    return designs.random_pi_sample(n, seed, np.log10(lo), np.log10(hi))[list(INPUTS)]


def _batch_args(df):
    return [df[k].to_numpy(dtype=float) for k in INPUTS]


def run_setting(df: pd.DataFrame, s: MethodSetting, repeats: int = 3, partner: bool = False):
    """Outputs and best wall time per collision [s] of one setting (one thread)."""
    args = _batch_args(df)
    if s.method == "solve_ivp":
        kw = dict(s.kwargs)
        best, out = np.inf, None
        for _ in range(max(1, repeats)):
            t0 = time.perf_counter()
            res = [collide_reference(*row, **kw) for row in zip(*args)]
            best = min(best, time.perf_counter() - t0)
            out = {
                "J_c": np.array([r.J_c for r in res]),
                "e": np.array([r.e for r in res]),
                "t_col": np.array([r.t_col for r in res]),
                "stuck": np.array([r.stuck for r in res]),
                "n_eval": np.array([r.nfev for r in res]),
            }
        return out, best / len(df)
    kw = dict(s.kwargs)
    collide_batch(*[a[:2] for a in args], method=s.method, threads=1, partner=partner, **kw)  # compile
    best, out = np.inf, None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        out = collide_batch(*args, method=s.method, threads=1, partner=partner, **kw)
        best = min(best, time.perf_counter() - t0)
    return out, best / len(df)


def relative_errors(out: dict, ref: dict) -> dict:
    """Max relative errors in J_c, e and t_col on the points both call non-stuck."""
    st = np.asarray(out.get("status", np.where(out["stuck"], 1, 0)))
    ok = (~np.asarray(ref["stuck"])) & (st == 0) & (np.asarray(ref["J_c"]) > 0)
    res = {}
    for k in ("J_c", "e", "t_col"):
        a, b = np.asarray(out[k])[ok], np.asarray(ref[k])[ok]
        res[k] = float(np.max(np.abs(a / b - 1))) if ok.any() else np.nan
    res["stuck_mismatch"] = int(np.sum((np.asarray(ref["stuck"]) != np.asarray(out["stuck"])) & (st >= 0)))
    res["failed"] = int(np.sum(st < 0))
    return res


def measure(df: pd.DataFrame, settings, reference: MethodSetting, repeats: int = 3) -> pd.DataFrame:
    """Table of cost and error for each setting against ``reference``.

    Returns
    -------
    pandas.DataFrame
        Columns method, setting, us_per_collision, evals_per_collision,
        max_rel_err_J, max_rel_err_e, max_rel_err_t, stuck_mismatch, failed
        (status < 0: step cap, non-finite, unstable), n.
    """
    ref, _ = run_setting(df, reference, repeats=1)
    rows = []
    for s in settings:
        out, t = run_setting(df, s, repeats=repeats)
        err = relative_errors(out, ref)
        rows.append({
            "method": s.method, "setting": s.setting, "us_per_collision": 1e6 * t,
            "evals_per_collision": float(np.mean(out["n_eval"])), "max_rel_err_J": err["J_c"],
            "max_rel_err_e": err["e"], "max_rel_err_t": err["t_col"], "stuck_mismatch": err["stuck_mismatch"],
            "failed": err["failed"],
            "n": len(df),
        })  # fmt: skip
    return pd.DataFrame(rows)
