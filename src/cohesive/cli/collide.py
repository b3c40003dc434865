"""``cohesive collide``: one collision, or a batch table (``--from IN --out OUT``).

One collision from effective properties (``--R-eff --m-eff --E-eff``) or from
particle properties (``--r1 [--r2 | --wall] --rho --E --nu``); a batch from a
CSV or Parquet table with columns R_eff, m_eff, E_eff, gamma, A, v0
(:mod:`cohesive.cli.tables`).  Every error names the flag as typed.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from cohesive.cli import EXIT_FAILED, EXIT_OK, exit_codes_text
from cohesive.physics.validation import InputError, check_finite, check_nonnegative, check_poisson, check_positive

OUT_KEYS = ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "stuck", "status")
UNITS = {"J_c": "kg m/s", "J_c_comp": "kg m/s", "J_c_rec": "kg m/s", "e": "-", "e_m": "-", "t_col": "s",
         "a_max": "m", "delta_max": "m"}
#: attribute -> (flag as typed, check); every given value is checked under its flag's name
FLAGS = {
    "R_eff": ("--R-eff", check_positive), "m_eff": ("--m-eff", check_positive), "E_eff": ("--E-eff", check_positive),
    "r1": ("--r1", check_positive), "r2": ("--r2", check_positive), "rho": ("--rho", check_positive),
    "E": ("--E", check_positive), "nu": ("--nu", check_poisson), "gamma": ("--gamma", check_nonnegative),
    "A": ("--A", check_nonnegative), "v0": ("--v0", check_positive), "rtol": ("--rtol", check_positive),
    "steps_per_hertz_time": ("--steps-per-hertz-time", check_positive), "threads": ("--threads", check_positive),
}
#: the only method each knob applies to
KNOB_METHOD = {"rtol": "default", "steps_per_hertz_time": "rk4"}

METHOD_HELP = ("default: adaptive DOP853 in the regularised variable with events inside the step and a Radau IIA "
               "continuation for heavy damping (recommended; accuracy knob --rtol, default 1e-10); "
               "rk4: classical RK4 in time, --steps-per-hertz-time N (default 1000), conditionally stable; "
               "paper: the paper's fixed step dt = t_est/10^4 (Eq. 29), ~2000x slower, a reference. "
               "(default: %(default)s)")
DISSIPATION_HELP = ("viscoelastic dissipation term: consistent = (3/2) sqrt(16 pi gamma E* a) with the per-surface "
                    "gamma of Eqs. 21-23; paper = the literal Eq. 25, sqrt(2) smaller (docs/integrator.md, "
                    "section 7). (default: %(default)s)")
BREAK_HELP = ("where the contact breaks on separation: pull-off = at the minimum of the elastic force (Eq. 30, as in "
              "LAMMPS); stable-branch-end = at the end of the stable JKR branch (minimum overlap). "
              "(default: %(default)s)")


def add_parser(sub) -> argparse.ArgumentParser:
    """Register ``collide`` on the subparsers ``sub``."""
    c = sub.add_parser(
        "collide", help="integrate one collision or a batch table",
        description="Soft-sphere JKR collision with viscoelastic damping. SI units throughout. Prints the outputs "
                    f"({', '.join(OUT_KEYS)}) or writes them as columns of the batch table.",
        epilog=exit_codes_text() + ". Docs: docs/integrator.md, docs/contracts.md.",
    )
    eff = c.add_argument_group("effective properties")
    eff.add_argument("--R-eff", type=float, help="effective radius R* [m]")
    eff.add_argument("--m-eff", type=float, help="effective mass m* [kg]")
    eff.add_argument("--E-eff", type=float, help="effective modulus E* [Pa]")
    par = c.add_argument_group("particle properties (instead of the effective ones)")
    par.add_argument("--r1", type=float, help="radius of particle 1 [m]")
    par.add_argument("--r2", type=float, help="radius of particle 2 [m] (default: r1)")
    par.add_argument("--wall", action="store_true", help="particle 1 hits a flat wall of the same material")
    par.add_argument("--rho", type=float, help="density [kg/m^3]")
    par.add_argument("--E", type=float, help="Young's modulus [Pa]")
    par.add_argument("--nu", type=float, help="Poisson ratio [-], 0 <= nu < 0.5")
    c.add_argument("--gamma", type=float, help="surface energy per surface [J/m^2]")
    c.add_argument("--A", type=float, help="viscoelastic dissipation constant [s]")
    c.add_argument("--v0", type=float, help="normal approach speed [m/s]")
    opt = c.add_argument_group("integrator")
    opt.add_argument("--method", default="default", choices=["default", "rk4", "paper"], help=METHOD_HELP)
    opt.add_argument("--dissipation", default="consistent", choices=["consistent", "paper"], help=DISSIPATION_HELP)
    opt.add_argument("--break", dest="break_point", default="pull-off", choices=["pull-off", "stable-branch-end"],
                     help=BREAK_HELP)
    opt.add_argument("--rtol", type=float, default=None, help="relative tolerance (--method default only)")
    opt.add_argument("--steps-per-hertz-time", type=float, default=None, help="RK4 steps per Hertz time (--method rk4 only)")
    io = c.add_argument_group("output and batch")
    io.add_argument("--json", action="store_true", help="print one JSON object (strict JSON: inf/nan as strings)")
    io.add_argument("--from", dest="infile", metavar="IN",
                    help="batch table (.parquet/.pq: Parquet, else CSV; '-': stdin, CSV or Parquet) with columns "
                         "R_eff, m_eff, E_eff, gamma, A, v0; other columns are carried through")
    io.add_argument("--out", metavar="OUT", help="batch output (.parquet/.pq: Parquet, else CSV; '-': CSV on stdout); "
                                                 "required with --from; written atomically")
    io.add_argument("--threads", type=int, default=None, help="numba threads for a batch")
    io.add_argument("--map", dest="cmap", metavar="PATH", help="take the outputs from a collision map file "
                    "(docs/collision_map.md; points outside its domain fall back to the integrator)")
    c.set_defaults(func=run)
    return c


def check_flags(a) -> None:
    """Every given numeric flag in range, the knobs only with their method; messages name the flag."""
    for attr, (flag, check) in FLAGS.items():
        v = getattr(a, attr, None)
        if v is not None:
            check_finite(flag, v)
            check(flag, v)
    for attr, method in KNOB_METHOD.items():
        if getattr(a, attr) is not None and a.method != method:
            flag = FLAGS[attr][0]
            raise InputError(f"{flag} applies only to --method {method}, not --method {a.method}")


def pair_from_args(a) -> tuple:
    """(R*, m*, E*) [m, kg, Pa] from the effective or the particle flags."""
    from cohesive.physics.properties import Particle, Wall, pair_properties

    eff = (a.R_eff, a.m_eff, a.E_eff)
    part = (a.r1, a.rho, a.E, a.nu)
    if any(v is not None for v in eff):
        if any(v is not None for v in part) or a.r2 is not None or a.wall:
            raise InputError("give either --R-eff/--m-eff/--E-eff or particle flags --r1/--rho/--E/--nu, not both")
        missing = [n for n, v in zip(("--R-eff", "--m-eff", "--E-eff"), eff) if v is None]
        if missing:
            raise InputError(f"missing {', '.join(missing)}")
        return eff
    missing = [n for n, v in zip(("--r1", "--rho", "--E", "--nu"), part) if v is None]
    if missing:
        raise InputError(f"missing {', '.join(missing)} (or give --R-eff --m-eff --E-eff)")
    p1 = Particle(a.r1, a.rho, a.E, a.nu)
    if a.wall:
        if a.r2 is not None:
            raise InputError("--wall and --r2 exclude each other")
        p2 = Wall(a.E, a.nu)
    else:
        p2 = Particle(a.r2 if a.r2 is not None else a.r1, a.rho, a.E, a.nu)
    pp = pair_properties(p1, p2)
    return pp.R_eff, pp.m_eff, pp.E_eff


def json_value(v):
    """Strict JSON has no inf/nan: write them as the strings "inf", "-inf", "nan"."""
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return v


def _options(a) -> dict:
    return dict(method=a.method, dissipation=a.dissipation, break_point=a.break_point, rtol=a.rtol,
                steps_per_hertz_time=a.steps_per_hertz_time)


def single(a) -> int:
    """One collision; prints text or JSON."""
    from cohesive.integrator import collide

    R, m, E = pair_from_args(a)
    missing = [n for n, v in (("--gamma", a.gamma), ("--A", a.A), ("--v0", a.v0)) if v is None]
    if missing:
        raise InputError(f"missing {', '.join(missing)}")
    if a.cmap:
        out = load_map(a).evaluate(R, m, E, a.gamma, a.A, a.v0)
        r = {k: (bool(v[0]) if v.dtype == bool else (int(v[0]) if k == "status" else float(v[0]))) for k, v in out.items()}
        source = "the integrator (outside the map's domain)" if r["fallback"] else f"the collision map {a.cmap}"
        return report(a, R, m, E, r, OUT_KEYS + ("J_eff", "fallback"), f"from {source}", f"from {source}")
    r = collide(R, m, E, a.gamma, a.A, a.v0, **_options(a))
    return report(a, R, m, E, r.as_dict(), OUT_KEYS, r.message,
                  f"{r.message}; {r.n_steps} steps, {r.n_eval} force evaluations")


def report(a, R, m, E, r: dict, keys, message, detail) -> int:
    """Print one collision's outputs ``r`` (JSON with ``keys``, or text); exit code from its status."""
    if a.json:
        obj = {k: json_value(r[k]) for k in keys}
        obj["message"] = message
        print(json.dumps(obj, allow_nan=False))
    else:
        print(f"collision R*={R:.6g} m, m*={m:.6g} kg, E*={E:.6g} Pa, gamma={a.gamma:g} J/m^2, A={a.A:g} s, v0={a.v0:g} m/s")
        for k in OUT_KEYS[:8]:
            print(f"  {k:<10s} = {r[k]:.10g} [{UNITS[k]}]")
        print(f"  stuck      = {str(r['stuck']).lower()}")
        print(f"  status     = {r['status']} ({detail})")
    return EXIT_OK if r["status"] >= 0 else EXIT_FAILED


def load_map(a):
    """The collision map of ``--map``, checked against --dissipation/--break."""
    from cohesive.collision_map import CollisionMap, MapFileError

    try:
        cm = CollisionMap.load(a.cmap)
    except MapFileError as err:
        raise InputError(str(err)) from None
    if (a.dissipation, a.break_point) != (cm.dissipation, cm.break_point):
        raise InputError(f"--map {a.cmap} is for dissipation {cm.dissipation!r}, break {cm.break_point!r}; "
                         f"got --dissipation {a.dissipation!r} --break {a.break_point!r}")
    return cm


def batch(a) -> int:
    """A table of collisions: read and validate (vectorised), integrate, write."""
    from cohesive.cli import tables
    from cohesive.integrator import collide_batch

    if not a.out:
        raise InputError("--from needs --out OUT (a .csv or .parquet file, or '-' for stdout)")
    for attr in ("R_eff", "m_eff", "E_eff", "r1", "r2", "rho", "E", "nu", "gamma", "A", "v0"):
        if getattr(a, attr) is not None:
            raise InputError(f"{FLAGS[attr][0]} cannot be combined with --from (the table gives the inputs)")
    if a.wall or a.json:
        raise InputError(f"{'--wall' if a.wall else '--json'} cannot be combined with --from")
    tables.check_out(a.out)
    if not a.cmap and not tables.is_parquet(a.out):
        return _batch_csv(a)
    table, v = tables.read(a.infile, tables.REQUIRED)
    if a.cmap:
        cm = load_map(a)
        res = cm.evaluate(*(v[c] for c in tables.REQUIRED), threads=a.threads)
        print(f"collision map {a.cmap}: {cm.n_fallback} of {table.num_rows} rows outside its domain (integrator)",
              file=sys.stderr)
    else:
        res = collide_batch(*(v[c] for c in tables.REQUIRED), **_options(a), threads=a.threads,
                            progress=sys.stderr.isatty())
    if tables.is_parquet(a.out):  # typed numbers in Parquet (a CSV input carries its cells as text)
        table = tables.with_columns(table, v)
    tables.write(tables.with_columns(table, {k: res[k] for k in OUT_KEYS}), a.out)
    return _summary(a, table.num_rows, res)


#: rows of a CSV batch's blocks (:func:`cohesive.cli.stream.block_size`): the first, the largest, and the
#: final block's.  Block k is written while block k + 1 is integrated; the first starts as soon as its rows are
#: read, and the final one, written after the integration has ended, is short.
FIRST_ROWS, BLOCK_ROWS, LAST_ROWS = 1024, 16384, 2048


def _batch_csv(a) -> int:
    """A batch with CSV output: read, integrate and write overlapping (:mod:`cohesive.cli.stream`).

    The reader, the integrator (numba's parallel batch kernel) and pyarrow's
    CSV writer all run without the GIL, so on a machine with a free core the
    reading and writing cost no wall time but that of the first chunk and
    the last block.
    """
    from cohesive.cli import stream, tables
    from cohesive.integrator import collide_batch

    rows = stream.Rows(a.infile, tables.REQUIRED, first=FIRST_ROWS)
    parts = []
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=rows.total(), unit="collision", disable=None)

    def blocks():
        # the next block's rows are fetched before this block goes to the writer: once the writer thread
        # wakes up, the caller goes straight into the integrator (no waiting for the GIL in between)
        try:
            it = rows.blocks(FIRST_ROWS, BLOCK_ROWS, LAST_ROWS)
            block = next(it, None)
            while block is not None:
                _, table, v = block
                res = collide_batch(*(v[c] for c in tables.REQUIRED), **_options(a), threads=a.threads)
                parts.append(res)
                if bar is not None:
                    bar.total = rows.total()
                    bar.update(len(res["status"]))
                out = tables.with_columns(table, {k: res[k] for k in OUT_KEYS})
                block = next(it, None)
                yield out
        finally:
            rows.close()

    names = rows.names + [k for k in OUT_KEYS if k not in rows.names]
    try:
        tables.write_csv_blocks(a.out, names, blocks(), rows.quoted)
    finally:
        if bar is not None:
            bar.close()
    res = {k: np.concatenate([p[k] for p in parts]) if parts else np.zeros(0) for k in ("status", "stuck")}
    return _summary(a, sum(len(p["status"]) for p in parts), res)


def _summary(a, n: int, res) -> int:
    """The closing line on stderr; the exit code from the statuses."""
    n_bad = int((res["status"] < 0).sum())
    where = "stdout" if a.out == "-" else a.out
    print(f"{n} collisions -> {where} ({int(res['stuck'].sum())} stuck, {n_bad} failed)", file=sys.stderr)
    return EXIT_OK if n_bad == 0 else EXIT_FAILED


def run(a) -> int:
    """``cohesive collide``."""
    check_flags(a)
    return batch(a) if a.infile else single(a)
