"""How cost grows with the size of a scene and of a design (issue 15, README "How cost grows").

    PYTHONPATH=src python benchmarks/bench_scaling.py [--scenes-max 262144] [--designs-max 1000000]
        [--threads 1 2] [--parts scenes designs] [--json results/benchmarks/scaling.json]
        [--figure results/figures/scaling.png]
    PYTHONPATH=src python benchmarks/bench_scaling.py --table results/benchmarks/scaling.json

Scenes: the clouds scene (``direct`` provider, gamma = 0.37 J/m^2) at the
paper's number density (2 x 4096 particles in 0.853 x 0.64 x 0.64 m clouds),
the clouds scaled with N (every edge by (N/8192)^(1/3)), gap and speed as in
the paper, 10 s (the clouds meet at 3 s).  Printed: engine CPU and wall time,
the cost per particle-second (engine CPU time / (N t_end); the wall-clock one
beside it) and each ratio to the smallest N; with several thread counts the
wall-clock speed-up over one thread.

The engine's phases that touch every particle run on numba threads and
give the same result bit for bit for any thread count; with 2 threads the
CPU time sums both threads, so the speed-up is the wall-clock one (it needs
a quiet machine to mean anything).  The README table is printed at the end.

Designs: a chunk job (``cohesive.study.simulation.simulate_chunk``, the job
of the workflow's ``simulate_chunk`` rule) in a fresh Python process, on
designs of 10^4 ... 10^6 points, for a chunk of 10^4 points (and the whole
design up to 10^5 points): start-up s0 (imports and kernels, measured as the time of a 1-point
chunk), integration cost per point c, and the job's peak RSS.  From them the
chunk size at which start-up is 20 % of a job, 4 s0/c.

CPU times are the honest numbers on a shared machine: wall times inflate with
the machine's load (the script prints the load average at start and end).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

PAPER_PER_CLOUD = 4096
PAPER_SIZE = (0.853, 0.64, 0.64)
DIRECT = {"kind": "direct", "impulse": "paper"}
JOB = """
import json, re, sys, time
t0, c0 = time.perf_counter(), time.process_time()
from cohesive.study import pipeline, simulation
pipeline.set_threads(1)
info = simulation.simulate_chunk(sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), {}, threads=1)
print(json.dumps({"wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0,
                  # VmHWM: this process's peak (ru_maxrss would keep the forking parent's after exec)
                  "rss_MB": int(re.search(r"VmHWM:\\s+(\\d+)", open("/proc/self/status").read()).group(1)) / 1024,
                  "pandas": "pandas" in sys.modules, **info}))
"""


# ------------------------------------------------------------------ scenes
def clouds_run(n_total, threads, t_end=10.0, seed=1):
    """One clouds run of n_total particles; returns its timings and counts.

    ``cpu_s`` is the engine's CPU time: the run's minus the placement's
    (``initial_state``, timed again on its own; it is deterministic).
    """
    import numba

    from cohesive.scenes.clouds import CloudsScene, initial_state, run_clouds
    from cohesive.providers import make_provider

    n = max(1, n_total // 2)
    k = (n / PAPER_PER_CLOUD) ** (1.0 / 3.0)
    scene = CloudsScene(n_per_cloud=n, size=tuple(k * s for s in PAPER_SIZE), t_end=t_end, t_efficiency=t_end,
                        snapshots=())
    numba.set_num_threads(threads)
    c0 = time.process_time()
    out = run_clouds(scene, make_provider(DIRECT, name="direct"), 0.37, seed)
    c1 = time.process_time()
    initial_state(scene, seed)
    cpu = (c1 - c0) - (time.process_time() - c1)
    s = out["summary"]
    return {"N": 2 * n, "threads": threads, "wall_s": s["wall_time"], "cpu_s": cpu,
            "events": s["events"], "collisions": s["collisions"],
            "us_per_particle_s": 1e6 * cpu / (2 * n * t_end),
            "wall_us_per_particle_s": 1e6 * s["wall_time"] / (2 * n * t_end),
            "us_per_event": 1e6 * cpu / max(1, s["events"])}


def scenes(sizes, threads):
    clouds_run(64, 1, t_end=4.0)  # warm-up: load every kernel
    rows = []
    for N in sizes:
        for k in threads:
            r = clouds_run(N, k)
            rows.append(r)
            print(f"  N = {r['N']:>8d}  threads {k}  wall {r['wall_s']:8.2f} s  cpu {r['cpu_s']:8.2f} s  "
                  f"{r['us_per_particle_s']:6.2f} us CPU/particle-s (wall: {r['wall_us_per_particle_s']:6.2f})  "
                  f"({r['events']} events)", flush=True)
    base = {k: next(r for r in rows if r["threads"] == k) for k in threads}
    ref = {k: next((r for r in rows if r["threads"] == k and r["N"] == 8192), base[k]) for k in threads}
    for r in rows:
        r["ratio_to_smallest"] = r["us_per_particle_s"] / base[r["threads"]]["us_per_particle_s"]
        r["ratio_to_8192"] = r["us_per_particle_s"] / ref[r["threads"]]["us_per_particle_s"]
        one = next((q for q in rows if q["N"] == r["N"] and q["threads"] == 1), None)
        r["speedup"] = one["wall_s"] / r["wall_s"] if one else float("nan")
    return rows


def scene_table(rows):
    """The README "How cost grows" scene table (markdown) of these rows."""
    sizes = sorted({r["N"] for r in rows})
    one = {r["N"]: r for r in rows if r["threads"] == 1}
    two = {r["N"]: r for r in rows if r["threads"] == 2}
    lines = ["| scene: clouds, `direct`, γ = 0.37 J/m², 10 s | " + " | ".join(f"{n:,}".replace(",", " ") for n in sizes)
             + " particles |", "| --- " * (len(sizes) + 1) + "|"]
    if one:
        lines.append("| engine CPU per particle-second, 1 thread | "
                     + " | ".join(f"{one[n]['us_per_particle_s']:.1f} µs" if n in one else "" for n in sizes) + " |")
        lines.append("| ratio to 8 192 | " + " | ".join(f"{one[n]['ratio_to_8192']:.2f}" if n in one else ""
                                                     for n in sizes) + " |")
    if two:
        from cohesive.scenes.engine import PARALLEL_MIN

        lines.append("| 2 threads: wall-clock speed-up over 1 thread | "
                     + " | ".join((f"{two[n]['speedup']:.2f}" if n >= PARALLEL_MIN else "(1 thread)") if n in two else ""
                                  for n in sizes) + " |")
    return "\n".join(lines)


# ----------------------------------------------------------------- designs
def design_file(n, directory):
    from cohesive.study import chunks
    from cohesive.study.designs import Study

    cfg = {"sampler": "sobol", "seed": 21,
           "impulse": {"size": int(0.9 * n), "ranges": {"Pi1": [1.67e5, 1.167e6], "Pi2": [5.4e12, 2.76e13],
                                                        "Pi3": [162, 1620]}},
           "restitution": {"size": n - int(0.9 * n), "ranges": {"X": [0.005, 0.05], "Y": [1e-6, 1.9e-5]}},
           "mapping": {"R_eff": 0.01, "v0": 0.01, "gamma": 0.1, "m_eff": 0.01, "A": 1e-5}}
    path = Path(directory) / f"design_{n}.parquet"
    chunks.write_design(Study.from_config("bench", cfg).table(), path)
    return path


def chunk_job(design, chunk, chunk_size, out):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(__file__).resolve().parents[1] / "src"),
                                                         os.environ.get("PYTHONPATH", "")]))
    r = subprocess.run([sys.executable, "-c", JOB, str(design), str(out), str(chunk), str(chunk_size)],
                       capture_output=True, text=True, env=env, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])


def designs(sizes, directory):
    rows = []
    for n in sizes:
        path = design_file(n, directory)
        s0 = min(chunk_job(path, 0, 1, Path(directory) / "one.parquet")["cpu_s"] for _ in range(2))
        for size in sorted({min(10_000, n)} | ({n} if n <= 100_000 else set())):
            j = chunk_job(path, 0, size, Path(directory) / "chunk.parquet")
            c = (j["cpu_s"] - s0) / size
            rows.append({"design_points": n, "chunk_points": size, "job_cpu_s": j["cpu_s"], "job_wall_s": j["wall_s"],
                         "startup_cpu_s": s0, "us_per_point": 1e6 * c, "rss_MB": j["rss_MB"],
                         "pandas_imported": j["pandas"]})
            print(f"  design {n:>8d}  chunk {size:>8d}  job cpu {j['cpu_s']:6.2f} s (start-up {s0:.2f} s)  "
                  f"{1e6 * c:6.1f} us/point  peak RSS {j['rss_MB']:5.0f} MB", flush=True)
    c = np.median([r["us_per_point"] for r in rows if r["chunk_points"] >= 10_000]) * 1e-6
    s0 = float(np.median([r["startup_cpu_s"] for r in rows]))
    return rows, {"startup_cpu_s": s0, "us_per_point": 1e6 * c, "chunk_for_20pct_startup": int(4 * s0 / c)}


def figure(scene_rows, design_rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    a.set_xscale("log")
    b.set_xscale("log")
    for k in sorted({r["threads"] for r in scene_rows}):
        rs = [r for r in scene_rows if r["threads"] == k]
        a.loglog([r["N"] for r in rs], [r["us_per_particle_s"] for r in rs], "o-", label=f"{k} thread(s)")
    a.set_xlabel("particles N")
    a.set_ylabel("engine CPU [us per particle-second]")
    a.set_title("clouds scene, direct provider")
    a.legend()
    for size in sorted({r["chunk_points"] for r in design_rows}):
        rs = [r for r in design_rows if r["chunk_points"] == size]
        b.semilogx([r["design_points"] for r in rs], [r["rss_MB"] for r in rs], "s-", label=f"chunk of {size}")
    b.set_xlabel("design points")
    b.set_ylabel("chunk job peak RSS [MB]")
    b.set_ylim(0, 400)
    b.set_title("one simulate_chunk job")
    b.legend(fontsize=8)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes-max", type=int, default=262144, help="largest scene N (up to 1048576)")
    ap.add_argument("--designs-max", type=int, default=1_000_000, help="largest design size")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--parts", nargs="+", choices=("scenes", "designs"), default=["scenes", "designs"])
    ap.add_argument("--json", default="results/benchmarks/scaling.json")
    ap.add_argument("--figure", default="results/figures/scaling.png")
    ap.add_argument("--table", metavar="JSON", help="only print the README scene table of a saved run's JSON")
    a = ap.parse_args(argv)
    if a.table:
        print(scene_table(json.loads(Path(a.table).read_text())["scenes"]))
        return
    print(f"load average at start: {os.getloadavg()}  ({os.cpu_count()} CPUs)")
    sizes = [n for n in (1024, 8192, 32768, 131072, 262144, 1048576) if n <= a.scenes_max]
    scene_rows, design_rows, model = [], [], {}
    if "scenes" in a.parts:
        print("scenes (clouds, direct, gamma = 0.37, 10 s):")
        scene_rows = scenes(sizes, a.threads)
    if "designs" in a.parts:
        print("designs (one simulate_chunk job in a fresh process):")
        with tempfile.TemporaryDirectory() as d:
            design_rows, model = designs([n for n in (10_000, 100_000, 1_000_000) if n <= a.designs_max], d)
        print(f"  start-up {model['startup_cpu_s']:.2f} s CPU, {model['us_per_point']:.1f} us CPU per point: "
              f"start-up is 20 % of a job of {model['chunk_for_20pct_startup']} points")
    if scene_rows:
        print(scene_table(scene_rows))
    print(f"load average at end: {os.getloadavg()}")
    out = {"load_average": os.getloadavg(), "scenes": scene_rows, "designs": design_rows, "design_model": model}
    Path(a.json).parent.mkdir(parents=True, exist_ok=True)
    Path(a.json).write_text(json.dumps(out, indent=1))
    figure(scene_rows, design_rows, a.figure)
    print(f"-> {a.json}, {a.figure}")


if __name__ == "__main__":
    main()
