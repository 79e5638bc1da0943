"""``walk_demo``: a gamepad scenario through the whole ROS graph, recorded and drawn.

Starts ``stabilizer``, ``walk_generator`` and ``teleop`` (the walk graph of
``config/walk_graph.yaml``, as the launch file starts it) in a ROS domain of its own, records
the walk topics (and ``footstep_plan``) into a rosbag2 bag from raw subscriptions, then starts
``virtual_gamepad`` with the scenario. When the gamepad has played it (it exits; after a
scenario's goal, once the goal has its result), every started process is stopped (also on
Ctrl-C, SIGTERM or a failure: SIGINT to each process group, SIGKILL after a grace period) and
``plot_walk`` draws the bag into the output directory.

With ``--sim`` the MuJoCo ``simulator`` closes the loop (the graph's ``sim`` argument: the
stabilizer's targets go to its servo as ``joint_command``, the nodes run on its ``/clock``), the
bag adds ``SIM_TOPICS`` (the stabilizer's targets and measured ZMP, the ground truth) and the
gamepad waits until the simulated robot has taken up the stabilizer's posture (``SIM_SETTLE``).

    walk_demo [--scenario paper_experiment|circle|plans_and_goals|FILE] [--output DIR] [--sim]
"""

from __future__ import annotations

import argparse
import importlib
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from types import FrameType
from typing import TextIO

import rclpy
from rclpy.context import Context
from rclpy.experimental import EventsExecutor
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions

from lipm_analysis import plot_walk
from lipm_analysis.bag_io import PLAN_TOPICS, SIM_TOPICS, WALK_TOPICS, BagWriter, bag_writer
from lipm_bringup.dds import localhost_env
from lipm_bringup.graph import NodeSpec, load_graph
from lipm_teleop.params import DEFAULT_PROFILE
from lipm_teleop.scenario import Goal, ScenarioError, load_scenario
from lipm_teleop.virtual_gamepad import DEFAULT_SCENARIO, RESULT_TIMEOUT, scenario_path

BAG_NAME = "walk_demo_bag"
READY_TIMEOUT = 60.0  # [s] for the nodes to come up (the stabilizer loads the robot)
STOP_GRACE = 5.0  # [s] between SIGINT and SIGKILL
GAMEPAD_SLACK = 30.0  # [s] beyond the gamepad's longest run before the run counts as hung
PROGRESS_PERIOD = 1.0  # [s]
# [s] of stabilizer output before the gamepad plays, with the simulator: the simulated servo
# blends from the posture it holds to the commanded one over its start_blend_time (1 s).
SIM_SETTLE = 2.0
TARGET_RATE = 200.0  # [Hz] of the stabilizer's output (one per walk_target)
DOMAIN_IDS = range(1, 102)  # the ROS domains the demo picks one of (from its PID), off 0


def walk_graph(
    scenario: Path, profile: str, sim: bool, real_time_factor: float
) -> tuple[list[NodeSpec], NodeSpec]:
    """The walk graph's nodes with these options: the others, and the virtual gamepad (started
    once they are up)."""
    nodes = load_graph().resolve({
        "scenario": str(scenario), "profile": profile, "sim": "true" if sim else "false",
        "real_time_factor": f"{real_time_factor:g}",
    })
    gamepads = [n for n in nodes if n.executable == "virtual_gamepad"]
    if len(gamepads) != 1:
        raise DemoError("config/walk_graph.yaml must start one virtual_gamepad with a scenario")
    return [n for n in nodes if n is not gamepads[0]], gamepads[0]


class DemoError(RuntimeError):
    """The demo cannot go on; the message says why and where the logs are."""


class Interrupted(Exception):  # noqa: N818 (a stop request, not an error)
    """SIGTERM (or SIGINT) asked the demo to stop."""


class InterruptHandler:
    """SIGINT and SIGTERM raise ``Interrupted``, except inside ``deferred()``, which raises it
    when the block ends: a process being started is then on the list that ``stop_all`` ends
    (a Ctrl-C between its fork and the list's append left it running)."""

    def __init__(self) -> None:
        self._pending: list[str] | None = None

    def __call__(self, signum: int, _frame: FrameType | None) -> None:
        name = signal.Signals(signum).name
        if self._pending is None:
            raise Interrupted(name)
        self._pending.append(name)

    @contextmanager
    def deferred(self) -> Iterator[None]:
        self._pending = []
        try:
            yield
        finally:
            pending, self._pending = self._pending, None
            if pending:
                raise Interrupted(pending[0])


_interrupt = InterruptHandler()


@dataclass
class Started:
    name: str
    popen: subprocess.Popen[bytes]
    log: Path

    def tail(self, lines: int = 15) -> str:
        text = self.log.read_text(errors="replace").splitlines()[-lines:]
        return "\n".join(f"    {line}" for line in text)


@dataclass
class Processes:
    """Processes this run started, each in its own session; ``stop_all`` ends exactly them."""

    env: dict[str, str]
    log_dir: Path
    started: list[Started] = field(default_factory=list)

    def start(self, spec: NodeSpec) -> Started:
        log = self.log_dir / f"{spec.executable}.log"
        with _interrupt.deferred(), log.open("wb") as out:
            popen = subprocess.Popen(
                spec.argv(), env=self.env, stdout=out, stderr=subprocess.STDOUT,
                start_new_session=True,
            )
            proc = Started(spec.executable, popen, log)
            self.started.append(proc)
        return proc

    def check_alive(self, *, except_for: Started | None = None) -> None:
        for proc in self.started:
            if proc is not except_for and (code := proc.popen.poll()) is not None:
                raise DemoError(
                    f"{proc.name} exited early with code {code}; log {proc.log}:\n{proc.tail()}"
                )

    def stop_all(self) -> None:
        running = [p for p in self.started if p.popen.poll() is None]
        for proc in running:
            os.killpg(proc.popen.pid, signal.SIGINT)
        deadline = time.monotonic() + STOP_GRACE
        for proc in running:
            try:
                proc.popen.wait(timeout=max(deadline - time.monotonic(), 0.1))
            except subprocess.TimeoutExpired:
                os.killpg(proc.popen.pid, signal.SIGKILL)
                proc.popen.wait()


def _message_class(msgtype: str) -> type:
    package, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


class Recorder:
    """Raw subscriptions to the writer's topics: each message goes into the bag as received.

    The graph is ready once ``min_outputs`` stabilizer outputs (on ``output``: ``joint_states``,
    or ``joint_command`` with the simulator) are recorded."""

    def __init__(
        self, context: Context, writer: BagWriter, topics: dict[str, str], output: str,
        min_outputs: int,
    ) -> None:
        self.node = rclpy.create_node("walk_demo_recorder", context=context)
        self.executor = EventsExecutor(context=context)
        self.executor.add_node(self.node)
        self._writer = writer
        self._output, self._min_outputs = output, min_outputs
        self.last_target: bytes | None = None
        self._joys: list[bytes] = []  # the first and the latest Joy
        self._walk_target = _message_class(WALK_TOPICS["walk_target"])
        self._joy = _message_class(WALK_TOPICS["joy"])
        for topic, msgtype in topics.items():
            self.node.create_subscription(
                _message_class(msgtype), topic, partial(self._on_message, topic),
                QoSProfile(depth=1000), raw=True,
            )

    def _on_message(self, topic: str, data: bytes) -> None:
        self._writer.write(topic, time.time_ns(), data)
        if topic == "walk_target":
            self.last_target = data
        elif topic == "joy":
            self._joys[1:] = [data]

    def spin_once(self) -> None:
        self.executor.spin_once(timeout_sec=0.02)

    def graph_ready(self, node_names: set[str]) -> bool:
        """The nodes are up and the stabilizer has solved its first targets."""
        return self._writer.counts[self._output] >= self._min_outputs and node_names <= set(
            self.node.get_node_names()) and all(
            self.node.count_publishers(t) > 0 for t in ("walk_target", self._output,
                                                        "step_command")
        )

    def step_index(self) -> int:
        if self.last_target is None:
            return 0
        return int(deserialize_message(self.last_target, self._walk_target).step_index)

    def scenario_time(self) -> float:
        """[s] played so far, by the Joy stamps (on the gamepad's clock, simulated or not)."""
        if not self._joys:
            return 0.0
        first, last = (deserialize_message(d, self._joy).header.stamp for d in
                       (self._joys[0], self._joys[-1]))
        return (last.sec - first.sec) + (last.nanosec - first.nanosec) * 1e-9

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()


class Progress:
    """One short line per period: on a terminal rewritten in place, else every few periods."""

    def __init__(self, out: TextIO, duration: float) -> None:
        self._out, self._duration = out, duration
        self._tty = out.isatty()
        self._next = time.monotonic()
        self._lines = 0

    def update(self, writer: BagWriter, recorder: Recorder, force: bool = False) -> None:
        now = time.monotonic()
        if now < self._next and not force:
            return
        self._next = now + PROGRESS_PERIOD
        self._lines += 1
        c = writer.counts
        line = (
            f"[walk_demo] scenario {recorder.scenario_time():5.1f} / "
            f"{self._duration:g} s  steps {recorder.step_index():2d}  recorded walk_target "
            f"{c['walk_target']}, "
            f"joint_states {c['joint_states']}, joy {c['joy']}"
        )
        if self._tty:
            self._out.write(f"\r{line}\033[K" + ("\n" if force else ""))
        elif force or self._lines % 5 == 1:
            self._out.write(line + "\n")
        self._out.flush()


def _wait_for_graph(recorder: Recorder, processes: Processes, names: set[str]) -> None:
    deadline = time.monotonic() + READY_TIMEOUT
    while not recorder.graph_ready(names):
        processes.check_alive()
        if time.monotonic() > deadline:
            raise DemoError(f"the nodes {sorted(names)} did not come up in {READY_TIMEOUT:g} s")
        recorder.spin_once()


def record(
    scenario: Path, duration: float, bag: Path, profile: str, domain: int, sim: bool = False,
    real_time_factor: float = 1.0, result_wait: float = 0.0,
) -> None:
    """Run the graph (with the simulator at ``real_time_factor`` if ``sim``) with the scenario
    and record it into ``bag``; stop everything after. ``result_wait``: [s] the gamepad may
    play on beyond the scenario's ``duration`` (for a goal's result)."""
    env = {**os.environ, **localhost_env(domain)}  # this machine only, over UDP (``dds``)
    os.environ.update(env)  # this process's recorder joins the same domain
    log_dir = bag.parent / "logs"
    log_dir.mkdir(parents=True, exist_ok=True)
    processes = Processes(env, log_dir)
    context = Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    try:
        topics = {**WALK_TOPICS, **PLAN_TOPICS, **(SIM_TOPICS if sim else {})}
        with bag_writer(bag, topics) as writer:
            output, settle = ("joint_command", round(SIM_SETTLE * TARGET_RATE)) if sim else (
                "joint_states", 1)
            recorder = Recorder(context, writer, topics, output, settle)
            try:
                nodes, gamepad_spec = walk_graph(scenario, profile, sim, real_time_factor)
                for spec in nodes:
                    processes.start(spec)
                _wait_for_graph(recorder, processes, {spec.executable for spec in nodes})
                print(f"[walk_demo] nodes up (ROS_DOMAIN_ID={domain}); playing {scenario}")
                # Teleop (on joy) or walk_generator (on footstep_plan), and the recorder: the
                # bag holds the scenario from its start.
                gamepad = processes.start(gamepad_spec.with_params(("min_subscribers", "2")))
                progress = Progress(sys.stdout, duration)
                longest = (duration + result_wait) / real_time_factor
                deadline = time.monotonic() + longest + GAMEPAD_SLACK
                while gamepad.popen.poll() is None:
                    processes.check_alive(except_for=gamepad)
                    if time.monotonic() > deadline:
                        raise DemoError(f"virtual_gamepad still running after "
                                        f"{longest:g} s")
                    recorder.spin_once()
                    progress.update(writer, recorder)
                progress.update(writer, recorder, force=True)
                if gamepad.popen.returncode != 0:
                    raise DemoError(
                        f"virtual_gamepad exited with code {gamepad.popen.returncode}; log "
                        f"{gamepad.log}:\n{gamepad.tail()}"
                    )
            finally:
                # A second Ctrl-C must not cut the clean-up short.
                signal.signal(signal.SIGINT, signal.SIG_IGN)
                signal.signal(signal.SIGTERM, signal.SIG_IGN)
                processes.stop_all()
                recorder.close()
    finally:
        rclpy.try_shutdown(context=context)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="walk_demo", description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default=DEFAULT_SCENARIO,
                        help="a name in lipm_teleop's config/scenarios or a scenario YAML file "
                        "(default: %(default)s)")
    parser.add_argument("--output", type=Path, default=Path("demo_output"),
                        help="directory for the bag, pictures and summary (default: %(default)s)")
    parser.add_argument("--profile", default=DEFAULT_PROFILE,
                        help="gamepad profile of teleop and the virtual gamepad "
                        "(default: %(default)s)")
    parser.add_argument("--sim", action="store_true",
                        help="walk the MuJoCo simulation of the robot (lipm_sim's simulator) "
                        "instead of the kinematic one")
    parser.add_argument("--real-time-factor", type=float, default=1.0,
                        help="with --sim: simulated seconds per wall-clock second (the nodes "
                        "run on the simulated clock; default: %(default)s)")
    parser.add_argument("--domain-id", type=int, default=None,
                        help="ROS_DOMAIN_ID, 0..232 (default: one of "
                        f"{DOMAIN_IDS[0]}..{DOMAIN_IDS[-1]} picked from the PID)")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if args.real_time_factor <= 0.0:
        parser.error("--real-time-factor must be positive")
    if args.domain_id is not None and not 0 <= args.domain_id <= 232:
        parser.error("--domain-id must be in 0..232 (the ROS 2 domain ids)")
    scenario = scenario_path(args.scenario).resolve()
    try:
        played = load_scenario(scenario)
    except ScenarioError as err:
        print(f"walk_demo: {err}", file=sys.stderr)
        return 2
    output: Path = args.output.resolve()
    bag = output / BAG_NAME
    output.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(bag, ignore_errors=True)  # this tool's previous recording
    domain = args.domain_id
    if domain is None:
        domain = DOMAIN_IDS[os.getpid() % len(DOMAIN_IDS)]
    previous = signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, _interrupt)
    began = time.monotonic()
    try:
        record(scenario, played.duration, bag, args.profile, domain, args.sim,
               args.real_time_factor, RESULT_TIMEOUT if played.has(Goal) else 0.0)
    except Interrupted as stop:
        print(f"\nwalk_demo: stopped by {stop}; every started process is stopped. "
              f"Partial recording: {bag}", file=sys.stderr)
        return 130
    except DemoError as err:
        print(f"\nwalk_demo: {err}", file=sys.stderr)
        return 1
    finally:
        signal.signal(signal.SIGTERM, previous)
        signal.signal(signal.SIGINT, signal.default_int_handler)
    label = f"walk_demo{' --sim' if args.sim else ''}, scenario {scenario.stem}"
    written = plot_walk.write_outputs(bag, output, label)
    print(f"[walk_demo] done in {time.monotonic() - began:.0f} s; wrote into {output}/:")
    for path in [bag, *written]:
        print(f"    {path.relative_to(output)}")
    return 0
