"""Pipeline plumbing: canonical params, chunking, benchmark summaries (atomic writes: test_atomic.py)."""
import pandas as pd

from cohesive.study import pipeline, snakefile


def test_canonical_sorts_keys():
    a = snakefile.canonical({"b": 1, "a": {"d": [1, {"z": 0, "y": 1}], "c": 2}})
    assert repr(a) == repr({"a": {"c": 2, "d": [1, {"y": 1, "z": 0}]}, "b": 1})


def test_chunks_cover_all_points_once():
    cfg = {"simulation": {"chunk_size": 7},
           "studies": {"s": {"impulse": {"size": 20, "ranges": {"Pi1": [1e5, 1e6], "Pi2": [1e12, 1e13],
                                                                "Pi3": [100, 1000]}}}}}
    n = snakefile.n_chunks(cfg, "s")
    design = snakefile.study(cfg, "s").table()
    parts = [pipeline.chunk_of(design, i, 7) for i in range(n)]
    assert n == 3 and [len(p) for p in parts] == [7, 7, 6]
    assert pd.concat(parts)["point"].tolist() == list(range(20))


def test_benchmark_summary(tmp_path):
    for rule, s in (("fit/a", 2.0), ("fit/b", 3.0), ("design", 1.0)):
        p = tmp_path / f"{rule}.tsv"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(f"s\th:m:s\tmax_rss\n{s}\t0:00:0{int(s)}\t100.5\n")
    df = pipeline.benchmark_summary(tmp_path).set_index("rule")
    assert df.loc["fit", "jobs"] == 2 and df.loc["fit", "total_s"] == 5.0 and df.loc["design", "max_s"] == 1.0
