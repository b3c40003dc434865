"""Batch tables of the CLI: CSV or Parquet in and out, read and validated column-wise.

The format follows the file extension (``.parquet``/``.pq`` Parquet, anything else
CSV); ``-`` is stdin (CSV, or Parquet recognised by its magic bytes) or stdout
(CSV).  Reading is pyarrow's multi-threaded C++ parser, every CSV column as
text; the required columns are converted to float64 (pyarrow's cast) and
checked as whole arrays.  Only when a check fails does a second, row-by-row
pass over the text find the first bad row and column and quote the cell as
written.  Every input column is carried through unchanged: a CSV cell is
written back as the user wrote it (no float formatting of the inputs, which
was a third of the CSV writer's time); Parquet output gets the inputs as
float64.
"""
from __future__ import annotations

import csv
import io
import os
import sys

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.csv as pacsv
import pyarrow.parquet as pq

from cohesive.physics.validation import InputError

REQUIRED = ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")
#: column -> allowed range (all finite)
RANGE = {"R_eff": "> 0", "m_eff": "> 0", "E_eff": "> 0", "gamma": ">= 0", "A": ">= 0", "v0": "> 0"}
PARQUET_EXT = (".parquet", ".pq")
#: no quotes; a table with a comma, quote or newline in a text cell is written quoted (_QUOTED)
#: (batches of 64k rows: ~7 % less CPU than pyarrow's default 1024)
_PLAIN = pacsv.WriteOptions(quoting_style="none", include_header=False, batch_size=65536)
_QUOTED = pacsv.WriteOptions(quoting_style="needed", include_header=False, batch_size=65536)


def is_parquet(path: str) -> bool:
    return path.lower().endswith(PARQUET_EXT)


def _source(path: str):
    """(bytes or path, display name, is Parquet) of ``--from``."""
    if path == "-":
        data = sys.stdin.buffer.read()
        return data, "stdin", data[:4] == b"PAR1"
    if not os.path.isfile(path):
        raise InputError(f"--from {path}: no such file")
    return path, path, is_parquet(path)


def _in_range(v: np.ndarray, col: str) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        return np.isfinite(v) & ((v >= 0.0) if RANGE[col] == ">= 0" else (v > 0.0))


def read(path: str, required=REQUIRED) -> tuple:
    """Read and validate ``--from``; returns (pyarrow.Table, {column: float64 array}).

    Raises
    ------
    InputError
        Missing file or column, unreadable table, or a cell that is not a
        number or out of range (naming row and column; row 1 is the CSV header).
    """
    src, name, parquet = _source(path)
    if parquet:
        try:
            table = pq.read_table(pa.BufferReader(src) if isinstance(src, bytes) else src)
        except (pa.ArrowException, OSError) as err:
            raise InputError(f"--from {name}: cannot be read as Parquet: {err}") from None
    else:
        table = _read_csv(src, name, required)
    missing = [c for c in required if c not in table.column_names]
    if missing:
        raise InputError(f"--from {name}: missing column(s) {', '.join(missing)}; required: {', '.join(required)}")
    values = {}
    for col in required:
        v = _floats(table.column(col))
        if v is None or not _in_range(v, col).all():
            _raise_first_bad(src, name, parquet, table, required)
        values[col] = np.ascontiguousarray(v, dtype=np.float64)
    return table, values


def _floats(column):
    """float64 values of a column (numbers, or text as written in a CSV); None if a cell is not a number."""
    try:
        return column.cast(pa.float64()).to_numpy(zero_copy_only=False)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        pass
    if pa.types.is_string(column.type):  # blanks around a number: accepted, as by pyarrow's CSV number parser
        try:
            return pc.utf8_trim_whitespace(column).cast(pa.float64()).to_numpy(zero_copy_only=False)
        except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
            pass
    return None


def _header(src) -> list:
    if isinstance(src, bytes):
        line = src.split(b"\n", 1)[0].decode("utf-8", "replace")
    else:
        with open(src, newline="", encoding="utf-8", errors="replace") as fh:
            line = fh.readline()
    return next(csv.reader([line]), [])


def _read_csv(src, name: str, required) -> pa.Table:
    header = _header(src)
    if not header:
        raise InputError(f"--from {name}: empty file; expected a header with {', '.join(required)}")
    types = {c: pa.string() for c in header}  # every cell as written; the required ones are cast in read()
    convert = pacsv.ConvertOptions(column_types=types, strings_can_be_null=False, quoted_strings_can_be_null=False)
    try:
        return pacsv.read_csv(io.BytesIO(src) if isinstance(src, bytes) else src, convert_options=convert)
    except (pa.ArrowInvalid, UnicodeDecodeError):
        # not numeric, a ragged row, bad encoding: the slow pass names the place
        _raise_first_bad(src, name, False, None, required)
        raise  # pragma: no cover - _raise_first_bad always raises for a table pyarrow refuses


def _csv_rows(src, name):
    try:
        text = src.decode("utf-8") if isinstance(src, bytes) else open(src, newline="", encoding="utf-8").read()
        return [r for r in csv.reader(io.StringIO(text, newline=""))]
    except (csv.Error, UnicodeDecodeError) as err:
        raise InputError(f"--from {name}: cannot be read as CSV: {err}") from None


def _raise_first_bad(src, name, parquet, table, required):
    """The slow pass, on error only: raise an InputError for the first bad row (then column)."""
    if parquet:
        header = table.column_names
        cols = {c: table.column(c).to_pylist() for c in required}
        rows = [[cols[c][i] if c in cols else "" for c in header] for i in range(table.num_rows)]
        first_row = 1  # Parquet rows counted from 1
    else:
        raw = _csv_rows(src, name)
        header, rows = raw[0], []
        for i, r in enumerate(raw[1:]):
            if not any(c.strip() for c in r):
                continue  # blank lines are skipped, as the fast reader does
            if len(r) != len(header):
                raise InputError(f"--from {name}: cannot be read as CSV: row {i + 2} has {len(r)} fields, "
                                 f"the header {len(header)}")
            rows.append(r)
        first_row = 2  # 1 is the header line
        missing = [c for c in required if c not in header]
        if missing:
            raise InputError(f"--from {name}: missing column(s) {', '.join(missing)}; required: {', '.join(required)}")
    idx = {c: header.index(c) for c in required}
    for i, r in enumerate(rows):
        for col in required:
            cell = r[idx[col]]
            try:
                v = float(cell)
            except (TypeError, ValueError):
                raise InputError(f"--from {name}: row {i + first_row}, column {col}: {cell!r} is not a number") from None
            if not _in_range(np.array([v]), col)[0]:
                raise InputError(f"--from {name}: row {i + first_row}, column {col}: {cell!r} is out of range; "
                                 f"allowed: {col} {RANGE[col]} (finite)")
    raise InputError(f"--from {name}: cannot be read as a table")  # pragma: no cover


def with_columns(table: pa.Table, columns: dict) -> pa.Table:
    """``table`` with ``columns`` ({name: array}) appended, or replaced where the name exists."""
    for k, v in columns.items():
        arr = pa.array(v)
        if k in table.column_names:
            table = table.set_column(table.column_names.index(k), k, arr)
        else:
            table = table.append_column(k, arr)
    return table


def check_out(path: str) -> None:
    """``--out`` must be ``-`` or a file in an existing folder (checked before any work)."""
    if path == "-":
        return
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise InputError(f"--out {path}: the folder {folder} does not exist (create it first)")
    if os.path.isdir(path):
        raise InputError(f"--out {path} is a folder; give a file name (.csv or .parquet)")


def write(table: pa.Table, path: str) -> None:
    """Write ``table`` to ``path`` by extension (atomically), or as CSV to stdout for ``-``."""
    if path == "-":
        sys.stdout.flush()
        _write_csv(table, sys.stdout.buffer)
        sys.stdout.buffer.flush()
        return
    from cohesive.atomic import atomic_write

    if is_parquet(path):
        atomic_write(path, lambda tmp: pq.write_table(table, tmp))
    else:
        atomic_write(path, lambda tmp: _write_csv(table, tmp))


def _write_csv(table: pa.Table, sink) -> None:
    """CSV without quotes unless a text cell needs them; the header as Python's csv module writes it.

    The body comes from :func:`cohesive.cli.csvtext.write_rows` (the same text
    as pyarrow's writer, faster, overlapped with the file write); pyarrow's
    writer is the fallback for what that kernel does not take (:func:`_body_fast`).
    """
    head = io.StringIO()
    csv.writer(head, lineterminator="\n").writerow(table.column_names)
    body = _body_fast(table)
    if body is None:
        out = pa.BufferOutputStream()
        try:
            pacsv.write_csv(table, out, _PLAIN)
        except pa.ArrowInvalid:  # a text cell needs quotes
            out = pa.BufferOutputStream()
            pacsv.write_csv(table, out, _QUOTED)
        data = out.getvalue()
        body = lambda fh: fh.write(data)  # noqa: E731
    if isinstance(sink, str):
        with open(sink, "wb") as fh:
            fh.write(head.getvalue().encode())
            body(fh)
    else:
        sink.write(head.getvalue().encode())
        body(sink)


def _text_buffers(column) -> tuple:
    """(offsets int64, bytes uint8, first offset) of a string column without nulls; cell i is
    bytes[offsets[i] - first:offsets[i + 1] - first]."""
    arr = column.combine_chunks() if isinstance(column, pa.ChunkedArray) else column
    width = np.int64 if pa.types.is_large_string(arr.type) else np.int32
    _, off_buf, data_buf = arr.buffers()
    offsets = np.frombuffer(off_buf, dtype=width)[arr.offset:arr.offset + len(arr) + 1].astype(np.int64)
    data = np.frombuffer(data_buf, dtype=np.uint8) if data_buf is not None else np.zeros(0, np.uint8)
    return offsets, data[offsets[0]:offsets[-1]], offsets[0]


def _column_arrays(table: pa.Table):
    """(plan, {kind: [arrays]}) for :func:`cohesive.cli.csvtext.write_rows`, or None if a column is not taken."""
    from cohesive.cli import csvtext

    kinds = {csvtext.KIND_FLOAT: [], csvtext.KIND_INT: [], csvtext.KIND_BOOL: [], csvtext.KIND_TEXT: []}
    plan = []
    for col in table.columns:
        t = col.type
        if col.null_count:
            return None
        if pa.types.is_float64(t):
            kind, values = csvtext.KIND_FLOAT, col.to_numpy()
            a = np.abs(values)
            with np.errstate(invalid="ignore"):
                if (((a > csvtext.X_MAX) & np.isfinite(a)) | ((a < csvtext.X_MIN) & (a > 0.0))).any():
                    return None
        elif pa.types.is_boolean(t):
            kind, values = csvtext.KIND_BOOL, col.to_numpy(zero_copy_only=False)
        elif pa.types.is_integer(t) and not pa.types.is_uint64(t):
            kind, values = csvtext.KIND_INT, col.to_numpy().astype(np.int64)
            if values.size and values.min() == np.iinfo(np.int64).min:
                return None
        elif pa.types.is_string(t) or pa.types.is_large_string(t):
            kind, values = csvtext.KIND_TEXT, _text_buffers(col)
            data = values[1]
            if ((data == 44) | (data == 34) | (data == 10) | (data == 13)).any():  # , " \n \r: needs quotes
                return None
        else:
            return None
        plan.append((kind, len(kinds[kind])))
        kinds[kind].append(values)
    return np.array(plan, dtype=np.int64).reshape(-1, 2), kinds


#: rows per block of the CSV body: one block is written to the file while the next is formatted
BLOCK_ROWS = 16384


def _body_fast(table: pa.Table):
    """A writer ``body(fh)`` of the CSV body of ``table`` by the numba kernel, or None for pyarrow's writer.

    Taken: float64, integer, boolean and string columns without nulls.  Left
    to pyarrow: other types, nulls, text that needs quotes (comma, quote, line
    break) and floats beyond [1e-280, 1e280] in magnitude.  Blocks of
    :data:`BLOCK_ROWS` rows alternate between two buffers: a thread writes one
    to ``fh`` while the kernel (which releases the GIL) fills the other.
    """
    from concurrent.futures import ThreadPoolExecutor

    from cohesive.cli import csvtext

    columns = _column_arrays(table)
    if columns is None:
        return None
    plan, kinds = columns
    n = table.num_rows
    texts = kinds[csvtext.KIND_TEXT]
    starts = np.cumsum([0] + [len(d) for _, d, _ in texts])
    offsets = np.array([o - o0 + s for (o, _, o0), s in zip(texts, starts)], dtype=np.int64).reshape(len(texts), n + 1)
    text = np.concatenate([d for _, d, _ in texts]) if texts else np.zeros(0, np.uint8)

    def block(kind, dtype):
        cols = kinds[kind]
        return np.column_stack(cols).astype(dtype, copy=False) if cols else np.zeros((n, 0), dtype)

    arrays = (block(csvtext.KIND_FLOAT, np.float64), block(csvtext.KIND_INT, np.int64),
              block(csvtext.KIND_BOOL, np.bool_), text, offsets)
    bounds = np.append(np.arange(0, n, BLOCK_ROWS), n)
    block_text = np.diff(offsets[:, bounds].sum(axis=0)) if texts else np.zeros(len(bounds) - 1, np.int64)
    size = csvtext.body_bytes(min(n, BLOCK_ROWS), plan, int(block_text.max(initial=0)))

    def body(fh):
        bufs, pending = [np.empty(size, np.uint8), np.empty(size, np.uint8)], [None, None]
        with ThreadPoolExecutor(max_workers=1) as pool:
            for k in range(len(bounds) - 1):
                if pending[k % 2] is not None:
                    pending[k % 2].result()  # that buffer's write is done
                used = csvtext.write_rows(bounds[k], bounds[k + 1], plan, *arrays, bufs[k % 2])
                if used < 0:  # pragma: no cover - the float range is checked in _column_arrays
                    raise RuntimeError("csvtext.write_rows refused a float the range check let through")
                pending[k % 2] = pool.submit(fh.write, memoryview(bufs[k % 2])[:used])
            for p in pending:
                if p is not None:
                    p.result()

    return body
