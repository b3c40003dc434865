"""Study glue of the collision map: build + validate one map, the validation
table and the error map over (g, beta) with the sticking boundary and every
study's box (results/collision_map/, docs/collision_map.md).
"""
from __future__ import annotations

import itertools
import logging
import math
import time

import numpy as np
import pandas as pd

from cohesive.collision_map import CollisionMap, MapSpec, make
from cohesive.collision_map import validate as V
from cohesive.physics import groups, scaling
from cohesive.study.designs import Study

log = logging.getLogger(__name__)
#: outputs drawn in the error map (relative, except e absolute; ``_stuck``: the stuck side's a_max, delta_max)
ERROR_OUTPUTS = ("J_c", "e", "t_col", "a_max", "delta_max", "a_max_stuck", "delta_max_stuck")


def spec_from_config(block: dict, dissipation: str, break_point: str) -> MapSpec:
    """The :class:`MapSpec` of one map from the ``collision_map`` config block."""
    d = block.get("domain", {})
    kw = {k: float(d[k]) for k in ("g_min", "g_max", "beta_min", "beta_max") if k in d}
    for k in ("degree", "tol", "rtol"):
        if k in block:
            kw[k] = block[k]
    if "tol" in kw:  # the stuck side's tree at the map's tolerance
        kw["tol_comp"] = kw["tol"]
    return MapSpec(dissipation=dissipation, break_point=break_point, **kw)


def _num(v):
    """A float for strict JSON (None for NaN)."""
    return None if not math.isfinite(float(v)) else float(v)


def build_and_validate(spec: MapSpec, validation: dict) -> tuple:
    """Build a map, validate it on fresh random points; the validation summary
    goes into the map's header.  Returns (map, per-point table, validation table)."""
    cm = make(spec, log=log.info)
    t0 = time.perf_counter()
    n = int(validation["size"])
    seed = int(validation["seed"])
    rtol = float(validation.get("rtol", 1e-12))
    points = V.compare(cm, V.sample(cm, n, seed), rtol=rtol)
    bnd = V.boundary_check(cm, int(validation.get("boundary_points", 200)), seed, rtol=rtol)
    table = V.table(points, bnd)
    log.info("validation (%d points) in %.1f s:\n%s", len(points), time.perf_counter() - t0, table.to_string())
    cm.header["validation"] = {
        "points": int(len(points)), "seed": seed, "reference_rtol": rtol,
        "max_error": {r.output: _num(r.max) for r in table.itertuples()},
        "bound": {r.output: _num(r.bound) for r in table.itertuples()},
        "reference_noise": {r.output: _num(r.ref_noise) for r in table.itertuples()},
    }
    return cm, points, table


def study_boxes(studies: dict) -> pd.DataFrame:
    """(g, beta) extent of every study's impulse box (the corners: g, beta are power laws in the Pi groups)."""
    rows = []
    for name, cfg in sorted(studies.items()):
        st = Study.from_config(name, cfg)
        if st.impulse is None:
            continue
        corners = np.array(list(itertools.product(*[(lo, hi) for _, lo, hi in st.impulse.ranges])))
        d = groups.from_impulse_groups(corners[:, 0], corners[:, 1], corners[:, 2],
                                       st.mapping["R_eff"], st.mapping["v0"], st.mapping["gamma"])
        R, m, E, gam, A, v = (np.broadcast_to(np.asarray(d[k], float), (len(corners),))
                              for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0"))
        g = scaling.adhesion_parameter(R, m, E, gam, v)
        b = scaling.damping_parameter(R, m, E, A, v)
        rows.append({"study": name, "g_min": g.min(), "g_max": g.max(), "beta_min": b.min(), "beta_max": b.max()})
    return pd.DataFrame(rows)


def coverage(cm: CollisionMap, boxes: pd.DataFrame) -> pd.DataFrame:
    """Whether each study box lies inside the map's domain."""
    d = cm.header["domain"]
    out = boxes.copy()
    out["inside"] = ((out["g_min"] >= d["g_min"]) & (out["g_max"] <= d["g_max"])
                     & (out["beta_min"] >= d["beta_min"]) & (out["beta_max"] <= d["beta_max"]))
    return out


def error_grid(points: pd.DataFrame, n_bins: int = 40) -> pd.DataFrame:
    """Largest error per (ln g, ln beta) bin and output (the data of errors.png)."""
    p = points[points["g"] > 0]
    lg, lb = np.log10(p["g"].to_numpy()), np.log10(p["beta"].to_numpy())
    ge = np.linspace(lg.min(), lg.max() + 1e-12, n_bins + 1)
    be = np.linspace(lb.min(), lb.max() + 1e-12, n_bins + 1)
    i = np.clip(np.searchsorted(ge, lg, side="right") - 1, 0, n_bins - 1)
    j = np.clip(np.searchsorted(be, lb, side="right") - 1, 0, n_bins - 1)
    df = pd.DataFrame({"i": i, "j": j})
    for k in ERROR_OUTPUTS:
        df[k] = p[f"err_{k}"].to_numpy()
    agg = df.groupby(["i", "j"]).max().reset_index()
    agg["log10_g_low"], agg["log10_g_high"] = ge[agg["i"]], ge[agg["i"] + 1]
    agg["log10_beta_low"], agg["log10_beta_high"] = be[agg["j"]], be[agg["j"] + 1]
    return agg.drop(columns=["i", "j"])


# ------------------------------------------------- the map beside the closures
#: closure targets the map is compared on (v_stick lives in the threshold table)
MAP_TARGETS = ("J_c", "J_eff", "e", "t_col", "a_max", "e_m")


def map_on_points(cm: CollisionMap, points: pd.DataFrame) -> pd.DataFrame:
    """The map's outputs at every design point (``point`` plus ``<target>_map``)."""
    cols = [points[k].to_numpy(float) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")]
    out = cm.evaluate(*cols)
    df = pd.DataFrame({"point": points["point"].to_numpy()})
    for k in MAP_TARGETS:
        df[f"{k}_map"] = out[k]
    df["fallback"] = out["fallback"]
    return df


def map_metrics(study: str, points: pd.DataFrame, mapped: pd.DataFrame, used: dict) -> pd.DataFrame:
    """closure_metrics.csv rows of closure ``map``: one per target, on the points the fitted
    closures of that target use (``used[target]``: point ids), so that fits and map are
    compared on the same points.  r2 in ln space; cv_rms_rel = rms_rel (nothing is fitted)."""
    rows = []
    sim = points.set_index("point")
    got = mapped.set_index("point")
    if "J_eff" not in sim:
        sim = sim.assign(J_eff=sim["m_eff"] * (sim["e_m"] - sim["e"]) * sim["v0"])
    for target, ids in sorted(used.items()):
        if target not in MAP_TARGETS or not len(ids):
            continue
        y = sim.loc[ids, target].to_numpy(float)
        p = got.loc[ids, f"{target}_map"].to_numpy(float)
        rel = p / y - 1.0
        with np.errstate(divide="ignore", invalid="ignore"):
            a, b = np.log(np.abs(y)), np.log(np.abs(p))
        ss = np.sum((a - a.mean()) ** 2)
        rms = float(np.sqrt(np.mean(rel**2)))
        rows.append({"study": study, "closure": "map", "target": target, "form": "map", "inputs": "g beta",
                     "n": int(y.size), "r2": float(1 - np.sum((b - a) ** 2) / ss) if ss > 0 else math.nan,
                     "rms_rel": rms, "max_rel": float(np.max(np.abs(rel))), "cv_rms_rel": rms,
                     "fallback": int(got.loc[ids, "fallback"].sum())})
    return pd.DataFrame(rows)
