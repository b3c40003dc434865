# The two entry points of the README.  Each installs what it needs first.
PY ?= python3

.PHONY: install install-peer install-slurm results test test-slurm benchmark

install:
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'

# LAMMPS is an optional independent peer for the integrator tests; the
# tests that need it skip with a message when it is absent.
install-peer:
	-@command -v lmp >/dev/null 2>&1 || { (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps >/dev/null) || echo "LAMMPS not installed: peer tests will skip"; }

# A one-node SLURM cluster on this machine for the scale-out test
# (tests/test_slurm.py; tools/slurm/start.sh starts it, the test stops it).
install-slurm: install
	-@command -v sbatch >/dev/null 2>&1 || { (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null) || echo "SLURM not installed: the scale-out test will skip"; }
	$(PY) -m pip install --quiet -e '.[test,slurm]'

results: install
	$(PY) -m snakemake -j2

benchmark: install
	$(PY) benchmarks/bench_collision.py

# The suite includes the SLURM end-to-end test (tests/test_slurm.py): where Slurm
# is installed and we are root it must pass (COHESIVE_REQUIRE_SLURM=1); only
# where it cannot be installed does it skip, with the reason.
REQUIRE_SLURM = $$(command -v sbatch >/dev/null 2>&1 && [ "$$(id -u)" = 0 ] && echo 1 || echo 0)

test: install install-peer install-slurm
	COHESIVE_REQUIRE_SLURM=$(REQUIRE_SLURM) $(PY) -m pytest -n 2 -q

# The SLURM end-to-end test alone (marker `slurm`, ~4 min): a real one-node cluster
# on this machine runs config/test.yaml through profiles/slurm and must give
# the tables of a local run (docs/scale-out.md).
test-slurm: install-slurm
	COHESIVE_REQUIRE_SLURM=1 $(PY) -m pytest -m slurm -q -s tests/test_slurm.py
