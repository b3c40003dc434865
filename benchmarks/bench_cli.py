"""What ``cohesive collide --from`` adds per row on top of the integrator (one thread).

Writes a batch of random Pi points (``cohesive.study.performance.random_pi_sample``)
as CSV and Parquet, then times, interleaved and best of ``--repeats``:

* ``collide_batch`` on the arrays (the integrator with its gamma = 0 partner);
* the CLI in this process, ``main(["collide", "--from", IN, "--out", OUT, "--threads", "1"])``,
  for CSV and Parquet input/output;
* the CSV run again as one block (``cohesive.cli.collide.FIRST_ROWS``, ``BLOCK_ROWS`` and
  ``LAST_ROWS`` beyond the row count: read everything, integrate, then write; the CLI
  before reading and writing overlapped the integration), for a before/after in one run;
* optionally a second CLI implementation from a file (``--other path/to/cli.py``, e.g. an
  older ``cohesive/cli.py``) on the same files, for a before/after in one run.

The CLI's overhead per row is measured directly: the same CLI runs are repeated
with ``cohesive.integrator.collide_batch`` replaced by a function returning the
precomputed result (parsing, validation, table building and writing only);
(CLI time - collide_batch time)/rows is printed too but carries the integrator's
timing noise.

    python benchmarks/bench_cli.py [--n 20000] [--repeats 3] [--other old_cli.py]
"""
import argparse
import importlib.util
import os
import tempfile
import time

import numba
import numpy as np

import cohesive.cli.collide
import cohesive.integrator
from cohesive.cli import main as cli_main
from cohesive.integrator import collide_batch
from cohesive.study.performance import random_pi_sample

COLS = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def _load(path):
    spec = importlib.util.spec_from_file_location("other_cli", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.main


def _time(fn):
    """(wall, process CPU) seconds of one call; CPU time is the robust one on a shared machine."""
    t0, c0 = time.perf_counter(), time.process_time()
    fn()
    return np.array([time.perf_counter() - t0, time.process_time() - c0])


def _one_block(fn):
    """Run ``fn`` with the CSV batch integrated as one block: read everything, integrate, then write (no overlap)."""
    C = cohesive.cli.collide
    sizes = C.FIRST_ROWS, C.BLOCK_ROWS, C.LAST_ROWS
    C.FIRST_ROWS = C.BLOCK_ROWS = C.LAST_ROWS = 1 << 62
    try:
        return fn()
    finally:
        C.FIRST_ROWS, C.BLOCK_ROWS, C.LAST_ROWS = sizes


class _Replay:
    """collide_batch replaced by its precomputed result, handed out block by block in call order."""

    def __init__(self, result):
        self.result, self.pos = result, 0
        self.n = len(result["status"])

    def __call__(self, R, *args, **kw):
        s, m = self.pos, len(R)
        self.pos = (s + m) % self.n
        return {k: v[s:s + m] for k, v in self.result.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20000, help="rows")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--other", help="a second cli.py to time on the same CSV files")
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    df = random_pi_sample(a.n, a.seed)
    df["label"] = [f"p{i}" for i in range(a.n)]  # an extra column the CLI carries through
    d = tempfile.mkdtemp(prefix="bench-cli-")
    csv_in, pq_in = os.path.join(d, "in.csv"), os.path.join(d, "in.parquet")
    df.to_csv(csv_in, index=False)
    df.to_parquet(pq_in, index=False)
    arrays = [df[c].to_numpy(float) for c in COLS]
    runs = {
        "collide_batch": lambda: collide_batch(*arrays, threads=1),
        "cli csv": lambda: cli_main(["collide", "--from", csv_in, "--out", os.path.join(d, "o.csv"),
                                     "--threads", "1"]),
        "cli parquet": lambda: cli_main(["collide", "--from", pq_in, "--out", os.path.join(d, "o.parquet"),
                                         "--threads", "1"]),
        "cli csv 1 block": lambda: _one_block(lambda: cli_main(["collide", "--from", csv_in, "--out",
                                                                 os.path.join(d, "o3.csv"), "--threads", "1"])),
    }
    if a.other:
        other = _load(a.other)
        runs["other cli csv"] = lambda: other(["collide", "--from", csv_in, "--out", os.path.join(d, "o2.csv"),
                                               "--threads", "1"])
    for fn in runs.values():  # compile / warm caches
        fn()
    result = collide_batch(*arrays, threads=1)
    stub = _Replay(result)  # the integrator replaced by its result
    best = {k: np.full(2, np.inf) for k in runs}
    bare = {k: np.full(2, np.inf) for k in runs if k != "collide_batch"}
    for _ in range(a.repeats):
        for k, fn in runs.items():
            best[k] = np.minimum(best[k], _time(fn))
        cohesive.integrator.collide_batch = stub
        try:
            for k in bare:
                bare[k] = np.minimum(bare[k], _time(runs[k]))
        finally:
            cohesive.integrator.collide_batch = collide_batch
    base = best["collide_batch"]
    print(f"{a.n} rows, one thread, best of {a.repeats} (interleaved); us/row as wall / process CPU; "
          f"load average {os.getloadavg()[0]:.2f} at the end")
    print(f"{'run':<16s} {'us/row':>14s} {'CLI alone us/row':>17s} {'difference us/row':>18s}")
    us = lambda t: f"{t[0] / a.n * 1e6:.2f} / {t[1] / a.n * 1e6:.2f}"  # noqa: E731
    for k, t in best.items():
        extra = "" if k == "collide_batch" else f"{us(bare[k]):>17s} {us(t - base):>18s}"
        print(f"{k:<16s} {us(t):>14s} {extra}")


if __name__ == "__main__":
    main()
