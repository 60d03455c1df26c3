# The two commands of the README. Each sets itself up: a virtual environment in .venv with the
# package and its test dependencies, rebuilt when pyproject.toml changes.
VENV ?= .venv
PYTHON ?= python3
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
OUT ?= out

.PHONY: study test bench compare clean

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; assert sys.version_info >= (3, 11), "tailless needs Python >= 3.11"'
	@$(PYTHON) -m venv $(VENV) || { echo "python3 -m venv failed: on Debian run 'apt-get install python3-venv'"; exit 1; }
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

study: $(STAMP)
	$(VENV)/bin/tailless study --out $(OUT)/study

test: $(STAMP)
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) benchmarks/meshing.py
	$(PY) benchmarks/steady.py
	$(PY) benchmarks/panel_convergence.py
	$(PY) benchmarks/ice101_paper.py
	$(PY) benchmarks/study.py
	$(PY) benchmarks/interactive.py --no-study
	$(PY) benchmarks/simulation.py
	$(PY) benchmarks/memory.py
	$(PY) benchmarks/unsteady.py
	$(PY) benchmarks/cfd.py

compare: $(STAMP)
	$(PY) -m pip install --quiet -e '.[compare]'
	$(PY) benchmarks/compare_aerosandbox.py
	$(PY) benchmarks/compare_avl.py

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache
