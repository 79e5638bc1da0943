"""ROS 2 node `stabilizer`: WalkTarget in, JointState out, one for one (paper 4.2).

Only converts: the feedback laws, the inverse kinematics and the feed-forward torques are
`lipm_stabilizer.stabilizer`. Sensor messages (imu, left/right_foot_wrench) are optional; the
core rejects implausible or mis-framed ones and fades its feedback out when they stop. A tick
the core could not compute publishes the last good posture, coasted on or held, and reports
ERROR.

`stance` (geometry_msgs/PoseArray: the two soles of the last output, left then right) is
published at ``STANCE_RATE`` with transient-local durability, so that a walk generator that
(re)starts later gets the newest one at once and starts its pattern where the robot stands.

The 200 Hz path takes each WalkTarget and publishes its JointState as raw CDR bytes
(``lipm_stabilizer.wire``): rclpy's own conversions of these two messages cost the node more
than the whole-body IK (``lipm_common.cdr``). A WalkTarget in another encoding goes through
rclpy's deserialisation; if this middleware does not read the JointState bytes back as written
(checked at start-up), JointStates are published as messages. The two other outputs are filled
in place and published only when someone listens.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Sequence
from functools import partial
from typing import Any

import numpy as np
import pinocchio as pin
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point, PointStamped, Pose, PoseArray, PoseStamped, WrenchStamped
from lipm_msgs.msg import WalkTarget
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Header

from lipm_common import cdr
from lipm_common.diagnostics import ERROR, OK, WARN, diagnostic_array
from lipm_common.node_main import run
from lipm_common.ros_params import ParameterBinding, ParameterError
from lipm_common.sides import SIDES, Side
from lipm_common.throttle import Throttle
from lipm_common.tick_stats import TickStats
from lipm_stabilizer.params import SPECS, StabilizerParams
from lipm_stabilizer.stabilizer import Stabilizer, StabilizerFaultError
from lipm_stabilizer.walk_target import Target
from lipm_stabilizer.wire import JointStateWriter, imu, walk_target, wrench

NODE_NAME = "stabilizer"
LOG_PERIOD = 5.0  # [s] between two warnings of one kind
STANCE_RATE = 10.0  # [Hz] a (re)started walk generator waits for one, nothing faster is needed


def _xyz(v) -> tuple[float, float, float]:
    return v.x, v.y, v.z


def _xyzw(q) -> tuple[float, float, float, float]:
    return q.x, q.y, q.z, q.w


def _set_xyz(msg: Point, v: np.ndarray) -> None:
    msg.x, msg.y, msg.z = v.tolist()


def _stamp(msg) -> tuple[int, int]:
    return msg.sec, msg.nanosec


def _header(stamp: tuple[int, int], frame_id: str) -> Header:
    header = Header(frame_id=frame_id)
    header.stamp.sec, header.stamp.nanosec = stamp
    return header


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def target_from_msg(msg: WalkTarget) -> Target:
    """The core's target of one WalkTarget sample."""
    return Target.of_message(_seconds(msg.header.stamp), msg)


def take_walk_target(data: bytes) -> tuple[Target, tuple[int, int], str]:
    """The target, header stamp (sec, nanosec) and frame of one raw WalkTarget: read directly
    when it is plain little-endian CDR, else deserialised by rclpy. ``ValueError`` if it is
    malformed or not a valid target."""
    if cdr.is_plain_little_endian(data):
        return walk_target(data)
    msg = _deserialised(data, WalkTarget)
    return target_from_msg(msg), _stamp(msg.header.stamp), msg.header.frame_id


def _deserialised(data: bytes, msg_type: type) -> Any:
    try:
        return deserialize_message(data, msg_type)
    except RuntimeError as err:  # rclpy's RMWError: bytes the middleware cannot read
        raise ValueError(f"not a {msg_type.__name__} ({len(data)} bytes): {err}") from None


def take_imu(data: bytes) -> tuple[float, str, Sequence[float], Sequence[float], Sequence[float]]:
    """Stamp [s], frame, orientation, angular velocity, linear acceleration of a raw Imu (read
    directly when plain little-endian CDR, else deserialised); ``ValueError`` if malformed."""
    if cdr.is_plain_little_endian(data):
        return imu(data)
    msg = _deserialised(data, Imu)
    return (_seconds(msg.header.stamp), msg.header.frame_id, _xyzw(msg.orientation),
            _xyz(msg.angular_velocity), _xyz(msg.linear_acceleration))


def take_wrench(data: bytes) -> tuple[float, str, Sequence[float], Sequence[float]]:
    """Stamp [s], frame, force, torque of a raw WrenchStamped (as ``take_imu``)."""
    if cdr.is_plain_little_endian(data):
        return wrench(data)
    msg = _deserialised(data, WrenchStamped)
    w = msg.wrench
    return _seconds(msg.header.stamp), msg.header.frame_id, _xyz(w.force), _xyz(w.torque)


class StabilizerNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._binding = ParameterBinding(self, SPECS, StabilizerParams.from_values, self._on_change)
        try:
            self._core = Stabilizer(self._binding.params)
        except (OSError, ValueError) as err:
            raise ParameterError(f"cannot load the robot: {err}") from None
        qos = QoSProfile(depth=10)
        self._pub_joints = self.create_publisher(JointState, "joint_states", qos)
        self._pub_base = self.create_publisher(PoseStamped, "base_pose", qos)
        self._pub_zmp = self.create_publisher(PointStamped, "measured_zmp", qos)
        self._pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", qos)
        self._pub_stance = self.create_publisher(
            PoseArray,
            "stance",
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL),
        )
        # One JointState per target: a queue deep enough to ride out a slow tick (the first one
        # solves from the reference posture) without dropping samples.
        self.create_subscription(
            WalkTarget, "walk_target", self._on_target, QoSProfile(depth=100), raw=True
        )
        sensor_qos = QoSProfile(depth=5)
        self.create_subscription(Imu, "imu", self._on_imu, sensor_qos, raw=True)
        for side in SIDES:
            self.create_subscription(
                WrenchStamped, f"{side.label}_foot_wrench", partial(self._on_wrench, side),
                sensor_qos, raw=True,
            )
        self._stats = TickStats()
        self._throttle = Throttle(LOG_PERIOD)
        # output messages reused from tick to tick (see the module docstring)
        self._joints = JointState(name=list(self._core.robot.joint_names))
        self._writer = JointStateWriter(self._joints.name)
        self._raw_joints = self._writer_reads_back()
        self._base = PoseStamped()
        self._zmp = PointStamped()
        self._last_diagnostics: dict = {}
        self._rejected_targets = 0
        self._faults_reported = 0
        self._last_stamp: tuple[tuple[int, int], str] | None = None
        self.create_timer(1.0, self._publish_diagnostics)
        self.create_timer(1.0 / STANCE_RATE, self._publish_stance)
        robot = self._core.robot
        self.get_logger().info(
            f"robot {self._binding.params.robot!r}: {len(robot.joint_names)} actuated joints, "
            f"{robot.mass:.2f} kg; feet {self._binding.params.left_foot_frame!r} / "
            f"{self._binding.params.right_foot_frame!r}"
        )

    def _on_change(self, new: StabilizerParams, changed: set[str]) -> str | None:
        # The IK is warm-started and the feedback integrates state: a new model or new gains
        # mid-walk would jump the output. They are read at start-up only.
        names = ", ".join(sorted(changed))
        return f"{names}: stabilizer parameters apply at start-up; restart the node"

    def _warn(self, key: str, message: str) -> None:
        """A warning at most every ``LOG_PERIOD`` per key (cheap while throttled)."""
        if self._throttle.ready(key):
            self.get_logger().warn(message)

    def _on_imu(self, data: bytes) -> None:
        try:
            if not self._core.set_imu(*take_imu(data)):
                self._warn("imu", f"rejected an imu message: {self._core.rejections.last}")
        except ValueError as err:
            self._warn("imu", f"rejected an imu message: {err}")

    def _on_wrench(self, side: Side, data: bytes) -> None:
        topic = f"{side.label}_foot_wrench"
        try:
            if not self._core.set_wrench(side, *take_wrench(data)):
                self._warn(topic, f"rejected a {topic} message: {self._core.rejections.last}")
        except ValueError as err:
            self._warn(topic, f"rejected a {topic} message: {err}")

    def _writer_reads_back(self) -> bool:
        """Whether this middleware reads the raw JointState bytes back as the message meant."""
        values = np.arange(len(self._joints.name), dtype=float)
        sample = self._writer.write((12, 345), "odom", values, -values, 2.0 * values)
        back = deserialize_message(sample, JointState)
        same = (
            _stamp(back.header.stamp) == (12, 345)
            and back.header.frame_id == "odom"
            and back.name == self._joints.name
            and np.array_equal(back.position, values)
            and np.array_equal(back.velocity, -values)
            and np.array_equal(back.effort, 2.0 * values)
        )
        if not same:
            self.get_logger().warn(
                "this middleware does not read plain little-endian CDR back as written: "
                "joint_states are published as messages (slower)"
            )
        return same

    def _on_target(self, data: bytes) -> None:
        # plain clocks: a ROS Time from the node's clock costs several us twice a tick
        arrival, began = time.time(), time.perf_counter()
        try:
            target, stamp, frame_id = take_walk_target(data)
        except ValueError as err:
            self._rejected_targets += 1
            self._warn("walk_target", f"rejected a walk_target: {err}")
            return
        try:
            out = self._core.update(target)
        except StabilizerFaultError as err:  # no posture to hold yet: nothing to publish
            if self._throttle.ready("fault"):
                self.get_logger().error(str(err))
            return
        if out.fault and self._throttle.ready("fault"):
            self.get_logger().error(f"tick failed, holding the last good posture: {out.fault}")
        base_listened = self._pub_base.get_subscription_count() > 0  # the rest costs only then
        measured_zmp = out.measured_zmp
        if measured_zmp is not None and self._pub_zmp.get_subscription_count() == 0:
            measured_zmp = None
        header = None
        if not self._raw_joints or base_listened or measured_zmp is not None:
            header = _header(stamp, frame_id)
        if self._raw_joints:
            self._pub_joints.publish(self._writer.write(stamp, frame_id, out.q, out.v, out.tau))
        else:
            joints = self._joints
            joints.header = header
            joints.position = array("d", out.q.tobytes())
            joints.velocity = array("d", out.v.tobytes())
            joints.effort = array("d", out.tau.tobytes())
            self._pub_joints.publish(joints)
        if base_listened:
            base = self._base
            base.header = header
            _set_xyz(base.pose.position, out.base_position)
            o = base.pose.orientation
            o.x, o.y, o.z, o.w = out.base_orientation.tolist()
            self._pub_base.publish(base)
        if measured_zmp is not None:
            zmp = self._zmp
            zmp.header = header
            _set_xyz(zmp.point, measured_zmp)
            self._pub_zmp.publish(zmp)
        self._last_diagnostics = out.diagnostics
        self._last_stamp = (stamp, frame_id)
        self._stats.tick(arrival, time.perf_counter() - began)

    def _publish_stance(self) -> None:
        soles = self._core.stance()
        if soles is None or self._last_stamp is None:
            return
        stamp, frame_id = self._last_stamp
        poses = []
        for sole in soles:
            pose = Pose()
            _set_xyz(pose.position, sole.translation)
            o = pose.orientation
            o.x, o.y, o.z, o.w = pin.Quaternion(sole.rotation).coeffs().tolist()
            poses.append(pose)
        self._pub_stance.publish(PoseArray(header=_header(stamp, frame_id), poses=poses))

    def _publish_diagnostics(self) -> None:
        diagnostics = self._last_diagnostics
        values = {
            **self._stats.summary(),
            **diagnostics,
            "rejected_targets": self._rejected_targets,
        }
        faults = self._core.faults - self._faults_reported
        self._faults_reported = self._core.faults
        unreachable = bool(diagnostics.get("unreachable", False))
        if faults:
            level, message = ERROR, (
                f"{faults} failed ticks held the last good posture, the last: "
                f"{diagnostics.get('fault') or self._core.last_fault}"
            )
        elif unreachable:
            level, message = WARN, "target unreachable: closest feasible posture"
        else:
            level, message = OK, "tracking"
        self._pub_diag.publish(diagnostic_array(self, "whole-body IK", level, message, values))


def main() -> None:
    raise SystemExit(run(StabilizerNode, NODE_NAME, events_executor=True))
