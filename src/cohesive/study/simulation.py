"""Running design tables through the soft-sphere integrator.

The simulation rules rerun when this module, or anything it or their scripts
import, changes (rule inputs from the import graph, :mod:`cohesive.study.codedeps`).
"""
from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from cohesive.study.designs import add_groups

log = logging.getLogger(__name__)
DIM = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def simulate(points: pd.DataFrame, options: dict, threads: int | None = None, progress: bool = False) -> pd.DataFrame:
    """Run every row through ``collide_batch`` (with its gamma = 0 partner for e_m).

    ``progress`` shows collide_batch's tqdm bar (drawn only when stderr is a terminal).

    Returns the input table with every output of ``collide_batch`` appended
    plus ``J_eff`` = m* (e_m - e) v0 [kg m/s], ``ok`` (status 0 or 1) and
    ``status_message`` (the integrator's text for the status code).
    """
    from cohesive.integrator import collide_batch, status_message

    out = collide_batch(*(points[k].to_numpy(float) for k in DIM), partner=True, threads=threads,
                       progress=progress, **options)
    df = points.copy()
    for k, v in out.items():
        df[k] = np.asarray(v)
    df["J_eff"] = df["m_eff"] * (df["e_m"] - df["e"]) * df["v0"]
    df["ok"] = df["status"].isin([0, 1])
    df["status_message"] = [status_message(int(v)) for v in df["status"]]
    counts = df["status"].value_counts().to_dict()
    log.info("simulated %d points; status counts %s", len(df), counts)
    if (~df["ok"]).any():
        log.warning("%d points failed (status < 0): %s", int((~df["ok"]).sum()),
                    df.loc[~df["ok"], "point"].tolist()[:20])
    return df


def sticking_thresholds(points: pd.DataFrame, options: dict, threads=None, *, bracket_factor=10.0,
                        max_expansions=12, iterations=30) -> pd.DataFrame:
    """Sticking threshold v_stick [m/s] of every row by bisection in log v0.

    For fixed (R*, m*, E*, gamma, A) a collision sticks below v_stick and
    separates above it.  Bracketing starts at the row's own v0 and expands by
    ``bracket_factor``; then ``iterations`` geometric bisection steps (relative
    precision bracket_factor^(2^-iterations)).  Step-cap failures (status -1,
    very long contacts, which occur next to the threshold) count as stuck.

    Returns the rows with ``v_stick`` and ``threshold_status`` ("bracketed",
    "never_stuck" if still separating at v0/factor^max_expansions,
    "always_stuck" likewise above) and ``status`` = 0 where bracketed (so the
    generic fit selection can use it).
    """
    from cohesive.integrator import collide_batch

    dims = [points[k].to_numpy(float) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A")]

    def stuck(v):
        o = collide_batch(*dims, v, partner=False, threads=threads, **options)
        return np.asarray(o["status"]) != 0

    v0 = points["v0"].to_numpy(float)
    s0 = stuck(v0)
    lo = np.where(s0, v0, np.nan)   # a speed that sticks
    hi = np.where(s0, np.nan, v0)   # a speed that separates
    for _ in range(max_expansions):
        need_lo, need_hi = np.isnan(lo), np.isnan(hi)
        if not (need_lo.any() or need_hi.any()):
            break
        trial = np.where(need_lo, hi / bracket_factor, np.where(need_hi, lo * bracket_factor, v0))
        s = stuck(trial)
        lo = np.where(need_lo & s, trial, lo)
        hi = np.where(need_lo & ~s, trial, hi)
        hi = np.where(need_hi & ~s, trial, hi)
        lo = np.where(need_hi & s, trial, lo)
    ok = np.isfinite(lo) & np.isfinite(hi)
    for _ in range(iterations):
        mid = np.sqrt(np.where(ok, lo * hi, v0 * v0))
        s = stuck(mid)
        lo = np.where(ok & s, mid, lo)
        hi = np.where(ok & ~s, mid, hi)
    df = points.loc[:, ["point", "design", *DIM]].copy()
    df["v_stick"] = np.where(ok, np.sqrt(lo * hi), np.nan)
    df["v_stick_rel_width"] = np.where(ok, hi / lo - 1.0, np.nan)
    df["threshold_status"] = np.where(ok, "bracketed", np.where(np.isnan(lo), "never_stuck", "always_stuck"))
    df["status"] = np.where(ok, 0, -1)
    log.info("thresholds: %s", df["threshold_status"].value_counts().to_dict())
    return add_groups(df)


def warm_up(options: dict) -> dict:
    """Run two tiny collisions (gamma > 0 with partner, and a stuck one) so numba compiles and caches."""
    from cohesive.integrator import collide_batch

    out = collide_batch([0.01, 0.01], [0.01, 0.01], [1e9, 1e9], [0.1, 5.0], [1e-5, 1e-5], [0.01, 1e-4],
                        partner=True, **options)
    return {"status": [int(s) for s in out["status"]]}
