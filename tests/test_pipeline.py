"""Pipeline plumbing: canonical params, chunking, benchmark summaries (atomic writes: test_atomic.py)."""
import pandas as pd

from cohesive.study import pipeline, snakefile


def test_canonical_sorts_keys():
    a = snakefile.canonical({"b": 1, "a": {"d": [1, {"z": 0, "y": 1}], "c": 2}})
    assert repr(a) == repr({"a": {"c": 2, "d": [1, {"y": 1, "z": 0}]}, "b": 1})


def test_benchmark_summary(tmp_path):
    for rule, s in (("fit/a", 2.0), ("fit/b", 3.0), ("design", 1.0)):
        p = tmp_path / f"{rule}.tsv"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(f"s\th:m:s\tmax_rss\n{s}\t0:00:0{int(s)}\t100.5\n")
    df = pipeline.benchmark_summary(tmp_path).set_index("rule")
    assert df.loc["fit", "jobs"] == 2 and df.loc["fit", "total_s"] == 5.0 and df.loc["design", "max_s"] == 1.0
