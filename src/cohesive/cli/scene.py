"""``cohesive scene clouds|pair|channel``: one scene run from the command line (docs/scenes.md).

Every option defaults to the ``scenes:`` section of ``--config`` (default
``config/config.yaml``, as the workflow runs it); the flags override it.
The summary (``--out FILE.json``, else standard output) holds at least

* ``n_particles`` (at the start), ``n_collisions`` and ``n_agglomerations``
  (particle-particle collisions over the whole run), ``efficiency``
  (their ratio; null without collisions),
* ``wall_time_s``: engine time, the time stepping alone.  A two-particle
  warm-up run loads the compiled kernels first, so start-up (imports,
  numba's cache, placement, the channel's spin-up) is not counted;

and the scene's own summary (docs/scenes.md).  A progress bar over the
simulated time is drawn when standard error is a terminal.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

from cohesive.physics.validation import InputError

DEFAULT_CONFIG = "config/config.yaml"
DEFAULT_PROVIDER = "direct"


# ------------------------------------------------------------------ parser
def _common() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    g = p.add_argument_group("every scene")
    g.add_argument("--config", default=DEFAULT_CONFIG, metavar="FILE",
                   help="config whose scenes: section gives the defaults (default: %(default)s)")
    g.add_argument("--provider", default=DEFAULT_PROVIDER, metavar="NAME",
                   help="collision provider, a key of scenes.providers (default: %(default)s)")
    g.add_argument("--gamma", type=float, metavar="G",
                   help="surface energy per surface [J/m^2] (default: the largest of the scene's gammas)")
    g.add_argument("--seed", type=int, metavar="S", help="seed of the random placement (default: the scene's seed_base)")
    g.add_argument("--threads", type=int, metavar="K", help="engine threads (default: scenes.threads, else 1)")
    g.add_argument("--friction", type=float, metavar="MU", help="Coulomb friction coefficient [-]")
    g.add_argument("--out", metavar="FILE.json", help="write the JSON summary here (default: standard output)")
    return p


def add_parser(sub) -> None:
    """Register ``scene`` and its ``clouds``, ``pair``, ``channel`` commands on ``cohesive``'s subparsers."""
    s = sub.add_parser("scene", help="run one scene: clouds, pair or channel",
                       description="One run of a hard-sphere scene of the paper's Section 8. SI units throughout.")
    s.set_defaults(func=run)
    ss = s.add_subparsers(dest="scene", required=True)
    common = _common()
    c = ss.add_parser("clouds", parents=[common], help="two particle clouds that fly into each other",
                      description="Two clouds of random non-overlapping particles approach along x (Section 8.2).")
    c.add_argument("--particles-per-cloud", type=int, metavar="N", help="particles in each cloud")
    c.add_argument("--size", type=float, nargs=3, metavar=("X", "Y", "Z"), help="edge lengths of each cloud [m]")
    c.add_argument("--gap", type=float, metavar="G", help="initial distance between the clouds' facing edges [m]")
    c.add_argument("--speed", type=float, metavar="U", help="speed of each cloud towards the other [m/s]")
    c.add_argument("--t-end", type=float, metavar="T", help="end of the run [s]")
    c.add_argument("--dt", type=float, metavar="DT", help="engine step [s]")
    c.set_defaults(handler=_clouds)
    p = ss.add_parser("pair", parents=[common], help="two particles, one collision",
                      description="Two identical particles approach along x at U each (Section 8.1).")
    p.add_argument("--speed", type=float, metavar="U", default=0.01,
                   help="U_init, speed of each particle towards the other [m/s] (default: %(default)s)")
    p.add_argument("--impact-parameter", type=float, metavar="B", default=0.0,
                   help="lateral offset b/(r1 + r2), 0 head-on (default: %(default)s)")
    p.add_argument("--gap", type=float, metavar="G", help="initial surface gap [m]")
    p.set_defaults(handler=_pair)
    h = ss.add_parser("channel", parents=[common], help="particles in a periodic channel flow",
                      description="Particles in a fixed-flow-rate channel between two walls (Section 8.3).")
    h.add_argument("--particles", type=int, metavar="N", help="number of particles")
    h.add_argument("--size", type=float, nargs=3, metavar=("X", "H", "Z"),
                   help="channel length, height (wall to wall) and width [m]")
    h.add_argument("--bulk-velocity", type=float, metavar="U", help="bulk fluid velocity [m/s]")
    h.add_argument("--spin-up", type=float, metavar="T", help="particle-free spin-up of the flow [s]")
    h.add_argument("--t-end", type=float, metavar="T", help="duration after the insertion [s]")
    h.add_argument("--dt", type=float, metavar="DT", help="engine step [s]")
    h.set_defaults(handler=_channel)


# ------------------------------------------------------------------ config
def _scenes_config(path) -> dict:
    import yaml

    p = Path(path)
    if not p.is_file():
        raise InputError(f"--config {path}: no such file")
    try:
        cfg = yaml.safe_load(p.read_text())
    except yaml.YAMLError as err:
        raise InputError(f"--config {path}: not YAML ({err})") from None
    if not isinstance(cfg, dict) or not isinstance(cfg.get("scenes"), dict):
        raise InputError(f"--config {path}: no scenes: section")
    return cfg["scenes"]


def _provider(cfg, name, config_path):
    from cohesive.providers import make_provider, provider_files

    providers = cfg.get("providers", {})
    if name not in providers:
        raise InputError(f"--provider {name!r} is not in scenes.providers of {config_path}; allowed: {sorted(providers)}")
    missing = [f for f in provider_files(providers[name]) if not Path(f).is_file()]
    if missing:
        raise InputError(f"--provider {name!r} reads {', '.join(missing)}, which does not exist; the workflow makes it "
                         f"(snakemake -j2 {missing[0]})")
    return make_provider(providers[name], name=name)


def _threads(a, cfg) -> int:
    import numba

    k = int(a.threads if a.threads is not None else cfg.get("threads", 1))
    top = numba.config.NUMBA_NUM_THREADS
    if not 1 <= k <= top:
        raise InputError(f"--threads {k}; allowed: 1..{top} (numba's thread pool)")
    numba.set_num_threads(k)
    return k


def _replace(scene, **changes):
    """The scene with the given fields replaced (None: keep); the dataclass checks the values."""
    return dataclasses.replace(scene, **{k: v for k, v in changes.items() if v is not None})


def _gamma(a, scene_cfg) -> float:
    if a.gamma is not None:
        return a.gamma
    gs = [float(g) for g in scene_cfg.get("gammas", [0.0])]
    return max(gs)


def _seed(a, scene_cfg) -> int:
    return a.seed if a.seed is not None else int(scene_cfg.get("seed_base", 0))


# -------------------------------------------------------------------- runs
@dataclasses.dataclass(frozen=True)
class _Run:
    """What a scene command runs: ``run(provider, gamma, seed, progress)`` -> {summary, record}."""

    material: object
    n_particles: int
    t_end: float | None
    scene_cfg: dict
    run: object


class _Progress:
    """tqdm bar over the simulated time, fed by ParticleSystem.run's progress callback (terminal only)."""

    def __init__(self, total, label):
        from tqdm import tqdm

        self.bar = tqdm(total=total, unit="s", desc=label, disable=None,
                        bar_format="{desc}: {percentage:3.0f}%|{bar}| t = {n:.3g}/{total:.3g} s [{elapsed}<{remaining}]")
        self.offset = 0.0

    def __call__(self, t):
        self.bar.update(t - self.offset - self.bar.n)

    def close(self):
        self.bar.close()


def _warm_up(material, provider, gamma):
    """One two-particle collision: loads the engine's and the provider's compiled kernels."""
    from cohesive.scenes.pair import PairScene, run_pair

    run_pair(PairScene(material=material), provider, gamma, 0.01, 0.0)


def _clouds(a, cfg):
    from cohesive.scenes.clouds import run_clouds
    from cohesive.scenes.workflow import clouds_scene

    sc = cfg["clouds"]
    scene = clouds_scene(cfg)
    t_end = a.t_end if a.t_end is not None else scene.t_end
    scene = _replace(scene, n_per_cloud=a.particles_per_cloud, size=tuple(a.size) if a.size else None, gap=a.gap,
                     speed=a.speed, dt=a.dt, friction=a.friction, t_end=t_end, snapshots=(),
                     t_efficiency=min(scene.t_efficiency, t_end))
    summary_keys = {"efficiency": "efficiency_at_t_efficiency"}

    def run(oc, g, seed, bar):
        out = run_clouds(scene, oc, g, seed, progress=bar)
        s = {summary_keys.get(k, k): v for k, v in out["summary"].items()}
        return {"summary": {**s, "t_efficiency": scene.t_efficiency}, "record": out["record"]}

    return _Run(scene.material, 2 * scene.n_per_cloud, t_end, sc, run)


def _channel(a, cfg):
    from cohesive.scenes.channel import run_channel
    from cohesive.scenes.workflow import channel_scene

    scene = _replace(channel_scene(cfg), n_particles=a.particles, size=tuple(a.size) if a.size else None,
                     bulk_velocity=a.bulk_velocity, spin_up=a.spin_up, t_end=a.t_end, dt=a.dt, friction=a.friction)
    return _Run(scene.material, scene.n_particles, scene.t_end, cfg["channel"],
                lambda oc, g, seed, bar: run_channel(scene, oc, g, seed, progress=bar))


def _pair(a, cfg):
    from cohesive.scenes.pair import run_pair
    from cohesive.scenes.workflow import pair_scene

    scene = _replace(pair_scene(cfg), initial_gap=a.gap, friction=a.friction)
    if not a.speed > 0 or not 0.0 <= a.impact_parameter < 1.0:
        raise InputError(f"--speed {a.speed}, --impact-parameter {a.impact_parameter}; allowed: speed > 0 [m/s], "
                         "0 <= impact parameter < 1")

    def run(oc, g, seed, bar):
        wall = time.perf_counter()
        res = run_pair(scene, oc, g, a.speed, a.impact_parameter)
        wall = time.perf_counter() - wall
        summary = {**res, "U_init": a.speed, "impact_parameter": a.impact_parameter, "collisions": 1,
                   "agglomerations": int(res["agglomerated"]), "particles_end": 1 if res["agglomerated"] else 2,
                   "wall_time": wall}
        return {"summary": summary, "record": None}

    return _Run(scene.material, 2, None, cfg["pair"], run)


def _json_safe(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    return obj


def run(a) -> int:
    """Run the scene of the parsed arguments ``a`` and write its JSON summary."""
    cfg = _scenes_config(a.config)
    oc = _provider(cfg, a.provider, a.config)
    threads = _threads(a, cfg)
    job = a.handler(a, cfg)
    gamma, seed = _gamma(a, job.scene_cfg), _seed(a, job.scene_cfg)
    if not gamma >= 0:
        raise InputError(f"--gamma {gamma}; allowed: >= 0 [J/m^2]")
    _warm_up(job.material, oc, gamma)
    bar = _Progress(job.t_end, f"{a.scene} {a.provider}") if job.t_end is not None and sys.stderr.isatty() else None
    try:
        out = job.run(oc, gamma, seed, bar)
    finally:
        if bar is not None:
            bar.close()
    s = dict(out["summary"])
    if out["record"] is not None:  # whole-run counts (the clouds' own are also given at t_efficiency)
        pp = out["record"].particle_mask()
        s["collisions"], s["agglomerations"] = int(pp.sum()), int(out["record"].agglomerated[pp].sum())
    n, k = s.pop("collisions"), s.pop("agglomerations")
    result = {"scene": a.scene, "provider": a.provider, "gamma": gamma, "seed": seed, "threads": threads,
              "config": str(a.config), "n_particles": job.n_particles, "n_collisions": n, "n_agglomerations": k,
              "efficiency": k / n if n else None, "wall_time_s": s.pop("wall_time")}
    s.pop("efficiency", None)
    result.update({key: v for key, v in s.items() if key not in result})
    text = json.dumps(_json_safe(result), indent=1, sort_keys=True)
    if a.out:
        from cohesive.atomic import write_text

        write_text(a.out, text + "\n")
    else:
        print(text)
    return 0
