# `make run` and `make test` each do every set-up step themselves, idempotently:
# the Vulkan CPU driver (Mesa >= 23 from bookworm-backports), the virtual environment at .venv,
# the package installed editable, and a render probe that explains what is missing if SAPIEN cannot render.
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed-stamp
ARGS ?=
PYTEST_ARGS ?=
# pytest-xdist processes (auto: one per core); 0 runs the tests in the pytest process itself
PYTEST_WORKERS ?= auto

.PHONY: run test setup system probe bench bench-scale lint

run: setup
	$(PY) -m abn_torchrl.pipeline $(ARGS)

test: setup
	$(PY) -m pytest -n $(PYTEST_WORKERS) $(PYTEST_ARGS)

setup: system $(STAMP) probe

system:
	@bash scripts/install_vulkan_driver.sh

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null || { echo "error: $(PYTHON) not found; set PYTHON=/path/to/python3.11" >&2; exit 1; }
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

probe: $(STAMP)
	@$(PY) -m abn_torchrl.probe

bench: setup
	$(PY) benchmarks/env_throughput.py

bench-scale: setup
	$(PY) benchmarks/collector_scale.py

lint: $(STAMP)
	$(PY) -m ruff check abn_torchrl tests benchmarks
