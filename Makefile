# Workspace commands. Each one sets the workspace up first if needed (scripts/setup.sh is
# idempotent: a second run only rebuilds) and runs inside scripts/env.sh's environment.
SHELL := /bin/bash
IN_ENV := source scripts/env.sh &&
PYTEST_ARGS ?=
# make demo SCENARIO=circle (a name in lipm_teleop's config/scenarios) or SCENARIO=path/to.yaml
SCENARIO ?= paper_experiment
# make demo SIM=1: the same walk on the MuJoCo simulation (lipm_sim) at RTF x real time. The
# nodes run on the simulated clock, so the walk does not depend on RTF as long as the graph keeps
# its 5 ms periods: at real time it takes 1.2-1.8 of two cores (docs/benchmarks.md), so RTF=1
# walks where nothing else needs them; half real time leaves the graph its periods on two
# cores shared with other work.
SIM ?= 0
RTF ?= 0.5

.PHONY: setup build test test-unit lint bench bench-peers reliability sim-eval demo clean

setup build:
	@bash scripts/setup.sh

# Every test (CI); test-unit: the tier without a ROS graph or the simulator.
test: setup
	@$(IN_ENV) python -m pytest $(PYTEST_ARGS)

test-unit: setup
	@$(IN_ENV) python -m pytest -m unit -n auto $(PYTEST_ARGS)

lint: setup
	@$(IN_ENV) ruff check src tests bench scripts && mypy

# Every bench/bench_*.py, each printing its table, then a compact summary. The node benches
# measure for BENCH_SECONDS (default 60 s each): BENCH_SECONDS=10
# make bench is a quick pass.
bench: setup
	@$(IN_ENV) python bench/run_benches.py

# Side by side with PlaCo and pink (bench/peers.py; neither in make bench nor in make test): the
# peers in a venv of their own, .venv-peers, made and pip-installed from
# bench/peers-requirements.txt on the first run (again when that file changes). PEERS_ROUNDS
# (default 10) rounds of every row on both sides, in alternating order.
PEERS_ROUNDS ?= 10
bench-peers: setup
	@$(IN_ENV) python bench/peers.py --rounds "$(PEERS_ROUNDS)"

# The reliability suite at length (minutes; tests/ros/test_reliability.py is its short version):
# garbage sensors, killed and restarted nodes, target gaps, floods, parameter fuzz, a soak.
# RELIABILITY_SECONDS (default 60) is the length of the long scenarios.
RELIABILITY_SECONDS ?= 60
reliability: setup
	@$(IN_ENV) python bench/reliability.py --seconds "$(RELIABILITY_SECONDS)"

# The paper's gamepad walk through the whole ROS graph: bag, pictures and summary in demo_output/
# (SIM=1: with the simulator in the loop, in demo_output/sim/).
demo: setup
	@$(IN_ENV) walk_demo --scenario "$(SCENARIO)" $(if $(filter 1,$(SIM)),--sim \
		--real-time-factor "$(RTF)" --output demo_output/sim,--output demo_output)

# The simulated experiments (MuJoCo): paper walk, push, ramp; feedback on and off.
sim-eval: setup
	@$(IN_ENV) python -m lipm_sim.sim_eval

clean:
	rm -rf build install log demo_output
