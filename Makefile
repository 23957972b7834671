# origami-spring — fresh machine: `make demo` or `make test` (each creates .venv and installs).
# The install resolves with uv (a fresh venv, cold cache: 25 s against pip's 108 s, the same versions). It does
# not compile bytecode (pip did, for every package): the tests write the caches of what they import, even where
# PYTHONDONTWRITEBYTECODE is set, since without them each of the suite's ~25 processes compiles its imports.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint typecheck bench clean install chromium aot

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet 'uv>=0.5'
	$(BIN)/uv pip install --quiet --python $(BIN)/python -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

# The solver's kernels compiled ahead of time for this machine (about 20-40 s on 2 cores; nothing to do when
# current; bytecode written, as for the tests: its five worker processes import numba): a process then runs
# a path without numba's ~0.4 s start-up. Out of date after an edit of a kernel
# module, they are simply not used (the numba dispatchers run) until this runs again.
aot: $(STAMP)
	env -u PYTHONDONTWRITEBYTECODE $(BIN)/python -m origami_spring.solver.aot

demo: aot
	$(BIN)/origami-spring reproduce --out demo-output

lint: $(STAMP)
	$(BIN)/ruff check src tests examples benchmarks
	$(BIN)/ruff format --check src tests examples benchmarks

typecheck: $(STAMP)
	$(BIN)/mypy src

# The studio's browser tests drive Debian's Chromium; install it when missing and we are root.
# Without it they skip loudly (ORIGAMI_SPRING_REQUIRE_BROWSER=1, set by .ci/run, makes that a failure).
chromium:
	@if [ ! -x /usr/bin/chromium ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; \
	  else \
	    echo "!!! /usr/bin/chromium missing and not root: the studio browser tests will skip"; \
	  fi; \
	fi

# The type check (mypy on src/) is one test of the suite (tests/test_typecheck.py, which conftest.py puts
# first): the two pytest workers share its minute of CPU (fresh clone, no cache). Run beside pytest at the lowest
# priority it got few cycles while both workers were busy, then ran alone on one core for ~50 s after them.
test: aot lint chromium
	env -u PYTHONDONTWRITEBYTECODE $(BIN)/python -m pytest -n 2 tests

bench: aot
	$(BIN)/python benchmarks/run_all.py

clean:
	rm -rf $(VENV) demo-output example-output .pytest_cache .mypy_cache .ruff_cache
	find src -name '_aot_*' -path '*__pycache__*' -delete
