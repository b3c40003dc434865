"""The repository stands alone: no file cites the external SPEC; docs/model.md states the model instead."""
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TEXT = (".py", ".md", ".smk", ".yaml", ".rst", ".in", ".cff", ".toml", ".c")


def test_no_reference_to_an_external_spec():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    bad = []
    for f in files:
        if f.endswith(TEXT) and f != "tests/test_repo_stands_alone.py" and (ROOT / f).is_file():
            for i, line in enumerate((ROOT / f).read_text(errors="replace").splitlines(), 1):
                if re.search(r"\bSPEC\b", line):
                    bad.append(f"{f}:{i}: {line.strip()}")
    assert not bad, "cite docs/model.md instead of SPEC:\n" + "\n".join(bad)


def test_model_page_has_the_cited_sections():
    text = (ROOT / "docs/model.md").read_text()
    for n in range(1, 10):
        assert re.search(rf"^## {n}\. ", text, re.M), n
