"""Command-line interface: ``cohesive collide``.

One collision from effective properties (``--R-eff --m-eff --E-eff``) or from
particle properties (``--r1 [--r2 | --wall] --rho --E --nu``), or a batch
from a CSV file (``--from IN.csv --out OUT.csv``).
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from cohesive.physics.validation import InputError

_OUT_KEYS = ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "stuck", "status")
_UNITS = {"J_c": "kg m/s", "J_c_comp": "kg m/s", "J_c_rec": "kg m/s", "e": "-", "e_m": "-", "t_col": "s",
          "a_max": "m", "delta_max": "m"}  # fmt: skip


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="cohesive", description="Cohesive impulse of adhesive particle collisions.")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser(
        "collide",
        help="integrate one collision or a CSV batch",
        description="Soft-sphere JKR collision with viscoelastic damping. SI units throughout.",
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
    par.add_argument("--nu", type=float, help="Poisson ratio [-]")
    c.add_argument("--gamma", type=float, help="surface energy per surface [J/m^2]")
    c.add_argument("--A", type=float, help="dissipation constant [s]")
    c.add_argument("--v0", type=float, help="normal approach speed [m/s]")
    c.add_argument("--method", default="default", choices=["default", "rk4", "paper"])
    c.add_argument("--dissipation", default="consistent", choices=["consistent", "paper"])
    c.add_argument("--break", dest="break_point", default="pull-off", choices=["pull-off", "stable-branch-end"])
    c.add_argument("--rtol", type=float, default=None, help="relative tolerance of the default method")
    c.add_argument("--steps-per-hertz-time", type=float, default=None, help="RK4 steps per Hertz time (rk4)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.add_argument("--from", dest="infile", metavar="IN.csv", help="batch input with columns R_eff, m_eff, E_eff, gamma, A, v0")
    c.add_argument("--out", metavar="OUT.csv", help="batch output (required with --from)")
    c.add_argument("--threads", type=int, default=None, help="numba threads for a batch")
    return p


def _pair_from_args(a):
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


def _json_value(v):
    """Strict JSON has no inf/nan: write them as the strings "inf", "-inf", "nan"."""
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return v


def _single(a) -> int:
    from cohesive.integrator import collide

    R, m, E = _pair_from_args(a)
    missing = [n for n, v in (("--gamma", a.gamma), ("--A", a.A), ("--v0", a.v0)) if v is None]
    if missing:
        raise InputError(f"missing {', '.join(missing)}")
    r = collide(R, m, E, a.gamma, a.A, a.v0, method=a.method, dissipation=a.dissipation, break_point=a.break_point,
                rtol=a.rtol, steps_per_hertz_time=a.steps_per_hertz_time)
    if a.json:
        obj = {k: _json_value(getattr(r, k)) for k in _OUT_KEYS}
        obj["message"] = r.message
        print(json.dumps(obj, allow_nan=False))
    else:
        print(f"collision R*={R:.6g} m, m*={m:.6g} kg, E*={E:.6g} Pa, gamma={a.gamma:g} J/m^2, A={a.A:g} s, v0={a.v0:g} m/s")
        for k in _OUT_KEYS[:8]:
            print(f"  {k:<10s} = {getattr(r, k):.10g} [{_UNITS[k]}]")
        print(f"  stuck      = {str(r.stuck).lower()}")
        print(f"  status     = {r.status} ({r.message}; {r.n_steps} steps, {r.n_eval} force evaluations)")
    return 0 if r.status >= 0 else 3


_REQUIRED = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
_RANGE = {"R_eff": "> 0", "m_eff": "> 0", "E_eff": "> 0", "gamma": ">= 0", "A": ">= 0", "v0": "> 0"}


def read_batch(path):
    """Read and validate a batch CSV; raise InputError naming row and column."""
    import pandas as pd

    import csv

    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (csv.Error, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot be read as CSV: {err}") from None
    if not rows:
        raise InputError(f"{path}: empty file; expected a header with {', '.join(_REQUIRED)}")
    for i, r in enumerate(rows[1:]):
        if len(r) != len(rows[0]) and any(c.strip() for c in r):
            raise InputError(f"{path}: cannot be read as CSV: row {i + 2} has {len(r)} fields, the header {len(rows[0])}")
    df = pd.read_csv(path, keep_default_na=False, dtype=str, index_col=False, skip_blank_lines=True)
    missing = [c for c in _REQUIRED if c not in df.columns]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}; required: {', '.join(_REQUIRED)}")
    values = {}
    for col in _REQUIRED:
        arr = np.empty(len(df))
        for i, cell in enumerate(df[col]):
            row = i + 2  # 1-based, after the header line
            try:
                v = float(cell)
            except ValueError:
                raise InputError(f"{path}: row {row}, column {col}: {cell!r} is not a number") from None
            ok = math.isfinite(v) and (v >= 0 if _RANGE[col] == ">= 0" else v > 0)
            if not ok:
                raise InputError(f"{path}: row {row}, column {col}: {cell!r} is out of range; allowed: {col} {_RANGE[col]} (finite)")
            arr[i] = v
        values[col] = arr
    return df, values


def _atomic_write_csv(df, path):
    from cohesive.atomic import atomic_write

    atomic_write(path, lambda tmp: df.to_csv(tmp, index=False))


def _batch(a) -> int:
    from cohesive.integrator import collide_batch

    if not a.out:
        raise InputError("--from needs --out OUT.csv")
    for flag in ("R_eff", "m_eff", "E_eff", "r1", "r2", "rho", "E", "nu", "gamma", "A", "v0"):
        if getattr(a, flag) is not None:
            raise InputError(f"--{flag.replace('_', '-')} cannot be combined with --from (the CSV gives the inputs)")
    df, v = read_batch(a.infile)
    res = collide_batch(v["R_eff"], v["m_eff"], v["E_eff"], v["gamma"], v["A"], v["v0"], method=a.method,
                        dissipation=a.dissipation, break_point=a.break_point, rtol=a.rtol,
                        steps_per_hertz_time=a.steps_per_hertz_time, threads=a.threads,
                        progress=sys.stderr.isatty())  # fmt: skip
    out = df.copy()
    for k in _OUT_KEYS:
        col = res[k]
        out[k] = np.where(col, "true", "false") if k == "stuck" else col
    _atomic_write_csv(out, a.out)
    n_bad = int(np.sum(res["status"] < 0))
    print(f"{len(out)} collisions -> {a.out} ({int(res['stuck'].sum())} stuck, {n_bad} failed)", file=sys.stderr)
    return 0 if n_bad == 0 else 3


def main(argv=None) -> int:
    """Entry point of the ``cohesive`` command."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "collide":
            return _batch(args) if args.infile else _single(args)
    except InputError as err:
        print(f"cohesive: error: {err}", file=sys.stderr)
        return 2
    return 1  # pragma: no cover


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
