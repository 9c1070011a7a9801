# Quick start (README): `make all` installs into .venv and regenerates/verifies everything;
# `make test` runs the whole test suite.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.installed-stamp

.PHONY: all test install bench clean

all: $(STAMP)
	$(VENV)/bin/derive all

test: $(STAMP)
	$(PY) -m pytest -n 2 -q

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test]'
	touch $@

bench: $(STAMP)
	$(PY) -m pip install -q -e '.[bench]'
	$(PY) bench/bench_ik.py
	$(PY) bench/bench_c.py
	$(PY) bench/bench_ik_boundary.py

clean:
	rm -rf $(VENV) build *.egg-info
