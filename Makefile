# subcert: `make verify` re-proves every paper under proofs/, `make test` runs the tests.
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: verify test bench install clean

install: $(STAMP)

# A fresh machine has only python3: create the venv and install the package with its test deps.
$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

# Both start many Python processes (pytest's workers, the CLI in subprocesses, verify's workers): with bytecode
# caches switched off in the environment, each would compile every module again.
WITH_PYC := env -u PYTHONDONTWRITEBYTECODE

verify: $(STAMP)
	$(WITH_PYC) $(VENV)/bin/subcert verify proofs --out reports

# One worker per core; loadgroup keeps the tests that share the he2025 audit in one worker (it is made once).
test: $(STAMP)
	$(WITH_PYC) $(PY) -m pytest -q -n auto --dist loadgroup

bench: $(STAMP)
	$(PY) bench/bench_analyze.py
	$(PY) bench/bench_region1d.py
	$(PY) bench/bench_region_peer.py
	$(PY) bench/bench_region_boxes.py
	$(PY) bench/bench_region2d_exact.py
	$(PY) bench/bench_regularity.py

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .hypothesis
