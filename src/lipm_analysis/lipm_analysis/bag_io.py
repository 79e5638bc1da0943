"""rosbag2 recordings of a walk, written and read with ``rosbags`` (no ROS needed).

Writing: ``BagWriter`` stores raw CDR messages (as rclpy's ``raw=True`` subscriptions deliver
them) under their receive time, with the message definitions of a typestore that knows
``lipm_msgs`` (registered from its ``.msg`` files), so ``ros2 bag info/play`` can use the bag.

Reading: ``read_bag`` turns a bag into plain arrays: the ``walk_target`` samples as a
``WalkRecording`` plus the joint states, base poses, Joy input, step commands, footholds,
footstep plans and diagnostics, and those of a simulated run (``SIM_TOPICS``: the stabilizer's
joint targets, its measured ZMP, the simulator's ground truth). It takes the types from the
bag's own definitions (any bag ``ros2 bag record`` wrote since Iron has them) and falls back to
the typestore for bags without. Topics are matched by their last name component
(``ground_truth/...`` by the last two), so a namespaced recording reads too; a missing topic is
empty.
All times are seconds from the first Joy message: the start of the gamepad input (in a bag
without Joy, from the first ``walk_target`` stamp); what was recorded before has t < 0. Receive
times count from its arrival. Header stamps count from it too when they are on the receive
clock; stamps more than ``OTHER_CLOCK`` away from their receive time are on another one (the
simulator's ``/clock``, from 0), and then count from the first Joy's stamp (``sim_clock``).
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from lipm_analysis.recording import WalkRecording
from lipm_common.sides import Side
from lipm_walk_gen.rotation import heading

MSG_PACKAGE = "lipm_msgs"

#: The topics a demo recording holds and their types (relative names, as the nodes use them).
WALK_TOPICS: dict[str, str] = {
    "joy": "sensor_msgs/msg/Joy",
    "step_command": "lipm_msgs/msg/StepCommand",
    "walk_target": "lipm_msgs/msg/WalkTarget",
    "footsteps": "lipm_msgs/msg/Footsteps",
    "joint_states": "sensor_msgs/msg/JointState",
    "base_pose": "geometry_msgs/msg/PoseStamped",
    "/diagnostics": "diagnostic_msgs/msg/DiagnosticArray",
}

#: The footstep plans given to the walk generator: a demo records them whatever its scenario (a
#: bag of a scenario without plans has the topic with no message).
PLAN_TOPICS: dict[str, str] = {"footstep_plan": "lipm_msgs/msg/FootstepPlan"}

#: What a run with the simulator adds: the stabilizer's joint targets (its ``joint_states``
#: remapped; ``joint_states`` is then the simulator's measurement), its ZMP from the foot
#: wrenches, and the simulator's ground truth.
SIM_TOPICS: dict[str, str] = {
    "joint_command": "sensor_msgs/msg/JointState",
    "measured_zmp": "geometry_msgs/msg/PointStamped",
    "ground_truth/base_pose": "geometry_msgs/msg/PoseStamped",
    "ground_truth/com": "geometry_msgs/msg/PointStamped",
    "ground_truth/zmp": "geometry_msgs/msg/PointStamped",
}
_ROLES = {**WALK_TOPICS, **PLAN_TOPICS, **SIM_TOPICS}
#: Header stamps this far from their receive time are on another clock than the recorder's.
OTHER_CLOCK = 3600.0  # [s]


def msg_dir() -> Path:
    """``lipm_msgs``' ``.msg`` files: installed (ament index), else beside this source tree."""
    source = Path(__file__).resolve().parents[2] / MSG_PACKAGE / "msg"
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        installed = Path(prefix) / "share" / MSG_PACKAGE / "msg"
        if prefix and installed.is_dir():
            return installed
    if source.is_dir():
        return source
    raise FileNotFoundError(f"no {MSG_PACKAGE}/msg directory on AMENT_PREFIX_PATH or in {source}")


def walk_typestore(definitions: Path | None = None) -> Typestore:
    """ROS 2 Jazzy's standard types plus ``lipm_msgs`` from its ``.msg`` files."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict[str, Any] = {}
    for path in sorted((definitions or msg_dir()).glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(), f"{MSG_PACKAGE}/msg/{path.stem}"))
    store.register(types)
    return store


def qualified(topic: str) -> str:
    """The absolute name under which a relative topic of the root namespace is recorded."""
    return topic if topic.startswith("/") else f"/{topic}"


class BagWriter:
    """An MCAP rosbag2 bag with one connection per topic; ``write`` takes raw CDR bytes."""

    def __init__(
        self, path: Path, topics: Mapping[str, str], typestore: Typestore | None = None
    ) -> None:
        store = typestore or walk_typestore()
        self.path = path
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections = {
            topic: self._writer.add_connection(qualified(topic), msgtype, typestore=store)
            for topic, msgtype in topics.items()
        }
        self.counts = dict.fromkeys(topics, 0)

    def write(self, topic: str, receive_ns: int, data: bytes) -> None:
        self._writer.write(self._connections[topic], receive_ns, data)
        self.counts[topic] += 1

    def close(self) -> None:
        self._writer.close()


@contextmanager
def bag_writer(
    path: Path, topics: Mapping[str, str], typestore: Typestore | None = None
) -> Iterator[BagWriter]:
    writer = BagWriter(path, topics, typestore)
    try:
        yield writer
    finally:
        writer.close()


# --- reading --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Timing:
    """Receive times and header stamps [s] of one topic's messages, in arrival order."""

    receive: np.ndarray
    stamp: np.ndarray

    def __len__(self) -> int:
        return len(self.receive)

    def since(self, start: float) -> Timing:
        """The messages received at or after ``start``."""
        keep = self.receive >= start
        return Timing(self.receive[keep], self.stamp[keep])


def matching_stamps(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Indices (ia, ib) of the samples of stamp arrays ``a`` and ``b`` [s] with the same
    stamp (to the nanosecond), in stamp order."""
    _, ia, ib = np.intersect1d(np.round(a * 1e9).astype(np.int64),
                               np.round(b * 1e9).astype(np.int64), return_indices=True)
    return ia, ib


def walk_since(rec: WalkRecording, start: float) -> WalkRecording:
    """The samples stamped at or after ``start``."""
    keep = rec.t >= start
    return WalkRecording(**{f.name: getattr(rec, f.name)[keep] for f in fields(rec)})


@dataclass(frozen=True)
class JointStates:
    timing: Timing
    names: tuple[str, ...]
    position: np.ndarray  # (N, J)


@dataclass(frozen=True)
class BasePoses:
    timing: Timing
    position: np.ndarray  # (N, 3)
    quaternion: np.ndarray  # (N, 4) x, y, z, w


@dataclass(frozen=True)
class Points:
    timing: Timing
    position: np.ndarray  # (N, 3)


@dataclass(frozen=True)
class JoyInput:
    timing: Timing
    axes: tuple[tuple[float, ...], ...]
    buttons: tuple[tuple[int, ...], ...]


@dataclass(frozen=True)
class Commands:
    timing: Timing
    values: np.ndarray  # (N, 4): walk (0/1), stride_x, stride_y, turn


@dataclass(frozen=True)
class Foothold:
    index: int
    side: Side
    position: np.ndarray  # (3,)
    yaw: float
    touchdown: float  # [s] on the bag's time axis
    fixed_at: float  # [s] receive time of the first footsteps message that held it


@dataclass(frozen=True)
class Plan:
    """One footstep_plan message: when it came [s] and its footholds as (K, 4) rows (x, y, yaw,
    side), next first, in its frame (the walk's)."""

    receive: float
    footholds: np.ndarray


@dataclass(frozen=True)
class Diagnostic:
    receive: float
    name: str
    level: int
    values: dict[str, str]


@dataclass(frozen=True)
class WalkBag:
    """A recording as arrays; absent topics give ``None`` (or empty collections)."""

    path: Path
    origin_ns: int  # the instant t = 0 of the receive times below (first Joy received)
    counts: dict[str, int]  # messages per recorded topic (full names)
    walk: WalkRecording | None
    walk_timing: Timing | None
    foot_quaternions: np.ndarray | None  # (N, 2, 4) left, right sole orientation per sample
    joints: JointStates | None
    base: BasePoses | None
    joy: JoyInput | None
    commands: Commands | None
    footholds: tuple[Foothold, ...] = ()  # by index, every foothold any footsteps message held
    plans: tuple[Plan, ...] = ()  # footstep_plan messages in arrival order
    diagnostics: tuple[Diagnostic, ...] = field(default_factory=tuple)
    sim_clock: bool = False  # stamps on another clock (simulated time), from the first Joy's
    commanded: JointStates | None = None  # joint_command: the stabilizer's targets
    measured_zmp: Points | None = None  # the stabilizer's, from the foot wrenches
    true_base: BasePoses | None = None  # ground_truth/base_pose
    true_com: Points | None = None  # ground_truth/com
    true_zmp: Points | None = None  # ground_truth/zmp: contact centre of pressure

    @property
    def stabilizer_joints(self) -> JointStates | None:
        """The stabilizer's joint targets: ``joint_command`` in a simulated run (where
        ``joint_states`` is measured), else ``joint_states``."""
        return self.commanded if self.commanded is not None else self.joints

    @property
    def robot_base(self) -> BasePoses | None:
        """The base of the robot that moved: ground truth if simulated, else the IK's."""
        return self.true_base if self.true_base is not None else self.base


def _ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _xyz(v: Any) -> tuple[float, float, float]:
    return (v.x, v.y, v.z)


def _xyzw(q: Any) -> tuple[float, float, float, float]:
    return (q.x, q.y, q.z, q.w)


def _role(topic: str) -> str | None:
    """Which of ``WALK_TOPICS`` or ``SIM_TOPICS`` a recorded topic is (its last component, the
    last two under ``ground_truth``), if any."""
    parts = topic.split("/")
    name = "/".join(parts[-2:]) if parts[-2:-1] == ["ground_truth"] else parts[-1]
    return "/diagnostics" if name == "diagnostics" else (name if name in _ROLES else None)


def _messages(path: Path) -> tuple[dict[str, list[tuple[int, Any]]], dict[str, int]]:
    """Deserialised messages by role (receive ns, message) and the count of every topic."""
    by_role: dict[str, list[tuple[int, Any]]] = {}
    with AnyReader([path], default_typestore=walk_typestore()) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        wanted = [c for c in reader.connections if _role(c.topic) is not None]
        for conn, receive_ns, raw in reader.messages(connections=wanted):
            role = _role(conn.topic)
            assert role is not None
            by_role.setdefault(role, []).append(
                (receive_ns, reader.deserialize(raw, conn.msgtype))
            )
    return by_role, counts


def _joints(rows: list[tuple[int, Any]], origin: _Origin) -> JointStates:
    """The messages with the first one's joint names (in its order)."""
    names = tuple(rows[0][1].name)
    same = [(r, m) for r, m in rows if tuple(m.name) == names]
    return JointStates(
        _timing(same, origin), names, np.array([m.position for _, m in same], dtype=float)
    )


def _poses(rows: list[tuple[int, Any]], origin: _Origin) -> BasePoses:
    return BasePoses(
        _timing(rows, origin),
        np.array([_xyz(m.pose.position) for _, m in rows]),
        np.array([_xyzw(m.pose.orientation) for _, m in rows]),
    )


def _points(rows: list[tuple[int, Any]], origin: _Origin) -> Points:
    return Points(_timing(rows, origin), np.array([_xyz(m.point) for _, m in rows]))


def walk_recording(msgs: Sequence[Any], origin: int) -> WalkRecording:
    """lipm_msgs/WalkTarget messages as a recording, t = 0 at stamp ``origin`` [ns]."""

    def arr(get: Any) -> np.ndarray:
        return np.array([get(m) for m in msgs], dtype=float)

    stamps = np.array([_ns(m.header.stamp) for m in msgs])
    return WalkRecording(
        t=(stamps - origin) * 1e-9,
        step_index=np.array([m.step_index for m in msgs], dtype=int),
        support=np.array([m.support for m in msgs], dtype=int),
        phase=arr(lambda m: m.phase),
        com=arr(lambda m: _xyz(m.com)),
        com_velocity=arr(lambda m: _xyz(m.com_velocity)),
        com_acceleration=arr(lambda m: _xyz(m.com_acceleration)),
        zmp=arr(lambda m: _xyz(m.zmp)),
        left=arr(lambda m: _xyz(m.left_foot.position)),
        right=arr(lambda m: _xyz(m.right_foot.position)),
        left_yaw=heading(arr(lambda m: _xyzw(m.left_foot.orientation))),
        right_yaw=heading(arr(lambda m: _xyzw(m.right_foot.orientation))),
        base_yaw=heading(arr(lambda m: _xyzw(m.base_orientation))),
    )


@dataclass(frozen=True)
class _Origin:
    receive: int  # [ns] t = 0 of receive times
    stamp: int  # [ns] t = 0 of header stamps
    other_clock: bool = False  # the stamps are on another clock than the receive times


def _timing(rows: list[tuple[int, Any]], origin: _Origin) -> Timing:
    receive = np.array([r for r, _ in rows], dtype=np.int64)
    stamp = np.array([_ns(m.header.stamp) for _, m in rows], dtype=np.int64)
    return Timing(receive=(receive - origin.receive) * 1e-9, stamp=(stamp - origin.stamp) * 1e-9)


def _footholds(rows: list[tuple[int, Any]], origin: _Origin) -> tuple[Foothold, ...]:
    found: dict[int, Foothold] = {}
    for receive_ns, msg in rows:
        for f in (*msg.placed, *msg.planned):
            # A foothold is fixed once planned; the latest message has its landed pose.
            first = found.get(f.index)
            found[f.index] = Foothold(
                index=int(f.index),
                side=Side(f.side),
                position=np.array(_xyz(f.pose.position)),
                yaw=float(heading(np.array(_xyzw(f.pose.orientation)))),
                touchdown=(_ns(f.touchdown) - origin.stamp) * 1e-9,
                fixed_at=first.fixed_at if first else (receive_ns - origin.receive) * 1e-9,
            )
    return tuple(found[k] for k in sorted(found))


def _plans(rows: list[tuple[int, Any]], origin: _Origin) -> tuple[Plan, ...]:
    return tuple(
        Plan(
            receive=(receive_ns - origin.receive) * 1e-9,
            footholds=np.array([
                (s.pose.position.x, s.pose.position.y,
                 float(heading(np.array(_xyzw(s.pose.orientation)))), s.side)
                for s in msg.footsteps
            ], dtype=float).reshape(-1, 4),
        )
        for receive_ns, msg in rows
    )


def _origin(by_role: dict[str, list[tuple[int, Any]]]) -> _Origin:
    """t = 0: the first Joy received (without Joy: the first walk_target's stamp); stamps on
    another clock count from the stamp of that same message."""
    for role in ("joy", "walk_target"):
        if rows := by_role.get(role):
            receive, msg = rows[0]
            stamp = _ns(msg.header.stamp)
            if abs(receive - stamp) > OTHER_CLOCK * 1e9:
                return _Origin(receive, stamp, other_clock=True)
            start = receive if role == "joy" else stamp
            return _Origin(start, start)
    first = min((rows[0][0] for rows in by_role.values()), default=0)
    return _Origin(first, first)


def read_bag(path: Path) -> WalkBag:
    """Read a rosbag2 directory (or file) holding some or all of ``WALK_TOPICS``,
    ``PLAN_TOPICS`` and ``SIM_TOPICS``."""
    by_role, counts = _messages(Path(path))
    origin = _origin(by_role)

    walk = walk_timing = feet = joy = commands = None
    if rows := by_role.get("walk_target"):
        walk = walk_recording([m for _, m in rows], origin.stamp)
        walk_timing = _timing(rows, origin)
        feet = np.array([(_xyzw(m.left_foot.orientation), _xyzw(m.right_foot.orientation))
                         for _, m in rows])
    if rows := by_role.get("joy"):
        joy = JoyInput(
            _timing(rows, origin),
            tuple(tuple(float(a) for a in m.axes) for _, m in rows),
            tuple(tuple(int(b) for b in m.buttons) for _, m in rows),
        )
    if rows := by_role.get("step_command"):
        commands = Commands(
            _timing(rows, origin),
            np.array([(float(m.walk), m.stride_x, m.stride_y, m.turn) for _, m in rows]),
        )
    diagnostics = tuple(
        Diagnostic(
            receive=(r - origin.receive) * 1e-9,
            name=s.name,
            level=int.from_bytes(s.level) if isinstance(s.level, bytes) else int(s.level),
            values={kv.key: kv.value for kv in s.values},
        )
        for r, m in by_role.get("/diagnostics", [])
        for s in m.status
    )

    def read(role: str, convert: Any) -> Any:
        rows = by_role.get(role)
        return convert(rows, origin) if rows else None

    return WalkBag(
        path=Path(path),
        origin_ns=origin.receive,
        counts=counts,
        walk=walk,
        walk_timing=walk_timing,
        foot_quaternions=feet,
        joints=read("joint_states", _joints),
        base=read("base_pose", _poses),
        joy=joy,
        commands=commands,
        footholds=_footholds(by_role.get("footsteps", []), origin),
        plans=_plans(by_role.get("footstep_plan", []), origin),
        diagnostics=diagnostics,
        sim_clock=origin.other_clock,
        commanded=read("joint_command", _joints),
        measured_zmp=read("measured_zmp", _points),
        true_base=read("ground_truth/base_pose", _poses),
        true_com=read("ground_truth/com", _points),
        true_zmp=read("ground_truth/zmp", _points),
    )
