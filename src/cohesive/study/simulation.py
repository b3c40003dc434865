"""Running design tables through the soft-sphere integrator.

The simulation rules rerun when this module, or anything it or their scripts
import, changes (rule inputs from the import graph, :mod:`cohesive.study.codedeps`).
Imports are lean on purpose (numpy and pyarrow at the top; pandas, the designs
and the integrator where used): :func:`simulate_chunk` runs a chunk job without pandas.
"""
from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import numpy as np
import pyarrow.parquet as pq

from cohesive.atomic import atomic_write
from cohesive.study import chunks

if TYPE_CHECKING:
    import pandas as pd

log = logging.getLogger(__name__)
DIM = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")


def point_outputs(inputs, options: dict, threads: int | None = None, progress: bool = False,
                  e_m_from=None) -> dict:
    """The simulated columns of design points, from their dimensional inputs.

    Parameters
    ----------
    inputs : mapping of str to array_like
        At least the columns :data:`DIM` (R_eff [m], m_eff [kg], E_eff [Pa],
        gamma [J/m^2], A [s], v0 [m/s]), all of one length.
    options : dict
        Integrator keyword options (``config['integrator']``).
    threads : int, optional
        numba threads of ``collide_batch``.
    progress : bool
        Show collide_batch's tqdm bar (drawn only when stderr is a terminal).
    e_m_from : cohesive.collision_map.CollisionMap, optional
        Take e_m from the map's e_m(beta) instead of integrating the gamma = 0
        partner (``collide_batch(e_m_from=...)``; docs/collision_map.md §6).

    Returns
    -------
    dict of numpy.ndarray
        Every output of ``collide_batch`` (run with its gamma = 0 partner, or
        the map, for e_m), ``J_eff`` = m* (e_m - e) v0 [kg m/s], ``ok`` (status 0 or 1) and
        ``status_message`` (the integrator's text for the status code), in
        this order.
    """
    from cohesive.integrator import collide_batch, status_message

    dims = [np.asarray(inputs[k], dtype=float) for k in DIM]
    out = {k: np.asarray(v) for k, v in collide_batch(*dims, partner=True, threads=threads, progress=progress,
                                                       e_m_from=e_m_from, **options).items()}
    status = out["status"]
    out["J_eff"] = dims[1] * (out["e_m"] - out["e"]) * dims[5]
    out["ok"] = np.isin(status, (0, 1))
    codes, inverse = np.unique(status, return_inverse=True)
    out["status_message"] = np.array([status_message(int(c)) for c in codes], dtype=object)[inverse.ravel()]
    counts = dict(zip(codes.tolist(), np.bincount(inverse.ravel()).tolist()))
    log.info("simulated %d points; status counts %s", status.size, counts)
    if not out["ok"].all():
        bad = np.flatnonzero(~out["ok"])
        points = np.asarray(inputs["point"])[bad[:20]].tolist() if "point" in inputs else bad[:20].tolist()
        log.warning("%d points failed (status < 0): %s", bad.size, points)
    return out


def simulate(points: pd.DataFrame, options: dict, threads: int | None = None, progress: bool = False) -> pd.DataFrame:
    """Run every row of a design table through ``collide_batch`` (see :func:`point_outputs`).

    Returns the input table (a pandas DataFrame) with the columns of
    :func:`point_outputs` appended.
    """
    cols = {k: points[k].to_numpy(float) for k in DIM}
    if "point" in points:
        cols["point"] = points["point"].to_numpy()
    out = point_outputs(cols, options, threads=threads, progress=progress)
    df = points.copy()
    for k, v in out.items():
        df[k] = v
    return df


def simulate_rows(rows, chunk: int, options: dict, threads=None, e_m_from=None):
    """Design rows (a pyarrow Table) with a ``chunk`` column (second) and the
    outputs of :func:`point_outputs` appended (built without pandas)."""
    out = point_outputs({k: chunks.column(rows, k) for k in (*DIM, "point")}, options, threads=threads,
                        e_m_from=e_m_from)
    table = rows.replace_schema_metadata(None)
    table = table.add_column(1, "chunk", chunks.arrow_array(np.full(rows.num_rows, int(chunk), dtype=np.int64)))
    for k, v in out.items():
        table = table.append_column(k, chunks.arrow_array(v))
    return table


def simulate_chunk(design, output, chunk: int, chunk_size: int, options: dict, threads=None,
                   progress: bool = False, e_m_map=None) -> dict:
    """Simulate the rows of chunk ``chunk`` of ``design`` (Parquet) into ``output`` (Parquet), atomically.

    Parameters
    ----------
    design, output : path
        The study's design table and the chunk's table.
    chunk, chunk_size : int
        Chunk number and rows per chunk (``config['simulation']['chunk_size']``).
    options : dict
        Integrator options.
    threads : int, optional
        numba threads.
    progress : bool
        A tqdm bar over the chunk's rows (only when stderr is a terminal).
    e_m_map : path, optional
        A collision map: e_m of every row from its e_m(beta) (``studies.<name>.e_m_from: map``).

    Returns
    -------
    dict
        ``start``, ``stop`` (the rows) and ``row_groups`` (how many were read).
    """
    cm = None
    if e_m_map is not None:
        from cohesive.collision_map import CollisionMap

        cm = CollisionMap.load(e_m_map)
    start, stop = chunks.chunk_rows(chunks.n_rows(design), chunk, chunk_size)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=stop - start, unit="point", disable=None)
    groups = 0

    def write(tmp):
        nonlocal groups
        writer = None
        try:
            for rows in chunks.iter_rows(design, start, stop):
                table = simulate_rows(rows, chunk, options, threads=threads, e_m_from=cm)
                if writer is None:
                    writer = pq.ParquetWriter(tmp, table.schema)
                writer.write_table(table)
                groups += 1
                if bar is not None:
                    bar.update(rows.num_rows)
        finally:
            if writer is not None:
                writer.close()

    atomic_write(output, write)
    if bar is not None:
        bar.close()
    return {"start": start, "stop": stop, "row_groups": groups}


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
    from cohesive.integrator import collide_batch
    from cohesive.study.designs import add_groups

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
    from cohesive.integrator import collide_batch

    out = collide_batch([0.01, 0.01], [0.01, 0.01], [1e9, 1e9], [0.1, 5.0], [1e-5, 1e-5], [0.01, 1e-4],
                        partner=True, **options)
    return {"status": [int(s) for s in out["status"]]}
