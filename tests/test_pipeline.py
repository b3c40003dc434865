"""Pipeline plumbing: atomic writes, code hashes, canonical params, chunking."""
import os
import time

import pandas as pd
import pytest

from cohesive.study import pipeline


def test_atomic_write_failure_leaves_old_file(tmp_path):
    p = tmp_path / "t.csv"
    pipeline.write_table(pd.DataFrame({"a": [1, 2]}), p)

    def broken(tmp):
        with open(tmp, "w") as fh:
            fh.write("a\n1\n")  # partial content, then the job dies
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        pipeline.atomic_write(p, broken)
    assert pd.read_csv(p)["a"].tolist() == [1, 2]
    assert [f.name for f in tmp_path.iterdir()] == ["t.csv"]


def test_code_hash_tracks_content_not_mtime(tmp_path):
    (tmp_path / "integrator").mkdir()
    f = tmp_path / "integrator" / "kernels.py"
    f.write_text("x = 1\n")
    (tmp_path / "jkr.py").write_text("y = 2\n")
    h0 = pipeline.code_hash(tmp_path)
    t = time.time() + 100
    os.utime(f, (t, t))
    assert pipeline.code_hash(tmp_path) == h0
    f.write_text("x = 2\n")
    assert pipeline.code_hash(tmp_path) != h0
    (tmp_path / "figures.py").write_text("z = 3\n")  # not a simulation source
    f.write_text("x = 1\n")
    assert pipeline.code_hash(tmp_path) == h0


def test_real_simulation_sources_are_found():
    from pathlib import Path
    import cohesive

    src = Path(cohesive.__file__).parent
    files = {p.relative_to(src).as_posix() for pat in pipeline.SIMULATION_SOURCES for p in src.glob(pat)}
    assert {"physics/jkr.py", "physics/scaling.py", "study/designs.py", "study/simulation.py"} <= files
    assert any(f.startswith("integrator") for f in files)


def test_canonical_sorts_keys():
    a = pipeline.canonical({"b": 1, "a": {"d": [1, {"z": 0, "y": 1}], "c": 2}})
    assert repr(a) == repr({"a": {"c": 2, "d": [1, {"y": 1, "z": 0}]}, "b": 1})


def test_benchmark_summary(tmp_path):
    for rule, s in (("fit/a", 2.0), ("fit/b", 3.0), ("design", 1.0)):
        p = tmp_path / f"{rule}.tsv"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(f"s\th:m:s\tmax_rss\n{s}\t0:00:0{int(s)}\t100.5\n")
    df = pipeline.benchmark_summary(tmp_path).set_index("rule")
    assert df.loc["fit", "jobs"] == 2 and df.loc["fit", "total_s"] == 5.0 and df.loc["design", "max_s"] == 1.0
