"""Shared fixtures: the paper's ice particles (docs/model.md §8)."""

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
