"""The input of a CSV batch, read and checked in a background thread while the caller integrates it.

``cohesive collide --from IN --out OUT.csv`` runs in three threads, so that on a
machine with a free core the CLI costs little wall time beyond the integrator's:

* a reader (:class:`Rows`): pyarrow's streaming CSV parser, one chunk of
  :data:`cohesive.cli.tables.CHUNK_BYTES` at a time, each chunk's required
  columns cast and range-checked as :func:`cohesive.cli.tables.read` checks a
  whole table.  It runs ahead of the integrator (reading costs ~1 µs per row,
  integrating ~30) and never waits for it;
* the caller, which integrates the rows in blocks (:func:`block_size`) as soon
  as a block's rows are read;
* a writer (:func:`cohesive.cli.tables.write_csv_blocks`), which formats and
  writes block k while block k + 1 is integrated.  It writes nothing before the
  whole input is read and checked (:meth:`Rows.quoted`): a bad row anywhere
  leaves no output (not even on stdout), and the quoting style, which depends on
  every text cell, is known.

Blocks grow from a small first block (integration starts as soon as its rows
are read and checked, before the rest of the first chunk) and, once the row
count is known, the final block is short: its writing is the only one that
cannot overlap the integration.  A bad cell is reported as by
:func:`cohesive.cli.tables.read`, naming the first bad row and column of the
whole input, at the end of the block being integrated when the reader found it.
A Parquet input is read whole (it is binary and fast).
"""
from __future__ import annotations

import bisect
import threading

import numpy as np
import pyarrow as pa

from cohesive.cli import tables


class Cancelled(Exception):
    """The reader was stopped (:meth:`Rows.close`) before the end of the input."""


class Rows:
    """The rows of ``--from``, read and checked by a background thread, handed out in blocks.

    Parameters
    ----------
    path : str
        ``--from``: a CSV or Parquet file, or ``-`` for stdin.
    required : tuple of str
        The columns cast to float64 and checked (:data:`cohesive.cli.tables.RANGE`).
    first : int
        Rows of the caller's first block: they are checked and handed out
        before the rest of the first chunk.

    Raises
    ------
    InputError
        At once: a missing file, an empty file, a missing column, or a
        Parquet input (read whole) with a bad cell.  Later, from
        :meth:`block` or :meth:`quoted`: a bad cell or row of the CSV.
    """

    def __init__(self, path: str, required=tables.REQUIRED, first: int = 1024):
        self._cond = threading.Condition()
        self._tables: list = []  # the rows read: one pyarrow.Table per chunk (the first chunk in two)
        self._values: list = []  # and its {column: float64 array}
        self._ends = [0]  # rows before table i: _ends[i]; all rows read: _ends[-1]
        self._quoted = False
        self._done, self._error, self._stop = False, None, False
        src, name, parquet = tables.source(path)
        if parquet:
            table = tables.read_parquet(src, name)
            tables.check_columns(table.column_names, name, required)
            self.names = table.column_names
            self._add(table, tables.validate(table, src, name, True, required), tables.needs_quotes(table))
            self._done = True
            return
        reader = tables.open_csv(src, name, required)
        self.names = reader.schema.names
        threading.Thread(target=self._read, args=(reader, src, name, required, max(1, first)), daemon=True,
                         name="cohesive-csv-reader").start()

    def _add(self, table: pa.Table, values: dict, quoted: bool | None = None) -> None:
        with self._cond:
            self._tables.append(table)
            self._values.append(values)
            self._ends.append(self._ends[-1] + table.num_rows)
            self._cond.notify_all()
        self._quoted = self._quoted or (tables.needs_quotes(table) if quoted is None else quoted)

    def _read(self, reader, src, name, required, first: int) -> None:
        error = None
        try:
            while True:
                if self._stop:
                    raise Cancelled("the CSV reader was stopped")
                table = tables.next_batch(reader, src, name, required)
                if table is None:
                    break
                # the first rows alone first: the caller starts integrating before the rest of the chunk is checked
                pieces = (table.slice(0, first), table.slice(first)) if not self._tables else (table,)
                for piece in pieces:
                    if piece.num_rows:
                        self._add(piece, tables.validate(piece, src, name, False, required))
        except BaseException as err:  # handed to the caller's thread
            error = err
        with self._cond:
            self._done, self._error = True, error
            self._cond.notify_all()

    def total(self) -> int | None:
        """The number of rows, once the whole input is read (else None)."""
        with self._cond:
            return self._ends[-1] if self._done and self._error is None else None

    def quoted(self) -> bool:
        """Whether a text cell anywhere needs quotes (:func:`cohesive.cli.tables.needs_quotes`); waits for the reader.

        Raises the reader's error, if any.
        """
        with self._cond:
            self._cond.wait_for(lambda: self._done)
            if self._error is not None:
                raise self._error
            return self._quoted

    def block(self, start: int, stop: int) -> tuple:
        """(pyarrow.Table, {column: float64 array}) of rows [start, stop), waiting until they are read.

        Fewer rows (none) at the end of the input; raises the reader's error, if any.
        """
        with self._cond:
            self._cond.wait_for(lambda: self._done or self._ends[-1] >= stop)
            if self._error is not None:
                raise self._error
            stop = min(stop, self._ends[-1])
            first = bisect.bisect_right(self._ends, start) - 1
            last = bisect.bisect_left(self._ends, stop)  # chunks first .. last - 1 hold the rows
            parts = [(i, max(start - self._ends[i], 0), min(stop, self._ends[i + 1]) - self._ends[i])
                     for i in range(first, last)]
            tabs = [self._tables[i].slice(lo, hi - lo) for i, lo, hi in parts]
            cols = self._values[first].keys() if parts else ()
            values = {c: np.concatenate([self._values[i][c][lo:hi] for i, lo, hi in parts]) for c in cols}
        table = pa.concat_tables(tabs) if tabs else self._empty()
        return table, values

    def _empty(self) -> pa.Table:
        return pa.table({c: pa.array([], pa.string()) for c in self.names})

    def blocks(self, first: int, largest: int, last: int):
        """Yield (start, table, values) block by block over all rows (sizes: :func:`block_size`)."""
        start, size = 0, 0
        while True:
            size = block_size(size, start, self.total(), first, largest, last)
            table, values = self.block(start, start + size)
            if table.num_rows == 0:
                return
            yield start, table, values
            start += table.num_rows

    def close(self) -> None:
        """Stop the reader at its next chunk (after an error of the caller)."""
        self._stop = True


def block_size(previous: int, start: int, total: int | None, first: int, largest: int, last: int) -> int:
    """Rows of the next block: ``first``, then 4 times the previous up to ``largest``; the final block ``last``.

    Parameters
    ----------
    previous : int
        Rows of the previous block (0 for the first).
    start : int
        Its first row.
    total : int or None
        The number of rows, if the reader has finished.
    first, largest, last : int
        The first block's rows, the largest block's, and the final block's
        (or what is left, if less).

    Returns
    -------
    int
        Few blocks (each costs a hand-over between threads), and with
        ``total`` known, the block before the final one ends ``last`` rows
        before the end: its writing overlaps the final block's integration,
        and only the final block's writing, ~``last`` rows' time, comes after
        the integration has ended.  Growing by 4 keeps each block's writing
        (~1 µs per row) shorter than the next block's integration (~30 µs per row).
    """
    size = min(largest, max(first, 4 * previous))
    if total is not None:
        rest = total - start
        size = min(size, rest - last) if rest > last else rest
    return max(1, size)
