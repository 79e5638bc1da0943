"""Side by side with PlaCo and pink (``make bench-peers``; not part of ``make bench``).

Run: ``python bench/peers.py [--rounds N] [--no-install]`` from the repository root, in
scripts/env.sh's environment (``make bench-peers`` does both).

The peers live in a venv of their own, ``.venv-peers`` (CPython 3.12, found as
scripts/setup.sh finds it; PlaCo pulls Pinocchio 3, ours is 4), at the exact versions of
``bench/peers-requirements.txt``; it is made and pip-installed on the first run and again
only when that file changes (a stamp of its hash, as scripts/setup.sh). ``bench/_peers_side.py``
measures them there, as a second process that waits idle while our side is measured.

The same on both sides: the Talos URDF our stabilizer loads from example-robot-data (handed
to the peers by path), its half-sitting posture, the timing (single support 0.8 s, double
support 0.2 s, start and end double supports as our 0.8 s weight shifts), CoM height 0.87 m,
sole 0.21 m x 0.13 m, swing height 0.05 m; the footholds: our walk generator's 20 of a walk
commanded step by step (``STEPS``), given to PlaCo as its footsteps after the two standing
feet; the whole-body reference: our walk's 200 Hz targets (soles, CoM, base orientation).

Rows (each side's figures and the ratio ours / peer, from the same run):
  1. a 200 Hz sample: ``WalkGenerator.sample`` / PlaCo's trajectory's four getters (left
     foot, right foot, CoM, ZMP), over every tick of the walk;
  2. reaction to a new command: ``set_command`` + the touch-down tick that fixes the foothold
     the command moves (as bench_walk_core.py times them) / a PlaCo replan 10 footholds ahead
     (``make_supports`` + ``WalkPatternGenerator.replan``, chained as PlaCo's walk loop does)
     at the middle of a single support; one each per step that has 10 footholds ahead;
  3. the whole walk: the generator, the plan, every 200 Hz sample;
  4. single-support samples whose ZMP is outside the support sole's rectangle (not timed);
  5. whole-body tick: ``Stabilizer.update`` / PlaCo's KinematicsSolver (``solve(True)`` +
     ``update_kinematics()``) on the full Talos (38 DoF) and on the legs-only one (18 DoF,
     the other joints locked at half-sitting); our compiled IK alone (``ik_time``);
  6. the same with pink (``solve_ik`` with daqp, ``integrate_inplace``).

Measurement: ``time.perf_counter_ns`` around exactly the work compared, the garbage collector
disabled while timing on both sides; a warm-up pass of every row first, not counted; then
``--rounds`` rounds (default 10), each running every row on both sides, ours first in even
rounds and the peers first in odd ones; each row has the same number of samples on both
sides, and its median and p99 are of all rounds' samples pooled. The first whole-body target
converges (our stabilizer's first tick, 50 steps of each peer's) and is not timed.

When a peer cannot be installed or imported, its rows say so; the exit code is 1 only if no
peer row could be measured at all. Figures depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import gc
import glob
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# lipm_stabilizer from install/ (scripts/env.sh): its compiled kernels exist only in the build
sys.path[:0] = [str(REPO / "src" / "lipm_walk_gen"), str(REPO / "src" / "lipm_common"),
                str(REPO / "bench")]

from _bench_common import machine_note  # noqa: E402

from lipm_common.sides import Side, Support  # noqa: E402
from lipm_common.step_command import StepCommand  # noqa: E402
from lipm_stabilizer.params import StabilizerParams  # noqa: E402
from lipm_stabilizer.stabilizer import Stabilizer  # noqa: E402
from lipm_stabilizer.walk_target import Target  # noqa: E402
from lipm_walk_gen.generator import WalkGenerator  # noqa: E402
from lipm_walk_gen.params import WalkParams  # noqa: E402
from lipm_walk_gen.pattern import PatternSample  # noqa: E402
from lipm_walk_gen.scenarios import (  # noqa: E402
    STOP_STEPS,
    TimedCommand,
    per_step_commands,
    run,
    walk_duration,
)

VENV = REPO / ".venv-peers"
REQUIREMENTS = REPO / "bench" / "peers-requirements.txt"
STAMP = VENV / ".peers-stamp"
PEER_SCRIPT = REPO / "bench" / "_peers_side.py"
PEER_TAG = "PEER "
PEER_GROUPS = {"placo": ("placo",), "pink": ("pin-pink", "daqp")}
"""What each peer needs from the requirements (installed one peer at a time when installing
them all at once fails)."""

WALK = {"single_support_time": 0.8, "double_support_time": 0.2, "com_height": 0.87}
STEPS: tuple[tuple[float, float], ...] = (
    (0.10, 0.00), (0.15, 0.00), (0.20, 0.00), (0.22, 0.05), (0.20, 0.10), (0.18, 0.15),
    (0.16, 0.20), (0.15, 0.15), (0.16, 0.10), (0.18, 0.05), (0.20, 0.00), (0.22, -0.05),
    (0.20, -0.10), (0.18, -0.15), (0.15, -0.10), (0.10, -0.05), (0.05, 0.00), (0.02, 0.00),
)
"""(stride_x [m], turn [rad]) of the 18 commanded steps, each command a new one (a repeated
command costs ``set_command`` nothing); the stop's capture and closing steps make 20."""
REPLAN_AHEAD = 10
WALKS_PER_ROUND = 3
CONVERGE = 50
"""Steps each peer's IK takes on the first target, untimed (our ik_initial_iterations)."""


# ---- the peers' venv ---------------------------------------------------------------------------
def find_python312() -> str | None:
    """CPython 3.12 as scripts/setup.sh finds it: python3.12 on PATH, then pyenv's versions."""
    candidates = [shutil.which("python3.12")]
    pyenv = shutil.which("pyenv")
    if pyenv:
        root = subprocess.run([pyenv, "root"], capture_output=True, text=True).stdout.strip()
        candidates += sorted(glob.glob(f"{root}/versions/3.12*/bin/python3.12"))
    candidates += sorted(glob.glob(str(Path.home() / ".pyenv/versions/3.12*/bin/python3.12")))
    for cand in candidates:
        if not cand or not os.access(cand, os.X_OK):
            continue
        # pyenv shims exist on PATH even when they resolve to no 3.12: ask the interpreter
        # (and not a venv's, such as .venv's python3.12 on PATH in scripts/env.sh)
        check = [cand, "-c", "import sys; sys.exit(sys.version_info[:2] != (3, 12) "
                 "or sys.prefix != sys.base_prefix)"]
        if subprocess.run(check, capture_output=True).returncode == 0:
            return cand
    return None


def _pip(python: Path, args: list[str], log: Path) -> bool:
    with log.open("a") as out:
        out.write(f"\n$ pip install {' '.join(args)}\n")
        out.flush()
        return subprocess.run(
            [str(python), "-m", "pip", "install", "--disable-pip-version-check", "-q",
             "--timeout", "60", *args], stdout=out, stderr=subprocess.STDOUT,
        ).returncode == 0


def _pinned(names: tuple[str, ...]) -> list[str]:
    lines = [ln.split("#")[0].strip() for ln in REQUIREMENTS.read_text().splitlines()]
    return [ln for ln in lines if ln.split("==")[0].lower() in names]


def peers_venv(install: bool) -> tuple[Path | None, list[str]]:
    """The peers' Python (None: no venv) and what to tell about its making."""
    python = VENV / "bin" / "python"
    notes: list[str] = []
    if not python.exists():
        if not install:
            return None, [f"no {VENV.name} (and --no-install)"]
        base = find_python312()
        if base is None:
            return None, ["no CPython 3.12 found (python3.12 on PATH, $(pyenv root)/versions/"
                          "3.12*): the peers cannot be installed"]
        print(f"[peers] creating {VENV.name} with {base}", flush=True)
        made = subprocess.run([base, "-m", "venv", str(VENV)], capture_output=True, text=True)
        if made.returncode != 0:
            return None, [f"{base} -m venv failed: {made.stderr.strip()[-300:]}"]
    want = hashlib.sha256(REQUIREMENTS.read_bytes()).hexdigest()[:16]
    if not install or (STAMP.exists() and STAMP.read_text().strip() == want):
        return python, notes
    log = VENV / "pip-install.log"
    log.write_text("")
    print(f"[peers] pip installing {REQUIREMENTS.relative_to(REPO)} into {VENV.name} "
          f"(log: {log.relative_to(REPO)})", flush=True)
    if _pip(python, ["-r", str(REQUIREMENTS)], log):
        STAMP.write_text(want + "\n")
        return python, notes
    tail = " | ".join(log.read_text().strip().splitlines()[-3:])
    notes.append(f"installing all the peers failed ({tail}); trying each peer alone")
    for peer, names in PEER_GROUPS.items():
        ok = _pip(python, [*_pinned(names), "-c", str(REQUIREMENTS)], log)
        notes.append(f"{peer}: {'installed' if ok else 'could not be installed'} (see {log})")
    return python, notes


class Peer:
    """The peers' process (bench/_peers_side.py): one JSON request, one answer at a time."""

    def __init__(self, python: Path, work: Path) -> None:
        env = {k: v for k, v in os.environ.items() if k not in (
            "PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "LD_LIBRARY_PATH", "AMENT_PREFIX_PATH",
            "CMAKE_PREFIX_PATH", "COLCON_PREFIX_PATH")}  # nothing of our venv
        self.log = work / "peers-stderr.txt"
        self._stderr = self.log.open("w")
        self.proc = subprocess.Popen(
            [str(python), str(PEER_SCRIPT), str(work)], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=self._stderr, text=True, env=env, cwd=work,
        )
        self.setup: dict[str, Any] = self._answer().get("setup", {})

    def _answer(self) -> dict[str, Any]:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            if line.startswith(PEER_TAG):
                answer: dict[str, Any] = json.loads(line[len(PEER_TAG):])
                return answer
        self.proc.wait()
        tail = " | ".join(self.log.read_text().strip().splitlines()[-4:])
        return {"error": f"the peers' process ended (exit {self.proc.returncode}): {tail}"}

    def run(self, row: str, n: int, warmup: bool = False) -> dict[str, Any]:
        if self.proc.poll() is not None:
            return {"error": f"the peers' process has ended (exit {self.proc.returncode})"}
        assert self.proc.stdin is not None
        self.proc.stdin.write(json.dumps({"op": "run", "row": row, "n": n,
                                          "warmup": warmup}) + "\n")
        self.proc.stdin.flush()
        return self._answer()

    def close(self) -> None:
        if self.proc.poll() is None and self.proc.stdin is not None:
            self.proc.stdin.write(json.dumps({"op": "quit"}) + "\n")
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._stderr.close()


# ---- our side ---------------------------------------------------------------------------------
@contextmanager
def no_gc() -> Iterator[None]:
    """Timing without the garbage collector (collected just before)."""
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


def _yaw(quaternion: np.ndarray) -> float:
    return 2.0 * math.atan2(float(quaternion[2]), float(quaternion[3]))


@dataclass
class Walk:
    """Our walk: its parameters, its commands, its samples (the reference of both sides)."""

    params: WalkParams
    schedule: tuple[TimedCommand, ...]
    samples: list[PatternSample]
    generator: WalkGenerator

    @classmethod
    def make(cls) -> Walk:
        params = WalkParams.from_values(WALK)
        schedule = per_step_commands(
            params, [StepCommand(True, stride, 0.0, turn) for stride, turn in STEPS])
        gen = WalkGenerator(params)
        samples = run(gen, schedule, walk_duration(params, len(STEPS) + STOP_STEPS))
        moving = [k for k in range(1, len(samples))
                  if not np.array_equal(samples[k].com, samples[k - 1].com)]
        return cls(params, schedule, samples[: moving[-1] + 1], gen)  # until at rest

    def scenario(self, stab: Stabilizer, ticks: int) -> dict[str, Any]:
        p, robot = self.params, stab.robot
        placed, planned = self.generator.footsteps()
        if planned or len(placed) != len(STEPS) + STOP_STEPS:
            raise RuntimeError(f"the walk has {len(placed)} footholds, not "
                               f"{len(STEPS) + STOP_STEPS}")
        legs = set(robot.reduced.names[1:])
        first = self.samples[0]
        return {
            "urdf": str(stab_urdf(stab)),
            "joint_names": list(robot.full.names),
            "q_ref": robot.q_ref_full.tolist(),
            "locked_joints": [n for n in robot.full.names[2:] if n not in legs],
            "walk": {"rate": p.rate, "gravity": p.gravity, "single_support_time":
                     p.single_support_time, "double_support_time": p.double_support_time,
                     "weight_shift_time": p.weight_shift_time, "com_height": p.com_height,
                     "step_width": p.step_width, "foot_length": p.foot_length,
                     "foot_width": p.foot_width, "swing_height": p.swing_height},
            "stance": {side.label: [float(pose.position[0]), float(pose.position[1]),
                                    _yaw(pose.quaternion)]
                       for side, pose in ((Side.LEFT, first.left_foot),
                                          (Side.RIGHT, first.right_foot))},
            "com0": [float(first.com[0]), float(first.com[1])],
            "footholds": [{"side": f.side.label, "x": float(f.pose.position[0]),
                           "y": float(f.pose.position[1]), "yaw": _yaw(f.pose.quaternion),
                           "touchdown": f.touchdown} for f in placed],
            "ticks": ticks,
            "replans": replans(),
            "replan_ahead": REPLAN_AHEAD,
            "walks_per_round": WALKS_PER_ROUND,
            "ik_weights": {"com": stab.params.ik_com_weight,
                           "base_orientation": stab.params.ik_base_orientation_weight},
            "dt": stab.params.dt,
            "converge": CONVERGE,
        }


def replans() -> int:
    """How many steps have REPLAN_AHEAD footholds ahead: the support foot of the first swing
    and the 20 footholds make 21 supports, a replan at support j needs j + 10 of them."""
    return len(STEPS) + STOP_STEPS + 1 - REPLAN_AHEAD


def stab_urdf(stab: Stabilizer) -> Path:
    from lipm_stabilizer.robot_model import resolve_robot_files

    p = stab.params
    return resolve_robot_files(p.robot, p.urdf_path, p.srdf_path)[0]


def zmp_outside(walk: Walk, n: int) -> dict[str, Any]:
    """Our single-support samples whose ZMP is outside the support sole's rectangle."""
    length, width = walk.params.foot_length, walk.params.foot_width
    single = outside = 0
    worst = 0.0
    for s in walk.samples[:n]:
        if s.support == Support.DOUBLE:
            continue
        single += 1
        foot = s.left_foot if s.support == Support.LEFT else s.right_foot
        yaw = _yaw(foot.quaternion)
        dx, dy = s.zmp[0] - foot.position[0], s.zmp[1] - foot.position[1]
        u = math.cos(yaw) * dx + math.sin(yaw) * dy
        v = -math.sin(yaw) * dx + math.cos(yaw) * dy
        gap = math.hypot(max(abs(u) - length / 2, 0.0), max(abs(v) - width / 2, 0.0))
        if gap > 1e-9:
            outside += 1
            worst = max(worst, gap)
    return {"single": single, "outside": outside, "worst_m": worst}


class Ours:
    """Our rows, on the current build (install/) and src/ of this checkout."""

    def __init__(self, walk: Walk, targets: list[Target]) -> None:
        self.walk, self.targets = walk, targets

    def _commands(self) -> list[TimedCommand]:
        return sorted(self.walk.schedule, key=lambda item: item[0])

    def samples(self, n: int) -> list[int]:
        gen = WalkGenerator(self.walk.params)
        sample, rate, pending = gen.sample, self.walk.params.rate, self._commands()
        ns = [0] * n
        clock = time.perf_counter_ns
        with no_gc():
            for k in range(n):
                t = k / rate
                while pending and pending[0][0] <= t:
                    gen.set_command(pending.pop(0)[1])
                start = clock()
                sample(t)
                ns[k] = clock() - start
        return ns

    def reactions(self, count: int, n: int) -> list[int]:
        """set_command k + the touch-down tick that fixes foothold k, for k = 1..count.

        Command k goes out half a step before foothold k is fixed (per_step_commands), at the
        touch-down of foothold k - 1: the tick whose step_index becomes k."""
        gen = WalkGenerator(self.walk.params)
        sample, rate, pending = gen.sample, self.walk.params.rate, self._commands()
        command: dict[int, int] = {}
        landing: dict[int, int] = {}
        sent = 0
        clock = time.perf_counter_ns
        with no_gc():
            for k in range(n):
                t = k / rate
                while pending and pending[0][0] <= t:
                    cmd = pending.pop(0)[1]
                    start = clock()
                    gen.set_command(cmd)
                    command[sent] = clock() - start
                    sent += 1
                landed = gen.footsteps_landed
                start = clock()
                s = sample(t)
                cost = clock() - start
                if s.step_index != landed:
                    landing[s.step_index] = cost
        return [command[k] + landing[k] for k in range(1, count + 1)]

    def walks(self, n: int, count: int) -> list[int]:
        params, schedule = self.walk.params, self._commands()
        rate = params.rate
        out: list[int] = []
        clock = time.perf_counter_ns
        for _ in range(count):
            with no_gc():
                start = clock()
                gen = WalkGenerator(params)
                sample, pending = gen.sample, list(schedule)
                for k in range(n):
                    t = k / rate
                    while pending and pending[0][0] <= t:
                        gen.set_command(pending.pop(0)[1])
                    sample(t)
                out.append(clock() - start)
        return out

    def ticks(self, targets: list[Target]) -> dict[str, Any]:
        """Stabilizer.update per target, a fresh stabilizer (its first tick, converging from
        the reference posture, not timed); ik_time from its diagnostics."""
        stab = Stabilizer(StabilizerParams.from_values({}))
        stab.update(targets[0])
        update = stab.update
        ns: list[int] = []
        ik: list[int] = []
        sole: list[float] = []
        com: list[float] = []
        clock = time.perf_counter_ns
        with no_gc():
            for target in targets[1:]:
                start = clock()
                out = update(target)
                ns.append(clock() - start)
                d = out.diagnostics
                ik.append(round(d["ik_time"] * 1e9))
                sole.append(d["foot_position_error"])
                com.append(d["com_error"])
        return {"ns": ns, "ik_ns": ik, "failures": stab.faults + stab.unreachable_ticks,
                "sole_err_max": max(sole), "com_err_max": max(com),
                "sole_err_p50": float(np.median(sole))}


# ---- the table -------------------------------------------------------------------------------
@dataclass
class Row:
    label: str
    ours: str  # key of our samples
    peer: str  # key of the peer's samples
    unit: str  # "us" or "ms"


ROWS = (
    Row("1. 200 Hz sample (PlaCo: 4 trajectory getters)", "ours_sample", "placo_sample", "us"),
    Row("2. reaction to a new command (PlaCo: replan 10 ahead)", "ours_reaction",
        "placo_reaction", "us"),
    Row("3. whole 20-step walk at 200 Hz (plan + every sample)", "ours_walk", "placo_walk",
        "ms"),
    Row("5a. whole-body tick vs PlaCo, 38 DoF", "ours_wb", "placo_wb38", "us"),
    Row("5b. whole-body tick vs PlaCo, 18 DoF", "ours_wb", "placo_wb18", "us"),
    Row("5c. our compiled IK alone vs PlaCo, 18 DoF", "ours_ik", "placo_wb18", "us"),
    Row("6a. whole-body tick vs pink (daqp), 38 DoF", "ours_wb", "pink_wb38", "us"),
    Row("6b. whole-body tick vs pink (daqp), 18 DoF", "ours_wb", "pink_wb18", "us"),
    Row("6c. our compiled IK alone vs pink, 18 DoF", "ours_ik", "pink_wb18", "us"),
)
PEER_ROWS = ("placo_sample", "placo_reaction", "placo_walk", "placo_wb38", "placo_wb18",
             "pink_wb38", "pink_wb18")


def _stats(ns: list[int], unit: str) -> tuple[float, float]:
    scale = 1e3 if unit == "us" else 1e6
    a = np.asarray(ns, dtype=float) / scale
    return float(np.median(a)), float(np.percentile(a, 99))


def _number(x: float) -> str:
    return f"{x:.1f}" if x < 99.95 else f"{x:.0f}"


def _figure(ns: list[int] | None, unit: str) -> str:
    if not ns:
        return "n/a"
    med, p99 = _stats(ns, unit)
    return f"{_number(med)} / {_number(p99)} {'µs' if unit == 'us' else 'ms'}"


def _ratio(ours: list[int] | None, peer: list[int] | None, unit: str) -> str:
    if not ours or not peer:
        return "-"
    (om, op), (pm, pp) = _stats(ours, unit), _stats(peer, unit)
    return " / ".join(f"{r:.2f}" if r >= 0.1 else f"{r:.2g}" for r in (om / pm, op / pp))


def _zmp(z: dict[str, Any] | None) -> str:
    if not z:
        return "n/a"
    if not z["outside"]:
        return f"0 of {z['single']}"
    when = (f", all in the first {1e3 * z['latest_s']:.0f} ms of a single support"
            if "latest_s" in z else "")
    return f"{z['outside']} of {z['single']} (farthest {1e3 * z['worst_m']:.1f} mm{when})"


def _residuals(r: dict[str, Any] | None) -> str:
    if not r:
        return "n/a"
    return (f"sole {1e3 * r['sole_err_max']:.2g} mm, CoM {1e3 * r['com_err_max']:.2g} mm"
            + (f", {r['failures']} failed" if r.get("failures") else ""))


class Bench:
    """Both sides' rows, round after round, and what they gave."""

    def __init__(self, ours: Ours, peer: Peer | None, why: dict[str, str], n: int) -> None:
        self.peer, self.n = peer, n
        count = replans()
        targets = ours.targets
        self.ours: dict[str, Callable[[bool], dict[str, Any]]] = {
            "ours_sample": lambda w: {"ns": ours.samples(200 if w else n)},
            "ours_reaction": lambda w: {"ns": ours.reactions(count, n)},
            "ours_walk": lambda w: {"ns": ours.walks(n, 1 if w else WALKS_PER_ROUND)},
            "ours_wb": lambda w: ours.ticks(targets[:200] if w else targets),
        }
        self.peers = [r for r in PEER_ROWS if peer is not None and not why[r.split("_")[0]]]
        self.rounds: dict[str, list[list[int]]] = {}  # key -> each round's samples
        self.extra: dict[str, dict[str, Any]] = {}
        self.errors: dict[str, str] = {}

    def pooled(self, key: str) -> list[int] | None:
        rounds = self.rounds.get(key)
        return [v for r in rounds for v in r] if rounds else None

    def measure(self, key: str, warmup: bool) -> None:
        if key.startswith("ours"):
            result = self.ours[key](warmup)
        else:
            assert self.peer is not None
            result = self.peer.run(key, 200 if warmup else self.n, warmup)
        if "error" in result:
            self.errors[key] = result["error"]
            return
        if warmup:
            return
        self.rounds.setdefault(key, []).append(result.pop("ns"))
        if key == "ours_wb":
            self.rounds.setdefault("ours_ik", []).append(result.pop("ik_ns"))
        previous = self.extra.setdefault(key, {})
        for k, v in result.items():  # failures summed, residuals the worst over the rounds
            previous[k] = previous.get(k, 0) + v if k in ("failures", "failed") else max(
                previous.get(k, v), v)

    def run(self, rounds: int) -> None:
        """A warm-up pass of every row (not counted), then the rounds, ours first in the even
        ones, the peers first in the odd ones."""
        began = time.monotonic()
        for key in [*self.ours, *self.peers]:
            self.measure(key, warmup=True)
        for r in range(rounds):
            sides = [list(self.ours), [k for k in self.peers if k not in self.errors]]
            for group in sides if r % 2 == 0 else sides[::-1]:
                for key in group:
                    self.measure(key, warmup=False)
            print(f"[peers] round {r + 1}/{rounds} done ({time.monotonic() - began:.0f} s)",
                  flush=True)


def start_peers(python: Path | None, walk: Walk, stab: Stabilizer, targets: list[Target],
                work: Path) -> tuple[Peer | None, dict[str, Any], dict[str, str]]:
    """The peers' process on our scenario, its set-up, and why a peer is not measured."""
    if python is None:
        return None, {}, {"placo": "no peers' venv", "pink": "no peers' venv"}
    (work / "scenario.json").write_text(json.dumps(walk.scenario(stab, len(walk.samples))))
    np.savez(work / "targets.npz", targets=np.array([
        [*t.left_foot[0], *t.left_foot[1], *t.right_foot[0], *t.right_foot[1], *t.com,
         *t.base_orientation] for t in targets]))
    peer = Peer(python, work)
    if not peer.setup:
        reason = " | ".join(peer.log.read_text().strip().splitlines()[-3:])
        reason = reason or "the peers' process failed"
        return peer, {}, {"placo": reason, "pink": reason}
    why = {"placo": "", "pink": ""}
    why.update({k: v for k, v in peer.setup["available"].items() if v})
    return peer, peer.setup, why


def report(bench: Bench, walk: Walk, setup: dict[str, Any], why: dict[str, str],
           rounds: int) -> None:
    n = bench.n
    print()
    print(f"bench-peers: {rounds} rounds, {n} ticks of 200 Hz ({n / 200:.1f} s walk, "
          f"{len(STEPS) + STOP_STEPS} footholds); median / p99 of the rounds' samples pooled")
    print()
    print("| row | ours | peer | ratio ours/peer |")
    print("|---|---|---|---|")
    for row in ROWS:
        peer_name = row.peer.split("_")[0]
        o, p = bench.pooled(row.ours), bench.pooled(row.peer)
        missing = f" ({peer_name}: not measured, see above)" if why[peer_name] else ""
        print(f"| {row.label} | {_figure(o, row.unit)} | {_figure(p, row.unit)}{missing} | "
              f"{_ratio(o, p, row.unit)} |")
        if row.ours == "ours_walk":
            placo_zmp = None if why["placo"] else setup.get("placo_zmp")
            print(f"| 4. single-support samples with the ZMP outside the support sole "
                  f"({walk.params.foot_length:.2f} x {walk.params.foot_width:.2f} m) | "
                  f"{_zmp(zmp_outside(walk, n))} | {_zmp(placo_zmp)} | - |")
    print()
    print("samples per side (rounds x per round), the spread of the round medians:")
    for key, per_round in bench.rounds.items():
        unit = "ms" if key.endswith("_walk") else "us"
        medians = [_stats(r, unit)[0] for r in per_round]
        print(f"  {key:<15} {len(per_round)} x {len(per_round[0]):>5}  "
              f"{_number(min(medians))}-{_number(max(medians))} "
              f"{'µs' if unit == 'us' else 'ms'}")
    extra = bench.extra
    print("largest residual over the timed ticks (posture vs target): "
          + "; ".join(f"{k} {_residuals(extra.get(k))}"
                      for k in ("ours_wb", "placo_wb38", "placo_wb18", "pink_wb38", "pink_wb18")
                      if k in extra))
    if extra.get("placo_reaction", {}).get("failed"):
        print(f"PlaCo replans that failed: {extra['placo_reaction']['failed']}")
    if setup:
        pw, rc = setup.get("placo_walk", {}), setup.get("reduced_urdf_check", {})
        if pw:
            print(f"checks: PlaCo's plan lands on our footholds within "
                  f"{1e3 * pw['foothold_error_m']:.3g} mm and ends at {pw['t_end']:.2f} s "
                  f"(ours at rest at {(len(walk.samples) - 1) / 200:.2f} s); the first "
                  f"replan starts its CoM {1e3 * pw['replan_com_jump_m']:.2g} mm from the plan's "
                  f"and stays within {1e3 * pw['replan_com_drift_m']:.2g} mm of it for a step")
        if rc:
            print(f"checks: the legs-only URDF for PlaCo vs pin.buildReducedModel: CoM "
                  f"{rc['com_mm']:.2g} mm, mass {rc['mass_kg']:.2g} kg, soles {rc['soles']:.2g}")
        v = setup["versions"]
        print(f"peers: Python {setup['python']}, placo {v['placo']}, pin-pink {v['pin-pink']}, "
              f"daqp {v['daqp']}, qpsolvers {v['qpsolvers']}, pin {v['pin']}, "
              f"numpy {v['numpy']}")
    print(f"ours: Python {sys.version.split()[0]}, pin {metadata.version('pin')}, "
          f"numpy {np.__version__}; {provenance()}")
    print("timing: time.perf_counter_ns, garbage collector disabled while timing, both sides")
    print(f"machine: {machine_note()}")
    for key, error in bench.errors.items():
        print(f"error in {key}: {error}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--no-install", action="store_true",
                        help=f"use {VENV.name} as it is (no venv made, no pip)")
    args = parser.parse_args()
    print(f"bench-peers: {machine_note()}", flush=True)
    python, notes = peers_venv(not args.no_install)
    for note in notes:
        print(f"[peers] {note}", flush=True)

    walk = Walk.make()
    targets = [Target.of_sample(s) for s in walk.samples]
    stab = Stabilizer(StabilizerParams.from_values({}))
    work = Path(tempfile.mkdtemp(prefix="bench-peers-"))
    peer: Peer | None = None
    try:
        peer, setup, why = start_peers(python, walk, stab, targets, work)
        for name, reason in why.items():
            if reason:
                print(f"[peers] {name}: not measured: {reason}", flush=True)
        n = len(walk.samples)
        t_end = setup.get("placo_walk", {}).get("t_end")
        if t_end is not None:  # the same ticks on both sides
            n = min(n, round(t_end * walk.params.rate) + 1)
        bench = Bench(Ours(walk, targets), peer, why, n)
        bench.run(args.rounds)
    finally:
        if peer is not None:
            peer.close()
        shutil.rmtree(work, ignore_errors=True)
    report(bench, walk, setup, why, args.rounds)
    if not any(k in bench.rounds for k in PEER_ROWS):
        print("bench-peers: no peer could be measured", file=sys.stderr)
        return 1
    return 0


def provenance() -> str:
    """Which code of ours was measured: the walk generator of src/ at this checkout's commit,
    the stabilizer of install/ (its build: the compiled kernels exist only there)."""
    import lipm_stabilizer.stabilizer as module

    done = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True)
    dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--", "src"],
                           capture_output=True, text=True).stdout.strip()
    imported = Path(module.__file__)
    kernels = sorted(imported.parent.glob("_native*.so"))
    when = "at an unknown time"
    if kernels:
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(kernels[0].stat().st_mtime))
    source = REPO / "src" / "lipm_stabilizer" / "lipm_stabilizer" / "stabilizer.py"
    same = source.exists() and source.read_bytes() == imported.read_bytes()
    where = imported.parent
    if where.is_relative_to(REPO):
        where = where.relative_to(REPO)
    return (f"walk generator of src/ at {done.stdout.strip() or 'unknown'}"
            f"{' (modified)' if dirty else ''}, stabilizer of {where} built {when}"
            f"{'' if same else ' (not the one of src/)'}")


if __name__ == "__main__":
    raise SystemExit(main())
