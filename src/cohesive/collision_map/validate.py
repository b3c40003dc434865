"""Validation of a collision map against the integrator on fresh random points.

The sample is log-uniform in (g, beta) over the map's domain, drawn with its
own seed (independent of the build nodes, which are Chebyshev points), plus
a log-uniform sample of the g = 0 line.  The reference is the integrator at
``rtol`` (default 1e-12).  Errors are measured in the scaled outputs, which
equal the relative errors of the SI outputs (e, e_m, J_eff: absolute).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from cohesive.collision_map.sampling import scaled_outputs, sticking_boundary

#: accuracy bounds of issue 10 (relative unless the output is e, e_m abs, J_eff)
BOUNDS = {"J_c": 1e-6, "J_c_comp": 1e-6, "J_c_rec": 1e-6, "t_col": 1e-6, "a_max": 1e-6, "delta_max": 1e-6,
          "e_m": 1e-6, "e": 1e-6, "J_eff": 1e-6, "boundary": 1e-9}
#: the table's row ``e_m (beta <= 30)``: kept for comparison with earlier tables (until the
#: integrator added the coasting rest of a gamma = 0 exit closed at x_cut, its e_m and t_col
#: beyond beta ~ 50 were reproducible only to ~1e-6; now to ~1e-10)
RELIABLE_BETA = 30.0
#: points within this relative distance of the boundary may disagree on the stuck flag
BOUNDARY_BAND = 1e-6
#: per-point error columns (``err_<key>``); ``_stuck``: the stuck side's compression outputs
ERROR_KEYS = ("J_c", "J_c_comp", "J_c_rec", "e", "t_col", "a_max", "delta_max", "e_m", "J_eff", "a_max_stuck",
              "delta_max_stuck")


def sample(cm, n: int, seed: int) -> pd.DataFrame:
    """Random (g, beta) points of the domain: n with g > 0 and n // 10 on g = 0."""
    d = cm.header["domain"]
    rng = np.random.default_rng(seed)
    lg = rng.uniform(math.log(d["g_min"]), math.log(d["g_max"]), n)
    lb = rng.uniform(math.log(d["beta_min"]), math.log(d["beta_max"]), n + n // 10)
    g = np.concatenate([np.exp(lg), np.zeros(n // 10)])
    return pd.DataFrame({"g": g, "beta": np.exp(lb)})


def compare(cm, points: pd.DataFrame, rtol: float = 1e-12, rtol_noise: float = 1e-14, n_noise: int = 2000) -> pd.DataFrame:
    """Per-point map and integrator outputs and errors (scaled variables).

    The reference's own noise is measured on the first ``n_noise`` points with
    g > 0 and every g = 0 point: columns ``noise_<output>``, the difference
    between the integrator at ``rtol`` and at ``rtol_noise`` (NaN elsewhere).
    """
    from cohesive.physics import jkr

    law, brk = jkr.dissipation_code(cm.dissipation), jkr.break_code(cm.break_point)
    g = points["g"].to_numpy(float)
    beta = points["beta"].to_numpy(float)
    ref = scaled_outputs(g, beta, law, brk, rtol)
    ref0 = scaled_outputs(np.zeros_like(beta), beta, law, brk, rtol)
    mp = cm.scaled_batch(g, beta)
    df = points.copy()
    df["status_ref"] = ref[:, 6].astype(int)
    df["status_map"] = mp["status"]
    B = cm.boundary_ln_g(beta)
    with np.errstate(divide="ignore", invalid="ignore"):
        df["boundary_distance"] = np.log(g) - B  # > 0 stuck side (NaN beyond the boundary's end)
        both = (df["status_ref"] == 0) & (df["status_map"] == 0)

        def rel(a, b):
            return np.where(both, np.abs(a / b - 1.0), np.nan)

        df["err_J_c"] = np.where(g > 0, rel(mp["J"], ref[:, 0]), np.nan)
        df["err_J_c_comp"] = np.where(g > 0, rel(mp["J_comp"], ref[:, 1]), np.nan)
        df["err_J_c_rec"] = np.where(g > 0, rel(mp["J"] - mp["J_comp"], ref[:, 0] - ref[:, 1]), np.nan)
        df["err_e"] = np.where(both, np.abs(mp["e"] - ref[:, 2]), np.nan)
        df["err_t_col"] = rel(mp["t_col"], ref[:, 3])
        df["err_a_max"] = rel(mp["x_max"] ** 2, ref[:, 4] ** 2)
        df["err_delta_max"] = rel(mp["delta_max"], ref[:, 5])
        df["err_e_m"] = np.abs(mp["e_m"] / ref0[:, 2] - 1.0)
        stuck = (df["status_ref"] == 1) & (df["status_map"] == 1)
        # a stuck pair the map has no a_max for is an infinite error, never a dropped point
        df["err_a_max_stuck"] = np.where(stuck, np.nan_to_num(np.abs(mp["x_max"] ** 2 / ref[:, 4] ** 2 - 1.0),
                                                              nan=np.inf), np.nan)
        df["err_delta_max_stuck"] = np.where(stuck, np.nan_to_num(np.abs(mp["delta_max"] / ref[:, 5] - 1.0),
                                                                  nan=np.inf), np.nan)
        df["err_J_eff"] = np.where(both, np.abs((mp["e_m"] - mp["e"]) - (ref0[:, 2] - ref[:, 2])), np.nan)
    df["e_ref"] = ref[:, 2]
    over = np.zeros(len(df), bool)
    for k in ERROR_KEYS:
        over |= (df[f"err_{k}"].to_numpy(float) > BOUNDS[k.replace("_stuck", "")])
    sub = np.flatnonzero(g > 0)[:n_noise]
    sub = np.unique(np.concatenate([sub, np.flatnonzero(g == 0), np.flatnonzero(over)]))
    fine = scaled_outputs(g[sub], beta[sub], law, brk, rtol_noise)
    fine0 = scaled_outputs(np.zeros(sub.size), beta[sub], law, brk, rtol_noise)
    sep = (ref[sub, 6] == 0) & (fine[:, 6] == 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        noise = {
            "J_c": np.abs(ref[sub, 0] / fine[:, 0] - 1), "J_c_comp": np.abs(ref[sub, 1] / fine[:, 1] - 1),
            "J_c_rec": np.abs((ref[sub, 0] - ref[sub, 1]) / (fine[:, 0] - fine[:, 1]) - 1),
            "e": np.abs(ref[sub, 2] - fine[:, 2]), "t_col": np.abs(ref[sub, 3] / fine[:, 3] - 1),
            "a_max": np.abs((ref[sub, 4] / fine[:, 4]) ** 2 - 1), "delta_max": np.abs(ref[sub, 5] / fine[:, 5] - 1),
            "e_m": np.abs(ref0[sub, 2] / fine0[:, 2] - 1),
            "J_eff": np.abs((ref0[sub, 2] - ref[sub, 2]) - (fine0[:, 2] - fine[:, 2])),
        }
    stuck = (ref[sub, 6] == 1) & (fine[:, 6] == 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        noise["a_max_stuck"] = np.where(stuck, np.abs((ref[sub, 4] / fine[:, 4]) ** 2 - 1), np.nan)
        noise["delta_max_stuck"] = np.where(stuck, np.abs(ref[sub, 5] / fine[:, 5] - 1), np.nan)
    for k, v in noise.items():
        col = np.full(len(df), np.nan)
        col[sub] = np.where(sep | (k in ("e_m", "a_max_stuck", "delta_max_stuck")), v, np.nan)
        df[f"noise_{k}"] = col
    fine_err = _fine_errors(mp, sub, fine, fine0, g)
    for k in ERROR_KEYS:
        # flagged: over the bound against the rtol-1e-12 reference, but within it against the
        # rtol-1e-14 one, or the reference itself moves by at least half the error between the two
        err, nz = df[f"err_{k}"].to_numpy(float), df[f"noise_{k}"].to_numpy(float)
        bound = BOUNDS[k.replace("_stuck", "")]
        ef = np.full(len(df), np.nan)
        ef[sub] = fine_err[k]
        with np.errstate(invalid="ignore"):
            df[f"flag_{k}"] = (err > bound) & ((ef <= bound) | (nz >= 0.5 * err))
    return df


def _fine_errors(mp, sub, fine, fine0, g):
    """The map's errors against the finer reference (rtol_noise) at the points ``sub``."""
    m = {k: np.asarray(v)[sub] for k, v in mp.items()}
    with np.errstate(divide="ignore", invalid="ignore"):
        sep = (m["status"] == 0) & (fine[:, 6] == 0)
        stk = (m["status"] == 1) & (fine[:, 6] == 1)
        gp = g[sub] > 0

        def rel(a, b, sel):
            return np.where(sel, np.abs(a / b - 1.0), np.nan)

        return {
            "J_c": rel(m["J"], fine[:, 0], sep & gp), "J_c_comp": rel(m["J_comp"], fine[:, 1], sep & gp),
            "J_c_rec": rel(m["J"] - m["J_comp"], fine[:, 0] - fine[:, 1], sep & gp),
            "e": np.where(sep, np.abs(m["e"] - fine[:, 2]), np.nan), "t_col": rel(m["t_col"], fine[:, 3], sep),
            "a_max": rel(m["x_max"] ** 2, fine[:, 4] ** 2, sep), "delta_max": rel(m["delta_max"], fine[:, 5], sep),
            "e_m": np.abs(m["e_m"] / fine0[:, 2] - 1.0),
            "J_eff": np.where(sep, np.abs((m["e_m"] - m["e"]) - (fine0[:, 2] - fine[:, 2])), np.nan),
            "a_max_stuck": rel(m["x_max"] ** 2, fine[:, 4] ** 2, stk), "delta_max_stuck": rel(m["delta_max"], fine[:, 5], stk),
        }


def boundary_check(cm, n: int, seed: int, rtol: float = 1e-12, rtol_noise: float = 1e-14) -> tuple:
    """|ln g_s(map) - ln g_s(bisection)| at n fresh random beta on the boundary's range, the
    bisection with the integrator at ``rtol_noise`` (its sharpest stuck/separated decision),
    and that bisection's own noise |ln g_s(rtol) - ln g_s(rtol_noise)| there.

    The rtol-1e-14 bisection is within 1.2e-12 of the true boundary (the
    double-double reference of tests/boundary_reference.py; docs/collision_map.md §1)."""
    from cohesive.physics import jkr

    d = cm.header["domain"]
    rng = np.random.default_rng(seed + 1)
    lb = rng.uniform(math.log(d["beta_min"]), cm.data[0][4], n)
    law, brk = jkr.dissipation_code(cm.dissipation), jkr.break_code(cm.break_point)
    exact = sticking_boundary(np.exp(lb), law, brk, rtol)
    fine = sticking_boundary(np.exp(lb), law, brk, rtol_noise)
    return np.abs(cm.boundary_ln_g(np.exp(lb)) - fine), np.abs(exact - fine), np.exp(lb)


def _row(df, label, k, sel):
    """One output's row: error statistics, the bound, the reference's noise and the flagged points."""
    err = df[f"err_{k}"].to_numpy(float)[sel]
    flag = df[f"flag_{k}"].to_numpy(bool)[sel]
    ok = ~np.isnan(err)  # an infinite error (no map value where the reference has one) counts
    err, flag = err[ok], flag[ok]
    noise = df[f"noise_{k}"].to_numpy(float)[sel]
    bound = BOUNDS[k.replace("_stuck", "")]
    kind = "absolute" if k in ("e", "J_eff") else "relative"
    clean = err[~flag]
    return {"output": label, "error": kind, "n": err.size, "max": float(err.max()) if err.size else math.nan,
            "p99": float(np.quantile(err, 0.99)) if err.size else math.nan,
            "rms": float(np.sqrt(np.mean(err**2))) if err.size else math.nan, "bound": bound,
            "ref_noise": float(np.nanmax(noise)) if np.isfinite(noise).any() else math.nan,
            "n_over": int((err > bound).sum()), "n_flagged": int(flag.sum()),
            "max_unflagged": float(clean.max()) if clean.size else math.nan}


def table(df: pd.DataFrame, boundary: tuple) -> pd.DataFrame:
    """The validation table: one row per output (``validation.csv``).

    ``ref_noise`` is the largest difference of the reference itself between
    rtol 1e-12 and 1e-14 (on the noise subset and on every point over its
    bound); ``n_over`` counts points over the bound, ``n_flagged`` those of
    them where the reference moves by at least half the error (the
    integrator is not reproducible there), ``max_unflagged`` the largest
    error elsewhere.  ``pass`` is max <= bound; ``pass_unflagged`` the same
    without the flagged points.
    """
    boundary_err, boundary_noise, boundary_beta = boundary
    rows = []
    g0 = (df["g"] == 0).to_numpy()
    beta_ok = (df["beta"] <= RELIABLE_BETA).to_numpy()
    parts = [(k, k, ~g0) for k in ("J_c", "J_c_comp", "J_c_rec", "e", "t_col", "a_max", "delta_max")]
    parts += [(f"{k} (g = 0)", k, g0) for k in ("t_col", "a_max", "delta_max")]
    parts += [("e_m", "e_m", np.ones(len(df), bool)), (f"e_m (beta <= {RELIABLE_BETA:g})", "e_m", beta_ok),
              ("J_eff", "J_eff", ~g0), ("a_max (stuck side)", "a_max_stuck", ~g0),
              ("delta_max (stuck side)", "delta_max_stuck", ~g0)]
    for label, k, sel in parts:
        rows.append(_row(df, label, k, sel))
    for label, sel in (("boundary", boundary_beta > 0), ("boundary (beta <= 1)", boundary_beta <= 1.0)):
        err, noise = boundary_err[sel], boundary_noise[sel]
        rows.append({"output": label, "error": "absolute in ln g, vs bisection at rtol 1e-14", "n": err.size,
                     "max": float(err.max()) if err.size else math.nan,
                     "p99": float(np.quantile(err, 0.99)) if err.size else math.nan,
                     "rms": float(np.sqrt(np.mean(err**2))) if err.size else math.nan, "bound": BOUNDS["boundary"],
                     "ref_noise": float(noise.max()) if err.size else math.nan})
    ok = df["status_ref"].isin([0, 1])
    near = np.abs(df["boundary_distance"].to_numpy(float)) < BOUNDARY_BAND
    dis = ok & (df["status_ref"] != df["status_map"])
    rows.append({"output": "stuck", "error": "disagreements outside the 1e-6 band", "n": int(ok.sum()),
                 "max": float((dis & ~near).sum()), "p99": float((dis & near).sum()), "rms": math.nan, "bound": 0.0})
    rows.append({"output": "reference_failed", "error": "integrator status < 0", "n": len(df),
                 "max": float((~ok).sum()), "p99": math.nan, "rms": math.nan, "bound": 0.0})
    t = pd.DataFrame(rows)
    t["pass"] = t["max"] <= t["bound"]
    # a row that misses its bound only at flagged points (the reference's own noise) passes here, and says so
    t["pass_unflagged"] = t["max_unflagged"].fillna(t["max"]) <= t["bound"]
    return t
