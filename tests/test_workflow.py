"""End to end: config/test.yaml through Snakemake in temporary directories.

Runs the workflow (from a copy of the checkout, so that its sources can be
edited) with --cores 2 and --cores 1 (identical tables), then deletes one
chunk and checks that only that chunk (and what depends on it) is scheduled
again; edits one closure and checks that only it is refitted; edits every
library module and checks that each edit reruns every rule whose script
imports it, and only those.
"""
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "test.yaml"
OUTPUT_KEYS = ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "stuck", "status",
               "n_steps", "n_eval")

pytestmark = pytest.mark.slow


def snakemake(workdir, *args, configfile=CONFIG, root=ROOT):
    env = dict(os.environ, PYTHONPATH=str(root / "src"))
    cmd = [sys.executable, "-m", "snakemake", "-s", str(root / "Snakefile"), "-d", str(workdir),
           "--configfile", str(configfile), *args]
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1800)  # a loaded 2-core CI host
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r.stdout + r.stderr


def scheduled(dry_run_output):
    """{rule: count} from the job-stats table of a dry run."""
    jobs = {}
    block = dry_run_output.split("Job stats:")[-1] if "Job stats:" in dry_run_output else ""
    for line in block.splitlines():
        m = re.match(r"^(\w+)\s+(\d+)\s*$", line.strip())
        if m and m.group(1) != "total":
            jobs[m.group(1)] = int(m.group(2))
    return jobs


def copy_checkout(dest):
    ignore = shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc")
    for d in ("src", "workflow", "config", "profiles"):
        shutil.copytree(ROOT / d, dest / d, ignore=ignore)
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    return dest


def test_workflow_end_to_end(tmp_path):
    """One test (not several sharing a fixture): under pytest-xdist a shared module fixture
    would run the whole workflow once per worker."""
    repo = copy_checkout(tmp_path / "repo")
    a, b = tmp_path / "j2", tmp_path / "j1"
    a.mkdir()
    b.mkdir()
    snakemake(a, "--cores", "2", root=repo)
    snakemake(b, "--cores", "1", root=repo)
    check_tables(a)
    check_j1_equals_j2(a, b)
    check_yaml_round_trip_is_not_an_edit(a, tmp_path, repo)
    check_editing_one_closure_refits_only_it(a, tmp_path, repo)
    check_resume_recomputes_only_the_missing_chunk(a, tmp_path, repo)
    check_every_module_edit_reruns_its_importers(a, repo)
    check_tables_edit_reruns_only_the_tables(a, repo)
    check_integrator_edit_reruns_simulations(a, repo)


def check_tables(wd):
    cfg = yaml.safe_load(open(CONFIG))
    pts = pd.read_parquet(wd / "results/tiny/points.parquet")
    csv = pd.read_csv(wd / "results/tiny/points.csv")
    n = cfg["studies"]["tiny"]["impulse"]["size"] + cfg["studies"]["tiny"]["restitution"]["size"]
    assert len(pts) == len(csv) == n and list(pts["point"]) == list(range(n))
    for col in OUTPUT_KEYS + ("Pi1", "Pi2", "Pi3", "X", "Y", "g", "beta", "R_eff", "m_eff", "E_eff", "gamma", "A",
                              "v0", "design", "chunk", "ok", "J_eff", "status_message"):
        assert col in pts.columns, col
    assert pts["ok"].all()
    assert (pts.loc[pts.design == "restitution", "J_c"] == 0).all()
    imp = pts[(pts.design == "impulse") & (pts.status == 0)]
    assert (imp["J_c"] > 0).all() and ((imp["e"] > 0) & (imp["e"] <= imp["e_m"] + 1e-9)).all()

    params = pd.read_csv(wd / "results/closures.csv")
    assert list(params.columns[:7]) == ["study", "closure", "target", "form", "parameter", "value", "stderr"]
    assert set(params["closure"]) == set(cfg["closures"])
    c1 = params[(params.closure == "em_series") & (params.parameter == "C1")]["value"].item()
    assert abs(c1 - 1.15345) < 0.05
    met = pd.read_csv(wd / "results/closure_metrics.csv")
    for col in ("study", "closure", "n", "r2", "rms_rel", "max_rel", "cv_rms_rel", "Pi1_min", "Pi1_max"):
        assert col in met.columns, col
    assert (met["n"] >= 3).all() and (met["rms_rel"] < 0.5).all() and (met["rms_rel"] <= met["max_rel"]).all()
    paper = pd.read_csv(wd / "results/paper_comparison.csv")
    assert {"eq34_reading_A", "eq34_reading_B", "eq37_printed", "jc_power"} <= set(paper["closure"])
    assert paper["supported_eq34_reading"].isin(["A", "B"]).all()
    for fig in ("fig3", "fig4", "fig5"):
        assert (wd / f"results/figures/{fig}.png").stat().st_size > 10000
        f = pd.read_csv(wd / f"results/figures/{fig}.csv")
        assert set(f["A"]) == {1e-4, 1e-5} and f["gamma"].min() == 0.0 and f["gamma"].max() == 1.0
    for c in cfg["closures"]:
        assert (wd / f"results/figures/parity/tiny/{c}.png").exists()
        assert (wd / f"results/closures/tiny/{c}.json").exists()
    for d in ("logs", "benchmarks"):
        assert any((wd / "results" / d).rglob("*"))
    assert not list((wd / "results").rglob(".tmp-*"))
    check_every_json_is_strict(wd)
    logs = sorted((wd / "results" / "logs").rglob("*.log"))
    assert logs and not [p.name for p in logs if "overlapping tick labels" in p.read_text()]  # style.save_figure


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")


def check_every_json_is_strict(wd):
    """Every JSON file the pipeline writes parses with a strict (RFC 8259) parser: no NaN/Infinity."""
    files = sorted((wd / "results").rglob("*.json"))
    assert any("closures" in p.parts for p in files) and any("scenes" in p.parts for p in files), files
    for p in files:
        json.loads(p.read_text(), parse_constant=_reject_constant)
    d = json.loads((wd / "results/closures/tiny/jc_gbeta.json").read_text())
    assert {"formula", "definitions", "validity", "options", "cohesive_version"} <= set(d)
    assert {"g", "beta", "delta_H", "R_eff", "v0"} <= set(d["definitions"])
    assert d["options"]["dissipation"] in ("consistent", "paper") and d["options"]["break_point"]


def check_j1_equals_j2(a, b):
    for t in ("tiny/points.parquet", "tiny/thresholds.parquet", "section6/grid.parquet"):
        pd.testing.assert_frame_equal(pd.read_parquet(a / "results" / t), pd.read_parquet(b / "results" / t))
    for t in ("closures.csv", "closure_metrics.csv", "paper_comparison.csv", "tradeoffs/extremes.csv",
              "tradeoffs/learning_curve.csv"):
        pd.testing.assert_frame_equal(pd.read_csv(a / "results" / t), pd.read_csv(b / "results" / t))
    # the integrator trade-off: identical but for its wall-clock column
    t = "tradeoffs/integrator.csv"
    pd.testing.assert_frame_equal(pd.read_csv(a / "results" / t).drop(columns="us_per_collision"),
                                  pd.read_csv(b / "results" / t).drop(columns="us_per_collision"))


def check_resume_recomputes_only_the_missing_chunk(complete, tmp_path, repo):
    """As after an interruption before the combine step: one chunk and the combined table missing."""
    wd = tmp_path / "copy"
    shutil.copytree(complete, wd, symlinks=True)  # copy2 keeps mtimes
    assert "Nothing to be done" in snakemake(wd, "--cores", "2", "-n", root=repo)
    chunks = sorted((wd / "results/tiny/chunks").glob("*.parquet"))
    assert len(chunks) >= 3
    before = {p.name: p.stat().st_mtime_ns for p in chunks}
    chunks[1].unlink()
    (wd / "results/tiny/points.parquet").unlink()
    jobs = scheduled(snakemake(wd, "--cores", "2", "-n", root=repo))
    assert jobs.get("simulate_chunk") == 1 and "design" not in jobs and "warm_numba" not in jobs, jobs
    snakemake(wd, "--cores", "2", "results/tiny/points.parquet", root=repo)  # the chunks' consumer is enough
    after = {p.name: p.stat().st_mtime_ns for p in (wd / "results/tiny/chunks").glob("*.parquet")}
    changed = [k for k in after if after[k] != before.get(k)]
    assert changed == [chunks[1].name]


def check_yaml_round_trip_is_not_an_edit(wd, tmp_path, repo):
    p = tmp_path / "same.yaml"
    p.write_text(yaml.safe_dump(yaml.safe_load(open(CONFIG))))  # sorts the keys
    assert "Nothing to be done" in snakemake(wd, "--cores", "2", "-n", configfile=p, root=repo)


def check_editing_one_closure_refits_only_it(wd, tmp_path, repo):
    cfg = yaml.safe_load(open(CONFIG))
    cfg["closures"]["jc_power"]["bootstrap"] = 7
    p = tmp_path / "edited.yaml"
    p.write_text(yaml.safe_dump(cfg))
    out = snakemake(wd, "--cores", "2", "-n", configfile=p, root=repo)
    jobs = scheduled(out)
    assert jobs.get("fit_closure") == 1 and "simulate_chunk" not in jobs and "design" not in jobs, jobs
    assert "closure=jc_power" in out
    # exactly the scenes that use it rerun: jc_power feeds only the `refit` provider (issue 16)
    runs = scheduled_wildcards(out)  # one job per provider runs all its gammas
    assert runs["scene_clouds_run"] == {"provider=refit"}, runs
    assert runs["scene_channel_run"] == {"provider=refit"}, runs
    assert "scene_sensitivity_run" not in runs and "scene_channel_flow" not in runs, runs
    assert jobs.get("scene_pair") == 1  # one job runs every provider of the pair scene


def _job_blocks(dry_run_output):
    """(rule, text) of each job block of a dry run (rules and local rules)."""
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", dry_run_output):
        m = re.match(r"(?:local)?rule (\w+):", block)
        if m:
            yield m.group(1), block


def scheduled_wildcards(dry_run_output):
    """{rule: set of wildcard strings} of the jobs of a dry run."""
    out = {}
    for rule, block in _job_blocks(dry_run_output):
        w = re.search(r"^\s*wildcards: (.*)$", block, re.M)
        out.setdefault(rule, set()).add(w.group(1).strip() if w else "")
    return out


def rule_scripts(repo):
    """{rule: script name} of every rule that runs a script, read from the rule files."""
    out = {}
    for smk in (repo / "workflow" / "rules").glob("*.smk"):
        for rule, script in re.findall(r"rule (\w+):.*?script:\s*\"\.\./scripts/(\w+\.py)\"", smk.read_text(), re.S):
            out[rule] = script
    return out


def _library_modules(files):
    return {".".join(Path(f.split("src/", 1)[1]).with_suffix("").parts).removesuffix(".__init__")
            for f in files if "src/cohesive/" in f}


def job_library_files(dry_run_output):
    """{rule: (library modules among the job inputs, those named in "Updated input files")}, per job block."""
    found = {}
    for rule, block in _job_blocks(dry_run_output):
        inputs = re.search(r"^\s*input: (.*)$", block, re.M)
        reason = re.search(r"^\s*reason: (.*)$", block, re.M)
        upd = re.search(r"Updated input files: ([^;]*)", reason.group(1)) if reason else None
        ins = _library_modules(inputs.group(1).split(", ")) if inputs else set()
        found.setdefault(rule, []).append((ins, _library_modules(upd.group(1).split(", ")) if upd else None))
    return found


def check_every_module_edit_reruns_its_importers(wd, repo):
    """Every job's inputs hold exactly the library modules its script imports (import graph), so an
    edit of any module reruns every rule whose script imports it and no other; editing every module
    at once schedules every rule and, where a job is not already scheduled by an upstream job (which
    masks its own reason), "Updated input files" names exactly those modules; restoring the content
    reruns nothing (checksums)."""
    from cohesive.study import codedeps

    scripts = rule_scripts(repo)
    assert len(scripts) >= 20, scripts
    expected = {rule: set(codedeps.script_modules(repo / "workflow" / "scripts" / s, repo / "src"))
                for rule, s in scripts.items()}
    listed = job_library_files(snakemake(wd, "--cores", "2", "-n", "--forceall", root=repo))
    for rule, mods in expected.items():
        assert listed.get(rule), rule
        for ins, _ in listed[rule]:
            assert ins == mods, (rule, sorted(mods ^ ins))
    modules = sorted((repo / "src" / "cohesive").rglob("*.py"))
    original = {p: p.read_bytes() for p in modules}
    try:
        for p in modules:
            p.write_bytes(original[p] + b"\n# edited\n")
        out = snakemake(wd, "--cores", "2", "-n", root=repo)
    finally:
        for p in modules:
            p.write_bytes(original[p])
    assert expected.keys() <= scheduled(out).keys(), sorted(expected.keys() - scheduled(out).keys())
    unmasked = {rule for rule, jobs in job_library_files(out).items() for _, upd in jobs if upd is not None}
    assert {"design", "warm_numba"} <= unmasked, unmasked
    for rule in unmasked & expected.keys():
        # a job of the rule whose own reason is masked by an upstream job (e.g. a scene run fed by a
        # refitted closure) has upd None; every job that states its reason must name exactly its modules
        for _, upd in job_library_files(out)[rule]:
            assert upd is None or upd == expected[rule], (rule, sorted(expected[rule] ^ upd))
    # by hand: the cases of issue 11 item 1
    importers = {m: {r for r, mods in expected.items() if m in mods} for m in {m for v in expected.values() for m in v}}
    assert {"paper_comparison", "closure_tables"} <= importers["cohesive.study.tables"]
    assert {"design", "simulate_chunk", "thresholds", "section6_grid", "fit_closure"} <= importers["cohesive.physics.scaling"]
    assert {"simulate_chunk", "scene_pair", "tradeoff_integrator"} <= importers["cohesive.physics.hertz"]
    assert {"tradeoff_integrator", "tradeoff_extremes"} <= importers["cohesive.study.tradeoffs_integrator"]
    assert {"tradeoff_integrator", "tradeoff_extremes"} <= importers["cohesive.study.performance"]
    assert "simulate_chunk" not in importers["cohesive.closures.forms"]
    assert "Nothing to be done" in snakemake(wd, "--cores", "2", "-n", root=repo)


def check_tables_edit_reruns_only_the_tables(wd, repo):
    """One real edit (issue 11 item 1: editing tables.py did not rerun paper_comparison/closure_tables)."""
    tables = repo / "src" / "cohesive" / "study" / "tables.py"
    text = tables.read_text()
    tables.write_text(text + "\n# edited\n")
    try:
        jobs = scheduled(snakemake(wd, "--cores", "2", "-n", root=repo))
    finally:
        tables.write_text(text)
    assert jobs.get("paper_comparison") == 1 and jobs.get("closure_tables") == 1, jobs
    assert not {"simulate_chunk", "fit_closure", "design", "section6_grid", "tradeoff_integrator"} & jobs.keys(), jobs


def check_integrator_edit_reruns_simulations(wd, repo):
    """Editing the integrator reruns the simulations (the repo copy is left edited: run last)."""
    assert "Nothing to be done" in snakemake(wd, "--cores", "2", "-n", root=repo)
    kernels = repo / "src" / "cohesive" / "integrator" / "kernels.py"
    kernels.write_text(kernels.read_text() + "\n# edited\n")
    jobs = scheduled(snakemake(wd, "--cores", "2", "-n", root=repo))
    assert jobs.get("simulate_chunk") == 3 and jobs.get("warm_numba") == 1, jobs
