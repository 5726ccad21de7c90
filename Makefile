# csph: the two set-up commands (each installs what it needs into .venv on its own)
#   make run    create .venv, install csph, run cases/slope_2to1.yaml
#   make test   create .venv, install csph with test extras, run the tests and the linter
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
CASE ?= cases/slope_2to1.yaml
SPACING ?=
SPACING_ARG := $(if $(SPACING),--spacing $(SPACING),)

.PHONY: run test test-fast docs lint bench validate validate-study sweep check-cases clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -qq --upgrade pip

# -qq: pip shows errors only (not setuptools' notice on every editable install)
$(VENV)/.installed: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install -qq -e .
	touch $@

$(VENV)/.installed-test: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install -qq -e '.[test]'
	touch $@ $(VENV)/.installed

run: $(VENV)/.installed
	$(BIN)/csph run $(CASE) $(SPACING_ARG)

test: $(VENV)/.installed-test
	$(BIN)/python -m pytest -q
	$(BIN)/ruff check .

$(VENV)/.installed-docs: pyproject.toml | $(BIN)/activate
	$(BIN)/pip install -qq -e '.[docs]'
	touch $@

# the manual as a static site in site/; a broken link or anchor fails it
docs: $(VENV)/.installed-docs
	$(BIN)/mkdocs build --strict --quiet

# the edit loop: the tests without the whole-scene ones (pytest -m "not slow"), and the linter
test-fast: $(VENV)/.installed-test
	$(BIN)/python -m pytest -q -m "not slow"
	$(BIN)/ruff check .

lint: $(VENV)/.installed-test
	$(BIN)/ruff check .

bench: $(VENV)/.installed
	$(BIN)/csph bench --sizes 20000,40000,100000 --first-step --json runs/bench.json

# the paper's validation at its spacing, both schemes side by side; the error-against-run-time
# sweep, the still tank, the propagation and dam-break validations of the paper's scheme; the
# walls' of the default, Stokes' layer and the progressive wave's mean flow (about an hour on 2 cores)
VALIDATE_SPACINGS ?= 0.04,0.03,0.02
validate: $(VENV)/.installed
	$(BIN)/csph validate zhang2001 --scheme paper,modern
	$(BIN)/csph validate zhang2001 --scheme paper --spacings $(VALIDATE_SPACINGS) --out runs/validate/convergence
	$(BIN)/csph validate still_tank --scheme paper
	$(BIN)/csph validate propagation --scheme paper
	$(BIN)/csph validate dambreak --scheme paper
	$(BIN)/csph validate loads
	$(BIN)/csph validate stokes
	$(BIN)/csph validate progressive_streaming
	$(BIN)/csph validate surface_gauge

# the absorbing paddle and the damping zone (3 runs, about 20 min on one core), the vertical
# wall's bed streaming against Longuet-Higgins, both schemes (2 runs, about 40 min on 2 cores),
# and the study's three flumes at rest (3 runs, about 25 min on one core)
validate-study: $(VENV)/.installed
	$(BIN)/csph validate absorption
	$(BIN)/csph validate streaming
	$(BIN)/csph validate still_water

# the breakwater-slope study: sweeps/slopes.yaml (the three slopes x the paper's and the modern
# scheme) on a local Dask cluster, one run a core (docs/user/sweeps.md), then the report.
# `make sweep SPACING=0.02` runs a quick, coarser sweep into runs/dx0.02/.
SWEEP_DIR := $(if $(SPACING),runs/dx$(SPACING),runs)
SWEEP_RUNS := $(if $(SPACING),runs/dx$(SPACING),runs/slopes)
sweep: $(VENV)/.installed
	$(BIN)/csph sweep sweeps/slopes.yaml $(if $(SPACING),--set fluid.spacing=$(SPACING) --out runs/dx$(SPACING),)
	$(BIN)/csph compare $(SWEEP_RUNS) --out $(SWEEP_DIR)/slopes

check-cases: $(VENV)/.installed
	for c in cases/*.yaml; do $(BIN)/csph check $$c > /dev/null || exit 1; done

clean:
	rm -rf runs
