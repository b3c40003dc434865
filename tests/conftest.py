"""Shared fixtures: the paper's ice particles (SPEC section 8)."""
import os

import pytest

from cohesive.physics.properties import identical_pair


@pytest.fixture(scope="session")
def ice_pair():
    """Two ice spheres r = 5 mm, rho = 1000 kg/m^3, E = 7 GPa, nu = 0.25."""
    return identical_pair(0.005, 1000.0, 7.0e9, 0.25)


def pytest_configure(config):
    # the marker of tests/test_slurm.py (pyproject.toml lists the others; registering
    # it here keeps `-m slurm` / `-m "not slurm"` free of unknown-mark warnings)
    config.addinivalue_line("markers", "slurm: needs a SLURM cluster (tools/slurm/start.sh starts a local one)")


def pytest_collection_modifyitems(config, items):
    # The SLURM end-to-end test takes 3-3.5 min of mostly waiting (docs/scale-out.md):
    # it runs when asked for (-m slurm, COHESIVE_SLURM=1 or COHESIVE_REQUIRE_SLURM=1),
    # not in every `make test` on a machine that happens to have sbatch.
    if ("slurm" in (config.option.markexpr or "") or os.environ.get("COHESIVE_SLURM") == "1"
            or os.environ.get("COHESIVE_REQUIRE_SLURM") == "1"):
        return
    skip = pytest.mark.skip(reason="SLURM end-to-end test runs only when asked: pytest -m slurm (docs/scale-out.md)")
    for item in items:
        if item.get_closest_marker("slurm"):
            item.add_marker(skip)
