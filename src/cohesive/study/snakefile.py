"""Library side of the Snakefile (parse time): config checks, chunk counts, rule inputs.

``workflow/rules/00_common.smk`` imports this module as ``P``.  Nothing here
runs inside a job, so editing it changes which jobs exist or what they are
given, never a job's code (:func:`code_inputs` lists that: the modules a
rule's script imports, :mod:`cohesive.study.codedeps`).
"""
from __future__ import annotations

import math
from pathlib import Path

from cohesive.closures.spec import ClosureConfigError, ClosureSpec
from cohesive.study import codedeps
from cohesive.study.designs import DesignError, Study

#: integrator options passed through from ``config['integrator']``
INTEGRATOR_OPTIONS = ("method", "dissipation", "break_point", "rtol", "steps_per_hertz_time")


class ConfigError(ValueError):
    """A config that the JSON schema accepts but that is inconsistent; the message names the key."""


# --------------------------------------------------------------------- config
#: the workflow's config schema (package data; workflow/schemas/config.schema.yaml links to it)
SCHEMA = Path(__file__).resolve().parents[1] / "schemas" / "config.schema.yaml"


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
    check_map_files(config)
    for sname in studies:
        e_m_map(config, sname)
    f = config.get("figures", {})
    if "gamma" in f:
        lo, hi, n = f["gamma"]["min"], f["gamma"]["max"], f["gamma"]["n"]
        if not (0 <= lo < hi):
            raise ConfigError(f"figures.gamma: need 0 <= min < max, got min = {lo}, max = {hi}")
        if n < 2:
            raise ConfigError(f"figures.gamma.n = {n}; allowed: >= 2")


def map_outputs(config: dict) -> list:
    """The collision-map files the pipeline builds (``collision_map.maps``)."""
    return [f"results/collision_map/{m['dissipation']}_{m['break_point']}.npz"
            for m in config.get("collision_map", {}).get("maps", [])]


def check_map_files(config: dict) -> None:
    """Every scene provider of kind map reads a map the pipeline builds or an existing file."""
    built = map_outputs(config)
    for name, spec in config.get("scenes", {}).get("providers", {}).items():
        if spec.get("kind") != "map":
            continue
        path = spec.get("file")
        if path is None:
            raise ConfigError(f"scenes.providers.{name}: kind map needs a file (one of {built})")
        if str(path) not in built and not Path(path).is_file():
            raise ConfigError(f"scenes.providers.{name}.file = {path!r}: no such file, and the pipeline builds "
                              f"only {built} (collision_map.maps)")


def e_m_map(config: dict, study_name: str, schema=SCHEMA):
    """The map a study takes e_m from (``studies.<name>.e_m_from: map``), or None (the default:
    e_m from the integrated gamma = 0 partner).  The map is the one of the integrator's
    dissipation law and break point.

    Raises
    ------
    ConfigError
        If the study asks for a map the pipeline does not build.
    """
    if config["studies"][study_name].get("e_m_from", "integrator") != "map":
        return None
    opts = integrator_settings(config, schema)
    path = f"results/collision_map/{opts['dissipation']}_{opts['break_point']}.npz"
    if path not in map_outputs(config):
        raise ConfigError(f"studies.{study_name}.e_m_from = 'map' needs {path} (the integrator's dissipation "
                          f"{opts['dissipation']!r} and break point {opts['break_point']!r}); collision_map.maps "
                          f"builds only {map_outputs(config)}")
    return path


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


def integrator_options(config: dict) -> dict:
    """Integrator keyword options from ``config['integrator']`` (unset = integrator default)."""
    opts = config.get("integrator", {})
    return {k: opts[k] for k in INTEGRATOR_OPTIONS if opts.get(k) is not None}


def integrator_settings(config: dict, schema_path) -> dict:
    """Every integrator option a run uses: the schema's defaults (``integrator.*.default`` of
    ``schema_path``, the one place they are stated) overridden by ``config['integrator']``.
    Written into each closure file as its ``options``."""
    import yaml

    with open(schema_path) as fh:
        props = yaml.safe_load(fh)["properties"]["integrator"]["properties"]
    defaults = {k: v["default"] for k, v in props.items() if "default" in v}
    return {**defaults, **integrator_options(config)}


# ------------------------------------------------------------ code inputs
def code_inputs(script, workdir=None) -> list:
    """The library source files ``script`` runs, for a rule's ``input: code=...``.

    Every ``cohesive`` module the script imports, directly or transitively
    (:func:`cohesive.study.codedeps.script_sources`): editing any of them
    makes Snakemake rerun the rule ("Updated input files"); Snakemake
    compares the content checksums it records, so a mere ``touch`` or a
    checkout that restores the content reruns nothing.  Paths are relative
    to ``workdir`` (default: the current directory, Snakemake's working
    directory at parse time), so moving a checkout together with its
    ``results/`` keeps the recorded input sets.
    """
    return codedeps.script_sources(script, relative_to=Path.cwd() if workdir is None else workdir)
