"""``cohesive collide``: single collisions, JSON, batches, and errors."""
import json
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from cohesive.cli import main
from cohesive.integrator import collide
from cohesive.physics.properties import identical_pair

KEYS = {"J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "stuck", "status"}


def run(capsys, *args):
    rc = main(list(args))
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_json_from_effective_properties(capsys):
    rc, out, _ = run(capsys, "collide", "--R-eff", "0.0025", "--m-eff", "2.6e-4", "--E-eff", "3.7e9",
                     "--gamma", "0.37", "--A", "1e-6", "--v0", "0.1", "--json")
    assert rc == 0
    obj = json.loads(out)
    assert KEYS <= set(obj)
    r = collide(0.0025, 2.6e-4, 3.7e9, 0.37, 1e-6, 0.1)
    assert obj["J_c"] == r.J_c and obj["e"] == r.e and obj["stuck"] is False and obj["status"] == 0


def test_particle_flags_equal_effective(capsys):
    p = identical_pair(0.005, 1000, 7e9, 0.25)
    _, out, _ = run(capsys, "collide", "--r1", "0.005", "--rho", "1000", "--E", "7e9", "--nu", "0.25",
                    "--gamma", "0.37", "--A", "1e-6", "--v0", "0.1", "--json")
    assert json.loads(out)["e"] == collide(p.R_eff, p.m_eff, p.E_eff, 0.37, 1e-6, 0.1).e


def test_wall_flag(capsys):
    rc, out, _ = run(capsys, "collide", "--r1", "0.005", "--wall", "--rho", "1000", "--E", "7e9", "--nu", "0.25",
                     "--gamma", "0.37", "--A", "1e-6", "--v0", "0.1", "--json")
    assert rc == 0 and json.loads(out)["status"] == 0


def test_stuck_json_is_strict(capsys):
    rc, out, _ = run(capsys, "collide", "--R-eff", "0.0025", "--m-eff", "2.6e-4", "--E-eff", "3.7e9",
                     "--gamma", "0.37", "--A", "0", "--v0", "1e-4", "--json")
    obj = json.loads(out)  # strict JSON: no bare Infinity
    assert obj["stuck"] is True and obj["J_c"] == "inf" and obj["status"] == 1


def test_text_output(capsys):
    rc, out, _ = run(capsys, "collide", "--R-eff", "0.0025", "--m-eff", "2.6e-4", "--E-eff", "3.7e9",
                     "--gamma", "0.37", "--A", "1e-6", "--v0", "0.1")
    assert rc == 0 and "J_c" in out and "[kg m/s]" in out and "status" in out


@pytest.mark.parametrize(
    "args, msg",
    [
        (["--R-eff", "0", "--m-eff", "1", "--E-eff", "1", "--gamma", "0", "--A", "0", "--v0", "1"], "--R-eff = 0.0"),
        (["--R-eff", "1", "--m-eff", "1", "--E-eff", "1", "--gamma", "-1", "--A", "0", "--v0", "1"], "--gamma = -1.0"),
        (["--R-eff", "1", "--m-eff", "1", "--gamma", "0", "--A", "0", "--v0", "1"], "--E-eff"),
        (["--r1", "0.01", "--rho", "1", "--E", "1e9", "--nu", "0.5", "--gamma", "0", "--A", "0", "--v0", "1"], "--nu = 0.5"),
        (["--r1", "-0.005", "--rho", "1", "--E", "1e9", "--nu", "0.2", "--gamma", "0", "--A", "0", "--v0", "1"],
         "--r1 = -0.005 is out of range; allowed: --r1 > 0"),
        (["--R-eff", "1", "--m-eff", "1", "--E-eff", "1", "--gamma", "0", "--A", "0", "--v0", "1", "--method", "rk4",
          "--rtol", "1e-8"], "--rtol applies only to --method default"),
        (["--R-eff", "1", "--m-eff", "1", "--E-eff", "1", "--gamma", "0", "--A", "0", "--v0", "1",
          "--steps-per-hertz-time", "100"], "--steps-per-hertz-time applies only to --method rk4"),
        (["--r1", "0.01", "--rho", "1", "--E", "1e9", "--nu", "0.2", "--gamma", "0", "--A", "0"], "--v0"),
        (["--R-eff", "1", "--m-eff", "1", "--E-eff", "1", "--r1", "1", "--gamma", "0", "--A", "0", "--v0", "1"], "not both"),
    ],
)
def test_bad_arguments(capsys, args, msg):
    rc, _, err = run(capsys, "collide", *args)
    assert rc == 2 and msg in err


def _write(tmp_path, text):
    p = tmp_path / "in.csv"
    p.write_text(text)
    return p


def test_batch_roundtrip_carries_columns(tmp_path, capsys):
    inp = _write(tmp_path, "label,R_eff,m_eff,E_eff,gamma,A,v0\n"
                           "a,0.0025,2.6e-4,3.7e9,0.37,1e-6,0.1\n"
                           "b,0.0025,2.6e-4,3.7e9,0.37,0,1e-4\n"
                           "c,0.0025,2.6e-4,3.7e9,0,1e-6,0.1\n")
    out = tmp_path / "out.csv"
    rc, _, err = run(capsys, "collide", "--from", str(inp), "--out", str(out))
    assert rc == 0 and "3 collisions" in err
    df = pd.read_csv(out, keep_default_na=False, dtype=str)
    assert list(df["label"]) == ["a", "b", "c"]
    assert KEYS <= set(df.columns)
    assert list(df["stuck"]) == ["false", "true", "false"]
    assert df["J_c"][1] == "inf"
    assert float(df["e"][0]) == collide(0.0025, 2.6e-4, 3.7e9, 0.37, 1e-6, 0.1).e
    assert not list(tmp_path.glob(".tmp-*"))


@pytest.mark.parametrize(
    "text, msg",
    [
        ("R_eff,m_eff,E_eff,gamma,A\n1,1,1,1,1\n", "missing column(s) v0"),
        ("R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,1,1,1\n1,1,x,1,1,1\n", "row 3, column E_eff"),
        ("R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,-1,1,1\n", "row 2, column gamma"),
        ("R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,1,1,\n", "row 2, column v0"),
        ("R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,1,1,nan\n", "row 2, column v0"),
        ("R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,1,1,1,7\n", "cannot be read as CSV"),
        ("R_eff,m_eff,E_eff,gamma,A,v0\n" + "1,1,1,1,1,1\n" * 500 + "1,1,1,1,0,0\n", "row 502, column v0: '0'"),
        ("", "empty file"),
    ],
)
def test_batch_bad_csv(tmp_path, capsys, text, msg):
    inp = _write(tmp_path, text)
    out = tmp_path / "out.csv"
    rc, _, err = run(capsys, "collide", "--from", str(inp), "--out", str(out))
    assert rc == 2 and msg in err
    assert not out.exists()


def test_batch_needs_out(tmp_path, capsys):
    inp = _write(tmp_path, "R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,1,1,1\n")
    rc, _, err = run(capsys, "collide", "--from", str(inp))
    assert rc == 2 and "--out" in err


def test_batch_parquet_and_stdio(tmp_path, capsys, monkeypatch):
    """Parquet in and out by extension; '-' reads stdin (CSV or Parquet) and writes CSV to stdout."""
    import io

    inp = _write(tmp_path, "label,R_eff,m_eff,E_eff,gamma,A,v0\nx,0.0025,2.6e-4,3.7e9,0.37,1e-6,0.1\n"
                           "y,0.0025,2.6e-4,3.7e9,0,1e-6,0.1\n")
    pq_out = tmp_path / "out.parquet"
    assert run(capsys, "collide", "--from", str(inp), "--out", str(pq_out))[0] == 0
    a = pd.read_parquet(pq_out)
    assert list(a["label"]) == ["x", "y"] and a["stuck"].dtype == bool
    assert a["e"][0] == collide(0.0025, 2.6e-4, 3.7e9, 0.37, 1e-6, 0.1).e
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(pq_out.read_bytes())))
    rc, out, err = run(capsys, "collide", "--from", "-", "--out", "-")
    assert rc == 0 and "-> stdout" in err
    b = pd.read_csv(io.StringIO(out))
    assert list(b["label"]) == ["x", "y"] and b["e"][0] == a["e"][0] and b["e_m"][1] == a["e_m"][1]
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(inp.read_bytes())))
    rc, out, _ = run(capsys, "collide", "--from", "-", "--out", "-")
    assert rc == 0 and pd.read_csv(io.StringIO(out))["J_c"][0] == a["J_c"][0]


def test_batch_text_cells_carried_verbatim(tmp_path, capsys):
    inp = _write(tmp_path, 'id,R_eff,m_eff,E_eff,gamma,A,v0\n007,0.0025,2.6e-4,3.7e9,0,1e-6,0.1\n'
                           '"a,b",0.0025,2.6e-4,3.7e9,0,1e-6,0.1\n')
    out = tmp_path / "o.csv"
    assert run(capsys, "collide", "--from", str(inp), "--out", str(out))[0] == 0
    assert list(pd.read_csv(out, dtype=str)["id"]) == ["007", "a,b"]


def test_batch_input_cells_carried_as_written(tmp_path, capsys):
    """CSV input cells come back as written (no reformatting), blanks around a number are accepted,
    and a Parquet output of a CSV input holds the inputs as float64."""
    inp = _write(tmp_path, "R_eff,m_eff,E_eff,gamma,A,v0\n2.50e-3, 2.6e-4 ,3.7E9,0.370,1e-6,.1\n")
    out = tmp_path / "o.csv"
    assert run(capsys, "collide", "--from", str(inp), "--out", str(out))[0] == 0
    row = pd.read_csv(out, dtype=str, keep_default_na=False).iloc[0]
    assert [row[c] for c in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")] == ["2.50e-3", " 2.6e-4 ", "3.7E9", "0.370", "1e-6", ".1"]
    assert float(row["e"]) == collide(0.0025, 2.6e-4, 3.7e9, 0.37, 1e-6, 0.1).e
    pq_out = tmp_path / "o.parquet"
    assert run(capsys, "collide", "--from", str(inp), "--out", str(pq_out))[0] == 0
    df = pd.read_parquet(pq_out)
    assert all(df[c].dtype == float for c in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0"))
    assert df["m_eff"][0] == 2.6e-4 and df["e"][0] == float(row["e"])


def test_batch_out_into_missing_folder(tmp_path, capsys):
    inp = _write(tmp_path, "R_eff,m_eff,E_eff,gamma,A,v0\n1,1,1,1,1,1\n")
    rc, _, err = run(capsys, "collide", "--from", str(inp), "--out", str(tmp_path / "nope" / "o.csv"))
    assert rc == 2 and "--out" in err and "does not exist" in err


def test_batch_failed_integration_exit_3(tmp_path, capsys):
    """RK4 with far too few steps on a heavily damped pair: status < 0 -> exit code 3, rows still written."""
    inp = _write(tmp_path, "R_eff,m_eff,E_eff,gamma,A,v0\n0.0025,2.6e-4,3.7e9,0.37,1e-6,0.1\n"
                           "0.01,459036,3.57434e+09,0.3,9.95974e-05,0.05\n")
    out = tmp_path / "o.csv"
    rc, _, err = run(capsys, "collide", "--from", str(inp), "--out", str(out), "--method", "rk4",
                     "--steps-per-hertz-time", "50")
    df = pd.read_csv(out)
    assert rc == 3 and "1 failed" in err and list(df["status"] >= 0) == [True, False]


def test_version_and_help(capsys):
    from cohesive import __version__

    with pytest.raises(SystemExit) as ex:
        main(["--version"])
    assert ex.value.code == 0 and __version__ in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["collide", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for s in ("exit codes: 0 ok; 2 bad input", "3 an integration failed", "pull-off", "stable-branch-end",
              "Eq. 25", "--method default only", "Parquet"):
        assert s in text, s


def test_console_script_installed():
    r = subprocess.run([sys.executable, "-m", "cohesive.cli", "collide", "--R-eff", "0.0025", "--m-eff", "2.6e-4",
                        "--E-eff", "3.7e9", "--gamma", "0", "--A", "0", "--v0", "0.1", "--json"],
                       capture_output=True, text=True, check=True)
    assert math.isclose(json.loads(r.stdout)["e"], 1.0, abs_tol=1e-9)


def test_batch_csv_blocks_round_trip_exactly(tmp_path, capsys, monkeypatch):
    """Written block by block (each block's writing overlaps the next's integration), the CSV is the same
    bytes as in one block, and every output parses back to collide_batch's float64 exactly."""
    from cohesive.cli import collide as C
    from cohesive.integrator import collide_batch

    rng = np.random.default_rng(4)
    n = 23
    rows = [f"{'q,' if i == 5 else ''}p{i},0.0025,{m:.6g},3.7e9,{g:.3g},1e-6,{v:.4g}"
            for i, (m, g, v) in enumerate(zip(10 ** rng.uniform(-5, -3, n), rng.uniform(0, 0.5, n),
                                              10 ** rng.uniform(-3, -1, n)))]
    for quoted in (False, True):
        body = [r.replace("q,", "") if not quoted else r.replace("q,p5", '"q,p5"') for r in rows]
        inp = _write(tmp_path, "label,R_eff,m_eff,E_eff,gamma,A,v0\n" + "\n".join(body) + "\n")
        one, many = tmp_path / f"one{quoted}.csv", tmp_path / f"many{quoted}.csv"
        assert run(capsys, "collide", "--from", str(inp), "--out", str(one))[0] == 0
        monkeypatch.setattr(C, "BLOCK_ROWS", 4)
        assert run(capsys, "collide", "--from", str(inp), "--out", str(many))[0] == 0
        rc, out, err = run(capsys, "collide", "--from", str(inp), "--out", "-")
        monkeypatch.undo()
        assert rc == 0 and f"{n} collisions" in err
        assert many.read_bytes() == one.read_bytes() == out.encode()
        df = pd.read_csv(many, keep_default_na=False, dtype=str)  # the text as written; Python's float() parses it
        assert df["label"][5] == ("q,p5" if quoted else "p5")
        exact = {k: np.array([float(x) for x in df[k]]) for k in df.columns if k not in ("label", "stuck")}
        ref = collide_batch(*(exact[c] for c in ("R_eff", "m_eff", "E_eff", "gamma", "A", "v0")))
        for k in ("J_c", "J_c_comp", "J_c_rec", "e", "e_m", "t_col", "a_max", "delta_max", "status"):
            assert np.array_equal(exact[k], ref[k]), k
        assert list(df["stuck"]) == ["true" if x else "false" for x in ref["stuck"]]
