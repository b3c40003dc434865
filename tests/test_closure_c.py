"""docs/examples/closure.c (evaluating a closure from C) and docs/examples/closure.f90 (from Fortran,
through bind(C)) against Closure.predict, every form."""
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from test_closures import DIMS, closures_of_every_form

DOCS = Path(__file__).resolve().parents[1] / "docs"
SRC = DOCS / "examples" / "closure.c"
FORTRAN = DOCS / "examples" / "closure.f90"


def _check_reader(exe, tmp_path):
    """Run a built reader (``exe FLAT < points``) on closures of every form against ``predict``."""
    forms = set()
    for c, pts in closures_of_every_form():
        ia, fa = c.kernel_arrays()
        flat = tmp_path / f"{c.name}.flat"
        flat.write_text(" ".join(map(str, ia)) + "\n" + " ".join(map(repr, map(float, fa))) + "\n")
        args = [pts[k].to_numpy() for k in DIMS]
        x = np.column_stack(args)
        x[0, 5] *= 1e-3  # one point far outside the fitted range (v0 / 1000)
        lines = "\n".join(" ".join(repr(float(v)) for v in row) for row in x)
        out = subprocess.run([str(exe), str(flat)], input=lines, capture_output=True, text=True, check=True).stdout
        got = np.array([list(map(float, ln.split())) for ln in out.splitlines()])
        assert got.shape == (len(x), 2), c.name
        want = c.predict(*x.T, on_out_of_range="ignore")
        np.testing.assert_allclose(got[:, 0], want, rtol=1e-12, err_msg=c.name)
        np.testing.assert_array_equal(got[:, 1] == 1, ~c.out_of_range(c.input_matrix(*x.T)), err_msg=c.name)
        forms.add(c.form)
    assert forms == {"power", "exp", "series", "poly"}


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) on PATH")
def test_c_reference_equals_predict(tmp_path):
    exe = tmp_path / "closure"
    subprocess.run(["cc", "-O2", "-std=c99", "-Wall", "-Werror", "-DCLOSURE_MAIN", str(SRC), "-lm", "-o", str(exe)],
                   check=True, capture_output=True, text=True)
    _check_reader(exe, tmp_path)


@pytest.mark.skipif(shutil.which("cc") is None or shutil.which("gfortran") is None,
                    reason="no C compiler (cc) or gfortran on PATH")
def test_fortran_through_bind_c_equals_predict(tmp_path):
    obj, exe = tmp_path / "closure.o", tmp_path / "closure_f"
    subprocess.run(["cc", "-O2", "-std=c99", "-Wall", "-Werror", "-c", str(SRC), "-o", str(obj)],
                   check=True, capture_output=True, text=True)
    subprocess.run(["gfortran", "-O2", "-std=f2008", "-Wall", "-Werror", "-J", str(tmp_path), str(FORTRAN), str(obj),
                    "-lm", "-o", str(exe)], check=True, capture_output=True, text=True)
    _check_reader(exe, tmp_path)


def test_documented_fortran_interface_is_the_tested_one():
    """The interface block shown in docs/using-closures.md is the one in the tested closure.f90."""
    doc = (DOCS / "using-closures.md").read_text()
    block = doc[doc.index("```fortran\n") + len("```fortran\n"):]
    block = block[: block.index("```")]
    squash = lambda t: " ".join(t.split())  # noqa: E731  (indentation may differ)
    assert "cohesive_closure_eval" in block and "cohesive_closure_in_range" in block
    assert squash(block) in squash(FORTRAN.read_text())
