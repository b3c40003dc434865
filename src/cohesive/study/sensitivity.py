"""One-factor-at-a-time sensitivity of the scenes (issue 12; docs/scenes.md, section 11).

Each scene has a *baseline*: the ``scenes.sensitivity.provider`` (default
``direct``, the soft-sphere reference with the paper's impulse) at one
gamma, with the scene's own config.  A *variant* changes one factor from
the baseline and runs the same seeds, so a variant and the baseline are
paired replicates (same initial state per seed) and the effect's 95 % CI
is the Student-t interval of the per-seed differences.

:data:`VARIANTS` is the catalogue; :func:`run_variant` runs one variant of
one scene, :func:`run_scene` the baseline and every variant of one scene (one
pipeline job per scene, ``results/scenes/sensitivity/<scene>.json``), and
:func:`sensitivity_table` turns the run files into ``results/scenes/sensitivity.csv``.
"""
from __future__ import annotations

import copy
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from cohesive.physics.validation import InputError
from cohesive.providers import make_provider, provider_outcome
from cohesive.scenes.common import mean_ci, seed_list

#: the columns of ``sensitivity.csv`` (issue 12), then extras
COLUMNS = ["scene", "factor", "level", "baseline_level", "metric", "value", "ci_low", "ci_high",
           "baseline_value", "effect", "significant", "seeds", "wall_time_s", "baseline_wall_time_s",
           "cpu_time_s", "baseline_cpu_time_s"]
BASELINE = "baseline"
#: metrics bounded to [0, 1]
BOUNDED_01 = ("efficiency", "mean_e_m_first")


@dataclass(frozen=True)
class Variant:
    """One factor at one non-default level.

    Attributes
    ----------
    name : str
        Wildcard-safe name ``<factor>-<level>``.
    factor, level, baseline_level : str
        What is changed, its value here and in the baseline.
    scenes : tuple of str
        The scenes it applies to.
    """

    name: str
    factor: str
    level: str
    baseline_level: str
    scenes: tuple = ("pair", "clouds", "channel")


_ALL = ("pair", "clouds", "channel")
_FLOW = ("clouds", "channel")
VARIANTS = {v.name: v for v in (
    Variant("break-stable", "break point", "stable-branch end", "pull-off"),
    Variant("dissipation-paper", "dissipation law", "paper", "consistent"),
    Variant("gamma-half", "gamma read as", "work of adhesion (gamma/2)", "surface energy"),
    Variant("impulse-consistent", "impulse model", "J_eff (direct_consistent)", "J_c (direct)"),
    Variant("em-constant", "e_m", "constant at its mean", "e_m(v)"),
    Variant("fload-paper", "friction load", "paper (1+e_m)m*u + J_c", "net", _FLOW),
    Variant("fload-repulsive", "friction load", "repulsive (1+e_m)m*u", "net", _FLOW),
    Variant("friction-off", "friction", "off", "on", _FLOW),
    Variant("rotation-off", "rotation", "off", "on", _FLOW),
    Variant("agglomerate-rigid", "agglomerate", "rigid two-sphere body", "merged sphere", _FLOW),
    Variant("coupling-twoway", "fluid coupling", "two-way", "one-way", ("channel",)),
    Variant("insertion-rest", "insertion velocity", "at rest", "local fluid velocity", ("channel",)),
    Variant("insertion-random", "insertion velocity", "fluid + random", "local fluid velocity", ("channel",)),
    Variant("length-double", "periodic length", "2 Lx (same volume fraction)", "Lx", ("channel",)),
    Variant("modulus-tenth", "particle properties", "E/10", "E = 7 GPa", ("channel",)),
)}


def settings(cfg):
    """The ``scenes.sensitivity`` section with defaults."""
    s = dict(cfg.get("sensitivity", {}))
    s.setdefault("provider", "direct")
    return s


def variants(cfg, scene):
    """Variant names run for a scene: ``scenes.sensitivity.factors`` (default all) that apply to it."""
    s = settings(cfg)
    names = s.get("factors", list(VARIANTS))
    unknown = sorted(set(names) - set(VARIANTS))
    if unknown:
        raise InputError(f"scenes.sensitivity.factors: unknown {unknown}; allowed: {sorted(VARIANTS)}")
    return [n for n in names if scene in VARIANTS[n].scenes]


def scene_setup(cfg, scene, name):
    """The scenes config, provider spec and gamma of one variant of one scene.

    Returns
    -------
    cfg : dict
        A copy of the ``scenes`` config with ``cfg[scene]`` set up for the
        sensitivity run (the ``scenes.sensitivity.<scene>`` overrides).
    provider : dict
        The provider's make_provider mapping.
    gamma : float
        [J/m^2].
    """
    s = settings(cfg)
    c = copy.deepcopy(cfg)
    over = dict(s.get(scene, {}))
    gi = int(over.pop("gamma_index", len(cfg[scene]["gammas"]) - 1))
    gamma = float(cfg[scene]["gammas"][gi]) if scene != "pair" else float(over.pop("gamma", max(cfg["pair"]["gammas"])))
    c[scene] = dict(cfg[scene], **over)
    prov = dict(cfg["providers"][s["provider"]])
    if prov.get("kind") != "direct":
        raise InputError(f"scenes.sensitivity.provider = {s['provider']!r} must be a direct provider "
                         "(the contact-physics factors change the integrator)")
    sc = c[scene]
    if name == "break-stable":
        prov["break_point"] = "stable-branch-end"
    elif name == "dissipation-paper":
        prov["dissipation"] = "paper"
    elif name == "gamma-half":
        gamma *= 0.5
    elif name == "impulse-consistent":
        prov["impulse"] = "consistent" if prov.get("impulse", "paper") == "paper" else "paper"
    elif name == "fload-paper":
        c["friction_load"] = "paper"
    elif name == "fload-repulsive":
        c["friction_load"] = "repulsive"
    elif name == "friction-off":
        sc["friction"] = 0.0
        if scene == "channel":
            sc["wall_friction"] = 0.0
    elif name == "rotation-off":
        sc["rotation"] = False
    elif name == "agglomerate-rigid":
        sc["agglomerate"] = "rigid"
    elif name == "coupling-twoway":
        sc["fluid"] = dict(sc.get("fluid", {}), two_way=True)
    elif name == "insertion-rest":
        sc["insertion"] = {"mode": "rest"}
    elif name == "insertion-random":
        sigma = float(s.get("insertion_sigma", 0.1 * sc.get("fluid", {}).get("bulk_velocity", 0.015625)))
        sc["insertion"] = {"mode": "random", "sigma": sigma}
    elif name == "length-double":
        size = list(sc.get("size", (0.256, 0.64, 0.64)))
        size[0] *= 2.0
        sc["size"] = size
        sc["n_particles"] = 2 * int(sc.get("n_particles", 2048))
    elif name == "modulus-tenth":
        c["material"] = dict(c.get("material", {}))
        c["material"]["youngs_modulus"] = 0.1 * float(c["material"].get("youngs_modulus", 7e9))
    elif name not in (BASELINE, "em-constant"):
        raise InputError(f"sensitivity variant {name!r} is unknown; allowed: {[BASELINE] + sorted(VARIANTS)}")
    return c, prov, gamma


def _pair_metrics(c, oc, gamma, e_m_fixed):
    from cohesive.scenes import workflow as SW
    from cohesive.scenes.pair import agglomeration_threshold

    scene = SW.pair_scene(c)
    out = {}
    for b in scene.impact_parameters:
        out[f"U_threshold_b{b:g}"] = agglomeration_threshold(scene, oc, gamma, b, e_m_fixed=e_m_fixed)
    mat = scene.material
    v0 = 2.0 * scene.speeds()
    if e_m_fixed is not None:
        out["mean_e_m"] = float(e_m_fixed)
        return out
    kind, ip, fp = oc.kernel_arrays()
    out["mean_e_m"] = float(np.mean([provider_outcome(kind, ip, fp, 0.5 * mat.radius, 0.5 * mat.mass, mat.E_eff,
                                                      float(gamma), mat.A, float(v))[0] for v in v0]))
    return out


def run_variant(cfg, scene, name, flow_npz=None, baseline_json=None):
    """Run one variant (or the baseline) of one scene on every seed.

    Parameters
    ----------
    cfg : dict
        The ``scenes`` config.
    scene : {"pair", "clouds", "channel"}
    name : str
        ``"baseline"`` or a :data:`VARIANTS` name.
    flow_npz : path, optional
        The channel's spun-up flow (``results/scenes/channel/flow.npz``).
    baseline_json : path or dict, optional
        The baseline's run file or its run dict (needed by ``em-constant``: e_m is
        held at the baseline's mean e_m over all particle collisions).

    Returns
    -------
    dict
        ``scene, variant, factor, level, baseline_level, gamma, runs`` with one
        dict of metrics per seed (the pair scene is deterministic: one run).
    """
    from cohesive.scenes import workflow as SW
    from cohesive.scenes.channel import run_channel
    from cohesive.scenes.clouds import run_clouds

    c, prov, gamma = scene_setup(cfg, scene, name)
    oc = make_provider(prov, name=settings(cfg)["provider"])
    e_fix = None
    if name == "em-constant":
        base = baseline_json if isinstance(baseline_json, dict) else json.loads(Path(baseline_json).read_text())
        ems = np.array([r["mean_e_m"] for r in base["runs"]], dtype=float)
        # a baseline without particle collisions has no e_m to hold: the variant is the baseline
        e_fix = float(ems[np.isfinite(ems)].mean()) if np.isfinite(ems).any() else None
    runs = []
    if scene == "pair":
        t0, c0 = time.perf_counter(), time.process_time()
        m = _pair_metrics(c, oc, gamma, e_fix)
        runs.append({"seed": 0, **m, "wall_time": time.perf_counter() - t0, "cpu_time": time.process_time() - c0})
    else:
        if e_fix is not None:
            c[scene] = dict(c[scene], e_m_fixed=e_fix)
        u0 = np.load(flow_npz)["u"] if scene == "channel" else None
        for seed in seed_list(c[scene]):
            if scene == "clouds":
                out = run_clouds(SW.clouds_scene(c), oc, gamma, seed)
            else:
                out = run_channel(SW.channel_scene(c), oc, gamma, seed, u0=u0)
            s, rec = out["summary"], out["record"]
            pp = rec.particle_mask()
            m = {"seed": int(seed), "efficiency": s["efficiency"], "collisions": s["collisions"],
                 "mean_e_m": float(rec.e_m[pp].mean()) if pp.any() else float("nan"), "wall_time": s["wall_time"],
                 "cpu_time": s["cpu_time"]}
            if scene == "clouds":
                m["mean_e_m_first"] = s["mean_e_m_first"]
            runs.append(m)
    v = VARIANTS.get(name)
    return {"scene": scene, "variant": name, "factor": v.factor if v else BASELINE,
            "level": v.level if v else BASELINE, "baseline_level": v.baseline_level if v else BASELINE,
            "gamma": gamma, "provider": settings(cfg)["provider"], "runs": runs}


def run_scene(cfg, scene, flow_npz=None, log=None) -> dict:
    """The baseline and every variant of one scene (:func:`run_variant` each, baseline first).

    One pipeline job per scene: every variant of a scene depends on the same config
    (the scene, the material and the sensitivity section), so one job per variant
    only multiplied the start-up (~2 s each for 2-7 s of work).

    Returns
    -------
    dict
        ``scene`` and ``variants``: the run dicts of :func:`run_variant`, baseline first.
    """
    base = run_variant(cfg, scene, BASELINE, flow_npz=flow_npz)
    done = [base]
    for name in variants(cfg, scene):
        done.append(run_variant(cfg, scene, name, flow_npz=flow_npz, baseline_json=base))
        if log is not None:
            log(f"sensitivity {scene} {name}: {done[-1]['runs']}")
    return {"scene": scene, "variants": done}


def load_runs(paths) -> list:
    """The run dicts in ``paths``: files of :func:`run_scene` (``variants``) or of one :func:`run_variant`."""
    runs = []
    for p in paths:
        d = json.loads(Path(p).read_text())
        runs.extend(d["variants"] if "variants" in d else [d])
    return runs


#: the metrics reported per scene (issue 12: pair thresholds; clouds efficiency and mean e_m; channel efficiency)
METRICS = {"pair": ("U_threshold_b0", "U_threshold_b0.5"), "clouds": ("efficiency", "mean_e_m_first"),
           "channel": ("efficiency",)}


def _metric_rows(base, var, metric, deterministic):
    b = {r["seed"]: r for r in base["runs"]}
    v = {r["seed"]: r for r in var["runs"]}
    seeds = sorted(set(b) & set(v))
    bv = np.array([b[s].get(metric, np.nan) for s in seeds], dtype=float)
    vv = np.array([v[s].get(metric, np.nan) for s in seeds], dtype=float)
    value, lo, hi = mean_ci(vv)
    if metric in BOUNDED_01:
        # an efficiency or a restitution coefficient lies in [0, 1]: clip the symmetric t interval
        lo, hi = max(0.0, lo), min(1.0, hi)
    bval = float(np.nanmean(bv)) if np.isfinite(bv).any() else float("nan")
    if deterministic:
        # one deterministic run (root found to rtol 1e-10): no sampling error
        lo = hi = value
        effect = value - bval
        sig = bool(np.isfinite(effect) and abs(effect) > 1e-6 * max(abs(bval), 1e-300))
        if np.isfinite(value) != np.isfinite(bval):
            sig = True  # agglomerates in one and never in the other
    else:
        d, dlo, dhi = mean_ci(vv - bv)
        effect = value - bval
        sig = bool(np.isfinite(dlo) and (dlo > 0 or dhi < 0))
    return {"metric": metric, "value": value, "ci_low": lo, "ci_high": hi, "baseline_value": bval,
            "effect": effect, "significant": sig, "seeds": len(seeds),
            "wall_time_s": float(np.mean([v[s]["wall_time"] for s in seeds])),
            "baseline_wall_time_s": float(np.mean([b[s]["wall_time"] for s in seeds])),
            "cpu_time_s": float(np.mean([v[s].get("cpu_time", np.nan) for s in seeds])),
            "baseline_cpu_time_s": float(np.mean([b[s].get("cpu_time", np.nan) for s in seeds]))}


def sensitivity_table(run_jsons) -> pd.DataFrame:
    """``sensitivity.csv`` from the run files (:func:`load_runs`) of every scene and variant, baselines included."""
    runs = load_runs(run_jsons)
    base = {r["scene"]: r for r in runs if r["variant"] == BASELINE}
    rows = []
    for r in runs:
        if r["variant"] == BASELINE:
            continue
        scene = r["scene"]
        if scene not in base:
            raise InputError(f"sensitivity: no baseline run for scene {scene!r}")
        for metric in METRICS[scene]:
            rows.append({"scene": scene, "factor": r["factor"], "level": r["level"],
                         "baseline_level": r["baseline_level"],
                         **_metric_rows(base[scene], r, metric, deterministic=scene == "pair")})
    df = pd.DataFrame(rows, columns=COLUMNS)
    order = {s: k for k, s in enumerate(("pair", "clouds", "channel"))}
    return df.sort_values(["scene", "factor", "level", "metric"], key=lambda c: c.map(order) if c.name == "scene"
                          else c).reset_index(drop=True)
