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

from cohesive.physics.groups import from_impulse_groups
from cohesive.integrator import collide_batch
from cohesive.integrator.reference import collide_reference
from cohesive.physics.properties import identical_pair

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
    """The paper's Section 6 grid: ice spheres, R* in {0.01, 0.02} m, v0 in {0.002, 0.05} m/s,
    A in {1e-4, 1e-5} s, gamma on [0, 1] J/m^2 (identical spheres of radius 2 R*)."""
    rows = []
    for R in (0.01, 0.02):
        p = identical_pair(2 * R, 1000.0, 7e9, 0.25)
        for v0 in (0.002, 0.05):
            for A in (1e-4, 1e-5):
                for gamma in np.linspace(0.0, 1.0, n_gamma):
                    rows.append((p.R_eff, p.m_eff, p.E_eff, gamma, A, v0))
    return pd.DataFrame(rows, columns=INPUTS)


def random_pi_sample(n: int, seed: int, lo=(1.67e3, 5.4e8, 1.62), hi=(1.167e8, 2.76e15, 1.62e5)) -> pd.DataFrame:
    """Log-uniform random (Pi1, Pi2, Pi3) realised with R* = 0.01 m, v0 = 0.05 m/s, gamma = 0.3 J/m^2."""
    rng = np.random.default_rng(seed)
    P = 10 ** rng.uniform(np.log10(lo), np.log10(hi), (n, 3))
    d = from_impulse_groups(P[:, 0], P[:, 1], P[:, 2], 0.01, 0.05, 0.3)
    return pd.DataFrame({k: np.broadcast_to(d[k], (n,)).astype(float) for k in INPUTS})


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
