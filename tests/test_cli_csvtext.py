"""The batch CLI's CSV writer (cohesive.cli.csvtext): float64 cells round-trip exactly, and the whole
body is the text pyarrow's CSV writer makes (the writer it replaced, still the fallback)."""
import io

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pytest

from cohesive.cli import csvtext, tables

SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.1, 0.3, 2.5, 1e-5, 1e-6, 1e-7, 1.5e-7, 999999999.0, 1e9, 1e10, 1e15, 1e16,
           2.0**-50, 2.0**60, 2.0**53 + 2, 9.999999999999999e9, 123456789.0, 5e-7, np.inf, -np.inf, np.nan,
           1e-280, 1e280, 2.2250738585072014e-270, 1.7976931348623157e279, 0.000028003915975271556]


def _floats(n=100_000, seed=3):
    rng = np.random.default_rng(seed)
    x = np.concatenate([10 ** rng.uniform(-25, 25, n), rng.random(n), rng.integers(0, 10**6, n) / 64.0,
                        np.nextafter(10.0 ** rng.integers(-20, 20, 1000), np.inf), np.array(SPECIAL)])
    return x * np.where(rng.random(x.size) < 0.3, -1.0, 1.0)


def _kernel_text(x: np.ndarray) -> list:
    plan = np.array([[csvtext.KIND_FLOAT, 0]], dtype=np.int64)
    buf = np.empty(csvtext.body_bytes(x.size, plan, 0), np.uint8)
    used = csvtext.write_rows(0, x.size, plan, x.reshape(-1, 1), np.zeros((x.size, 0), np.int64),
                              np.zeros((x.size, 0), np.bool_), np.zeros(0, np.uint8),
                              np.zeros((0, x.size + 1), np.int64), buf)
    assert used > 0
    return bytes(buf[:used]).decode().split("\n")[:-1]


def _pyarrow_text(table: pa.Table) -> bytes:
    out = pa.BufferOutputStream()
    pacsv.write_csv(table, out, pacsv.WriteOptions(include_header=False, quoting_style="none"))
    return out.getvalue().to_pybytes()


def test_floats_round_trip_exactly_and_shortest():
    x = _floats()
    text = _kernel_text(x)
    back = np.array([float(s) for s in text])
    assert np.array_equal(back, x, equal_nan=True) and np.array_equal(np.signbit(back), np.signbit(x))
    ref = _pyarrow_text(pa.table({"x": x})).decode().split("\n")[:-1]
    differ = [(a, b) for a, b in zip(text, ref) if a != b]
    # pyarrow's shortest text everywhere, except (2 % of them) integers beyond 2**53 that lie exactly half
    # a gap from a shorter decimal: that one is refused (the margin) and the text has more digits; never fewer
    big = np.abs(x) >= 2.0**53
    assert len(differ) < 0.05 * big.sum()
    assert all(len(a) > len(b) and abs(float(a)) >= 2.0**53 and float(a) == float(b) for a, b in differ)


def test_outside_range_refused():
    for v in (1e-300, 5e-324, 1e300, -1.7976931348623157e308):
        with pytest.raises(AssertionError):
            _kernel_text(np.array([1.0, v]))


def _table(**extra):
    n = 1000
    rng = np.random.default_rng(0)
    cols = {"label": pa.array([f"p{i}" for i in range(n)]), "v0": pa.array([f"{v:.6g}" for v in rng.random(n)]),
            "e": 10 ** rng.uniform(-8, 2, n), "stuck": rng.random(n) < 0.2,
            "status": rng.integers(-4, 2, n).astype(np.int64), "J_c": np.where(rng.random(n) < 0.1, np.inf,
                                                                                  rng.random(n))}
    cols.update(extra)
    return pa.table(cols)


@pytest.mark.parametrize("extra, fast", [
    ({}, True),
    ({"n32": pa.array(np.arange(1000, dtype=np.int32) - 500)}, True),
    ({"big": np.full(1000, 1e300)}, False),
    ({"note": pa.array(["a,b"] + ["x"] * 999)}, False),
    ({"gap": pa.array([None] + [1.0] * 999)}, False),
    ({"f32": pa.array(np.ones(1000, np.float32))}, False),
])
def test_csv_body_as_pyarrow_writes_it(extra, fast):
    """The numba body is pyarrow's text byte for byte; what it does not take goes to pyarrow (same bytes)."""
    table = _table(**extra)
    assert (tables._body_fast(table) is not None) == fast
    sink = io.BytesIO()
    tables._write_csv(table, sink)
    head, body = sink.getvalue().split(b"\n", 1)
    assert head.decode().split(",") == table.column_names
    quoting = "needed" if "note" in extra else "none"
    out = pa.BufferOutputStream()
    pacsv.write_csv(table, out, pacsv.WriteOptions(include_header=False, quoting_style=quoting))
    assert body == out.getvalue().to_pybytes()


def test_sliced_and_chunked_text_columns():
    """Text columns that are slices or several chunks (offsets not starting at 0) are copied right."""
    base = _table()
    chunked = pa.chunked_array([pa.array(["a", "bb"]), pa.array(["ccc", "d", "ee"])])
    t = pa.table({"s": chunked, "x": np.arange(5.0)}).slice(1, 3)
    t2 = pa.table({"s": base.column("label").slice(10, 5), "x": np.arange(5.0)})
    for table in (t, t2):
        sink = io.BytesIO()
        tables._write_csv(table, sink)
        assert sink.getvalue().split(b"\n", 1)[1] == _pyarrow_text(table)


def test_blocks_written_in_order(monkeypatch):
    """Many small blocks (formatted while the previous one is written) give the same bytes as one."""
    table = _table()
    monkeypatch.setattr(tables, "BLOCK_ROWS", 7)
    sink = io.BytesIO()
    tables._write_csv(table, sink)
    assert sink.getvalue().split(b"\n", 1)[1] == _pyarrow_text(table)
