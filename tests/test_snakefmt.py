"""The Snakefile and workflow/rules are snakefmt-formatted (pyproject.toml [tool.snakefmt])."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_snakefmt_check():
    pytest.importorskip("snakefmt", reason="snakefmt is in the test extra: pip install -e '.[test]'")
    r = subprocess.run([sys.executable, "-m", "snakefmt", "--check", "Snakefile", "workflow/rules"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, "run: snakefmt Snakefile workflow/rules\n" + r.stdout + r.stderr
