# Wavepilot: `make run` (set up + main job), `make test` (set up + whole suite),
# `make bench` (benchmarks, not part of the suite), `make lint` (ruff).
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-stamp
OUT    ?= out
EXTRAS := dev,viewer,codegen,mpc-extra

.PHONY: run test bench lint venv clean demo

venv: $(STAMP)

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[$(EXTRAS)]'
	@touch $(STAMP)

run: $(STAMP)
	@mkdir -p $(OUT)
	$(VENV)/bin/wavepilot sil --scenario waypoints --log $(OUT)/waypoints.wplog
	$(VENV)/bin/wavepilot log export $(OUT)/waypoints.wplog --rrd $(OUT)/waypoints.rrd

demo: $(STAMP)
	@mkdir -p $(OUT)
	$(VENV)/bin/wavepilot demo --out $(OUT)

test: $(STAMP)
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[$(EXTRAS),bench]'
	$(PY) -m tools.bench $(BENCH)

lint: $(STAMP)
	$(VENV)/bin/ruff check .

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .ruff_cache codegen_build
