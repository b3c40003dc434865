"""Library side of the Snakemake workflow: config checks, chunks, hashes, atomic io, logging.

Workflow scripts (``workflow/scripts/*.py``) only map the ``snakemake``
object onto these functions.  All files are written atomically
(:func:`atomic_write`): a temp file in the target directory is renamed over
the target, so an interrupted job never leaves a complete-looking partial file.
"""
from __future__ import annotations

import hashlib
import logging
import math
from pathlib import Path

import pandas as pd

from cohesive.closures.spec import ClosureConfigError, ClosureSpec
from cohesive.study.chunks import ROW_GROUP_ROWS
from cohesive.study.designs import DesignError, Study
from cohesive.study.jobs import atomic_write, set_threads, setup_logging, write_text  # noqa: F401 (re-exported)

log = logging.getLogger(__name__)
DIM = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
#: integrator options passed through from ``config['integrator']``
INTEGRATOR_OPTIONS = ("method", "dissipation", "break_point", "rtol", "steps_per_hertz_time")
#: the sources whose edits must rerun the simulations
SIMULATION_SOURCES = ("integrator*.py", "integrator/**/*.py", "physics/jkr.py", "physics/scaling.py", "physics/hertz.py", "physics/groups.py",
                      "physics/validation.py", "physics/properties.py", "study/designs.py", "study/simulation.py",
                      "study/chunks.py")


class ConfigError(ValueError):
    """A config that the JSON schema accepts but that is inconsistent; the message names the key."""


# --------------------------------------------------------------------- config
#: the workflow's config schema (in a source checkout)
SCHEMA = Path(__file__).resolve().parents[3] / "workflow" / "schemas" / "config.schema.yaml"


def validate_config(config: dict, schema=SCHEMA) -> None:
    """What the Snakefile does: JSON-schema validation, then :func:`check_config`."""
    from snakemake.utils import validate

    validate(config, str(schema))
    check_config(config)


def check_config(config: dict) -> None:
    """Checks the JSON schema cannot express (ordered ranges, form/input consistency)."""
    try:
        studies = {n: Study.from_config(n, c) for n, c in config["studies"].items()}
        specs = {n: ClosureSpec.from_config(n, c) for n, c in config.get("closures", {}).items()}
    except (DesignError, ClosureConfigError) as exc:
        raise ConfigError(str(exc)) from None
    for sname, st in studies.items():
        for cname, sp in specs.items():
            need = {"impulse": st.impulse, "restitution": st.restitution}.get(sp.points, True)
            if sp.target == "v_stick":
                need = st.impulse
            if need is None:
                raise ConfigError(f"closures.{cname} fits {sp.points!r} points but studies.{sname} has no "
                                  f"{'impulse' if sp.target == 'v_stick' else sp.points!r} block")
    if int(config["simulation"]["chunk_size"]) < 1:
        raise ConfigError("simulation.chunk_size must be >= 1")
    t = config.get("tradeoffs", {})
    for block in ("integrator", "learning_curve"):
        if block in t and t[block]["study"] not in studies:
            raise ConfigError(f"tradeoffs.{block}.study = {t[block]['study']!r} is not a study; "
                              f"allowed: {sorted(studies)}")
    for cname in t.get("learning_curve", {}).get("closures", []):
        if cname not in specs:
            raise ConfigError(f"tradeoffs.learning_curve.closures: {cname!r} is not a closure; allowed: {sorted(specs)}")
        if specs[cname].target == "v_stick":
            raise ConfigError(f"tradeoffs.learning_curve.closures: {cname!r} fits v_stick (the threshold table), "
                              "not design points; leave it out")
    sc = config.get("scenes", {})
    for block, key in (("scene_dt", "provider"), ("scene_providers", "reference")):
        name = t.get(block, {}).get(key)
        if name is not None and name not in sc.get("providers", {}):
            raise ConfigError(f"tradeoffs.{block}.{key} = {name!r} is not a scenes provider; "
                              f"allowed: {sorted(sc.get('providers', {}))}")
    f = config.get("figures", {})
    if "gamma" in f:
        lo, hi, n = f["gamma"]["min"], f["gamma"]["max"], f["gamma"]["n"]
        if not (0 <= lo < hi):
            raise ConfigError(f"figures.gamma: need 0 <= min < max, got min = {lo}, max = {hi}")
        if n < 2:
            raise ConfigError(f"figures.gamma.n = {n}; allowed: >= 2")


def canonical(obj):
    """``obj`` with every dict's keys sorted, recursively.

    Snakemake compares params by their repr, so the key order of a config
    block would otherwise count as an edit (e.g. after a YAML round trip).
    """
    if isinstance(obj, dict):
        return {k: canonical(obj[k]) for k in sorted(obj)}
    if isinstance(obj, (list, tuple)):
        return [canonical(v) for v in obj]
    return obj


def study(config: dict, name: str) -> Study:
    """The :class:`Study` named ``name``."""
    return Study.from_config(name, config["studies"][name])


def n_chunks(config: dict, name: str) -> int:
    """Number of simulation chunks of a study (known before any job runs)."""
    return math.ceil(study(config, name).n_points() / int(config["simulation"]["chunk_size"]))


def closure_table(config: dict, study_name: str, closure: str) -> str:
    """The table a closure is fitted on: the threshold table for v_stick, else the points table."""
    if config["closures"][closure]["target"] == "v_stick":
        return f"results/{study_name}/thresholds.parquet"
    return f"results/{study_name}/points.parquet"


def comparable_closures(config: dict) -> list:
    """Closure files that can stand next to the paper's Eqs. 34 and 37 (targets J_c and e_m)."""
    return [f"results/closures/{s}/{c}.json" for s in sorted(config["studies"])
            for c in sorted(config.get("closures", {})) if config["closures"][c]["target"] in ("J_c", "e_m")]


def code_hash(root, patterns=SIMULATION_SOURCES) -> str:
    """SHA-256 over the contents of the source files matching ``patterns`` under ``root``.

    Passed as a Snakemake param: content, unlike mtime, does not change on checkout.
    """
    h = hashlib.sha256()
    root = Path(root)
    files = sorted({p for pat in patterns for p in root.glob(pat) if p.is_file()})
    for p in files:
        h.update(p.relative_to(root).as_posix().encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


# ------------------------------------------------------------------------ io
def write_table(df: pd.DataFrame, path) -> None:
    """Write ``df`` as parquet or CSV (by suffix), atomically."""
    path = Path(path)
    if path.suffix == ".parquet":
        # row groups of ROW_GROUP_ROWS: a chunk job reads only the groups of its rows
        atomic_write(path, lambda t: df.to_parquet(t, index=False, row_group_size=ROW_GROUP_ROWS))
    elif path.suffix == ".csv":
        atomic_write(path, lambda t: df.to_csv(t, index=False, float_format="%.10g"))
    else:
        raise ValueError(f"unknown table format {path.suffix!r}")


def benchmark_summary(directory) -> pd.DataFrame:
    """Per-rule summary of Snakemake ``benchmark:`` files under ``directory`` (first path part = rule).

    Columns: rule, jobs, total_s, max_s, max_rss_MB (wall seconds and peak memory of the jobs).
    """
    rows = []
    for f in sorted(Path(directory).rglob("*.tsv")):
        d = pd.read_csv(f, sep="\t")
        rule = f.relative_to(directory).parts[0].removesuffix(".tsv")
        rows.append({"rule": rule, "s": float(d["s"].iloc[-1]), "rss": float(pd.to_numeric(d["max_rss"], errors="coerce").iloc[-1])})
    df = pd.DataFrame(rows, columns=["rule", "s", "rss"])
    return (df.groupby("rule").agg(jobs=("s", "size"), total_s=("s", "sum"), max_s=("s", "max"),
                                   max_rss_MB=("rss", "max"))
            .sort_values("total_s", ascending=False).round(1).reset_index())


# ------------------------------------------------------------------ chunks
def integrator_options(config: dict) -> dict:
    """Integrator keyword options from ``config['integrator']`` (unset = integrator default)."""
    opts = config.get("integrator", {})
    return {k: opts[k] for k in INTEGRATOR_OPTIONS if opts.get(k) is not None}



# --------------------------------------------------------------- thresholds
