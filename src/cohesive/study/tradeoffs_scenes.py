"""Scene trade-offs: time step (``scene_dt.csv``) and closure-fed providers against ``direct``
(``scene_providers.csv``, ``.png``) like with like, and the three sources of difference
(``scene_differences.csv``)."""
from __future__ import annotations

import numpy as np
import pandas as pd


def scene_dt_study(cfg: dict, spec: dict) -> pd.DataFrame:
    """Collision counts and efficiency of the clouds and channel scenes against dt.

    Parameters
    ----------
    cfg : dict
        The ``scenes`` config.
    spec : dict
        ``dts`` (list [s]), ``provider``, ``gamma_index``, ``seed`` and the
        reduced sizes ``clouds_particles`` (per cloud) and
        ``channel_particles``, ``channel_t_end`` [s].

    Returns
    -------
    pandas.DataFrame
        ``scene, dt, collisions, agglomerations, efficiency, cpu_s,
        same_collisions_as_smallest_dt`` (pair lists equal and times within
        1e-9 s of the smallest dt's run).
    """
    import time

    from cohesive.scenes import workflow as SW
    from cohesive.scenes.channel import run_channel, spun_up_flow
    from cohesive.scenes.clouds import run_clouds

    oc = SW.provider(cfg, spec["provider"])
    rows = []
    for scene in ("clouds", "channel"):
        c = {k: v for k, v in cfg.items()}
        if scene == "clouds":
            c["clouds"] = dict(cfg["clouds"], n_per_cloud=int(spec["clouds_particles"]))
        else:
            c["channel"] = dict(cfg["channel"], n_particles=int(spec["channel_particles"]),
                                t_end=float(spec["channel_t_end"]))
        g = SW.gammas(c, scene)[int(spec["gamma_index"])]
        ref = None
        u0 = None
        dts = sorted(float(d) for d in spec["dts"])
        # the first run of a process compiles or loads the kernels: time none of that
        for k, dt in enumerate([dts[-1]] + dts):
            c[scene] = dict(c[scene], dt=dt)
            t0 = time.process_time()
            if scene == "clouds":
                out = run_clouds(SW.clouds_scene(c), oc, g, int(spec["seed"]))
            else:
                sc = SW.channel_scene(c)
                if u0 is None:
                    u0, _ = spun_up_flow(sc)
                out = run_channel(sc, oc, g, int(spec["seed"]), u0=u0)
            cpu = time.process_time() - t0
            if k == 0:
                continue
            rec = out["record"]
            key = (rec.i, rec.j, rec.t)
            if ref is None:
                ref = key
            same = (len(key[0]) == len(ref[0]) and bool(np.all(key[0] == ref[0])) and bool(np.all(key[1] == ref[1]))
                    and bool(np.all(np.abs(key[2] - ref[2]) <= 1e-9)))
            pp = rec.j >= 0
            rows.append({"scene": scene, "gamma": g, "provider": spec["provider"], "dt": dt,
                         "collisions": int(pp.sum()), "agglomerations": int(rec.agglomerated[pp].sum()),
                         "efficiency": float(rec.agglomerated[pp].mean()) if pp.any() else float("nan"),
                         "cpu_s": cpu, "same_collisions_as_smallest_dt": same})
    return pd.DataFrame(rows)


#: like with like: each closure-fed provider against the direct model of the same impulse
#: definition (issue 12); direct_consistent against direct measures the impulse model itself
REFERENCES = {"paper": "direct", "refit": "direct", "map": "direct", "consistent": "direct_consistent",
              "map_consistent": "direct_consistent", "direct_consistent": "direct"}
#: the three sources of difference of issue 16: (source, provider, reference)
DIFFERENCE_SOURCES = (("printed vs refitted coefficients", "paper", "refit"),
                      ("form vs exact", "refit", "direct"),
                      ("impulse model", "direct_consistent", "direct"))
DIRECT = ("direct", "direct_consistent")


def comparison_pairs(providers, spec=None):
    """(provider, reference) pairs of the scene comparison: ``spec['references']`` over
    :data:`REFERENCES`; any other non-direct provider against ``spec['reference']`` (default direct)."""
    spec = spec or {}
    refs = dict(REFERENCES, **spec.get("references", {}))
    default = spec.get("reference", "direct")
    out = []
    for p in sorted(providers):
        r = refs.get(p, None if p in DIRECT else default)
        if r is not None and r in providers and r != p:
            out.append((p, r))
    return out


def seed_runs(run_jsons):
    """{(scene, provider, gamma): {seed: run summary}} from the scenes' run files."""
    import json
    from pathlib import Path

    out = {}
    for path in run_jsons:
        d = json.loads(Path(path).read_text())
        scene = Path(path).parent.parent.name
        out[(scene, d["provider"], float(d["gamma"]))] = {int(r["seed"]): r for r in d["runs"]}
    return out


def _paired(runs, key):
    """Per-seed values of ``key`` of two ensembles over their common seeds."""
    a, b = runs
    seeds = sorted(set(a) & set(b))
    return (np.array([a[s][key] for s in seeds], dtype=float), np.array([b[s][key] for s in seeds], dtype=float))


def _mean_of(runs, key):
    return float(np.mean([r.get(key, np.nan) for r in runs.values()]))


def _us_per_collision(runs):
    # process CPU time, not wall time: on a shared machine only the former measures the engine
    cost = [r.get("cpu_time", r["wall_time"]) / max(1, r["collisions"] + r.get("wall_collisions", 0))
            for r in runs.values()]
    return 1e6 * float(np.mean(cost)) if cost else np.nan


def scene_provider_comparison(pair: pd.DataFrame, thresholds: pd.DataFrame, runs: dict, pairs) -> pd.DataFrame:
    """Closure-fed providers against their reference providers in the scenes.

    Parameters
    ----------
    pair, thresholds : pandas.DataFrame
        The pair scene's ``pair.csv`` and ``thresholds.csv``.
    runs : dict
        :func:`seed_runs` of the clouds and channel ensembles.
    pairs : list of (provider, reference)
        :func:`comparison_pairs` or :data:`DIFFERENCE_SOURCES`.

    Returns
    -------
    pandas.DataFrame
        ``scene, gamma, provider, reference, impact_parameter, outcome_agreement``
        (pair: fraction of U_init with the reference's agglomerated/rebound
        outcome), ``U_threshold``, ``U_threshold_reference`` [m/s],
        ``efficiency``, ``efficiency_reference``, ``efficiency_difference``
        (provider - reference, mean over paired seeds) with its 95 % Student-t
        ``difference_ci_low``, ``difference_ci_high``, ``seeds``,
        ``us_per_collision``, ``us_per_collision_reference`` (engine CPU time per
        collision [µs], one core, particle and wall collisions counted),
        ``cpu_time_s``, ``cpu_time_reference_s``, ``wall_time_s``,
        ``wall_time_reference_s`` (per run, mean over seeds [s]).
    """
    from cohesive.scenes.common import mean_ci

    rows = []
    for (g, b), grp in pair[pair["gamma"] > 0].groupby(["gamma", "impact_parameter"]):
        th = thresholds[(thresholds["gamma"] == g) & (thresholds["impact_parameter"] == b)].set_index("provider")
        for prov, ref in pairs:
            a = grp[grp["provider"] == prov].set_index("U_init")["agglomerated"]
            r = grp[grp["provider"] == ref].set_index("U_init")["agglomerated"]
            if a.empty or r.empty:
                continue
            rows.append({"scene": "pair", "gamma": g, "provider": prov, "reference": ref, "impact_parameter": b,
                         "outcome_agreement": float((a.reindex(r.index) == r).mean()),
                         "U_threshold": float(th["U_threshold"].get(prov, np.nan)),
                         "U_threshold_reference": float(th["U_threshold"].get(ref, np.nan))})
    for (scene, prov, g), ens in sorted(runs.items()):
        for p, ref in pairs:
            other = runs.get((scene, ref, g))
            if p != prov or other is None:
                continue
            x, y = _paired((ens, other), "efficiency")
            d, lo, hi = mean_ci(x - y)
            rows.append({"scene": scene, "gamma": g, "provider": prov, "reference": ref,
                         "efficiency": float(np.mean(x)), "efficiency_reference": float(np.mean(y)),
                         "efficiency_difference": d, "difference_ci_low": lo, "difference_ci_high": hi,
                         "seeds": int(x.size), "us_per_collision": _us_per_collision(ens),
                         "us_per_collision_reference": _us_per_collision(other),
                         "cpu_time_s": _mean_of(ens, "cpu_time"), "cpu_time_reference_s": _mean_of(other, "cpu_time"),
                         "wall_time_s": float(np.mean([r["wall_time"] for r in ens.values()])),
                         "wall_time_reference_s": float(np.mean([r["wall_time"] for r in other.values()]))})
    cols = ["scene", "gamma", "provider", "reference", "impact_parameter", "outcome_agreement", "U_threshold",
            "U_threshold_reference", "efficiency", "efficiency_reference", "efficiency_difference",
            "difference_ci_low", "difference_ci_high", "seeds", "us_per_collision", "us_per_collision_reference",
            "cpu_time_s", "cpu_time_reference_s", "wall_time_s", "wall_time_reference_s"]
    return pd.DataFrame(rows, columns=cols)


def difference_sources(table_pairs: pd.DataFrame) -> pd.DataFrame:
    """The comparison rows of :data:`DIFFERENCE_SOURCES`, labelled by ``source``."""
    label = {(p, r): s for s, p, r in DIFFERENCE_SOURCES}
    t = table_pairs.copy()
    t.insert(0, "source", [label.get((p, r)) for p, r in zip(t["provider"], t["reference"])])
    return t[t["source"].notna()].reset_index(drop=True)
