"""A CSV batch read in chunks by a background thread (cohesive.cli.stream): same bytes, same errors, no output on error."""
import threading

import numpy as np
import pytest

from cohesive.cli import collide as C
from cohesive.cli import main, stream, tables

HEADER = "label,R_eff,m_eff,E_eff,gamma,A,v0\n"


def _rows(n, quoted_at=None, bad_at=None):
    rng = np.random.default_rng(7)
    out = []
    for i in range(n):
        label = f'"q,{i}"' if i == quoted_at else f"p{i}"
        gamma = "-0.1" if i == bad_at else f"{rng.uniform(0, 0.5):.3g}"
        out.append(f"{label},0.0025,{10 ** rng.uniform(-5, -3):.6g},3.7e9,{gamma},1e-6,{10 ** rng.uniform(-3, -1):.4g}\n")
    return HEADER + "".join(out)


def _small_chunks(monkeypatch, chunk=256, first=3, largest=8, last=2):
    """Many chunks and blocks that straddle them."""
    monkeypatch.setattr(tables, "CHUNK_BYTES", chunk)
    monkeypatch.setattr(C, "FIRST_ROWS", first)
    monkeypatch.setattr(C, "BLOCK_ROWS", largest)
    monkeypatch.setattr(C, "LAST_ROWS", last)


def _one_block(monkeypatch):
    for name in ("FIRST_ROWS", "BLOCK_ROWS", "LAST_ROWS"):
        monkeypatch.setattr(C, name, 1 << 62)


@pytest.mark.parametrize("total", [1, 2, 5, 17, 1000, 1025, 2049, 3000, 5000, 100000, 1234567])
@pytest.mark.parametrize("known_after", [0, 3])
def test_block_sizes_cover_the_rows_growing_then_shrinking(total, known_after):
    """Sizes add up to the rows, none exceeds `largest`, the first at most `first`, growing to a peak and then
    shrinking; with the total known in time (from the start, or only after three blocks: then a short input
    may end on a larger block) the final block is `last` rows (or the whole input, if that is shorter)."""
    first, largest, last = 1024, 16384, 2048
    sizes, start = [], 0
    while start < total:
        size = min(stream.block_size(sizes[-1] if sizes else 0, start, total if len(sizes) >= known_after else None,
                                     first, largest, last), total - start)
        sizes.append(size)
        start += size
    assert sum(sizes) == total and max(sizes) <= largest and sizes[0] <= max(first, min(total, last))
    if known_after == 0 or total >= 100000:
        assert sizes[-1] == last if total > last else sizes == [total]
    peak = sizes.index(max(sizes))
    assert sizes[:peak + 1] == sorted(sizes[:peak + 1])  # growing, then
    assert sizes[peak:] == sorted(sizes[peak:], reverse=True)  # shrinking
    if total >= 100000:
        assert sizes[:3] == [first, 4 * first, largest] and len(sizes) <= total // largest + 4


@pytest.mark.parametrize("quoted_at", [None, 57])
def test_chunked_reading_gives_the_same_bytes(tmp_path, capsys, monkeypatch, quoted_at):
    """Read in 256-byte chunks, integrated in blocks of 2..8 rows across them: the bytes of one block.
    A text cell needing quotes in the last chunk quotes every text cell, the first block's too."""
    inp = tmp_path / "in.csv"
    inp.write_text(_rows(60, quoted_at=quoted_at))
    one, many = tmp_path / "one.csv", tmp_path / "many.csv"
    _one_block(monkeypatch)
    assert main(["collide", "--from", str(inp), "--out", str(one)]) == 0
    monkeypatch.undo()
    _small_chunks(monkeypatch)
    assert main(["collide", "--from", str(inp), "--out", str(many)]) == 0
    capsys.readouterr()
    assert main(["collide", "--from", str(inp), "--out", "-"]) == 0
    out = capsys.readouterr()
    assert "60 collisions" in out.err
    assert many.read_bytes() == one.read_bytes() == out.out.encode()
    second = one.read_text().splitlines()[1]
    assert second.startswith('"p0",' if quoted_at is not None else "p0,")


def _reader_waits_for_integration(monkeypatch):
    """The reader hands out chunks after the first only once the first block has been integrated, so that
    a bad row in a later chunk is found while blocks are integrated and queued for the writer."""
    import cohesive.integrator

    integrated, real, real_next = threading.Event(), cohesive.integrator.collide_batch, tables.next_batch
    calls = []

    def collide_batch(*a, **k):
        calls.append(len(a[0]))
        integrated.set()
        return real(*a, **k)

    def next_batch(reader, *a, **k):
        table = real_next(reader, *a, **k)
        if table is not None and table.num_rows and table.column("label")[0].as_py() != "p0":
            assert integrated.wait(30)
        return table

    monkeypatch.setattr(cohesive.integrator, "collide_batch", collide_batch)
    monkeypatch.setattr(tables, "next_batch", next_batch)
    return calls


@pytest.mark.parametrize("out_name", ["out.csv", "-"])
def test_bad_row_in_a_later_chunk(tmp_path, capsys, monkeypatch, out_name):
    """Found after integration has begun: exit 2, the first bad row named, and no output at all
    (no file, no temporary file, nothing on stdout)."""
    inp = tmp_path / "in.csv"
    inp.write_text(_rows(60, bad_at=50))
    _small_chunks(monkeypatch)
    calls = _reader_waits_for_integration(monkeypatch)
    out = "-" if out_name == "-" else str(tmp_path / out_name)
    rc = main(["collide", "--from", str(inp), "--out", out])
    cap = capsys.readouterr()
    assert rc == 2 and "row 52, column gamma: '-0.1' is out of range" in cap.err
    assert calls and calls[0] == 3  # the first block was integrated before the error was found
    assert cap.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.csv"]


def test_rows_blocks_straddle_chunks(tmp_path, monkeypatch):
    """Rows.block joins the chunks' rows and float64 values in order; past the end it gives none."""
    inp = tmp_path / "in.csv"
    text = _rows(40)
    inp.write_text(text)
    monkeypatch.setattr(tables, "CHUNK_BYTES", 200)
    rows = stream.Rows(str(inp))
    assert rows.quoted() is False and rows.total() == 40 and len(rows._tables) > 3
    table, values = rows.block(5, 33)
    lines = text.splitlines()[1:]
    assert table.column("label").to_pylist() == [f"p{i}" for i in range(5, 33)]
    assert np.array_equal(values["v0"], [float(r.split(",")[6]) for r in lines[5:33]])
    assert rows.block(40, 50)[0].num_rows == 0
    sizes = [t.num_rows for _, t, _ in rows.blocks(3, 8, 2)]
    assert sum(sizes) == 40 and sizes[0] == 3 and sizes[-1] <= 2
