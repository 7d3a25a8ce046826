# Two commands for a fresh machine: `make demo` and `make test`. Both set up .venv first.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip
STAMP := $(VENV)/.installed

# This project's machines carry a CPU build of torch on disk (pip's find-links); installing it
# first keeps pip from resolving `torch` to a multi-GB CUDA build. Elsewhere the line is skipped
# and torch is an ordinary requirement.
LOCAL_TORCH := $(firstword $(wildcard /opt/wheels/torch-2.13.0+cpu-*.whl))

.PHONY: setup test lint demo bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(if $(LOCAL_TORCH),$(PIP) install "torch==2.13.0")
	$(PIP) install -e ".[dev]"
	touch $(STAMP)

lint: setup
	$(VENV)/bin/ruff check .

test: setup lint
	$(PY) -m pytest -q

demo: setup
	$(VENV)/bin/humanoid-walk compare --demo

bench: setup
	$(PY) benchmarks/env_speed.py

clean:
	rm -rf $(VENV) build *.egg-info
