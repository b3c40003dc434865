"""Library side of the Snakemake workflow: config checks, chunked simulation, tables.

Workflow scripts (``workflow/scripts/*.py``) only map the ``snakemake``
object onto these functions.  All files are written atomically
(:func:`atomic_write`): a temp file in the target directory is renamed over
the target, so an interrupted job never leaves a complete-looking partial file.
"""
from __future__ import annotations

import hashlib
import logging
import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from .closures.spec import ClosureConfigError, ClosureSpec
from .designs import DesignError, Study, add_groups

log = logging.getLogger(__name__)
DIM = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
#: integrator options passed through from ``config['integrator']``
INTEGRATOR_OPTIONS = ("method", "dissipation", "break_point", "rtol", "steps_per_hertz_time")
#: the sources whose edits must rerun the simulations
SIMULATION_SOURCES = ("integrator*.py", "integrator/**/*.py", "jkr.py", "scaling.py", "hertz.py", "groups.py",
                      "designs.py", "pipeline.py")


class ConfigError(ValueError):
    """A config that the JSON schema accepts but that is inconsistent; the message names the key."""


# --------------------------------------------------------------------- config
#: the workflow's config schema (in a source checkout)
SCHEMA = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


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
def atomic_write(path, writer) -> None:
    """Call ``writer(tmp_path)`` and rename the result onto ``path`` (same directory)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".tmp-{path.name}-")
    os.close(fd)
    try:
        writer(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_table(df: pd.DataFrame, path) -> None:
    """Write ``df`` as parquet or CSV (by suffix), atomically."""
    path = Path(path)
    if path.suffix == ".parquet":
        atomic_write(path, lambda t: df.to_parquet(t, index=False))
    elif path.suffix == ".csv":
        atomic_write(path, lambda t: df.to_csv(t, index=False, float_format="%.10g"))
    else:
        raise ValueError(f"unknown table format {path.suffix!r}")


def setup_logging(path) -> None:
    """Log INFO and above to ``path`` (the rule's ``log:`` file)."""
    logging.basicConfig(filename=str(path), level=logging.INFO, force=True,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.captureWarnings(True)


def set_threads(threads: int) -> None:
    """numba's thread count from the rule's ``threads`` (Snakemake does not set it)."""
    import numba

    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))


# ----------------------------------------------------------------- simulate
def integrator_options(config: dict) -> dict:
    """Integrator keyword options from ``config['integrator']`` (unset = integrator default)."""
    opts = config.get("integrator", {})
    return {k: opts[k] for k in INTEGRATOR_OPTIONS if opts.get(k) is not None}


def chunk_of(design: pd.DataFrame, chunk: int, chunk_size: int) -> pd.DataFrame:
    """Rows of chunk number ``chunk`` (consecutive point ids)."""
    return design.iloc[chunk * chunk_size:(chunk + 1) * chunk_size].reset_index(drop=True)


def simulate(points: pd.DataFrame, options: dict, threads: int | None = None) -> pd.DataFrame:
    """Run every row through ``collide_batch`` (with its gamma = 0 partner for e_m).

    Returns the input table with every output of ``collide_batch`` appended
    plus ``J_eff`` = m* (e_m - e) v0 [kg m/s] and ``ok`` (status 0 or 1).
    """
    from .integrator import collide_batch

    out = collide_batch(*(points[k].to_numpy(float) for k in DIM), partner=True, threads=threads, **options)
    df = points.copy()
    for k, v in out.items():
        df[k] = np.asarray(v)
    df["J_eff"] = df["m_eff"] * (df["e_m"] - df["e"]) * df["v0"]
    df["ok"] = df["status"].isin([0, 1])
    counts = df["status"].value_counts().to_dict()
    log.info("simulated %d points; status counts %s", len(df), counts)
    if (~df["ok"]).any():
        log.warning("%d points failed (status < 0): %s", int((~df["ok"]).sum()),
                    df.loc[~df["ok"], "point"].tolist()[:20])
    return df


def combine(paths) -> pd.DataFrame:
    """Concatenate chunk tables in point order (independent of job scheduling)."""
    df = pd.concat([pd.read_parquet(p) for p in paths], ignore_index=True)
    return df.sort_values("point", kind="stable").reset_index(drop=True)


# --------------------------------------------------------------- thresholds
def sticking_thresholds(points: pd.DataFrame, options: dict, threads=None, *, bracket_factor=10.0,
                        max_expansions=12, iterations=30) -> pd.DataFrame:
    """Sticking threshold v_stick [m/s] of every row by bisection in log v0.

    For fixed (R*, m*, E*, gamma, A) a collision sticks below v_stick and
    separates above it.  Bracketing starts at the row's own v0 and expands by
    ``bracket_factor``; then ``iterations`` geometric bisection steps (relative
    precision bracket_factor^(2^-iterations)).  Step-cap failures (status -1,
    very long contacts, which occur next to the threshold) count as stuck.

    Returns the rows with ``v_stick`` and ``threshold_status`` ("bracketed",
    "never_stuck" if still separating at v0/factor^max_expansions,
    "always_stuck" likewise above) and ``status`` = 0 where bracketed (so the
    generic fit selection can use it).
    """
    from .integrator import collide_batch

    dims = [points[k].to_numpy(float) for k in ("R_eff", "m_eff", "E_eff", "gamma", "A")]

    def stuck(v):
        o = collide_batch(*dims, v, partner=False, threads=threads, **options)
        return np.asarray(o["status"]) != 0

    v0 = points["v0"].to_numpy(float)
    s0 = stuck(v0)
    lo = np.where(s0, v0, np.nan)   # a speed that sticks
    hi = np.where(s0, np.nan, v0)   # a speed that separates
    for _ in range(max_expansions):
        need_lo, need_hi = np.isnan(lo), np.isnan(hi)
        if not (need_lo.any() or need_hi.any()):
            break
        trial = np.where(need_lo, hi / bracket_factor, np.where(need_hi, lo * bracket_factor, v0))
        s = stuck(trial)
        lo = np.where(need_lo & s, trial, lo)
        hi = np.where(need_lo & ~s, trial, hi)
        hi = np.where(need_hi & ~s, trial, hi)
        lo = np.where(need_hi & s, trial, lo)
    ok = np.isfinite(lo) & np.isfinite(hi)
    for _ in range(iterations):
        mid = np.sqrt(np.where(ok, lo * hi, v0 * v0))
        s = stuck(mid)
        lo = np.where(ok & s, mid, lo)
        hi = np.where(ok & ~s, mid, hi)
    df = points.loc[:, ["point", "design", *DIM]].copy()
    df["v_stick"] = np.where(ok, np.sqrt(lo * hi), np.nan)
    df["v_stick_rel_width"] = np.where(ok, hi / lo - 1.0, np.nan)
    df["threshold_status"] = np.where(ok, "bracketed", np.where(np.isnan(lo), "never_stuck", "always_stuck"))
    df["status"] = np.where(ok, 0, -1)
    log.info("thresholds: %s", df["threshold_status"].value_counts().to_dict())
    return add_groups(df)


def warm_up(options: dict) -> dict:
    """Run two tiny collisions (gamma > 0 with partner, and a stuck one) so numba compiles and caches."""
    from .integrator import collide_batch

    out = collide_batch([0.01, 0.01], [0.01, 0.01], [1e9, 1e9], [0.1, 5.0], [1e-5, 1e-5], [0.01, 1e-4],
                        partner=True, **options)
    return {"status": [int(s) for s in out["status"]]}
