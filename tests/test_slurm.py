"""The workflow on a real SLURM cluster: a one-node cluster on this machine.

tools/slurm/start.sh starts munged, slurmctld and slurmd (root, Debian's
slurm-wlm and munge); then config/test.yaml runs twice from scratch, once with
``--profile profiles/slurm`` (snakemake-executor-plugin-slurm: sbatch, squeue)
and once with ``--profile profiles/default`` (local, 2 cores), side by side,
and every table, fit and chunk of the two runs must be identical.

While the SLURM run keeps the node busy, a second start.sh (what a second
pytest-xdist worker or a second checkout does) must keep the running cluster,
and its stop.sh must leave it running for this run (tools/slurm/env.sh: the
lock and the leases; a busy node used to be taken for a half-started cluster
and restarted, which killed the daemons under the running jobs).

Part of ``make test``.  Skipped, with the reason, when sbatch or the plugin is
missing or the cluster does not come up, or with COHESIVE_SLURM=0; with
COHESIVE_REQUIRE_SLURM=1 (set by ``make test`` where Slurm is installed and
the user is root) those are failures instead, so a broken install cannot pass
as a skip.  One test function, not several sharing a module fixture: under
pytest-xdist each worker would otherwise start its own pair of runs.

    python -m pytest -m slurm -s tests/test_slurm.py     # -s prints the timings
"""
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "test.yaml"
START = ROOT / "tools" / "slurm" / "start.sh"
STOP = ROOT / "tools" / "slurm" / "stop.sh"
TIMEOUT = 3600  # s per Snakemake run: ~1 min (local) and ~3 min (SLURM) on an idle 2-core host, 12-20 min under load 15

RULES = ("warm_numba", "design", "simulate_chunk", "thresholds", "combine_chunks", "fit_closure", "parity_plots",
         "closure_tables", "paper_comparison", "section6_grid", "section6_figures", "tradeoff_integrator",
         "tradeoff_extremes", "tradeoff_learning_curve", "scene_pair", "scene_clouds_run", "scene_clouds_summary",
         "scene_channel_flow", "scene_channel_run", "scene_channel_summary", "tradeoff_scene_dt",
         "tradeoff_scene_providers", "collision_map", "collision_map_validation", "collision_map_closures")
# timing columns (wall-clock and CPU times, costs per collision): the only outputs that
# legitimately differ between two runs.  Matched by name, so a new table's timing columns are
# covered too; every other column must be identical.
TIMING_COLUMN = re.compile(r"wall_time|cpu_time|^cpu_s$|us_per_collision")
TIMING_KEYS = {"wall_time", "cpu_time"}  # in the scenes' per-run JSON summaries


def _without_timing(obj):
    if isinstance(obj, dict):
        return {k: _without_timing(v) for k, v in obj.items() if k not in TIMING_KEYS}
    if isinstance(obj, list):
        return [_without_timing(v) for v in obj]
    return obj

pytestmark = [pytest.mark.slurm, pytest.mark.slow]


def _unavailable(reason):
    if os.environ.get("COHESIVE_REQUIRE_SLURM") == "1":
        pytest.fail(f"COHESIVE_REQUIRE_SLURM=1 but {reason}")
    pytest.skip(reason)


def _node_up():
    r = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True)
    return r.returncode == 0 and r.stdout.strip().startswith(("idle", "mix", "alloc", "comp"))


def _script(path, holder, *args):
    """tools/slurm/start.sh or stop.sh on behalf of ``holder`` (the pid that holds the lease)."""
    env = dict(os.environ, COHESIVE_SLURM_HOLDER=str(holder))
    return subprocess.run(["bash", str(path), *args], capture_output=True, text=True, timeout=420, env=env)


def _daemon_pids():
    run = Path(os.environ.get("COHESIVE_SLURM_DIR", "/tmp/cohesive-slurm"))
    return {p.name: p.read_text().strip() for p in (run / "run" / "slurmctld.pid", run / "run" / "slurmd.pid",
                                                    run / "munge" / "munged.pid") if p.exists()}


@pytest.fixture(scope="module")
def cluster():
    """A SLURM cluster that sbatch can reach: ours (start.sh; a lease, released afterwards), or,
    without root, an existing one."""
    if os.environ.get("COHESIVE_SLURM") == "0":
        pytest.skip("COHESIVE_SLURM=0")
    if shutil.which("sbatch") is None:
        _unavailable("sbatch not found: install Slurm (apt-get install slurm-wlm munge, or tools/slurm/start.sh --install)")
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        _unavailable("snakemake-executor-plugin-slurm not installed (pip install snakemake-executor-plugin-slurm)")
    if os.geteuid() != 0:
        if _node_up():
            yield {"started": False, "seconds": 0.0}
            return
        _unavailable("no SLURM node up, and starting the local one needs root")
    t0 = time.perf_counter()
    r = _script(START, os.getpid())
    seconds = time.perf_counter() - t0
    if r.returncode != 0:
        _unavailable(f"local SLURM cluster did not start (tools/slurm/start.sh exit {r.returncode}): "
                     f"{(r.stderr or r.stdout).strip()[-1500:]}")
    print(f"\ncluster start: {seconds:.1f} s ({r.stdout.strip()})")
    try:
        yield {"started": True, "seconds": seconds}
    finally:
        print(_script(STOP, os.getpid()).stdout.strip())


def _snakemake(workdir, profile, *extra):
    """Start a run; its output goes to a file beside ``workdir`` (a pipe nobody reads would fill and block it)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(workdir),
           "--profile", str(ROOT / "profiles" / profile), "--configfile", str(CONFIG), *extra]
    log = Path(f"{workdir}.log")
    with open(log, "w") as fh:
        proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=fh, stderr=subprocess.STDOUT)
    proc.log = log
    return proc


def _finish(proc, name):
    try:
        proc.wait(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        pytest.fail(f"{name} run exceeded {TIMEOUT} s:\n{proc.log.read_text()[-3000:]}")
    out = proc.log.read_text()
    assert proc.returncode == 0, f"{name} run failed:\n{out[-5000:]}"
    return out


def runs(cluster, tmp_path_factory):
    """The SLURM and the local run, started together (the SLURM one mostly waits on polls)."""
    wd_slurm, wd_local = tmp_path_factory.mktemp("slurm"), tmp_path_factory.mktemp("local")
    t0 = time.perf_counter()
    p_slurm = _snakemake(wd_slurm, "slurm")
    p_local = _snakemake(wd_local, "default")
    second = _second_start_while_busy(p_slurm) if cluster["started"] else None
    out_local = _finish(p_local, "local")
    t_local = time.perf_counter() - t0
    out_slurm = _finish(p_slurm, "slurm")
    t_slurm = time.perf_counter() - t0
    print(f"\nlocal run: {t_local:.1f} s, slurm run: {t_slurm:.1f} s (concurrently; cluster start "
          f"{cluster['seconds']:.1f} s)")
    return {"slurm": (wd_slurm, out_slurm), "local": (wd_local, out_local), "second_start": second}


def _second_start_while_busy(p_slurm):
    """Once a SLURM job runs, start.sh and stop.sh for another holder: the cluster must stay up."""
    deadline = time.monotonic() + 600
    while p_slurm.poll() is None and time.monotonic() < deadline:
        if subprocess.run(["squeue", "-h", "-t", "R"], capture_output=True, text=True).stdout.strip():
            break
        time.sleep(1.0)
    else:
        return {"checked": False}
    before = _daemon_pids()
    other = subprocess.Popen(["sleep", "600"])  # a live holder that is not this process
    try:
        start = _script(START, other.pid)
        stop = _script(STOP, other.pid)
    finally:
        other.kill()
        other.wait()
    return {"checked": True, "before": before, "after": _daemon_pids(), "start": start, "stop": stop}


def _outputs(results):
    """Every table and fit of a run (csv, parquet, json), by path; logs and benchmarks excluded."""
    skip = {"logs", "benchmarks", ".numba"}
    return {p.relative_to(results).as_posix(): p for p in results.rglob("*")
            if p.is_file() and p.suffix in (".csv", ".parquet", ".json") and not skip & set(p.relative_to(results).parts)}


def _threads(output, rule):
    """The threads Snakemake printed for each job of ``rule`` (1 when it prints none)."""
    found = []
    for block in re.split(r"\n(?=\s*\[\w{3} \w{3} )", output):  # a job block starts with its timestamp
        m = re.search(rf"^\s*(?:local)?rule {rule}:$", block, re.M)
        if m:
            t = re.search(r"^\s*threads: (\d+)$", block, re.M)
            found.append(int(t.group(1)) if t else 1)
    return found


def test_slurm_end_to_end(cluster, tmp_path_factory):
    """Both runs, then every check (one test: see the module docstring)."""
    r = runs(cluster, tmp_path_factory)
    check_second_start_kept_the_cluster(r)
    check_slurm_equals_local(r)
    check_jobs_went_through_slurm_grouped(r)
    check_every_rule_logged(r)


def check_second_start_kept_the_cluster(runs):
    s = runs["second_start"]
    if s is None:
        return  # not our cluster: nothing to restart
    assert s["checked"], "no SLURM job was seen running"
    assert s["start"].returncode == 0 and "already up" in s["start"].stdout, s["start"].stdout + s["start"].stderr
    assert s["stop"].returncode == 0 and "left running" in s["stop"].stdout, s["stop"].stdout + s["stop"].stderr
    assert s["before"] and s["after"] == s["before"], (s["before"], s["after"])


def check_slurm_equals_local(runs):
    a = _outputs(runs["slurm"][0] / "results")
    b = _outputs(runs["local"][0] / "results")
    assert a.keys() == b.keys()
    for must in ("tiny/points.parquet", "tiny/points.csv", "tiny/thresholds.parquet", "closures.csv",
                 "closure_metrics.csv", "paper_comparison.csv", "section6/grid.parquet", "tiny/chunks/0.parquet"):
        assert must in a, must
    differ = [k for k in sorted(a) if a[k].read_bytes() != b[k].read_bytes()]
    # Not byte-identical (e.g. parquet metadata of another pyarrow): then the values must be.
    for k in differ:
        if k.endswith(".parquet"):
            pd.testing.assert_frame_equal(pd.read_parquet(a[k]), pd.read_parquet(b[k]), check_exact=True, obj=k)
        elif k.endswith(".json") and k.startswith("scenes/"):
            assert _without_timing(json.loads(a[k].read_text())) == _without_timing(json.loads(b[k].read_text())), k
        elif k.endswith(".csv"):
            drop = [c for c in pd.read_csv(a[k], nrows=0).columns if TIMING_COLUMN.search(c)]
            pd.testing.assert_frame_equal(pd.read_csv(a[k]).drop(columns=drop), pd.read_csv(b[k]).drop(columns=drop),
                                          check_exact=True, obj=k)
        else:
            pytest.fail(f"{k} differs between the SLURM and the local run")
    print(f"\n{len(a)} outputs compared, {len(a) - len(differ)} byte-identical, {len(differ)} equal in value")


def check_jobs_went_through_slurm_grouped(runs):
    """Every rule ran on the cluster, and grouping turned the Snakemake jobs into 4 SLURM jobs
    (prep, sim, post, scenes)."""
    wd, out = runs["slurm"]
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+) \(log: ([^)]+)\)", out)
    # SLURM's own output of each job, under slurm-logdir, one directory per group or rule
    dirs = [Path(log).parent.name for _, log in submitted]
    assert len(submitted) == 4 and all(d.startswith("group_") for d in dirs), dirs
    for rule in RULES:  # long group names are truncated in the log directory: look in the output too
        assert any(rule in d for d in dirs) or re.search(rf"^\s*(?:local)?rule {rule}:$", out, re.M), (rule, dirs)
    for _, log in submitted:  # kept by slurm-keep-successful-logs
        assert Path(log).is_file() and Path(log).stat().st_size > 0, log
    # the simulations ran with the profile's set-threads (2), the local run with the rule's 1
    assert set(_threads(out, "simulate_chunk")) == {2}
    assert set(_threads(runs["local"][1], "simulate_chunk")) == {1}


def check_every_rule_logged(runs):
    """A log file per rule and job (log: on every rule) in both runs, written by the jobs."""
    for name in ("slurm", "local"):
        logs = runs[name][0] / "results" / "logs"
        for rel in ("warm_numba.log", "design/tiny.log", "simulate/tiny/0.log", "combine/tiny.log",
                    "thresholds/tiny.log", "fit/tiny/jc_power.log", "parity/tiny.log", "closure_tables.log",
                    "paper_comparison.log", "section6_grid.log", "section6_figures.log"):
            assert (logs / rel).is_file(), f"{name}: {rel}"
        assert "simulated" in (logs / "simulate/tiny/0.log").read_text()
        assert len(list((logs / "simulate/tiny").glob("*.log"))) == len(list((logs.parent / "tiny/chunks").glob("*.parquet")))
