"""Using a closure, the collision map or the integrator needs numpy/numba/scipy only (lazy imports elsewhere)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
HEAVY = ("snakemake", "sklearn", "matplotlib", "pandas", "pyarrow", "jsonschema", "tqdm")


@pytest.mark.parametrize("module", ["cohesive.closures", "cohesive.closures.kernel", "cohesive.integrator",
                                    "cohesive.collision_map"])
def test_import_pulls_in_no_heavy_dependency(module):
    path = SRC / Path(*module.split("."))
    if not (path.exists() or path.with_suffix(".py").exists()):
        pytest.skip(f"{module} is not in this checkout yet")
    code = f"import sys, json; import {module}; print(json.dumps(sorted(m for m in {HEAVY!r} if m in sys.modules)))"
    env = dict(os.environ, PYTHONPATH=str(SRC))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert json.loads(r.stdout.splitlines()[-1]) == [], f"import {module} imports {r.stdout}"
