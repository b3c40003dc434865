"""Chunk jobs read only their rows and stream them; the combine streams the chunks (cohesive.study.chunks)."""
import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from cohesive.study import chunks, simulation, snakefile

CFG = {"simulation": {"chunk_size": 7},
       "studies": {"s": {"impulse": {"size": 14, "ranges": {"Pi1": [1e5, 1e6], "Pi2": [1e12, 1e13], "Pi3": [100, 1000]}},
                         "restitution": {"size": 6, "ranges": {"X": [0.005, 0.05], "Y": [1e-6, 1.9e-5]}}}}}
OPTIONS = {"dissipation": "consistent", "break_point": "pull-off"}


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    """The 20-point design written in row groups of 3 rows (so chunks of 7 straddle groups)."""
    path = tmp_path_factory.mktemp("design") / "design.parquet"
    df = snakefile.study(CFG, "s").table()
    pq.write_table(pa.Table.from_pandas(df, preserve_index=False), path, row_group_size=3)
    return path, df


def test_chunk_rows_cover_the_table_once():
    rows = [chunks.chunk_rows(20, c, 7) for c in range(snakefile.n_chunks(CFG, "s"))]
    assert rows == [(0, 7), (7, 14), (14, 20)]
    with pytest.raises(ValueError, match="chunk 3 .* allowed: 0..2"):
        chunks.chunk_rows(20, 3, 7)
    with pytest.raises(ValueError, match="chunk_size = 0"):
        chunks.chunk_rows(20, 0, 0)


def test_iter_rows_reads_only_the_overlapping_row_groups(design):
    path, df = design
    parts = list(chunks.iter_rows(path, 4, 11))
    assert [p.num_rows for p in parts] == [2, 3, 2]  # groups [3,6), [6,9), [9,12)
    got = pa.concat_tables(parts).column("point").to_pylist()
    assert got == df["point"].iloc[4:11].tolist()


def test_simulate_chunk_equals_simulating_the_rows_in_memory(design, tmp_path):
    path, df = design
    info = simulation.simulate_chunk(path, tmp_path / "1.parquet", 1, 7, OPTIONS, threads=1)
    assert info == {"start": 7, "stop": 14, "row_groups": 3}
    got = pd.read_parquet(tmp_path / "1.parquet")
    want = simulation.simulate(df.iloc[7:14].reset_index(drop=True), OPTIONS, threads=1)
    want.insert(1, "chunk", np.int64(1))
    assert list(got.columns) == list(want.columns)
    pd.testing.assert_frame_equal(got, want, check_dtype=False)
    assert got["ok"].all() and set(got["status"]) <= {0, 1}


def test_combine_streams_chunks_in_point_order_and_csv_reads_back_exactly(design, tmp_path):
    path, df = design
    parts = [tmp_path / f"{c}.parquet" for c in range(3)]
    for c, p in enumerate(parts):
        simulation.simulate_chunk(path, p, c, 7, OPTIONS)
    n = chunks.combine_chunks(parts, tmp_path / "points.parquet", tmp_path / "points.csv")
    pts = pd.read_parquet(tmp_path / "points.parquet")
    assert n == len(pts) == 20 and pts["point"].tolist() == list(range(20))
    pd.testing.assert_frame_equal(pts, pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True))
    csv = pd.read_csv(tmp_path / "points.csv")
    assert list(csv.columns) == list(pts.columns)
    for col in pts.columns:  # shortest round-trip decimals: every double reads back bit for bit
        if pts[col].dtype == float:
            assert np.array_equal(csv[col].to_numpy(), pts[col].to_numpy(), equal_nan=True), col
        else:
            assert csv[col].astype(str).str.lower().tolist() == pts[col].astype(str).str.lower().tolist(), col
    with pytest.raises(ValueError, match="point ids do not increase"):
        chunks.combine_chunks(parts[::-1], tmp_path / "bad.parquet", tmp_path / "bad.csv")
    assert not (tmp_path / "bad.parquet").exists() and not (tmp_path / "bad.csv").exists()
    assert not list(tmp_path.glob(".tmp-*"))


def test_arrow_array_round_trips_every_output_type():
    for x in (np.array([1.5, -np.inf, np.nan]), np.array([3, -1, 2**40]), np.array([True, False] * 9),
              np.array(["separated", "stuck", "separated"], dtype=object)):
        a = chunks.arrow_array(x)
        assert len(a) == x.size and a.null_count == 0
        assert np.array_equal(np.array(a.to_pylist(), dtype=x.dtype), x, equal_nan=x.dtype == float)
    t = pa.table({"v": chunks.arrow_array(np.arange(10.0))}).slice(3, 4)
    assert chunks.column(t, "v").tolist() == [3.0, 4.0, 5.0, 6.0]
    with pytest.raises(ValueError, match="column 'v' is string"):
        chunks.column(pa.table({"v": pa.array(["a"])}), "v")


def test_a_chunk_job_does_not_import_pandas(design, tmp_path):
    import subprocess
    import sys

    code = ("import sys; from cohesive.study import simulation; "
            f"simulation.simulate_chunk({str(design[0])!r}, {str(tmp_path / 'c.parquet')!r}, 0, 5, {OPTIONS!r}); "
            "assert 'pandas' not in sys.modules, 'pandas imported'")
    subprocess.run([sys.executable, "-c", code], check=True)
