# The two commands of the README: `make demo` and `make test`. Both set up what they need.
SHELL := /bin/bash
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test test-random setup lint typecheck bench clean

$(STAMP): pyproject.toml
	@# open3d-cpu needs libusb at import time; install it from Debian's packages if missing.
	@if ! ldconfig -p 2>/dev/null | grep -q 'libusb-1.0.so.0'; then \
	  echo "installing libusb-1.0-0 (needed by open3d)"; \
	  (apt-get update -qq && apt-get install -y -qq libusb-1.0-0 >/dev/null) || \
	  (sudo apt-get update -qq && sudo apt-get install -y -qq libusb-1.0-0 >/dev/null); \
	fi
	@# The dashboard's browser tests drive Debian's Chromium (Playwright never downloads one).
	@if [ ! -x /usr/bin/chromium ]; then \
	  echo "installing chromium (dashboard tests)"; \
	  (apt-get update -qq && apt-get install -y -qq chromium >/dev/null) || \
	  (sudo apt-get update -qq && sudo apt-get install -y -qq chromium >/dev/null); \
	fi
	@test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test]'
	@touch $(STAMP)

setup: $(STAMP)

demo: $(STAMP)
	$(BIN)/frame demo

test: $(STAMP)
	@$(BIN)/ruff check app tests bench migrations
	@set +e; $(BIN)/python -m pytest -q $(PYTEST_ARGS); rc=$$?; \
	 if [ $$rc -eq 5 ]; then echo "pytest collected no tests: failing"; exit 1; fi; exit $$rc

# the whole suite in a shuffled order (pytest-randomly); SEED=N repeats the order it printed
test-random: $(STAMP)
	@set +e; seed=$${SEED:-$$(( RANDOM * 32768 + RANDOM ))}; echo "random order: SEED=$$seed"; \
	 $(BIN)/python -m pytest -q -p randomly --randomly-seed=$$seed $(PYTEST_ARGS); rc=$$?; \
	 if [ $$rc -eq 5 ]; then echo "pytest collected no tests: failing"; exit 1; fi; exit $$rc

typecheck: $(STAMP)
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python bench/metrology_accuracy.py

clean:
	rm -rf .frame .pytest_cache
