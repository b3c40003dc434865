"""The integrator's cost at two git revisions, measured in one run (issue 14: "<= 5 % slower anywhere").

For each revision (default: 7c19966, where the refactoring step started, and
HEAD) a temporary detached worktree is made (``git worktree add --detach``);
each gets its own numba cache folder (``NUMBA_CACHE_DIR``; both revisions key
their kernels inside it, so no compiled kernel is shared across trees).  The
workloads then run in fresh subprocesses with ``PYTHONPATH=<tree>/src`` and
``NUMBA_NUM_THREADS=1``, the two trees alternating round by round (A B, B A,
A B, ...), after one untimed compile/warm-up run per tree.

Workloads (``collide_batch`` at both revisions, one thread):

* ``grid``: the paper's Section 6 grid (88 collisions, tiled to ``--grid-rows``);
* ``random``: ``--n`` log-uniform random Pi points (``random_pi_sample``);

each with the default method without and with the gamma = 0 partner, RK4 at
N = 250 steps per Hertz time, and the default method with the
stable-branch-end break point.

Reported per workload: process CPU time per row (best of ``--repeats`` inside
a process, then best over ``--rounds`` processes) before and after, their
ratio, the median of the per-round after/before ratios, and the step and
force-evaluation counts per row (``n_steps``, ``n_eval`` of the main
collision; the partner's are not counted), with CPU time per evaluation: the
two revisions do not integrate the same work everywhere (stuck pairs are now
integrated to their true maximum, the energy check runs for every method), so
per-evaluation cost compares like with like where the counts differ.  The
load average is printed at the start and the end.

    python benchmarks/bench_compare.py [--before 7c19966] [--after HEAD] [--n 2000] [--rounds 5]
        [--repeats 3] [--json out.json]

HEAD means the committed HEAD, not uncommitted edits.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: (name, collide_batch keyword arguments)
SETTINGS = (
    ("default", {"partner": False}),
    ("default+partner", {"partner": True}),
    ("rk4 N=250", {"method": "rk4", "steps_per_hertz_time": 250.0, "partner": False}),
    ("stable-branch-end", {"break_point": "stable-branch-end", "partner": False}),
)


# ---------------------------------------------------------------- worker side (runs inside one tree)
def _designs(n: int, grid_rows: int, seed: int) -> dict:
    """{name: list of the six input arrays} at the tree's own API."""
    import numpy as np

    from cohesive.study.performance import paper_section6_grid, random_pi_sample

    cols = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
    grid = paper_section6_grid()
    reps = max(1, -(-grid_rows // len(grid)))
    out = {"grid": [np.tile(grid[c].to_numpy(float), reps) for c in cols]}
    rnd = random_pi_sample(n, seed)
    out["random"] = [rnd[c].to_numpy(float) for c in cols]
    return out


def worker(n: int, grid_rows: int, seed: int, repeats: int) -> dict:
    """Time every workload in this process: {workload: {cpu_per_row, rows, steps_per_row, evals_per_row}}."""
    import numpy as np

    import cohesive
    from cohesive.integrator import collide_batch

    result = {"cohesive": str(Path(cohesive.__file__).resolve()), "workloads": {}}
    for design, arrays in _designs(n, grid_rows, seed).items():
        for name, kw in SETTINGS:
            collide_batch(*(a[:4] for a in arrays), threads=1, **kw)  # compile or load from the cache
            best, out = np.inf, None
            for _ in range(max(1, repeats)):
                c0 = time.process_time()
                out = collide_batch(*arrays, threads=1, **kw)
                best = min(best, time.process_time() - c0)
            rows = len(arrays[0])
            result["workloads"][f"{design} {name}"] = {
                "rows": rows, "cpu_per_row": best / rows,
                "steps_per_row": float(np.mean(out["n_steps"])), "evals_per_row": float(np.mean(out["n_eval"])),
                "failed": int(np.sum(out["status"] < 0)),
            }
    return result


# ---------------------------------------------------------------- driver side
def _git(repo: Path, *args) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True, text=True).stdout.strip()


def _run_worker(tree: Path, cache: Path, a, n: int, grid_rows: int, repeats: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree / "src"), NUMBA_NUM_THREADS="1", NUMBA_CACHE_DIR=str(cache),
               OMP_NUM_THREADS="1")
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", "--n", str(n), "--grid-rows", str(grid_rows),
           "--seed", str(a.seed), "--repeats", str(repeats)]
    r = subprocess.run(cmd, env=env, cwd=str(cache), capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"worker in {tree} failed:\n{r.stderr[-3000:]}")
    res = json.loads(r.stdout.strip().splitlines()[-1])
    if not res["cohesive"].startswith(str(tree.resolve())):
        raise RuntimeError(f"worker in {tree} imported cohesive from {res['cohesive']}")
    return res["workloads"]


def _table(labels, runs) -> tuple:
    """Rows of the summary and the worst ratio."""
    a, b = labels
    lines = [f"| workload | rows | {a} us/row | {b} us/row | ratio (best) | median paired ratio | "
             f"evals/row {a} | evals/row {b} | us/eval ratio | steps/row {a} | steps/row {b} | failed {a}/{b} |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    summary = {}
    for w in runs[a][0]:
        ca = [r[w]["cpu_per_row"] for r in runs[a]]
        cb = [r[w]["cpu_per_row"] for r in runs[b]]
        ra, rb = runs[a][0][w], runs[b][0][w]
        ratio = min(cb) / min(ca)
        paired = statistics.median(y / x for x, y in zip(ca, cb))
        per_eval = (min(cb) / rb["evals_per_row"]) / (min(ca) / ra["evals_per_row"])
        summary[w] = {"before_us": 1e6 * min(ca), "after_us": 1e6 * min(cb), "ratio": ratio, "median_paired": paired,
                      "per_eval_ratio": per_eval, "evals_before": ra["evals_per_row"], "evals_after": rb["evals_per_row"],
                      "steps_before": ra["steps_per_row"], "steps_after": rb["steps_per_row"], "rows": ra["rows"]}
        lines.append(f"| {w} | {ra['rows']} | {1e6 * min(ca):.2f} | {1e6 * min(cb):.2f} | {ratio:.3f} | {paired:.3f} | "
                     f"{ra['evals_per_row']:.1f} | {rb['evals_per_row']:.1f} | {per_eval:.3f} | "
                     f"{ra['steps_per_row']:.1f} | {rb['steps_per_row']:.1f} | {ra['failed']}/{rb['failed']} |")
    return lines, summary


def compare(a) -> dict:
    repo = Path(_git(Path(__file__).resolve().parent, "rev-parse", "--show-toplevel"))
    revs = {label: _git(repo, "rev-parse", "--short", f"{rev}^{{commit}}") for label, rev in
            (("before", a.before), ("after", a.after))}
    labels = (f"before {revs['before']}", f"after {revs['after']}")
    tmp = Path(tempfile.mkdtemp(prefix="bench-compare-"))
    trees = {}
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    try:
        for label, key in zip(labels, ("before", "after")):
            tree = tmp / key
            _git(repo, "worktree", "add", "--detach", str(tree), revs[key])
            cache = tmp / f"numba-cache-{key}"
            cache.mkdir()
            trees[label] = (tree, cache)
        for label, (tree, cache) in trees.items():  # compile once per tree (untimed)
            print(f"warm-up (numba compile) in {tree} ...", file=sys.stderr, flush=True)
            _run_worker(tree, cache, a, 8, 8, 1)
        runs = {label: [] for label in labels}
        for k in range(a.rounds):
            order = labels if k % 2 == 0 else labels[::-1]
            for label in order:
                runs[label].append(_run_worker(*trees[label], a, a.n, a.grid_rows, a.repeats))
            print(f"round {k + 1}/{a.rounds} done ({time.perf_counter() - t0:.0f} s)", file=sys.stderr, flush=True)
    finally:
        for tree, _ in trees.values():
            subprocess.run(["git", "-C", str(repo), "worktree", "remove", "--force", str(tree)], capture_output=True)
        subprocess.run(["git", "-C", str(repo), "worktree", "prune"], capture_output=True)
    lines, summary = _table(labels, runs)
    load1 = os.getloadavg()
    print(f"collide_batch, one thread, process CPU time per row: best of {a.repeats} repeats x {a.rounds} "
          f"interleaved rounds (fresh process each); load average {load0[0]:.2f} at the start, {load1[0]:.2f} "
          f"at the end; {time.perf_counter() - t0:.0f} s in all")
    print("\n".join(lines))
    worst = max(summary.values(), key=lambda s: s["ratio"])
    print(f"largest after/before ratio: {worst['ratio']:.3f} "
          f"({[w for w, s in summary.items() if s is worst][0]})")
    return {"revisions": revs, "load_start": load0, "load_end": load1, "rounds": a.rounds, "repeats": a.repeats,
            "workloads": summary}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", default="7c19966", help="git revision before (default: 7c19966)")
    ap.add_argument("--after", default="HEAD", help="git revision after (default: HEAD)")
    ap.add_argument("--n", type=int, default=2000, help="random Pi rows")
    ap.add_argument("--grid-rows", type=int, default=880, help="rows of the tiled Section 6 grid (88 per copy)")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved processes per revision")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats inside a process")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="also write the summary here")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.worker:
        print(json.dumps(worker(a.n, a.grid_rows, a.seed, a.repeats)))
        return 0
    summary = compare(a)
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as fh:
            json.dump(summary, fh, indent=1)
        os.replace(tmp, a.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
