"""Atomic writes (cohesive.atomic): one helper for the package, files readable as the umask allows."""
import ast
import json
import os
import stat
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import cohesive
from cohesive import atomic
from cohesive.study import pipeline

PACKAGE = Path(cohesive.__file__).parent


@pytest.fixture(params=[0o022, 0o002, 0o077])
def umask(request):
    old = os.umask(request.param)
    try:
        yield request.param
    finally:
        os.umask(old)


def _mode(p):
    return stat.S_IMODE(os.stat(p).st_mode)


def _closure(tmp_path):
    from cohesive.closures import ClosureSpec
    from cohesive.closures.fit import fit
    from cohesive.study.designs import Study

    cfg = {"sampler": "sobol", "seed": 1,
           "restitution": {"size": 16, "ranges": {"X": [0.005, 0.05], "Y": [1e-6, 1.9e-5]}}}
    pts = Study.from_config("s", cfg).table()
    pts["e_m"] = np.exp(-pts["X"] - pts["Y"])
    pts["status"], pts["ok"] = 0, True
    closure, _ = fit(ClosureSpec.from_config("em", {"target": "e_m", "form": "exp", "inputs": ["X", "Y"],
                                                    "bootstrap": 0}), pts, "s")
    return closure


def test_every_writer_honours_the_umask(tmp_path, umask):
    """Under umask 022 a shared cluster's group can read every result (was 0600 from mkstemp)."""
    import pyarrow as pa

    from cohesive.cli import tables as cli_tables
    from cohesive.scenes.workflow import save_npz, write_json

    df = pd.DataFrame({"a": [1.0, 2.0]})
    writers = {
        "text.json": lambda p: atomic.write_text(p, "{}"),
        "table.csv": lambda p: pipeline.write_table(df, p),
        "table.parquet": lambda p: atomic.write_table(df, p),
        "closure.json": lambda p: _closure(tmp_path).save(p),
        "batch.csv": lambda p: cli_tables.write(pa.table({"a": [1.0, 2.0]}), str(p)),
        "batch.parquet": lambda p: cli_tables.write(pa.table({"a": [1.0, 2.0]}), str(p)),
        "scene.json": lambda p: write_json({"x": 1}, p),
        "scene.npz": lambda p: save_npz(p, x=np.arange(3)),
    }
    want = 0o666 & ~umask
    for name, write in writers.items():
        p = tmp_path / "out" / name
        write(p)
        assert p.stat().st_size > 0, name
        assert _mode(p) == want, f"{name}: mode {oct(_mode(p))}, umask {oct(umask)} wants {oct(want)}"
        write(p)  # replacing an existing file: same mode
        assert _mode(p) == want, name
    assert json.loads((tmp_path / "out" / "closure.json").read_text())["form"] == "exp"
    assert sorted(f.name for f in (tmp_path / "out").iterdir()) == sorted(writers)  # no temp file left


def test_failed_write_leaves_target_and_no_temp_file(tmp_path):
    p = tmp_path / "t.csv"
    atomic.write_table(pd.DataFrame({"a": [1, 2]}), p)

    def broken(tmp):
        Path(tmp).write_text("a\n1\n")  # partial content, then the job dies
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic.atomic_write(p, broken)
    assert pd.read_csv(p)["a"].tolist() == [1, 2]
    assert [f.name for f in tmp_path.iterdir()] == ["t.csv"]


def test_unknown_table_suffix_is_named(tmp_path):
    with pytest.raises(ValueError, match=r"t\.xlsx.*allowed: \.parquet, \.csv"):
        atomic.write_table(pd.DataFrame({"a": [1]}), tmp_path / "t.xlsx")


def test_one_atomic_write_helper():
    """No module but cohesive/atomic.py renames files into place or makes temp files itself."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "atomic.py" and path.parent == PACKAGE:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Attribute) and node.attr in ("mkstemp", "NamedTemporaryFile", "replace", "rename"):
                if isinstance(node.value, ast.Name) and node.value.id in ("os", "tempfile"):
                    found.append(f"{path.relative_to(PACKAGE)}:{node.lineno} {node.value.id}.{node.attr}")
    assert not found, found
