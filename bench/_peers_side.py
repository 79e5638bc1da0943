"""The peers' side of ``bench/peers.py`` (``make bench-peers``): PlaCo and pink, measured in
their own venv (``.venv-peers``, ``bench/peers-requirements.txt``).

Run by ``peers.py`` only: ``python bench/_peers_side.py SCENARIO_DIR``. The scenario (written
by ``peers.py`` from our walk generator) holds the timing, the footholds, the whole-body targets
and the robot: the URDF file our stabilizer loads, its reference posture and the joints that
the legs-only model locks. This script imports neither our packages nor anything of our venv.

Protocol: one JSON request per line on stdin (``{"op": "run", "row": ..., "n": ...,
"warmup": ...}`` or ``{"op": "quit"}``), one answer per request on stdout, on a line starting
with ``PEER `` (anything else on stdout, e.g. a library's own message, is ignored by
``peers.py``). The first answer, unrequested, is the set-up: versions, what could be imported
(a peer that cannot be is reported with the reason, and its rows are not run), the checks.
Each timed row returns its samples in nanoseconds (``time.perf_counter_ns`` around exactly the
work compared, the garbage collector disabled while timing).
"""

from __future__ import annotations

import gc
import json
import math
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

TAG = "PEER "
FRAMES = (("left_foot", "left_sole_link"), ("right_foot", "right_sole_link"),
          ("trunk", "base_link"))
"""Frames PlaCo's HumanoidRobot needs (its names) and the Talos links they are fixed to: the
soles our stabilizer's IK controls and the floating base whose orientation it controls."""


def reply(message: dict[str, Any]) -> None:
    print(TAG + json.dumps(message), flush=True)


def version(dist: str) -> str:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


@contextmanager
def no_gc() -> Iterator[None]:
    """Timing without the garbage collector (collected just before)."""
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


# ---- the robot ------------------------------------------------------------------------------
def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()])


def write_placo_urdf(src: Path, dst: Path, locked: dict[str, float]) -> None:
    """Talos's URDF for PlaCo: without geometry (kinematics and inertias only), with PlaCo's
    frames (``FRAMES``), the joints of ``locked`` made fixed at their angle (the legs-only
    model; the URDF parser then merges their links' inertias as pin.buildReducedModel does)."""
    import pinocchio as pin

    tree = ET.parse(src)
    root = tree.getroot()
    for link in root.findall("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    for joint in root.findall("joint"):
        name = joint.get("name", "")
        if name not in locked:
            continue
        origin = joint.find("origin")
        if origin is None:
            origin = ET.SubElement(joint, "origin")
        xyz = _floats(origin.get("xyz"), "0 0 0")
        rpy = _floats(origin.get("rpy"), "0 0 0")
        axis_element = joint.find("axis")
        axis = _floats(None if axis_element is None else axis_element.get("xyz"), "1 0 0")
        axis = axis / np.linalg.norm(axis)
        rotation = pin.rpy.rpyToMatrix(*rpy)
        if joint.get("type") == "prismatic":
            xyz = xyz + rotation @ axis * locked[name]
        else:  # revolute, continuous
            rotation = rotation @ pin.AngleAxis(locked[name], axis).matrix()
        origin.set("xyz", " ".join(f"{v:.17g}" for v in xyz))
        origin.set("rpy", " ".join(f"{v:.17g}" for v in pin.rpy.matrixToRpy(rotation)))
        joint.set("type", "fixed")
        for tag in ("axis", "limit", "mimic", "safety_controller"):
            for element in joint.findall(tag):
                joint.remove(element)
    for frame, parent in FRAMES:
        ET.SubElement(root, "link", name=frame)
        joint = ET.SubElement(root, "joint", name=f"{frame}_placo_frame", type="fixed")
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=frame)
        ET.SubElement(joint, "origin", xyz="0 0 0", rpy="0 0 0")
    tree.write(dst)


class Models:
    """The full (38-DoF) and legs-only (18-DoF) Talos as our stabilizer builds them, and the
    URDF files PlaCo loads for each."""

    def __init__(self, scenario: dict[str, Any], work: Path) -> None:
        import pinocchio as pin

        self.full = pin.buildModelFromUrdf(scenario["urdf"], pin.JointModelFreeFlyer())
        if list(self.full.names) != scenario["joint_names"]:
            raise RuntimeError("the peers' Pinocchio builds Talos with other joints than ours")
        self.q_full = np.array(scenario["q_ref"])
        locked = scenario["locked_joints"]
        self.reduced = pin.buildReducedModel(
            self.full, [self.full.getJointId(n) for n in locked], self.q_full)
        self.q_reduced = np.concatenate([self.q_full[:7], [
            self.q_full[self.full.idx_qs[self.full.getJointId(self.reduced.names[j])]]
            for j in range(2, self.reduced.njoints)]])
        angles = {n: float(self.q_full[self.full.idx_qs[self.full.getJointId(n)]])
                  for n in locked}
        self.urdf = {38: work / "talos_placo_38.urdf", 18: work / "talos_placo_18.urdf"}
        write_placo_urdf(Path(scenario["urdf"]), self.urdf[38], {})
        write_placo_urdf(Path(scenario["urdf"]), self.urdf[18], angles)

    def model(self, dof: int) -> Any:
        return self.full if dof == 38 else self.reduced

    def q0(self, dof: int) -> np.ndarray:
        return (self.q_full if dof == 38 else self.q_reduced).copy()

    def check_reduced_urdf(self) -> dict[str, float]:
        """How far the legs-only URDF (PlaCo's) is from pin.buildReducedModel (pink's, ours):
        mass, CoM and soles at the reference posture."""
        import pinocchio as pin

        urdf = pin.buildModelFromUrdf(str(self.urdf[18]), pin.JointModelFreeFlyer())
        if list(urdf.names) != list(self.reduced.names):
            raise RuntimeError("the legs-only URDF has other joints than the reduced model")
        out = {}
        datas = [m.createData() for m in (urdf, self.reduced)]
        coms = [pin.centerOfMass(m, d, self.q_reduced) for m, d in
                zip((urdf, self.reduced), datas, strict=True)]
        out["com_mm"] = 1e3 * float(np.linalg.norm(coms[0] - coms[1]))
        out["mass_kg"] = abs(sum(i.mass for i in urdf.inertias)
                             - sum(i.mass for i in self.reduced.inertias))
        worst = 0.0
        for m, d in zip((urdf, self.reduced), datas, strict=True):
            pin.framesForwardKinematics(m, d, self.q_reduced)
        for sole in ("left_sole_link", "right_sole_link"):
            a = datas[0].oMf[urdf.getFrameId(sole)]
            b = datas[1].oMf[self.reduced.getFrameId(sole)]
            worst = max(worst, float(np.linalg.norm(pin.log6(a.actInv(b)).vector)))
        out["soles"] = worst
        return out


# ---- the whole-body tick -----------------------------------------------------------------------
class Tick:
    """One whole-body IK step per target (a peer's), with its residuals measured apart."""

    failures = 0

    def step(self, row: np.ndarray) -> None:
        raise NotImplementedError

    def residuals(self, row: np.ndarray) -> tuple[float, float]:
        """Worst sole position error and CoM error [m] of the posture against ``row``."""
        raise NotImplementedError


class PlacoTick(Tick):
    """PlaCo's KinematicsSolver on a HumanoidRobot: frame tasks on both soles, a CoM task, an
    orientation task on the trunk (the floating base), weights as our IK's (1, 1, 0.1); joint
    and velocity limits on; ``solve(True)`` then ``update_kinematics()``."""

    def __init__(self, urdf: Path, model: Any, q0: np.ndarray, row: np.ndarray,
                 weights: dict[str, float], dt: float) -> None:
        import pinocchio as pin
        import placo

        self.pin = pin
        robot = placo.HumanoidRobot(str(urdf), placo.Flags.ignore_collisions)
        if list(robot.model.names) != list(model.names):
            raise RuntimeError(f"PlaCo's model of {urdf.name} has other joints than ours")
        robot.state.q = q0
        robot.update_kinematics()
        solver = placo.KinematicsSolver(robot)
        solver.enable_joint_limits(True)
        solver.enable_velocity_limits(True)
        solver.dt = dt
        self.left = solver.add_frame_task("left_foot", pin.XYZQUATToSE3(row[0:7]).homogeneous)
        self.left.configure("left_foot", "soft", 1.0, 1.0)
        self.right = solver.add_frame_task("right_foot", pin.XYZQUATToSE3(row[7:14]).homogeneous)
        self.right.configure("right_foot", "soft", 1.0, 1.0)
        self.com = solver.add_com_task(row[14:17])
        self.com.configure("com", "soft", weights["com"])
        self.trunk = solver.add_orientation_task("trunk", pin.Quaternion(row[17:21]).matrix())
        self.trunk.configure("trunk", "soft", weights["base_orientation"])
        self.robot, self.solver = robot, solver

    def step(self, row: np.ndarray) -> None:
        pin = self.pin
        self.left.T_world_frame = pin.XYZQUATToSE3(row[0:7]).homogeneous
        self.right.T_world_frame = pin.XYZQUATToSE3(row[7:14]).homogeneous
        self.com.target_world = row[14:17]
        self.trunk.R_world_frame = pin.Quaternion(row[17:21]).matrix()
        self.solver.solve(True)
        self.robot.update_kinematics()

    def residuals(self, row: np.ndarray) -> tuple[float, float]:
        robot = self.robot
        sole = max(float(np.linalg.norm(robot.get_T_world_left()[:3, 3] - row[0:3])),
                   float(np.linalg.norm(robot.get_T_world_right()[:3, 3] - row[7:10])))
        return sole, float(np.linalg.norm(robot.com_world() - row[14:17]))


class PinkTick(Tick):
    """pink's IK step: FrameTasks on both soles, a ComTask, an orientation-only FrameTask on the
    floating base (weights as our IK's), ``solve_ik`` with daqp (pink's default limits: the
    model's configuration and velocity limits), ``integrate_inplace``."""

    def __init__(self, model: Any, q0: np.ndarray, weights: dict[str, float],
                 dt: float) -> None:
        import pink
        import pinocchio as pin
        from pink.tasks import ComTask, FrameTask

        self.pin, self.pink, self.dt, self.model = pin, pink, dt, model
        self.configuration = pink.Configuration(model, model.createData(), q0)
        self.left = FrameTask("left_sole_link", position_cost=1.0, orientation_cost=1.0)
        self.right = FrameTask("right_sole_link", position_cost=1.0, orientation_cost=1.0)
        self.com = ComTask(cost=weights["com"])
        self.base = FrameTask("base_link", position_cost=0.0,
                              orientation_cost=weights["base_orientation"])
        self.tasks = [self.left, self.right, self.com, self.base]
        self.check = model.createData()
        self.zero = np.zeros(3)

    def step(self, row: np.ndarray) -> None:
        pin = self.pin
        self.left.set_target(pin.XYZQUATToSE3(row[0:7]))
        self.right.set_target(pin.XYZQUATToSE3(row[7:14]))
        self.com.set_target(row[14:17])
        self.base.set_target(pin.SE3(pin.Quaternion(row[17:21]).matrix(), self.zero))
        velocity = self.pink.solve_ik(self.configuration, self.tasks, self.dt, solver="daqp")
        self.configuration.integrate_inplace(velocity, self.dt)

    def residuals(self, row: np.ndarray) -> tuple[float, float]:
        conf = self.configuration
        sole = max(
            float(np.linalg.norm(conf.get_transform_frame_to_world("left_sole_link").translation
                                 - row[0:3])),
            float(np.linalg.norm(conf.get_transform_frame_to_world("right_sole_link").translation
                                 - row[7:10])))
        com = self.pin.centerOfMass(self.model, self.check, conf.q)
        return sole, float(np.linalg.norm(com - row[14:17]))


def run_ticks(make: Callable[[], Tick], targets: np.ndarray, converge: int) -> dict[str, Any]:
    """A fresh solver converges on the first target (``converge`` steps, not timed, as our
    stabilizer's first tick), then one timed step per further target."""
    tick = make()
    for _ in range(converge):
        tick.step(targets[0])
    ns: list[int] = []
    sole: list[float] = []
    com: list[float] = []
    clock = time.perf_counter_ns
    with no_gc():
        for row in targets[1:]:
            start = clock()
            try:
                tick.step(row)
            except Exception:  # a QP without solution: counted, the posture kept
                tick.failures += 1
                continue
            ns.append(clock() - start)
            errors = tick.residuals(row)  # outside the timed work
            sole.append(errors[0])
            com.append(errors[1])
    return {"ns": ns, "failures": tick.failures,
            "sole_err_max": max(sole, default=math.nan), "com_err_max": max(com, default=math.nan),
            "sole_err_p50": float(np.median(sole)) if sole else math.nan}


# ---- PlaCo's walk -------------------------------------------------------------------------------
class PlacoWalk:
    """PlaCo's WalkPatternGenerator on our footholds: the two standing feet (the first to
    swing first, as PlaCo's planners list them) and then every foothold of our walk, our timing
    (single support, double support, the start and end double supports as our weight shifts),
    CoM height, sole size, swing height; PlaCo's defaults otherwise, but for the number of
    steps of its CoM QP per single support (12, its default 10 would not keep our timing)."""

    def __init__(self, scenario: dict[str, Any], urdf: Path) -> None:
        import placo

        self.placo = placo
        p = scenario["walk"]
        self.rate = p["rate"]
        self.omega = math.sqrt(p["gravity"] / p["com_height"])
        self.robot = placo.HumanoidRobot(str(urdf), placo.Flags.ignore_collisions)
        P = placo.HumanoidParameters()
        P.single_support_duration = p["single_support_time"]
        P.double_support_ratio = p["double_support_time"] / p["single_support_time"]
        P.startend_double_support_ratio = p["weight_shift_time"] / p["single_support_time"]
        P.walk_com_height = p["com_height"]
        P.feet_spacing = p["step_width"]
        P.foot_length = p["foot_length"]
        P.foot_width = p["foot_width"]
        P.walk_foot_height = p["swing_height"]
        # PlaCo rounds each phase to whole steps of its CoM QP (single_support_duration /
        # single_support_timesteps): its default 10 makes the 0.2 s double support 0.24 s; 12
        # (a 0.067 s step) is the nearest that keeps our timing exactly
        P.single_support_timesteps = 12
        got = (P.single_support_duration, P.double_support_duration(),
               P.startend_double_support_duration())
        want = (p["single_support_time"], p["double_support_time"], p["weight_shift_time"])
        if max(abs(a - b) for a, b in zip(got, want, strict=True)) > 1e-9:
            raise RuntimeError(f"PlaCo's phases last {got} s, ours {want} s")
        self.params = P
        self.sole = (p["foot_length"], p["foot_width"])
        self.timing: tuple[float, float, float] = (
            float(p["weight_shift_time"]), float(p["single_support_time"]),
            float(p["double_support_time"]))
        footholds = scenario["footholds"]
        first = footholds[0]["side"]
        other = "right" if first == "left" else "left"
        stance = scenario["stance"]
        self.footsteps = [self.footstep(first, *stance[first]),
                          self.footstep(other, *stance[other])]
        self.footsteps += [self.footstep(f["side"], f["x"], f["y"], f["yaw"]) for f in footholds]
        self.touchdowns = [f["touchdown"] for f in footholds]
        self.com0 = np.array([*scenario["com0"], p["com_height"]])
        self.ahead = scenario["replan_ahead"]
        self.trajectory = self.plan()

    def footstep(self, side: str, x: float, y: float, yaw: float) -> Any:
        placo = self.placo
        f = placo.Footstep(self.params.foot_width, self.params.foot_length)
        f.side = placo.HumanoidRobot_Side.left if side == "left" else placo.HumanoidRobot_Side.right
        frame = np.eye(4)
        c, s = math.cos(yaw), math.sin(yaw)
        frame[:2, :2] = ((c, -s), (s, c))
        frame[0, 3], frame[1, 3] = x, y
        f.frame = frame
        return f

    def plan(self) -> Any:
        placo = self.placo
        wpg = placo.WalkPatternGenerator(self.robot, self.params)
        supports = placo.FootstepsPlanner.make_supports(self.footsteps, 0.0, True, True, True)
        return wpg.plan(supports, self.com0, 0.0)

    def single_support_start(self, j: int) -> float:
        """Start of the single support on footstep j (1: the standing foot that supports the
        first swing)."""
        start, single, double = self.timing
        return start + (j - 1) * (single + double)

    # -- rows
    def samples(self, n: int) -> list[int]:
        traj, omega, rate = self.trajectory, self.omega, self.rate
        left, right = traj.get_T_world_left, traj.get_T_world_right
        com, zmp = traj.get_p_world_CoM, traj.get_p_world_ZMP
        ns = [0] * n
        clock = time.perf_counter_ns
        with no_gc():
            for k in range(n):
                t = k / rate
                start = clock()
                left(t)
                right(t)
                com(t)
                zmp(t, omega)
                ns[k] = clock() - start
        return ns

    def replans(self, count: int) -> tuple[list[int], int]:
        """A replan ``ahead`` footholds ahead at the middle of each of the first ``count``
        single supports, each from the trajectory the one before left (PlaCo's walk loop):
        the supports made from the support foot and the next footholds, then
        ``WalkPatternGenerator.replan``. Returns the times and how many replans failed
        (PlaCo then returns the old trajectory)."""
        placo = self.placo
        wpg = placo.WalkPatternGenerator(self.robot, self.params)
        traj = self.plan()
        single = self.timing[1]
        ns: list[int] = []
        failed = 0
        clock = time.perf_counter_ns
        make_supports = placo.FootstepsPlanner.make_supports
        with no_gc():
            for j in range(1, count + 1):
                window = self.footsteps[j:j + self.ahead + 1]
                t0 = self.single_support_start(j)
                t = t0 + 0.5 * single
                start = clock()
                supports = make_supports(window, t0, False, True, True)
                supports[0].elapsed_ratio = (t - t0) / single
                supports[0].time_ratio = 1.0
                new = wpg.replan(supports, traj, t)
                ns.append(clock() - start)
                failed += abs(new.t_start - t) > 1e-9
                traj = new
        return ns, failed

    def walks(self, n: int, count: int) -> list[int]:
        """``count`` whole walks: the generator, the plan of every support, ``n`` samples."""
        placo, rate, omega = self.placo, self.rate, self.omega
        out: list[int] = []
        clock = time.perf_counter_ns
        for _ in range(count):
            with no_gc():
                start = clock()
                wpg = placo.WalkPatternGenerator(self.robot, self.params)
                supports = placo.FootstepsPlanner.make_supports(
                    self.footsteps, 0.0, True, True, True)
                traj = wpg.plan(supports, self.com0, 0.0)
                left, right = traj.get_T_world_left, traj.get_T_world_right
                com, zmp = traj.get_p_world_CoM, traj.get_p_world_ZMP
                for k in range(n):
                    t = k / rate
                    left(t)
                    right(t)
                    com(t)
                    zmp(t, omega)
                out.append(clock() - start)
        return out

    # -- checks
    def zmp_outside(self, n: int) -> dict[str, Any]:
        """Single-support samples whose ZMP (PlaCo's trajectory ZMP) is outside the support
        sole's rectangle, and the farthest [m]."""
        traj, length, width = self.trajectory, *self.sole
        single = outside = 0
        worst = latest = 0.0
        for k in range(n):
            t = k / self.rate
            if traj.support_is_both(t):
                continue
            single += 1
            left = traj.support_side(t) == self.placo.HumanoidRobot_Side.left
            frame = traj.get_T_world_left(t) if left else traj.get_T_world_right(t)
            d = frame[:2, :2].T @ (traj.get_p_world_ZMP(t, self.omega) - frame[:2, 3])
            gap = math.hypot(max(abs(d[0]) - length / 2, 0.0), max(abs(d[1]) - width / 2, 0.0))
            if gap > 1e-9:
                outside += 1
                worst = max(worst, gap)
                latest = max(latest, t - traj.get_part_t_start(t))
        return {"single": single, "outside": outside, "worst_m": worst, "latest_s": latest}

    def checks(self) -> dict[str, Any]:
        """That the plan walks our footholds at our times, and how far a replan's CoM moves
        from the plan's (the same footholds, a shorter horizon)."""
        traj = self.trajectory
        worst = 0.0
        for k, touchdown in enumerate(self.touchdowns):
            f = self.footsteps[k + 2]
            left = f.side == self.placo.HumanoidRobot_Side.left
            at = touchdown + 1e-6  # just after the landing: in the double support
            frame = traj.get_T_world_left(at) if left else traj.get_T_world_right(at)
            worst = max(worst, float(np.linalg.norm(frame[:3, 3] - f.frame[:3, 3])))
            if not traj.support_is_both(at + 0.5 * self.timing[2]):
                raise RuntimeError(f"PlaCo is not in double support after foothold {k}")
        # the first replan (the one whose horizon cuts the plan most): the CoM where it starts
        # and how far it moves from the plan's within the next step
        wpg = self.placo.WalkPatternGenerator(self.robot, self.params)
        t0 = self.single_support_start(1)
        t = t0 + 0.5 * self.timing[1]
        supports = self.placo.FootstepsPlanner.make_supports(
            self.footsteps[1:self.ahead + 2], t0, False, True, True)
        supports[0].elapsed_ratio = 0.5
        new = wpg.replan(supports, traj, t)
        drift = [float(np.linalg.norm(new.get_p_world_CoM(t + dt) - traj.get_p_world_CoM(t + dt)))
                 for dt in np.arange(0.0, sum(self.timing[1:]), 0.01)]
        return {"t_end": float(traj.t_end), "foothold_error_m": worst,
                "replan_com_jump_m": drift[0], "replan_com_drift_m": max(drift)}


# ---- the server ---------------------------------------------------------------------------------
class Peers:
    def __init__(self, work: Path) -> None:
        self.scenario = json.loads((work / "scenario.json").read_text())
        self.targets = np.load(work / "targets.npz")["targets"]
        self.available: dict[str, str] = {}  # peer -> "" or why not
        self.models: Models | None = None
        self.walk: PlacoWalk | None = None
        setup: dict[str, Any] = {"python": sys.version.split()[0], "versions": {
            d: version(d) for d in ("placo", "pin-pink", "daqp", "pin", "numpy", "qpsolvers")}}
        try:
            self.models = Models(self.scenario, work)
            setup["reduced_urdf_check"] = self.models.check_reduced_urdf()
        except Exception as err:
            reason = f"the robot model: {type(err).__name__}: {err}"
            self.available = {"placo": reason, "pink": reason}
        for peer, modules in (("placo", ("placo",)), ("pink", ("pink", "daqp"))):
            if peer in self.available:
                continue
            try:
                for module in modules:
                    __import__(module)
                self.available[peer] = ""
            except Exception as err:
                self.available[peer] = f"import {module}: {type(err).__name__}: {err}"
        if not self.available["placo"]:
            try:
                assert self.models is not None
                self.walk = PlacoWalk(self.scenario, self.models.urdf[38])
                setup["placo_walk"] = self.walk.checks()
                # the ticks peers.py measures on both sides: ours until at rest, PlaCo's walk
                n = min(self.scenario["ticks"],
                        round(self.walk.trajectory.t_end * self.walk.rate) + 1)
                setup["placo_zmp"] = self.walk.zmp_outside(n)
            except Exception as err:
                self.available["placo"] = f"PlaCo's walk: {type(err).__name__}: {err}"
        setup["available"] = self.available
        reply({"setup": setup})

    def tick_maker(self, peer: str, dof: int) -> Callable[[], Tick]:
        models, s = self.models, self.scenario
        assert models is not None
        weights, dt = s["ik_weights"], s["dt"]
        if peer == "placo":
            return lambda: PlacoTick(models.urdf[dof], models.model(dof), models.q0(dof),
                                     self.targets[0], weights, dt)
        return lambda: PinkTick(models.model(dof), models.q0(dof), weights, dt)

    def run(self, row: str, n: int, warmup: bool) -> dict[str, Any]:
        peer = row.split("_")[0]
        if self.available.get(peer, "unknown row"):
            return {"error": self.available.get(peer, "unknown row")}
        s = self.scenario
        if row.startswith(("placo_wb", "pink_wb")):
            targets = self.targets[:200] if warmup else self.targets
            return run_ticks(self.tick_maker(peer, int(row[-2:])), targets, s["converge"])
        walk = self.walk
        assert walk is not None
        if row == "placo_sample":
            return {"ns": walk.samples(n)}
        if row == "placo_reaction":
            ns, failed = walk.replans(s["replans"])
            return {"ns": ns, "failed": failed}
        if row == "placo_walk":
            return {"ns": walk.walks(n, 1 if warmup else s["walks_per_round"])}
        return {"error": f"unknown row {row!r}"}


def main() -> int:
    peers = Peers(Path(sys.argv[1]))
    for line in sys.stdin:
        request = json.loads(line)
        if request.get("op") == "quit":
            break
        try:
            reply(peers.run(request["row"], int(request["n"]), bool(request.get("warmup"))))
        except Exception as err:
            reply({"error": f"{type(err).__name__}: {err}"})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
