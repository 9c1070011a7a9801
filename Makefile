# Quick start (README): `make all` installs into .venv and regenerates/verifies everything;
# `make test` runs the whole test suite.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.installed-stamp
# The editable install compiles the generated C into the package (derive.native.compiled, setup.py):
# a checksum of those sources, rewritten only when it changes, makes a change of them reinstall.
C_STAMP = $(VENV)/.c-sources-stamp
C_SOURCES = generated/c/ade_*.c generated/c/ade_*.h derive/native/*.c

.PHONY: all test install wheel-check bench fuzz pil mutate clean FORCE

all: $(STAMP)
	$(VENV)/bin/derive all

test: $(STAMP)
	$(PY) -m pytest -n 2 -q

install: $(STAMP)

$(STAMP): pyproject.toml setup.py $(C_STAMP)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip uninstall -q -y derive 2>/dev/null || true  # this project's distribution name before derive-ade
	$(PY) -m pip install -q -e '.[test]'
	touch $@

$(C_STAMP): FORCE
	@mkdir -p $(VENV)
	@sum=$$(cat $(C_SOURCES) | cksum); [ "$$(cat $@ 2>/dev/null)" = "$$sum" ] || echo "$$sum" > $@

# The package as a user installs it: wheel, fresh venv outside the checkout, CLI and API tests (CI runs it).
wheel-check:
	.ci/wheel_check $(PYTHON)

bench: $(STAMP)
	$(PY) -m pip install -q -e '.[bench]'
	$(PY) bench/bench_ik.py
	$(PY) bench/bench_c.py
	$(PY) bench/bench_ik_boundary.py
	$(PY) bench/bench_traj.py
	$(PY) bench/bench_pil.py

# Firmware in the loop (docs/pil.md): a scenario of `derive sim` with the controller's firmware image on an
# emulated Cortex-M4F; `make pil SCENARIO=payload-step FW_OPT=O2`. Needs the ARM toolchain and QEMU.
SCENARIO ?= line
FW_OPT ?= Os
pil: $(STAMP)
	$(VENV)/bin/derive sim $(SCENARIO) --pil --fw-opt $(FW_OPT)

# libFuzzer + ASan/UBSan harnesses of every public C function, double and float (docs/testing.md):
# `make fuzz` runs each for FUZZ_SECONDS (default 60), or FUZZ_RUNS executions if given; FUZZ=ik
# picks harnesses (ik, ik/float, ...), FUZZ_JOBS how many run at once (default: the CPU count).
FUZZ_SECONDS ?= 60
fuzz: $(STAMP)
	$(PY) tests/fuzz/fuzz.py $(if $(FUZZ_JOBS),--jobs $(FUZZ_JOBS)) run \
	    $(if $(FUZZ_RUNS),--runs $(FUZZ_RUNS),--seconds $(FUZZ_SECONDS)) $(FUZZ)

# Mutation testing (docs/testing.md, "Mutation testing"), in temporary copies of the checkout (never
# written): every curated mutant of the hand-written C and the templates (regenerated and rebuilt each),
# then mutmut 3.8 over the Python layers, MUTATE_PER_LAYER mutants drawn per layer (0: all) within
# MUTATE_MINUTES each. Prints the score per layer; fails when a mutant survives unexplained.
MUTATE_LAYERS ?= symbolic ik calibrate emit
MUTATE_PER_LAYER ?= 40
MUTATE_MINUTES ?= 15
mutate: $(STAMP)
	$(PY) -m pip install -q -e '.[mutate]'
	@rc=0; $(PY) tests/mutation/curated.py || rc=1; \
	$(PY) tests/mutation/mutmut_layers.py $(MUTATE_LAYERS) --per-layer $(MUTATE_PER_LAYER) \
	    --minutes $(MUTATE_MINUTES) || rc=1; exit $$rc

clean:
	rm -rf $(VENV) build dist *.egg-info derive/native/_ade_*.so
