"""Print the lowest versions pyproject.toml allows, one pip requirement per line.

``make test-floors`` installs exactly these (``name==floor`` for every
``name>=floor`` in ``[project] dependencies``) into a fresh virtualenv and runs
the fast tests there, so that every floor is a version the code really runs on.
A dependency without a floor is an error: its floor would be untested.

    python tools/floors.py [pyproject.toml]
"""
import re
import sys
import tomllib
from pathlib import Path


def floors(pyproject: Path) -> list[str]:
    deps = tomllib.loads(pyproject.read_text())["project"]["dependencies"]
    out = []
    for dep in deps:
        m = re.match(r"^\s*([A-Za-z0-9_.\-]+(?:\[[^\]]*\])?)\s*(.*)$", dep)
        name, spec = m.group(1), m.group(2)
        lo = re.search(r">=\s*([0-9][0-9A-Za-z.]*)", spec)
        if lo is None:
            raise SystemExit(f"{pyproject}: dependency {dep!r} has no '>=' floor")
        out.append(f"{name}=={lo.group(1)}")
    return out


if __name__ == "__main__":
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "pyproject.toml"
    print("\n".join(floors(path)))
