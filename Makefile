# The two entry points of the README.  Each installs what it needs first.
PY ?= python3

.PHONY: install install-peer results test benchmark

install:
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'

# LAMMPS is an optional independent peer for the integrator tests; the
# tests that need it skip with a message when it is absent.
install-peer:
	-@command -v lmp >/dev/null 2>&1 || { (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps >/dev/null) || echo "LAMMPS not installed: peer tests will skip"; }

results: install
	$(PY) -m snakemake -j2

test: install install-peer
	$(PY) -m pytest -n 2 -q
