# gearlib - reproduction of "Bifurcation and chaos analysis for a spur gear pair system with friction".
#
# Newcomer:  make figures   (every paper figure, full resolution, into figures/)
#            make test      (unit tests + notebooks at reduced resolution)
# Both build the project's virtual environment .venv first (make env); nothing else needs installing.
#
# Quick (reduced-resolution) mode: the environment variable GEARLIB_QUICK=1. Each notebook's parameters
# cell reads it (quick = os.environ.get("GEARLIB_QUICK") == "1") and shrinks its sweeps / periods.
# `make test` sets it for the nbval run; `make figures QUICK=1` sets it for papermill too (a fast draft).
#
# All notebooks run with their own folder notebooks/ as working directory (JupyterLab, nbval and papermill
# alike) and with the repository root on PYTHONPATH, so `import gearlib` works without installing it.

SHELL := /bin/bash
.DEFAULT_GOAL := help

# interpreter that creates the venv (used by `make env` only); everything else uses $(PY)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# the stamp is newer than environment.txt <=> the venv is up to date
STAMP  := $(VENV)/.stamp
# seconds allowed per notebook cell in `make test`
NBVAL_TIMEOUT ?= 1800
# `make figures QUICK=1`: reduced-resolution draft of the figures
QUICK  ?=

export MPLBACKEND := Agg
export PYTHONPATH := $(CURDIR)$(if $(PYTHONPATH),:$(PYTHONPATH))

NOTEBOOKS        := $(sort $(wildcard notebooks/*.ipynb))
FIGURE_NOTEBOOKS := $(sort $(wildcard notebooks/0[1-4]_*.ipynb))

.PHONY: help env test test-unit test-notebooks figures bench lab clean

help: ## list the targets
	@echo "gearlib make targets:"
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | awk 'BEGIN {FS = ":.*## "}; {printf "  make %-15s %s\n", $$1, $$2}'
	@echo "Quick mode: GEARLIB_QUICK=1 (set by 'make test' for notebooks; 'make figures QUICK=1' for a draft)."

env: $(STAMP) ## build .venv from environment.txt (no-op when up to date)

$(STAMP): environment.txt
	@if [ ! -x $(PY) ]; then echo "creating $(VENV) with $$($(PYTHON) --version)"; $(PYTHON) -m venv $(VENV); fi
	$(PY) -m pip install -r environment.txt
	@touch $@

PYTEST_UNIT      := $(PY) -m pytest tests
PYTEST_NOTEBOOKS := GEARLIB_QUICK=1 $(PY) -m pytest --nbval-lax --nbval-current-env \
                    --nbval-cell-timeout=$(NBVAL_TIMEOUT) -p no:cacheprovider $(NOTEBOOKS)
NO_NOTEBOOKS_MSG := make test: no notebooks/*.ipynb yet - notebook tests (nbval) skipped

test: env ## unit tests (tests/) and notebooks via nbval at reduced resolution (GEARLIB_QUICK=1)
ifeq ($(NOTEBOOKS),)
	@echo "$(NO_NOTEBOOKS_MSG)"
	$(PYTEST_UNIT)
else
	$(PYTEST_UNIT)
	$(PYTEST_NOTEBOOKS)
endif

test-unit: env ## unit tests only: pytest tests/
	$(PYTEST_UNIT)

test-notebooks: env ## notebooks only: GEARLIB_QUICK=1 pytest --nbval-lax notebooks/*.ipynb
ifeq ($(NOTEBOOKS),)
	@echo "$(NO_NOTEBOOKS_MSG)"
else
	$(PYTEST_NOTEBOOKS)
endif

figures: env ## run notebooks/0[1-4]_*.ipynb headless (papermill) -> build/notebooks/, figures/, reports/
ifeq ($(FIGURE_NOTEBOOKS),)
	@echo "make figures: no figure notebooks yet - expected notebooks/01_*.ipynb .. notebooks/04_*.ipynb"
	@echo "              (they write figures/ and reports/); nothing to run."
else
	@mkdir -p build/notebooks figures reports
	@set -e; for nb in $(FIGURE_NOTEBOOKS); do \
	    out=build/notebooks/$$(basename $$nb); \
	    echo "papermill $$nb -> $$out$(if $(QUICK), (GEARLIB_QUICK=1))"; \
	    $(if $(QUICK),GEARLIB_QUICK=1) $(PY) -m papermill --no-progress-bar -k python3 --cwd notebooks \
	        $$nb $$out; \
	done
	@echo "make figures: done - figures in figures/, reports in reports/, executed notebooks in build/notebooks/"
endif

bench: env ## timing benchmark: python -m gearlib bench
	$(PY) -m gearlib bench

lab: env ## JupyterLab on the project's env (.venv kernel) with notebooks/00_explore.ipynb open
	JUPYTER_PREFER_ENV_PATH=1 $(PY) -m jupyter lab --ServerApp.root_dir=$(CURDIR) \
	    $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS) notebooks/00_explore.ipynb

clean: ## remove build/, figures/ and caches (keeps .venv)
	rm -rf build figures .pytest_cache .numba_cache
	find . -path ./$(VENV) -prune -o \( -name __pycache__ -o -name .ipynb_checkpoints \) -type d -print0 \
	    | xargs -0 rm -rf
