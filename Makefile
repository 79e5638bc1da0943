# Workspace commands. Each one sets the workspace up first if needed (scripts/setup.sh is
# idempotent: a second run only rebuilds) and runs inside scripts/env.sh's environment.
SHELL := /bin/bash
IN_ENV := source scripts/env.sh &&
PYTEST_ARGS ?=
# make demo SCENARIO=circle (a name in lipm_teleop's config/scenarios) or SCENARIO=path/to.yaml
SCENARIO ?= paper_experiment

.PHONY: setup build test lint bench sim-eval demo clean

setup build:
	@bash scripts/setup.sh

test: setup
	@$(IN_ENV) python -m pytest $(PYTEST_ARGS)

lint: setup
	@$(IN_ENV) ruff check src tests bench scripts

bench: setup
	@$(IN_ENV) for b in bench/bench_*.py; do echo "== $$b"; python "$$b" || exit 1; done

# The paper's gamepad walk through the whole ROS graph: bag, pictures and summary in demo_output/.
demo: setup
	@$(IN_ENV) walk_demo --scenario "$(SCENARIO)" --output demo_output

# The simulated experiments of issue 7 (MuJoCo): paper walk, push, ramp; feedback on and off.
sim-eval: setup
	@$(IN_ENV) python -m lipm_sim.sim_eval

clean:
	rm -rf build install log demo_output
