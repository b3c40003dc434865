"""Large designs in chunks: each chunk job reads only its rows, the combine streams the chunks.

A design table is written in Parquet row groups of :data:`ROW_GROUP_ROWS`
rows (:func:`write_design`).  A chunk job
(:func:`cohesive.study.simulation.simulate_chunk`) reads the row groups that
hold its rows (:func:`iter_rows`), one at a time, runs them through the
integrator and appends them to its output, so its memory is one row group of
inputs and outputs, independent of the design size and of the chunk size.  :func:`combine_chunks` streams every row group
of every chunk, in chunk order, into ``points.parquet`` and ``points.csv``
(pyarrow's CSV writer: every float as the shortest decimal that reads back
to the same double), so it is independent of the design size too.

Only numpy and pyarrow are imported here (no integrator: the combine stays
lean); a chunk job never imports pandas (see :func:`column`, :func:`arrow_array`).
The start-up cost of a chunk job decides the chunk size (docs/scale-out.md,
benchmarks/bench_scaling.py).
"""
from __future__ import annotations

import logging

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq

from cohesive.atomic import atomic_write

log = logging.getLogger(__name__)
#: rows per Parquet row group of design tables (and of the chunk tables: at most this)
ROW_GROUP_ROWS = 16384


# pyarrow imports pandas (~0.25 s, ~45 MB) the first time it converts a Python or
# numpy object (pa.array, to_numpy); going through the buffers keeps a chunk job lean
_NUMERIC = {pa.float64(): np.dtype(np.float64), pa.int64(): np.dtype(np.int64)}


def column(table: pa.Table, name: str) -> np.ndarray:
    """A float64 or int64 column without nulls as a (read-only) numpy array, from its buffer.

    Raises
    ------
    ValueError
        For another type or a column with nulls.
    """
    a = table.column(name).combine_chunks()
    dtype = _NUMERIC.get(a.type)
    if dtype is None or a.null_count:
        raise ValueError(f"column {name!r} is {a.type} with {a.null_count} nulls; allowed: float64 or int64 "
                         "without nulls")
    return np.frombuffer(a.buffers()[1], dtype=dtype, count=len(a), offset=a.offset * dtype.itemsize)


def arrow_array(x) -> pa.Array:
    """A 1-D numpy array (float64, int64, bool or str) as a pyarrow Array, built from buffers.

    Strings are dictionary-decoded from their distinct values (few, e.g. status messages).
    """
    x = np.asarray(x)
    for atype, dtype in _NUMERIC.items():
        if x.dtype == dtype:
            return pa.Array.from_buffers(atype, x.size, [None, pa.py_buffer(np.ascontiguousarray(x))])
    if x.dtype == bool:
        return pa.Array.from_buffers(pa.bool_(), x.size, [None, pa.py_buffer(np.packbits(x, bitorder="little"))])
    if x.dtype.kind in "OU":
        values, inverse = np.unique(x.astype(str), return_inverse=True)
        enc = [str(v).encode() for v in values]
        offsets = np.concatenate([[0], np.cumsum([len(b) for b in enc], dtype=np.int64)]).astype(np.int32)
        dictionary = pa.Array.from_buffers(pa.string(), len(enc), [None, pa.py_buffer(offsets),
                                                                  pa.py_buffer(b"".join(enc))])
        indices = pa.Array.from_buffers(pa.int32(), x.size, [None, pa.py_buffer(inverse.astype(np.int32).ravel())])
        return pa.DictionaryArray.from_arrays(indices, dictionary).dictionary_decode()
    raise ValueError(f"arrow_array: dtype {x.dtype} is not supported; allowed: float64, int64, bool, str")


def write_design(df, path) -> None:
    """Write a design table (pandas DataFrame) as Parquet in row groups of :data:`ROW_GROUP_ROWS`, atomically."""
    atomic_write(path, lambda t: df.to_parquet(t, index=False, row_group_size=ROW_GROUP_ROWS))


def chunk_rows(n_rows: int, chunk: int, chunk_size: int) -> tuple:
    """Rows ``[start, stop)`` of chunk number ``chunk`` of a table of ``n_rows`` rows.

    Raises
    ------
    ValueError
        If ``chunk_size`` < 1 or the chunk holds no row of the table.
    """
    if int(chunk_size) < 1:
        raise ValueError(f"chunk_size = {chunk_size}; allowed: >= 1")
    start = int(chunk) * int(chunk_size)
    if chunk < 0 or start >= n_rows:
        last = max(0, -(-n_rows // int(chunk_size)) - 1)
        raise ValueError(f"chunk {chunk} of chunk_size {chunk_size} is outside a table of {n_rows} rows; "
                         f"allowed: 0..{last}")
    return start, min(start + int(chunk_size), int(n_rows))


def n_rows(path) -> int:
    """Rows of a Parquet file (from its metadata)."""
    return pq.ParquetFile(path).metadata.num_rows


def iter_rows(path, start: int, stop: int, columns=None):
    """Rows ``[start, stop)`` of a Parquet file, as one pyarrow Table per overlapping row group.

    Only the row groups that hold these rows are read (from the file's metadata).
    """
    f = pq.ParquetFile(path)
    first = 0
    for k in range(f.metadata.num_row_groups):
        n = f.metadata.row_group(k).num_rows
        lo, hi = max(start, first), min(stop, first + n)
        if lo < hi:
            yield f.read_row_group(k, columns=columns).slice(lo - first, hi - lo)
        first += n
        if first >= stop:
            break


def combine_chunks(paths, parquet, csv=None) -> int:
    """Stream chunk tables, in the given order, into one Parquet (and CSV) table, atomically.

    The chunks must hold consecutive, increasing point ids in this order (as
    :func:`simulate_chunk` writes them for chunks 0, 1, ...); the result is
    then in point order whatever order the jobs ran in.

    Returns
    -------
    int
        Number of rows.

    Raises
    ------
    ValueError
        If the point ids do not increase from chunk to chunk, or no chunk is given.
    """
    paths = [str(p) for p in paths]
    if not paths:
        raise ValueError("combine_chunks: no chunk tables given")
    rows = 0
    status = {}

    def stream(tmp_parquet, tmp_csv):
        nonlocal rows
        last = -1
        schema = pq.ParquetFile(paths[0]).schema_arrow
        with pq.ParquetWriter(tmp_parquet, schema) as pw:
            cw = pacsv.CSVWriter(tmp_csv, schema) if tmp_csv is not None else None
            try:
                for p in paths:
                    f = pq.ParquetFile(p)
                    for k in range(f.metadata.num_row_groups):
                        t = f.read_row_group(k)
                        point = column(t, "point")
                        if point.size and (point[0] <= last or np.any(np.diff(point) <= 0)):
                            raise ValueError(f"{p}: point ids do not increase after point {last}; "
                                             "give the chunks in chunk order")
                        last = int(point[-1]) if point.size else last
                        pw.write_table(t)
                        if cw is not None:
                            cw.write_table(t)
                        rows += t.num_rows
                        for code, n in zip(*np.unique(column(t, "status"), return_counts=True)):
                            status[int(code)] = status.get(int(code), 0) + int(n)
            finally:
                if cw is not None:
                    cw.close()

    if csv is None:
        atomic_write(parquet, lambda tp: stream(tp, None))
    else:
        atomic_write(parquet, lambda tp: atomic_write(csv, lambda tc: stream(tp, tc)))
    log.info("combined %d chunks: %d points, status %s", len(paths), rows, status)
    return rows
