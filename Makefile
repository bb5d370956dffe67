# gearlib - reproduction of "Bifurcation and chaos analysis for a spur gear pair system with friction".
#
# Newcomer:  make figures   (every paper figure, full resolution, into figures/)
#            make test      (unit tests + notebooks at reduced resolution)
# Developer: make test-fast (the unit tests marked neither slow nor subprocess, pytest.ini)
# Both build the project's virtual environment .venv first (make env); nothing else needs installing.
#
# .venv holds the locked environment (requirements.lock, resolved from the pins in environment.txt by
# `make lock`) and gearlib itself installed editable (pyproject.toml): `import gearlib` works from any
# directory with .venv/bin/python, and nothing sets PYTHONPATH.
#
# Quick (reduced-resolution) mode: the environment variable GEARLIB_QUICK=1. Each notebook's parameters
# cell reads it and shrinks its sweeps / periods. `make test` sets it for the nbval run; `make figures
# QUICK=1` sets it for papermill too (a fast draft).
#
# Notebooks are jupytext pairs: notebooks/NN_name.py (percent format, the source) and NN_name.ipynb (what
# JupyterLab, nbval and papermill open). `make sync` brings each pair in step after an edit of either side.
#
# Wide vectors: on AVX-512 machines the kernels are about 1.5x faster when LLVM may use 512-bit vectors,
# which numba does not do by default. The commands of test, figures, bench and lab run with
# NUMBA_CPU_FEATURES = the host's features plus -prefer-256-bit (WIDE_VECTORS=0 keeps numba's default). The bits of every result are the same
# either way (no fast-math; docs/design.md, "Wide vectors").

SHELL := /bin/bash
.DEFAULT_GOAL := help

# interpreter that creates the venv (used by `make env` only); everything else uses $(PY)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# the stamp is newer than its inputs <=> the venv is up to date
STAMP  := $(VENV)/.stamp
# seconds allowed per notebook cell in `make test`
NBVAL_TIMEOUT ?= 1800
# `make figures QUICK=1`: reduced-resolution draft of the figures
QUICK  ?=
WIDE_VECTORS ?= 1

export MPLBACKEND := Agg
# numpy's AVX-512 code paths (SVML) give float64 cos, sin, exp, log, ... that differ from libm's in the last
# bits, and the coefficient tables and stiffness integrals are computed with them: the same inputs then give
# other bits on an AVX-512 host than on an AVX2 one. With these dispatch targets off, numpy uses the same
# paths on both (libm's results, tests/test_host_independence.py; docs/design.md, "Reproducibility").
export NPY_DISABLE_CPU_FEATURES := X86_V4 AVX512_ICL AVX512_SPR
# NUMBA_CPU_FEATURES=<host features>,-prefer-256-bit on AVX-512 hosts (nothing elsewhere), for the commands
# below; expanded when a recipe runs, i.e. after `make env` has built .venv
# (gearlib/_environment.py, the rule the command line and tests/conftest.py apply too; WIDE_VECTORS=0 passes
# GEARLIB_WIDE_VECTORS=0 on, so that a `python -m gearlib` the tests start keeps numba's default as well)
WIDE     = $(if $(filter 1,$(WIDE_VECTORS)),$(shell $(PY) -m gearlib._environment 2>/dev/null),GEARLIB_WIDE_VECTORS=0)
# $(call run,command): print the command, run it with the wide-vector setting
run      = @echo '$(1)$(if $(filter NUMBA%,$(WIDE)),  [wide vectors],)'; $(WIDE) $(1)

NOTEBOOKS        := $(sort $(wildcard notebooks/*.ipynb))
FIGURE_NOTEBOOKS := $(sort $(filter-out notebooks/00_%,$(wildcard notebooks/[0-9][0-9]_*.ipynb)))
# notebooks/06_your_gear runs once more per gear file here (the loop above runs it for its default, the paper's
# pair): papermill -p gear_file ../<file>, figures named after the file's stem in figures/your_gear/
GEAR_FILES       := examples/stage_31_62_m4.toml

.PHONY: help env lock sync test test-fast test-unit test-notebooks figures bench lab clean

help: ## list the targets
	@echo "gearlib make targets:"
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | awk 'BEGIN {FS = ":.*## "}; {printf "  make %-15s %s\n", $$1, $$2}'
	@echo "Quick mode: GEARLIB_QUICK=1 (set by 'make test' for notebooks; 'make figures QUICK=1' for a draft)."

env: $(STAMP) ## build .venv from requirements.lock and install gearlib editable (no-op when up to date)

$(STAMP): requirements.lock pyproject.toml
	@if [ ! -x $(PY) ]; then echo "creating $(VENV) with $$($(PYTHON) --version)"; $(PYTHON) -m venv $(VENV); fi
	$(PY) -m pip install --disable-pip-version-check -q -r requirements.lock
	$(PY) -m pip install --disable-pip-version-check -q --no-deps --no-build-isolation -e .
	@touch $@

lock: ## resolve environment.txt into requirements.lock (a fresh throw-away venv), then `make env`
	rm -rf build/lockenv
	$(PYTHON) -m venv build/lockenv
	build/lockenv/bin/python -m pip install --disable-pip-version-check -q -r environment.txt
	{ echo "# The whole resolved environment of gearlib (make lock, from environment.txt); make env installs it."; \
	  build/lockenv/bin/python -m pip freeze --all --exclude-editable | grep -v '^pip=='; } > requirements.lock
	rm -rf build/lockenv

sync: env ## bring every jupytext pair notebooks/NN_name.py <-> .ipynb in step (the newer side wins)
	$(VENV)/bin/jupytext --sync $(NOTEBOOKS)

PYTEST_UNIT      := $(PY) -m pytest --durations=15 tests
# nbval executes copies of the notebooks in build/nbval/notebooks/ (a kernel runs in its notebook's folder), so
# that their reduced-resolution figures and reports go to build/nbval/figures/ and build/nbval/reports/ and
# never over those of `make figures` in figures/ and reports/
NBVAL_DIR        := build/nbval
NBVAL_NOTEBOOKS  := $(patsubst notebooks/%,$(NBVAL_DIR)/notebooks/%,$(NOTEBOOKS))
NBVAL_COPY       := rm -rf $(NBVAL_DIR) && mkdir -p $(NBVAL_DIR)/notebooks && cp $(NOTEBOOKS) $(NBVAL_DIR)/notebooks/ && \
                    cp -r examples $(NBVAL_DIR)/
PYTEST_NOTEBOOKS := GEARLIB_QUICK=1 $(PY) -m pytest --nbval-lax --nbval-current-env \
                    --nbval-cell-timeout=$(NBVAL_TIMEOUT) -p no:cacheprovider $(NBVAL_NOTEBOOKS)

# the numba kernels compiled first, their groups side by side (gearlib.engine.kernel_cache: two processes; the tests
# and notebooks then load them from numba's cache instead of compiling them one after the other)
COMPILE := $(PY) -m gearlib compile

test: env ## unit tests (tests/) and notebooks via nbval at reduced resolution (GEARLIB_QUICK=1, into build/nbval/)
	$(call run,$(COMPILE))
	$(call run,$(PYTEST_UNIT))
	@$(NBVAL_COPY)
	$(call run,$(PYTEST_NOTEBOOKS))

test-fast: env ## the developer's loop: the unit tests that are neither slow nor start a process (a minute or less)
	$(call run,$(COMPILE))
	$(call run,$(PY) -m pytest -q -m "not slow and not subprocess" tests)

test-unit: env ## unit tests only: pytest tests/
	$(call run,$(COMPILE))
	$(call run,$(PYTEST_UNIT))

test-notebooks: env ## notebooks only: GEARLIB_QUICK=1 pytest --nbval-lax on copies in build/nbval/notebooks/
	@$(NBVAL_COPY)
	$(call run,$(PYTEST_NOTEBOOKS))

figures: env ## run the figure notebooks headless, FIGURE_JOBS at once (papermill; 06 also per GEAR_FILES) -> figures/, reports/
	@mkdir -p build/notebooks figures reports
	$(call run,$(COMPILE))
	@$(MAKE) --no-print-directory -j$(FIGURE_JOBS) $(FIGURE_RUNS)
	@echo "make figures: done - figures in figures/, reports in reports/, executed notebooks in build/notebooks/"

# One papermill run per notebook (and per extra gear file of 06), FIGURE_JOBS of them side by side (default:
# the machine's cores): the scorecard of notebook 01 is mostly serial Python, so the maps of 05 and the
# notebook 06 runs take the other core meanwhile. 02-04 read the scorecard rows 01 leaves in build/cache,
# so they start after it (order-only prerequisites); every result is the same bits whatever the order
# (docs/design.md, "Reproducibility"). Measured on the 2-core Zen 5 EPYC: docs/engine.md, "make figures".
FIGURE_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
FIGURE_NB_RUNS   := $(patsubst notebooks/%.ipynb,figure-%,$(FIGURE_NOTEBOOKS))
FIGURE_GEAR_RUNS := $(patsubst examples/%.toml,figure-06_your_gear-%,$(GEAR_FILES))
FIGURE_RUNS      := $(FIGURE_NB_RUNS) $(FIGURE_GEAR_RUNS)
PAPERMILL         = $(WIDE) $(if $(QUICK),GEARLIB_QUICK=1) $(PY) -m papermill --no-progress-bar -k python3 --cwd notebooks
.PHONY: $(FIGURE_RUNS)
figure-02_speed figure-03_damping figure-04_backlash: | figure-01_validation
$(FIGURE_NB_RUNS): figure-%:
	@echo "papermill notebooks/$*.ipynb -> build/notebooks/$*.ipynb$(if $(QUICK), (GEARLIB_QUICK=1))"
	@$(PAPERMILL) notebooks/$*.ipynb build/notebooks/$*.ipynb
$(FIGURE_GEAR_RUNS): figure-06_your_gear-%:
	@echo "papermill notebooks/06_your_gear.ipynb -p gear_file ../examples/$*.toml -> build/notebooks/06_your_gear_$*.ipynb$(if $(QUICK), (GEARLIB_QUICK=1))"
	@$(PAPERMILL) -p gear_file ../examples/$*.toml notebooks/06_your_gear.ipynb build/notebooks/06_your_gear_$*.ipynb

bench: env ## timing benchmark: python -m gearlib bench
	$(call run,$(PY) -m gearlib bench)

lab: env ## JupyterLab on the project's env (.venv kernel) with notebooks/00_explore.ipynb open
	$(WIDE) JUPYTER_PREFER_ENV_PATH=1 $(PY) -m jupyter lab --ServerApp.root_dir=$(CURDIR) \
	    $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS) notebooks/00_explore.ipynb

clean: ## remove build/, figures/ and caches (keeps .venv)
	rm -rf build figures .pytest_cache .numba_cache
	find . -path ./$(VENV) -prune -o \( -name __pycache__ -o -name .ipynb_checkpoints \) -type d -print0 \
	    | xargs -0 rm -rf
