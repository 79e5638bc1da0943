# Workspace commands. Each one sets the workspace up first if needed (scripts/setup.sh is
# idempotent: a second run only rebuilds) and runs inside scripts/env.sh's environment.
SHELL := /bin/bash
IN_ENV := source scripts/env.sh &&
PYTEST_ARGS ?=

.PHONY: setup build test lint bench clean

setup build:
	@bash scripts/setup.sh

test: setup
	@$(IN_ENV) python -m pytest $(PYTEST_ARGS)

lint: setup
	@$(IN_ENV) ruff check src tests bench scripts

bench: setup
	@$(IN_ENV) for b in bench/bench_*.py; do echo "== $$b"; python "$$b" || exit 1; done

clean:
	rm -rf build install log demo_output
