"""Performance of the scene engine (docs/scenes.md, section 7).

    PYTHONPATH=src python benchmarks/bench_scenes.py [--quick] [--threads K] [--json results/scenes/benchmark.json]

Measured in one run, after a warm-up that compiles every kernel:

* clouds at full size (2 x 4096 particles, 28 s) with the ``direct``
  provider (soft-sphere integrator at every collision) and with a constant
  outcome (engine cost alone); target <= 30 s on one core;
* channel at full size (2048 particles, 2000 s spin-up + 3000 s) for
  gamma = 0 (most collisions) and gamma = 0.037; target <= 60 s;
* the speed-up over the O(N^2) brute-force reference
  (:func:`cohesive.scenes.engine.advance_reference`) on a reduced clouds
  scene that the reference finishes in reasonable time, both runs on the
  same initial state (their collision lists are checked equal);
* collisions processed per second;
* the cost of the engine step dt on the full clouds scene (collisions are
  exact for any dt; large dt approaches an event-driven run with big cells).

Wall-clock and CPU (process) times are both reported.  The engine runs on
``--threads`` numba threads (default 1: then CPU time is the one-core cost
even on a loaded machine; with more threads the CPU time sums the threads and
the wall time is the one to compare, on a quiet machine only).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from cohesive.scenes.channel import ChannelScene, run_channel, spun_up_flow
from cohesive.scenes.clouds import CloudsScene, initial_state, run_clouds
from cohesive.providers import FixedOutcome, make_provider
from cohesive.scenes.system import CollisionModel, Domain, ParticleSystem

DIRECT = {"kind": "direct", "impulse": "paper"}


def timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def warm_up():
    sc = CloudsScene(n_per_cloud=50, size=(0.1, 0.1, 0.1), gap=0.02, t_end=2.0, t_efficiency=1.0,
                     snapshots=(), dt=0.1)
    run_clouds(sc, make_provider(DIRECT, name="direct"), 0.37, 0)
    run_clouds(sc, FixedOutcome(0.9, 0.0, name="fixed"), 0.37, 0)
    ch = ChannelScene(n_particles=20, t_end=5.0, spin_up=5.0, n_cells=16)
    run_channel(ch, make_provider(DIRECT, name="direct"), 0.0, 0)
    pos, vel = initial_state(sc, 0)
    s = ParticleSystem(pos, vel, 5e-3, 1000.0, Domain(),
                       CollisionModel.for_material(FixedOutcome(0.9, 0.0), sc.material, 0.0, 0.05))
    s.run_reference(1.0, 0.1)


def bench_clouds(outcome, gamma, seed=1000):
    sc = CloudsScene()
    out, wall, cpu = timed(lambda: run_clouds(sc, outcome, gamma, seed))
    n = out["summary"]["collisions"]
    return {"scene": "clouds", "provider": outcome.name, "gamma": gamma, "particles": 2 * sc.n_per_cloud,
            "t_sim": sc.t_end, "wall_s": wall, "cpu_s": cpu, "collisions": n, "events": out["summary"]["events"],
            "collisions_per_cpu_s": n / cpu, "efficiency": out["summary"]["efficiency"]}


def bench_channel(outcome, gamma, seed=2000, t_end=3000.0):
    sc = ChannelScene(t_end=t_end)
    (u0, _), w0, c0 = timed(lambda: spun_up_flow(sc))
    out, wall, cpu = timed(lambda: run_channel(sc, outcome, gamma, seed, u0=u0))
    n = out["summary"]["collisions"] + out["summary"]["wall_collisions"]
    return {"scene": "channel", "provider": outcome.name, "gamma": gamma, "particles": sc.n_particles,
            "t_sim": sc.spin_up + sc.t_end, "wall_s": wall + w0, "cpu_s": cpu + c0, "spin_up_cpu_s": c0,
            "collisions": n, "events": out["summary"]["events"], "collisions_per_cpu_s": n / (cpu + c0),
            "efficiency": out["summary"]["efficiency"]}


def bench_dt(dt, outcome):
    """Clouds at full size with engine step dt [s]: the cost of the step choice."""
    sc = CloudsScene(dt=dt, snapshots=())
    out, wall, cpu = timed(lambda: run_clouds(sc, outcome, 0.37, 1000))
    return {"dt": dt, "cpu_s": cpu, "collisions": out["summary"]["collisions"],
            "efficiency": out["summary"]["efficiency"]}


def bench_reference(n_per_cloud, t_end):
    """Engine vs brute force on the same reduced clouds (constant outcome)."""
    sc = CloudsScene(n_per_cloud=n_per_cloud, t_end=t_end, t_efficiency=t_end, snapshots=())
    oc = FixedOutcome(0.9, 0.9 * 0.5 * sc.material.mass * 0.05, name="fixed")
    model = CollisionModel.for_material(oc, sc.material, 0.37, sc.friction)
    pos, vel = initial_state(sc, 1000)
    a = ParticleSystem(pos.copy(), vel.copy(), sc.material.radius, sc.material.density, Domain(), model)
    b = ParticleSystem(pos.copy(), vel.copy(), sc.material.radius, sc.material.density, Domain(), model)
    _, wa, ca = timed(lambda: a.run(t_end, sc.dt))
    _, wb, cb = timed(lambda: b.run_reference(t_end, sc.dt))
    ra, rb = a.record, b.record
    same = len(ra) == len(rb) and np.array_equal(ra.i, rb.i) and np.array_equal(ra.j, rb.j)
    return {"scene": "clouds-reduced", "particles": 2 * n_per_cloud, "t_sim": t_end, "collisions": len(ra),
            "engine_cpu_s": ca, "reference_cpu_s": cb, "engine_wall_s": wa, "reference_wall_s": wb,
            "speedup_cpu": cb / ca, "identical_collision_lists": bool(same)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="reduced reference comparison only at 2 x 256")
    ap.add_argument("--json", default=None, help="write the numbers to this JSON file")
    ap.add_argument("--threads", type=int, default=1, help="numba threads of the engine (default 1)")
    args = ap.parse_args(argv)
    import numba

    numba.set_num_threads(args.threads)
    print(f"threads {args.threads}, load average {os.getloadavg()}", flush=True)
    t0 = time.perf_counter()
    warm_up()
    print(f"warm-up (compilation or cache load): {time.perf_counter() - t0:.1f} s", flush=True)
    direct = make_provider(DIRECT, name="direct")
    fixed = FixedOutcome(0.9, 0.9 * 0.5 * CloudsScene().material.mass * 0.05, name="fixed")
    rows = []
    rows.append(bench_clouds(direct, 0.37))
    rows.append(bench_clouds(direct, 0.092))
    rows.append(bench_clouds(fixed, 0.37))
    rows.append(bench_channel(direct, 0.037))
    rows.append(bench_channel(direct, 0.0))
    sweep = [bench_dt(dt, fixed) for dt in (0.02, 0.1, 0.5, 2.0)]
    ref = [bench_reference(256, 28.0)] if args.quick else [bench_reference(256, 28.0), bench_reference(1024, 28.0)]
    print("\n| scene | provider | gamma [J/m^2] | particles | simulated [s] | wall [s] | CPU [s] | collisions |"
          " collisions / CPU s | target |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        target = 30.0 if r["scene"] == "clouds" else 60.0
        ok = "ok" if r["cpu_s"] <= target else "MISSED"
        print(f"| {r['scene']} | {r['provider']} | {r['gamma']:g} | {r['particles']} | {r['t_sim']:g} | "
              f"{r['wall_s']:.2f} | {r['cpu_s']:.2f} | {r['collisions']} | {r['collisions_per_cpu_s']:.0f} | "
              f"<= {target:g} s {ok} |")
    print("\n| reduced clouds | particles | collisions | engine CPU [s] | brute force CPU [s] | speed-up |"
          " identical lists |")
    print("|---|---|---|---|---|---|---|")
    for r in ref:
        print(f"| 28 s | {r['particles']} | {r['collisions']} | {r['engine_cpu_s']:.3f} | "
              f"{r['reference_cpu_s']:.2f} | {r['speedup_cpu']:.0f}x | {r['identical_collision_lists']} |")
    print("\n| clouds step dt [s] | CPU [s] | collisions | efficiency at 20 s |")
    print("|---|---|---|---|")
    for r in sweep:
        print(f"| {r['dt']:g} | {r['cpu_s']:.2f} | {r['collisions']} | {r['efficiency']:.4f} |")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps({"runs": rows, "reference": ref, "dt_sweep": sweep}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
