"""The collision map against the scenes' collisions (issue 10, items 1 and 7).

Both tables replay the particle-particle collisions the scenes recorded
(R*, m*, v_n of every collision of every seed; E*, gamma, A of the scene):

* :func:`coverage_table` (``results/collision_map/scene_coverage.csv``): the
  share of each (scene, provider, gamma) ensemble's collisions whose (g, beta)
  lie in a map's domain;
* :func:`agreement_table` (``results/tradeoffs/map_agreement.csv``): each map
  provider against its direct reference, collision by collision: the
  *reference run's* recorded collisions go through both providers, and the
  table counts identical outcomes (stuck soft-sphere contact, Eq. 12
  agglomeration), the largest differences of e_m and the impulse, the
  fall-backs, and the provider cost per collision (process CPU time, one
  thread, best of :data:`REPEATS` interleaved on up to :data:`TIMING_ROWS`
  collisions).
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numba
import numpy as np
import pandas as pd

from cohesive.physics import scaling
from cohesive.providers import MapProvider
from cohesive.providers.kernel import in_range_batch, outcome_batch
from cohesive.providers.layout import N_PO, PO_E_M, PO_J_C

#: timing: best of REPEATS interleaved passes over at most TIMING_ROWS collisions
REPEATS = 3
TIMING_ROWS = 5000
COVERAGE_COLUMNS = ["scene", "provider", "gamma", "map", "collisions", "inside", "inside_fraction",
                    "g_min", "g_max", "beta_min", "beta_max"]
AGREEMENT_COLUMNS = ["scene", "gamma", "provider", "reference", "collisions", "agglomerations_reference",
                     "stuck_reference", "outcome_agreement", "outcome_disagreements", "stuck_agreement", "fallback_fraction", "max_rel_diff_e_m",
                     "max_rel_diff_J_c", "max_diff_J_c_per_mv", "us_per_collision", "us_per_collision_reference"]


def run_collisions(run_json, run_npz) -> tuple:
    """(provider, gamma, {R_eff, m_eff, vn}) of one clouds/channel ensemble: its particle-particle
    collisions, all seeds concatenated."""
    d = json.loads(Path(run_json).read_text())
    z = np.load(run_npz)
    cols = {k: [] for k in ("R_eff", "m_eff", "vn")}
    for r in d["runs"]:
        s = f"s{r['seed']}"
        pp = z[f"{s}_j"] >= 0
        for k in cols:
            cols[k].append(z[f"{s}_{k}"][pp])
    return d["provider"], float(d["gamma"]), {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}


def pair_collisions(pair: pd.DataFrame, material) -> list:
    """[(provider, gamma, {R_eff, m_eff, vn})] of the pair scene (one collision per row of ``pair.csv``)."""
    out = []
    for (prov, g), grp in pair.groupby(["provider", "gamma"]):
        vn = grp["vn"].to_numpy(float)
        out.append((prov, float(g), {"R_eff": np.full(vn.size, 0.5 * material.radius),
                                     "m_eff": np.full(vn.size, 0.5 * material.mass), "vn": vn}))
    return out


def scene_collisions(material, pair=None, runs=()) -> list:
    """[(scene, provider, gamma, columns)] from ``pair.csv`` and {scene: [(json, npz), ...]}."""
    out = [("pair", *c) for c in pair_collisions(pair, material)] if pair is not None else []
    for scene, files in dict(runs).items():
        out += [(scene, *run_collisions(j, z)) for j, z in files]
    return out


def runs_by_scene(run_jsons, run_npzs) -> dict:
    """{scene: [(json, npz), ...]} of ``results/scenes/<scene>/runs/<provider>_g<i>.json`` / ``.npz`` (same order)."""
    out = {}
    for j, z in zip(run_jsons, run_npzs):
        out.setdefault(Path(j).parent.parent.name, []).append((str(j), str(z)))
    return out


def agreement_pairs(scenes_cfg: dict, scene: str, spec=None) -> list:
    """(map provider, reference) pairs a scene runs both of (references: :func:`cohesive.study.tradeoffs_scenes.comparison_pairs`)."""
    from cohesive.scenes.workflow import scene_providers
    from cohesive.study.tradeoffs_scenes import comparison_pairs

    kinds = {n: p.get("kind") for n, p in scenes_cfg["providers"].items()}
    return [(p, r) for p, r in comparison_pairs(scene_providers(scenes_cfg, scene), spec) if kinds.get(p) == "map"]


def _flat(material, gamma, c):
    n = c["vn"].size
    return [np.ascontiguousarray(c["R_eff"], dtype=float), np.ascontiguousarray(c["m_eff"], dtype=float),
            np.full(n, material.E_eff), np.full(n, float(gamma)), np.full(n, material.A),
            np.ascontiguousarray(c["vn"], dtype=float)]


def coverage_table(maps: dict, material, collisions) -> pd.DataFrame:
    """Share of each ensemble's collisions inside each map's domain.

    Parameters
    ----------
    maps : dict
        {stem: CollisionMap}.
    material : cohesive.scenes.common.Material
    collisions : list
        :func:`scene_collisions`.

    Returns
    -------
    pandas.DataFrame
        :data:`COVERAGE_COLUMNS`: counts, ``inside_fraction`` and the (g, beta)
        range the collisions span (g over gamma > 0 only).
    """
    rows = []
    for scene, prov, g, c in collisions:
        flat = _flat(material, g, c)
        gg = scaling.adhesion_parameter(flat[0], flat[1], flat[2], flat[3], flat[5])
        bb = scaling.damping_parameter(flat[0], flat[1], flat[2], flat[4], flat[5])
        n = int(gg.size)
        for stem, cm in maps.items():
            inside = int(cm.in_domain_scaled(gg, bb).sum()) if n else 0
            rows.append({"scene": scene, "provider": prov, "gamma": g, "map": stem, "collisions": n,
                         "inside": inside, "inside_fraction": inside / n if n else np.nan,
                         "g_min": float(gg.min()) if n and g > 0 else np.nan,
                         "g_max": float(gg.max()) if n and g > 0 else np.nan,
                         "beta_min": float(bb.min()) if n else np.nan, "beta_max": float(bb.max()) if n else np.nan})
    return pd.DataFrame(rows, columns=COVERAGE_COLUMNS)


def _outcomes(provider, flat):
    out = np.empty((flat[0].size, N_PO))
    outcome_batch(*provider.kernel_arrays(), *flat, out)
    return out


def _cpu_us(providers, flat):
    """Best-of-REPEATS process CPU time per collision [µs] of each provider, interleaved, one thread."""
    sub = [a[:TIMING_ROWS] for a in flat]
    n = max(1, sub[0].size)
    best = [np.inf] * len(providers)
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        for _ in range(REPEATS):
            for k, p in enumerate(providers):
                t = time.process_time()
                _outcomes(p, sub)
                best[k] = min(best[k], time.process_time() - t)
    finally:
        numba.set_num_threads(old)
    return [1e6 * b / n for b in best]


def _rel(a, b):
    ok = np.isfinite(a) & np.isfinite(b) & (b != 0)
    return float(np.max(np.abs(a[ok] / b[ok] - 1.0))) if ok.any() else np.nan


def agree(provider: MapProvider, reference, flat) -> dict:
    """Collision-by-collision agreement of a map provider with its reference on the same inputs.

    Returns
    -------
    dict
        ``collisions``, ``agglomerations_reference`` and ``stuck_reference``
        (how many the reference agglomerates / finds stuck: what the shares
        below are taken over), ``outcome_agreement`` (share with the same
        Eq. 12 agglomerated/rebound outcome, J_c > 0 and J_c >= e_m m* v_n),
        ``outcome_disagreements``, ``stuck_agreement`` (same soft-sphere
        stuck flag, J_c = inf), ``fallback_fraction`` (outside the map's
        domain), ``max_rel_diff_e_m``, ``max_rel_diff_J_c`` (both finite and
        nonzero), ``max_diff_J_c_per_mv`` (|Delta J_c|/(m* v_n): the error of
        a difference such as J_eff is absolute), ``us_per_collision`` and
        ``us_per_collision_reference``.
    """
    n = flat[0].size
    a, b = _outcomes(provider, flat), _outcomes(reference, flat)
    m, v = flat[1], flat[5]
    agg = [(x[:, PO_J_C] > 0) & (x[:, PO_J_C] >= x[:, PO_E_M] * m * v) for x in (a, b)]
    stuck = [np.isinf(x[:, PO_J_C]) for x in (a, b)]
    inside = np.empty(n, dtype=np.bool_)
    in_range_batch(*provider.kernel_arrays(), *flat, inside)
    fin = ~stuck[0] & ~stuck[1]
    dJ = np.abs(a[fin, PO_J_C] - b[fin, PO_J_C]) / (m * v)[fin]
    us, us_ref = _cpu_us([provider, reference], flat) if n else (np.nan, np.nan)
    return {"collisions": int(n), "agglomerations_reference": int(agg[1].sum()),
            "stuck_reference": int(stuck[1].sum()), "outcome_agreement": float((agg[0] == agg[1]).mean()) if n else np.nan,
            "outcome_disagreements": int((agg[0] != agg[1]).sum()),
            "stuck_agreement": float((stuck[0] == stuck[1]).mean()) if n else np.nan,
            "fallback_fraction": float((~inside).mean()) if n else np.nan,
            "max_rel_diff_e_m": _rel(a[:, PO_E_M], b[:, PO_E_M]),
            "max_rel_diff_J_c": _rel(a[fin, PO_J_C], b[fin, PO_J_C]),
            "max_diff_J_c_per_mv": float(dJ.max()) if dJ.size else np.nan,
            "us_per_collision": us, "us_per_collision_reference": us_ref}


def agreement_table(providers: dict, pairs: dict, material, collisions) -> pd.DataFrame:
    """:func:`agree` for every (map provider, reference) pair on the reference's recorded collisions.

    Parameters
    ----------
    providers : dict
        {name: Provider} holding every name in ``pairs``.
    pairs : dict
        {scene: [(map provider, reference), ...]} (:func:`agreement_pairs`).
    collisions : list
        :func:`scene_collisions` (the reference providers' ensembles are used).
    """
    rows = []
    for scene, prov, g, c in collisions:
        for p, ref in pairs.get(scene, ()):
            if prov != ref:
                continue
            rows.append({"scene": scene, "gamma": g, "provider": p, "reference": ref,
                         **agree(providers[p], providers[ref], _flat(material, g, c))})
    return pd.DataFrame(rows, columns=AGREEMENT_COLUMNS)
