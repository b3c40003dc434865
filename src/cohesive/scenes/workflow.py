"""Library side of the scene rules (``workflow/rules/40_scenes.smk``).

The ``workflow/scripts/scene_*.py`` scripts only map the ``snakemake``
object onto these functions.  Config: the ``scenes:`` section
(``workflow/schemas/scenes.schema.yaml``, docs/scenes.md).
"""
from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pandas as pd

from cohesive import atomic as P
from cohesive.scenes.channel import ChannelScene, run_channel, spun_up_flow
from cohesive.scenes.clouds import CloudsScene, run_clouds
from cohesive.providers import make_provider
from cohesive.providers import provider_files as _provider_files
from cohesive.scenes.common import Material, mean_ci, seed_list
from cohesive.scenes.fluid import poiseuille, startup_constant_flux
from cohesive.scenes import analysis
from cohesive.scenes.pair import PAIR_COLUMNS, PairScene, agglomeration_threshold, pair_table

log = logging.getLogger(__name__)
SCENES = ("pair", "clouds", "channel")


# ------------------------------------------------------------------ config
def material(cfg) -> Material:
    return Material.from_config(cfg.get("material", {}))


def provider_files(cfg, name):
    """Files a provider reads (closure JSONs, the collision map), for the rule's input."""
    return _provider_files(cfg["providers"][name])


def provider(cfg, name):
    """The named provider of ``scenes.providers`` (:func:`cohesive.providers.make_provider`)."""
    return make_provider(cfg["providers"][name], name=name)


def scene_providers(cfg, scene):
    """Provider names a scene runs (``scenes.<scene>.providers``, default all)."""
    return list(cfg[scene].get("providers", sorted(cfg["providers"])))


def friction_load(cfg):
    from cohesive.hardsphere import friction_load_code

    return friction_load_code(cfg.get("friction_load", "net"))


def pair_scene(cfg) -> PairScene:
    c = dict(cfg["pair"])
    c["friction_load"] = friction_load(cfg)
    return PairScene.from_config(c, material(cfg))


def clouds_scene(cfg) -> CloudsScene:
    c = dict(cfg["clouds"])
    c["friction_load"] = friction_load(cfg)
    return CloudsScene.from_config(c, material(cfg))


def channel_scene(cfg) -> ChannelScene:
    c = dict(cfg["channel"])
    c["friction_load"] = friction_load(cfg)
    return ChannelScene.from_config(c, material(cfg))


def scene_object(cfg, scene):
    """The scene ``scene`` ("pair", "clouds" or "channel") built from the ``scenes:`` config."""
    return {"pair": pair_scene, "clouds": clouds_scene, "channel": channel_scene}[scene](cfg)


def gammas(cfg, scene):
    """Surface energies [J/m^2] a scene runs (the scene object's, defaults included)."""
    return list(scene_object(cfg, scene).gammas)


def write_json(obj, path):
    """Strict JSON (non-finite numbers as null), atomically."""
    from cohesive.atomic import write_json as _write

    _write(path, obj, indent=1, sort_keys=True)


def save_npz(path, **arrays):
    def w(t):
        with open(t, "wb") as fh:
            np.savez_compressed(fh, **arrays)

    P.atomic_write(path, w)


# ------------------------------------------------------------------ warm-up
#: providers that need no pipeline file, one per kernel path (the engine's kernels take every
#: provider kind as the same (kind, int array, float array) triple, so these compile them all)
WARM_PROVIDERS = {
    "direct": {"kind": "direct", "impulse": "paper"},
    "printed": {"kind": "closure", "e_m": "printed:eq37_printed", "impulse": "printed:eq34_reading_B"},
}


def warm_up() -> dict:
    """Compile the scene kernels into numba's cache with tiny pair, clouds and channel runs.

    One job does it before the scene ensembles start, so that no two of them compile the
    engine at the same time (~45 s of CPU each, and a cache folder filled concurrently).
    Compilation depends on argument types only, so the runs use the default scenes at toy
    sizes and no config (editing the config must not rerun it); their results are discarded.
    Returns the collision count of each tiny run.
    """
    from dataclasses import replace

    from cohesive.scenes.pair import run_pair

    counts = {}
    for name, spec in WARM_PROVIDERS.items():
        oc = make_provider(spec, name=name)
        run_pair(PairScene(), oc, 0.37, 0.01, 0.0)  # raises unless exactly one collision happened
        counts[f"pair_{name}"] = 1
        sc = replace(CloudsScene(), n_per_cloud=24, size=(0.12, 0.12, 0.12), gap=0.01, t_end=1.0, t_efficiency=1.0,
                     snapshots=(), dt=0.1)
        counts[f"clouds_{name}"] = run_clouds(sc, oc, 0.37, 1)["summary"]["collisions"]
        sc = replace(ChannelScene(), n_particles=24, n_cells=16, spin_up=2.0, spin_up_dt=0.5, t_end=4.0, dt=1.0)
        counts[f"channel_{name}"] = run_channel(sc, oc, 0.0074, 1)["summary"]["collisions"]
    return counts


# -------------------------------------------------------------------- pair
def pair_energy(df):
    """``energy.csv`` of the pair scene: per case the kinetic energy at the start, dissipated by the
    collision (to the rigid two-sphere body if it agglomerates) and injected by the merge [J]."""
    e = df[["provider", "gamma", "impact_parameter", "U_init", "agglomerated", "ke_start"]].copy()
    e["dissipated_collisions"] = -df["dKE"]
    e["injected_merges"] = df["dKE_merge"]
    with np.errstate(divide="ignore", invalid="ignore"):
        e["merge_to_dissipation"] = np.where(e["dissipated_collisions"] > 0,
                                             e["injected_merges"] / e["dissipated_collisions"], np.nan)
    return e


def pair_impacts(cfg, df):
    """Impact histograms and sticking speeds of the pair scene's collisions (one per case)."""
    rows = []
    pp = df[df["gamma"] >= 0]
    for (prov, g), grp in pp.groupby(["provider", "gamma"]):
        rows += analysis.histogram_rows(prov, g, grp["vn"].to_numpy(), grp["impact_parameter"].to_numpy())
    tab = pd.DataFrame(rows, columns=analysis.IMPACT_COLUMNS)
    sc = pair_scene(cfg)
    sticks = analysis.sticking_table([provider(cfg, n) for n in scene_providers(cfg, "pair")], sc.material, sc.gammas)
    return tab, sticks


def run_pair_scene(cfg, table_path, threshold_path, energy_path=None):
    scene = pair_scene(cfg)
    ocs = [provider(cfg, n) for n in scene_providers(cfg, "pair")]
    df = pair_table(scene, ocs)
    P.write_table(df[PAIR_COLUMNS], table_path)
    if energy_path:
        P.write_table(pair_energy(df), energy_path)
    rows = []
    for oc in ocs:
        for g in scene.gammas:
            for b in scene.impact_parameters:
                U = agglomeration_threshold(scene, oc, g, b)
                rows.append({"gamma": g, "provider": oc.name, "impact_parameter": b, "U_threshold": U,
                             "v0_threshold": 2 * U * float(np.sqrt(1 - b * b))})
                log.info("pair: provider %s gamma %g b %g: agglomerates for U_init <= %s m/s", oc.name, g, b, U)
    thr = pd.DataFrame(rows)
    P.write_table(thr, threshold_path)
    return df, thr


# ------------------------------------------------------------------ clouds
def record_arrays(prefix, rec):
    return {f"{prefix}_{k}": np.asarray(v) for k, v in rec.as_columns().items()}


def run_clouds_ensemble(cfg, name, gi, json_path, npz_path):
    """All seeds of one (provider, gamma) of the clouds scene (``gi``: index into the scene's gammas)."""
    scene = clouds_scene(cfg)
    oc = provider(cfg, name)
    g = scene.gammas[int(gi)]
    summaries = []
    arrays = {}
    for seed in seed_list(cfg["clouds"]):
        out = run_clouds(scene, oc, g, seed)
        s = out["summary"]
        log.info("clouds %s gamma %g seed %d: %s", name, g, seed, s)
        summaries.append(s)
        arrays.update(record_arrays(f"s{seed}", out["record"]))
        for ts, (x, r) in out["snapshots"].items():
            arrays[f"s{seed}_snap{ts:g}_pos"] = x
            arrays[f"s{seed}_snap{ts:g}_radius"] = r
    write_json({"provider": name, "gamma": g, "runs": summaries}, json_path)
    save_npz(npz_path, **arrays)


def efficiency_table(run_jsons, e_m_first=True):
    """Ensemble means and 95 % CIs (Student t over seeds) of the run summaries.

    With ``e_m_first`` (the clouds), also ``mean_e_m_first`` (mean over seeds of
    each run's mean e_m of its first collisions, with ``e_m_ci_low``/``e_m_ci_high``)
    and ``n_first``, the number of collisions that mean covers per run (the
    config's ``n_first``; the smallest over the seeds if a run had fewer).
    """
    rows = []
    for path in run_jsons:
        d = json.loads(Path(path).read_text())
        runs = d["runs"]
        eff = [r["efficiency"] for r in runs]
        m, lo, hi = mean_ci(eff)
        # an efficiency lies in [0, 1]: clip the symmetric t interval
        lo, hi = max(0.0, lo), min(1.0, hi)
        row = {"gamma": d["gamma"], "provider": d["provider"], "seeds": len(runs),
               "efficiency": m, "ci_low": lo, "ci_high": hi}
        if e_m_first and "mean_e_m_first" in runs[0]:
            em, em_lo, em_hi = mean_ci([r["mean_e_m_first"] for r in runs])
            row.update({"mean_e_m_first": em, "n_first": min(int(r["n_first"]) for r in runs),
                        "e_m_ci_low": em_lo, "e_m_ci_high": em_hi})
        for key in ("collisions", "particles_end", "wall_time", "cpu_time"):
            row[f"mean_{key}"] = float(np.mean([r.get(key, np.nan) for r in runs]))
        # share of all the ensemble's particle-particle collisions outside the provider's fitted region
        n_coll = sum(r["collisions"] for r in runs)
        row["out_of_range_fraction"] = sum(r.get("out_of_range", 0) for r in runs) / n_coll if n_coll else 0.0
        row["pooled_efficiency"] = (
            sum(r.get("agglomerations_at_t_eff", r.get("agglomerations", 0)) for r in runs)
            / max(1, sum(r.get("collisions_at_t_eff", r["collisions"]) for r in runs))
        )
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["provider", "gamma"]).reset_index(drop=True)


def scene_impacts(cfg, scene, run_jsons, run_npzs):
    """(impact histogram table, sticking speeds) of a clouds/channel scene's ensembles."""
    tab = analysis.impact_table(run_jsons, run_npzs)
    sc = scene_object(cfg, scene)
    sticks = analysis.sticking_table([provider(cfg, n) for n in scene_providers(cfg, scene)], sc.material, sc.gammas)
    return tab, sticks


def write_scene_analysis(cfg, scene, run_jsons, run_npzs, impacts, sticking, energy):
    """Write ``impact_speeds.csv``, ``sticking_speeds.csv`` and ``energy.csv`` (paths);
    returns (impact table, sticking speeds) for the figure."""
    tab, sticks = scene_impacts(cfg, scene, run_jsons, run_npzs)
    P.write_table(tab, impacts)
    P.write_table(sticks, sticking)
    P.write_table(analysis.energy_table(run_jsons), energy)
    return tab, sticks


# ----------------------------------------------------------------- channel
def run_channel_flow(cfg, npz_path, check_path):
    """Spin-up of the particle-free channel and its analytic check at t = spin_up."""
    scene = channel_scene(cfg)
    u, G = spun_up_flow(scene)
    y = scene.fluid.nodes()
    H, nu, U = scene.size[1], scene.fluid_viscosity, scene.bulk_velocity
    ua = startup_constant_flux(y, scene.spin_up, H, nu, U) if scene.spin_up > 0 else np.zeros_like(y)
    up = poiseuille(y, H, U)
    save_npz(npz_path, y=y, u=u, u_analytic=ua, u_poiseuille=up, G=np.array(G))
    check = pd.DataFrame([{
        "t": scene.spin_up, "n_cells": scene.n_cells, "dt": scene.spin_up_dt,
        "max_error_vs_series": float(np.abs(u - ua).max() / U),
        "max_deviation_from_poiseuille": float(np.abs(u - up).max() / U),
        "G": float(G), "G_poiseuille": 12.0 * nu * U / H**2, "reynolds": scene.reynolds,
        "stokes_time": scene.stokes_time,
    }])
    P.write_table(check, check_path)
    log.info("channel flow: %s", check.iloc[0].to_dict())


def run_channel_ensemble(cfg, name, gi, flow_npz, json_path, npz_path):
    scene = channel_scene(cfg)
    oc = provider(cfg, name)
    g = scene.gammas[int(gi)]
    u0 = np.load(flow_npz)["u"]
    summaries = []
    arrays = {}
    for seed in seed_list(cfg["channel"]):
        out = run_channel(scene, oc, g, seed, u0=u0)
        s = out["summary"]
        log.info("channel %s gamma %g seed %d: %s", name, g, seed, s)
        summaries.append(s)
        arrays.update(record_arrays(f"s{seed}", out["record"]))
        arrays[f"s{seed}_u_end"] = out["u"]
    write_json({"provider": name, "gamma": g, "runs": summaries}, json_path)
    save_npz(npz_path, **arrays)


def clouds_snapshots(cfg, npz_paths):
    """Snapshots of one run for Fig. 11: ``clouds.snapshot`` = {provider, gamma_index, seed}
    (default: first provider, largest gamma, first seed).  Returns ([(t, x, r)], title)."""
    c = cfg["clouds"]
    scene = clouds_scene(cfg)
    gs = scene.gammas
    pick = c.get("snapshot", {})
    prov = pick.get("provider", scene_providers(cfg, "clouds")[0])
    gi = int(pick.get("gamma_index", int(np.argmax(gs))))
    seed = int(pick.get("seed", seed_list(c)[0]))
    name = f"{prov}_g{gi}.npz"
    path = next(p for p in npz_paths if Path(p).name == name)
    z = np.load(path)
    snaps = []
    for ts in scene.snapshots:
        snaps.append((ts, z[f"s{seed}_snap{ts:g}_pos"], z[f"s{seed}_snap{ts:g}_radius"]))
    return snaps, f"Clouds, provider {prov}, gamma = {gs[gi]:g} J/m^2, seed {seed} (paper Fig. 11)"
