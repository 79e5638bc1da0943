"""ROS 2 node `stabilizer`: WalkTarget in, one joint command out per target (paper 4.2).

Only converts: the feedback laws, the inverse kinematics and the feed-forward torques are
`lipm_stabilizer.stabilizer`. Sensor messages (imu, left/right_foot_wrench) are optional; the
core rejects implausible or mis-framed ones and fades its feedback out when they stop. A tick
the core could not compute publishes the last good posture, coasted on or held, and reports
ERROR.

The command goes out as ``command_interface`` says: a JointState on joint_states, or for
ros2_control a one-point JointTrajectory on joint_trajectory or a Float64MultiArray on commands,
of the ``joints`` (``lipm_stabilizer.commands``). The commanded base goes to base_pose, odom
(nav_msgs/Odometry) and /tf (``lipm_stabilizer.frames``).

`stance` (geometry_msgs/PoseArray: the two soles of the last output, left then right) is
published at ``STANCE_RATE`` with transient-local durability, so that a walk generator that
(re)starts later gets the newest one at once and starts its pattern where the robot stands.

The 200 Hz path takes each WalkTarget and publishes its JointState as raw CDR bytes
(``lipm_stabilizer.wire``): rclpy's own conversions of these two messages cost the node more
than the whole-body IK (``lipm_common.cdr``). A WalkTarget in another encoding goes through
rclpy's deserialisation; if this middleware does not read the JointState bytes back as written
(checked at start-up), JointStates are published as messages. The other outputs are filled in
place; those that are not the command are published only when someone listens.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Mapping, Sequence
from functools import partial
from typing import Any

import numpy as np
import pinocchio as pin
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import (
    Point,
    PointStamped,
    Pose,
    PoseArray,
    PoseStamped,
    TransformStamped,
    WrenchStamped,
)
from lipm_msgs.msg import WalkTarget
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray, Header
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from lipm_common import cdr
from lipm_common.diagnostics import ERROR, OK, WARN, diagnostic_array
from lipm_common.node_main import run
from lipm_common.ros_params import ParameterBinding, ParameterError
from lipm_common.sides import SIDES, Side
from lipm_common.throttle import Throttle
from lipm_common.tick_stats import TickStats
from lipm_stabilizer.commands import joint_indices
from lipm_stabilizer.frames import footprint
from lipm_stabilizer.params import SPECS, StabilizerParams
from lipm_stabilizer.stabilizer import Output, Stabilizer, StabilizerFaultError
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


def _set_xyzw(msg, q: np.ndarray) -> None:
    msg.x, msg.y, msg.z, msg.w = q.tolist()


def _doubles(values: np.ndarray) -> array:
    return array("d", values.tobytes())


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
        p = self._binding.params
        robot = self._core.robot
        self._interface = p.command_interface
        try:  # joints is the controllers' list: a JointState names every joint itself
            self._command_joints = joint_indices(
                robot.joint_names, p.joints if self._interface != "joint_states" else [])
        except ValueError as err:
            raise ParameterError(str(err)) from None
        qos = QoSProfile(depth=10)
        self._pub_command = self.create_publisher(
            *{"joint_states": (JointState, "joint_states"),
              "joint_trajectory": (JointTrajectory, "joint_trajectory"),
              "forward_command": (Float64MultiArray, "commands")}[self._interface], qos
        )
        self._pub_base = self.create_publisher(PoseStamped, "base_pose", qos)
        self._pub_odom = self.create_publisher(Odometry, "odom", qos)
        # tf2's own broadcasters: reliable, 100 deep
        self._pub_tf = self.create_publisher(TFMessage, "/tf", QoSProfile(depth=100)) \
            if p.publish_tf else None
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
        self._joints = JointState(name=list(robot.joint_names))
        self._writer = JointStateWriter(self._joints.name)
        self._raw_joints = self._interface == "joint_states" and self._writer_reads_back()
        names = [robot.joint_names[i] for i in self._command_joints]
        self._trajectory = JointTrajectory(joint_names=names, points=[JointTrajectoryPoint(
            time_from_start=Duration(seconds=p.trajectory_time_from_start).to_msg())])
        self._trajectory_efforts = p.trajectory_efforts
        self._forward = Float64MultiArray()
        self._forward_efforts = p.forward_command_interface == "effort"
        self._base = PoseStamped()
        self._odom = Odometry(child_frame_id=p.base_frame)
        self._to_base = TransformStamped(child_frame_id=p.base_frame)
        self._to_footprint = TransformStamped(
            header=Header(frame_id=p.base_frame), child_frame_id=p.footprint_frame)
        self._footprint_frame = p.footprint_frame
        self._zmp = PointStamped()
        self._last_diagnostics: Mapping[str, Any] = {}
        self._rejected_targets = 0
        self._faults_reported = 0
        self._last_stamp: tuple[tuple[int, int], str] | None = None
        self.create_timer(1.0, self._publish_diagnostics)
        self.create_timer(1.0 / STANCE_RATE, self._publish_stance)
        self.get_logger().info(
            f"robot {p.robot!r}: {len(robot.joint_names)} actuated joints, "
            f"{robot.mass:.2f} kg; feet {p.left_foot_frame!r} / {p.right_foot_frame!r}; "
            f"command on {self._pub_command.topic_name} ({self._interface}"
            + (f", {len(names)} joints" if self._interface != "joint_states" else "")
            + (f", {p.forward_command_interface}" if self._interface == "forward_command" else "")
            + ")"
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
        # the outputs besides the command cost the tick only while someone listens to them
        base, odom = (p.get_subscription_count() > 0 for p in (self._pub_base, self._pub_odom))
        tf = self._pub_tf if self._pub_tf and self._pub_tf.get_subscription_count() > 0 else None
        measured_zmp = out.measured_zmp
        if measured_zmp is not None and self._pub_zmp.get_subscription_count() == 0:
            measured_zmp = None
        header = None  # the raw JointState needs none
        if not self._raw_joints or base or odom or tf or measured_zmp is not None:
            header = _header(stamp, frame_id)
        if self._raw_joints:
            self._pub_command.publish(self._writer.write(stamp, frame_id, out.q, out.v, out.tau))
        else:
            self._publish_command(out, header)
        if base:
            msg = self._base
            msg.header = header
            _set_xyz(msg.pose.position, out.base_position)
            _set_xyzw(msg.pose.orientation, out.base_orientation)
            self._pub_base.publish(msg)
        if odom:
            self._publish_odometry(out, header)
        if tf:
            tf.publish(TFMessage(transforms=self._transforms(out, header)))
        if measured_zmp is not None:
            zmp = self._zmp
            zmp.header = header
            _set_xyz(zmp.point, measured_zmp)
            self._pub_zmp.publish(zmp)
        self._last_diagnostics = out.diagnostics
        self._last_stamp = (stamp, frame_id)
        self._stats.tick(arrival, time.perf_counter() - began)

    def _publish_command(self, out: Output, header: Header) -> None:
        """The joint command as a message, on the configured interface (``command_interface``;
        the raw JointState is written in ``_on_target``)."""
        if self._interface == "joint_states":
            joints = self._joints
            joints.header = header
            joints.position, joints.velocity, joints.effort = (
                _doubles(out.q), _doubles(out.v), _doubles(out.tau))
            self._pub_command.publish(joints)
            return
        chosen = self._command_joints
        if self._interface == "joint_trajectory":
            trajectory = self._trajectory
            trajectory.header = header
            point = trajectory.points[0]
            point.positions, point.velocities = _doubles(out.q[chosen]), _doubles(out.v[chosen])
            if self._trajectory_efforts:
                point.effort = _doubles(out.tau[chosen])
            self._pub_command.publish(trajectory)
        else:
            self._forward.data = _doubles((out.tau if self._forward_efforts else out.q)[chosen])
            self._pub_command.publish(self._forward)

    def _publish_odometry(self, out: Output, header: Header) -> None:
        odom = self._odom
        odom.header = header
        _set_xyz(odom.pose.pose.position, out.base_position)
        _set_xyzw(odom.pose.pose.orientation, out.base_orientation)
        _set_xyz(odom.twist.twist.linear, out.base_velocity[:3])
        _set_xyz(odom.twist.twist.angular, out.base_velocity[3:])
        self._pub_odom.publish(odom)

    def _transforms(self, out: Output, header: Header) -> list[TransformStamped]:
        """odom -> base_frame, and base_frame -> footprint_frame when there is one."""
        to_base = self._to_base
        to_base.header = header
        _set_xyz(to_base.transform.translation, out.base_position)
        _set_xyzw(to_base.transform.rotation, out.base_orientation)
        if not self._footprint_frame:
            return [to_base]
        to_floor = self._to_footprint
        to_floor.header.stamp = header.stamp
        t = to_floor.transform
        translation, rotation = footprint(out.base_position, out.base_orientation, out.floor)
        t.translation.x, t.translation.y, t.translation.z = translation
        t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w = rotation
        return [to_base, to_floor]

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
