# The two entry points of the README.  Each installs what it needs first,
# into a project virtual environment (PEP 668: a distribution's Python refuses
# `pip install` outside one).  Override with `make VENV=/path/to/venv ...`;
# PYTHON is the interpreter that creates it (Python >= 3.11 with venv).
PYTHON ?= python3
VENV ?= .venv
PY ?= $(VENV)/bin/python
# the optional extras installed into the venv (make EXTRAS=test,slurm ...)
EXTRAS ?= test

.PHONY: install install-peer install-slurm results test test-slurm test-floors benchmark venv docs-figures

# Create the venv.  Debian/Ubuntu ship `venv` without ensurepip in a separate
# package (python3-venv): installed here when we are root, otherwise a clear
# message says what to install.
$(PY):
	@command -v $(PYTHON) >/dev/null 2>&1 || { \
	  echo "cohesive needs Python >= 3.11 with venv; '$(PYTHON)' not found (make PYTHON=/path/to/python3.11 ...)." >&2; exit 1; }
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else 1)' || { \
	  echo "cohesive needs Python >= 3.11; '$(PYTHON)' is $$($(PYTHON) --version 2>&1)." >&2; \
	  echo "Install one, or run: make PYTHON=/path/to/python3.11 ..." >&2; exit 1; }
	@$(PYTHON) -c 'import venv, ensurepip' 2>/dev/null || { \
	  pkg="python3-venv python$$($(PYTHON) -c 'import sys; print("%d.%d" % sys.version_info[:2])')-venv"; \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "installing $$pkg (Python's venv module without ensurepip)"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$pkg >/dev/null; \
	  else \
	    echo "Python's venv module is missing (Debian/Ubuntu: sudo apt-get install $$pkg)." >&2; exit 1; \
	  fi; }
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

venv: $(PY)

install: $(PY)
	$(PY) -m pip install --quiet -e '.[$(EXTRAS)]'

# LAMMPS is an optional independent peer for the integrator tests, gfortran
# builds the Fortran closure example; the tests that need them skip when absent.
install-peer:
	-@command -v lmp >/dev/null 2>&1 || { (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq lammps >/dev/null) || echo "LAMMPS not installed: peer tests will skip"; }
	-@command -v gfortran >/dev/null 2>&1 || { (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gfortran >/dev/null) || echo "gfortran not installed: the Fortran closure test will skip"; }

# A one-node SLURM cluster on this machine for the scale-out test
# (tests/test_slurm.py; tools/slurm/start.sh starts it, the test stops it).
install-slurm: install
	-@command -v sbatch >/dev/null 2>&1 || { (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null) || echo "SLURM not installed: the scale-out test will skip"; }
	$(PY) -m pip install --quiet -e '.[test,slurm]'

results: install
	$(PY) -m snakemake -j2

benchmark: install
	$(PY) benchmarks/bench_collision.py

# The example figures in docs/img/ (docs/img/README.md): the tiny test config run in its own
# work folder (never results/), the figures copied from there.
DOCS_WORK ?= .docs-figures
DOCS_FIGURES = results/figures/fig3.png results/figures/fig5.png results/figures/parity/tiny/jc_power.png
docs-figures: install
	$(PY) -m snakemake $(DOCS_FIGURES) -j2 -d $(DOCS_WORK) --configfile $(CURDIR)/config/test.yaml
	cp $(DOCS_WORK)/results/figures/fig3.png $(DOCS_WORK)/results/figures/fig5.png docs/img/
	cp $(DOCS_WORK)/results/figures/parity/tiny/jc_power.png docs/img/parity_jc_power.png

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

# The fast tests on the lowest dependency versions pyproject.toml allows
# (tools/floors.py turns every `name>=floor` into `name==floor`), in a fresh
# virtualenv: proves the floors true.  Not part of `make test` (~10 min here,
# mostly installing; numba's first compile on the old versions).
FLOORS_VENV ?= .venv-floors
test-floors: venv
	rm -rf $(FLOORS_VENV)
	$(PYTHON) -m venv $(FLOORS_VENV)
	$(FLOORS_VENV)/bin/python -m pip install --quiet $$($(PY) tools/floors.py) pytest hypothesis pytest-xdist
	$(FLOORS_VENV)/bin/python -m pip install --quiet --no-deps -e .
	$(FLOORS_VENV)/bin/python -m pip list --format=freeze | grep -iE "^($$($(PY) tools/floors.py | sed 's/\[.*\]//; s/==.*//' | paste -sd'|'))=="
	COHESIVE_SLURM=0 $(FLOORS_VENV)/bin/python -m pytest -n 2 -q -m "not slow"

