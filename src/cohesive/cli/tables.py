"""Batch tables of the CLI: CSV or Parquet in and out, read and validated column-wise.

The format follows the file extension (``.parquet``/``.pq`` Parquet, anything else
CSV); ``-`` is stdin (CSV, or Parquet recognised by its magic bytes) or stdout
(CSV).  Reading is pyarrow's C++ parser (:func:`read`: the whole table,
multi-threaded; :func:`open_csv`: chunk by chunk, for :mod:`cohesive.cli.stream`),
every CSV column as text; the required columns are converted to float64
(pyarrow's cast) and checked as whole arrays (:func:`validate`).  Only when a
check fails does a second, row-by-row pass over the text find the first bad
row and column and quote the cell as written.  Every input column is carried through unchanged: a CSV cell is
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
#: no quotes; a table with a comma, quote or newline in a text cell is written quoted (_QUOTED, needs_quotes)
#: (batches of 64k rows: ~7 % less CPU than pyarrow's default 1024)
_PLAIN = pacsv.WriteOptions(quoting_style="none", include_header=False, batch_size=65536)
_QUOTED = pacsv.WriteOptions(quoting_style="needed", include_header=False, batch_size=65536)


def is_parquet(path: str) -> bool:
    return path.lower().endswith(PARQUET_EXT)


def source(path: str):
    """(bytes or path, display name, is Parquet) of ``--from``; stdin (``-``) is read whole."""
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
    src, name, parquet = source(path)
    table = read_parquet(src, name) if parquet else _read_csv(src, name, required)
    check_columns(table.column_names, name, required)
    return table, validate(table, src, name, parquet, required)


def read_parquet(src, name: str) -> pa.Table:
    """The whole Parquet table ``src`` (a path or bytes, shown as ``name`` in errors)."""
    try:
        return pq.read_table(pa.BufferReader(src) if isinstance(src, bytes) else src)
    except (pa.ArrowException, OSError) as err:
        raise InputError(f"--from {name}: cannot be read as Parquet: {err}") from None


def check_columns(names, name: str, required=REQUIRED) -> None:
    """Raise an InputError naming the required columns missing from ``names``."""
    missing = [c for c in required if c not in names]
    if missing:
        raise InputError(f"--from {name}: missing column(s) {', '.join(missing)}; required: {', '.join(required)}")


def validate(table: pa.Table, src, name: str, parquet: bool, required=REQUIRED) -> dict:
    """{column: float64 array} of the ``required`` columns of ``table``, each cast and range-checked whole.

    ``table`` is the input ``src`` or, for a CSV, any run of its rows (a block
    of the streaming reader): a failed check starts the slow pass over the
    whole ``src``, which names the first bad row and column of the input.
    """
    values = {}
    for col in required:
        v = _floats(table.column(col))
        if v is None or not _in_range(v, col).all():
            raise_first_bad(src, name, parquet, table, required)
        values[col] = np.ascontiguousarray(v, dtype=np.float64)
    return values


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


def _convert(src, name: str, required) -> pacsv.ConvertOptions:
    """Every column of the header as text (the required ones are cast by :func:`validate`)."""
    header = _header(src)
    if not header:
        raise InputError(f"--from {name}: empty file; expected a header with {', '.join(required)}")
    return pacsv.ConvertOptions(column_types={c: pa.string() for c in header}, strings_can_be_null=False,
                                quoted_strings_can_be_null=False)


def _read_csv(src, name: str, required) -> pa.Table:
    convert = _convert(src, name, required)
    try:
        return pacsv.read_csv(io.BytesIO(src) if isinstance(src, bytes) else src, convert_options=convert)
    except (pa.ArrowInvalid, UnicodeDecodeError):
        # not numeric, a ragged row, bad encoding: the slow pass names the place
        raise_first_bad(src, name, False, None, required)
        raise  # pragma: no cover - raise_first_bad always raises for a table pyarrow refuses


#: bytes per chunk of the streaming CSV reader (pyarrow's default block size, as read_csv uses)
CHUNK_BYTES = 1 << 20


def open_csv(src, name: str, required=REQUIRED) -> pacsv.CSVStreamingReader:
    """pyarrow's streaming reader over the CSV ``src``: one chunk of :data:`CHUNK_BYTES` per batch, every cell as text.

    Single-threaded (it runs beside the integrator).  The header is checked
    for the ``required`` columns; a chunk pyarrow refuses raises the slow
    pass's InputError, here and in :func:`next_batch`.
    """
    convert = _convert(src, name, required)
    options = pacsv.ReadOptions(use_threads=False, block_size=CHUNK_BYTES)
    try:
        reader = pacsv.open_csv(io.BytesIO(src) if isinstance(src, bytes) else src, read_options=options,
                                convert_options=convert)
    except (pa.ArrowInvalid, UnicodeDecodeError):
        raise_first_bad(src, name, False, None, required)
        raise  # pragma: no cover
    if any(c not in reader.schema.names for c in required):
        raise_first_bad(src, name, False, None, required)  # a ragged row later on is reported first, as by read()
    return reader


def next_batch(reader, src, name: str, required=REQUIRED):
    """The next batch of :func:`open_csv`'s ``reader`` as a table, or None at the end of the input."""
    try:
        return pa.Table.from_batches([reader.read_next_batch()])
    except StopIteration:
        return None
    except (pa.ArrowInvalid, UnicodeDecodeError):
        raise_first_bad(src, name, False, None, required)
        raise  # pragma: no cover


def _csv_rows(src, name):
    try:
        text = src.decode("utf-8") if isinstance(src, bytes) else open(src, newline="", encoding="utf-8").read()
        return [r for r in csv.reader(io.StringIO(text, newline=""))]
    except (csv.Error, UnicodeDecodeError) as err:
        raise InputError(f"--from {name}: cannot be read as CSV: {err}") from None


def raise_first_bad(src, name, parquet, table, required):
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
    if is_parquet(path):
        from cohesive.atomic import atomic_write

        atomic_write(path, lambda tmp: pq.write_table(table, tmp))
    else:
        write_csv_blocks(path, table.column_names, iter([table]), needs_quotes(table))


#: bytes that make pyarrow's unquoted CSV style refuse a text cell: comma, quote, CR, LF
_SPECIAL = np.zeros(256, dtype=bool)
_SPECIAL[[ord(","), ord('"'), ord("\r"), ord("\n")]] = True


def needs_quotes(table: pa.Table) -> bool:
    """Whether a text cell of ``table`` holds a comma, quote or line break (then every text cell is quoted).

    Looks at the bytes of each text column at once (a table lookup per byte, ~40x faster than a
    regular expression per cell).
    """
    for col in table.columns:
        if not (pa.types.is_string(col.type) or pa.types.is_large_string(col.type)):
            continue
        width = np.int64 if pa.types.is_large_string(col.type) else np.int32
        for chunk in col.chunks:
            _, offsets, data = chunk.buffers()
            if data is None or len(chunk) == 0:
                continue
            off = np.frombuffer(offsets, dtype=width)[chunk.offset:chunk.offset + len(chunk) + 1]
            if _SPECIAL[np.frombuffer(data, dtype=np.uint8)[off[0]:off[-1]]].any():
                return True
    return False


def write_csv_blocks(path: str, names, blocks, quoted) -> None:
    """Write the CSV header ``names`` and then the tables ``blocks`` (same columns), in order, to ``path``.

    ``blocks`` may be a generator that computes each block: a background
    thread formats (pyarrow's writer, which releases the GIL) and writes each
    block while the caller's generator computes the next ones.  The header is
    written as Python's csv module writes it.  ``path`` is written
    atomically; ``-`` is stdout.

    Parameters
    ----------
    path : str
        Output file, or ``-`` for stdout.
    names : list of str
        The header.
    blocks : iterable of pyarrow.Table
        The rows, in order.
    quoted : bool or callable
        Quote every text cell (as pyarrow's "needed" style does), or none.  A
        callable returning the choice is called once in the writer thread
        before anything is written, and may block: nothing reaches ``path``
        (stdout) until it returns, and if it raises, nothing is written.
        Meanwhile the caller goes on computing blocks, which queue up.
    """
    from collections import deque
    from concurrent.futures import ThreadPoolExecutor

    head = io.StringIO()
    csv.writer(head, lineterminator="\n").writerow(list(names))

    def start(fh):
        q = quoted() if callable(quoted) else quoted
        fh.write(head.getvalue().encode())
        return _QUOTED if q else _PLAIN

    def fill(fh) -> None:
        with ThreadPoolExecutor(max_workers=1) as pool:
            options = pool.submit(start, fh)
            pending = deque([options])
            for block in blocks:
                pending.append(pool.submit(lambda b: _write_block(b, fh, options.result()), block))
                while pending and (pending[0].done() or (len(pending) > _MAX_PENDING and options.done())):
                    pending.popleft().result()  # errors surface here
            for f in pending:
                f.result()

    if path == "-":
        sys.stdout.flush()
        fill(sys.stdout.buffer)
        sys.stdout.buffer.flush()
        return
    from cohesive.atomic import atomic_write

    def to_file(tmp: str) -> None:
        with open(tmp, "wb") as fh:
            fill(fh)

    atomic_write(path, to_file)


#: blocks queued for the writer before the caller waits for the oldest (while ``quoted`` blocks, they queue freely);
#: 1: block k - 1 must be written before block k + 1 is integrated, so the writer is at most one block behind
_MAX_PENDING = 1


def _write_block(table: pa.Table, fh, options) -> None:
    out = pa.BufferOutputStream()
    pacsv.write_csv(table, out, options)
    fh.write(out.getvalue())
