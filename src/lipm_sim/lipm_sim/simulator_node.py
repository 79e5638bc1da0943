"""ROS 2 node `simulator`: the MuJoCo robot under the node set.

Only converts: the physics, the joint servo and the sensor read-out are `lipm_sim.simulation`.
Subscribes `joint_command` (sensor_msgs/JointState: the stabilizer's `joint_states` remapped;
positions required, velocities and efforts optional, matched by joint name); publishes
`/clock`, the measured `joint_states`, `imu`, `left_foot_wrench` / `right_foot_wrench` (the
ground's wrench in the sole frames), and the ground truth `ground_truth/base_pose`,
`ground_truth/com`, `ground_truth/zmp` (contact centre of pressure) in `frame_id`.

Time: the simulation paces itself on the wall clock (steady), `real_time_factor` simulated
seconds per second, publishing every 1 / `rate` simulated seconds; everything it publishes is
stamped with simulated time, which `/clock` carries to nodes started with use_sim_time. A
command is applied from the simulated instant it arrives (its stamp is not compared with the
simulated clock, so the graph may or may not run on sim time).

Every message goes out as raw CDR bytes and joint_command is read from them
(``lipm_sim.wire``): built and converted by rclpy, the eight messages of each period cost more
than the physics. If this middleware does not read the bytes back as the messages meant
(checked at start-up), messages are published. The ground truth is computed only while
someone listens to it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import (
    Point,
    PointStamped,
    Pose,
    PoseStamped,
    Quaternion,
    Vector3,
    Wrench,
    WrenchStamped,
)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Header

from lipm_common import cdr
from lipm_common.diagnostics import ERROR, OK, diagnostic_array
from lipm_common.node_main import run
from lipm_common.ros_params import ParameterBinding, ParameterError
from lipm_common.sides import SIDES, Side
from lipm_common.throttle import Throttle
from lipm_common.tick_stats import TickStats
from lipm_sim.params import LIVE_PARAMETERS, SPECS, SimParams
from lipm_sim.robot import make_simulation
from lipm_sim.sensors import FootWrench, GroundTruth, ImuReading
from lipm_sim.servo import JointCommand
from lipm_sim.simulation import Push
from lipm_sim.wire import (
    IMU_DOUBLES,
    POINT_DOUBLES,
    POSE_DOUBLES,
    WRENCH_DOUBLES,
    JointStateReader,
    StampedDoubles,
    clock,
)
from lipm_stabilizer.wire import JointStateWriter

NODE_NAME = "simulator"
MAX_CATCH_UP = 5  # publish periods simulated per tick at most; beyond, the simulation slows


def _seconds(t: float) -> tuple[int, int]:
    """(sec, nanosec) of ``t`` [s]."""
    sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)
    return sec, nanosec


def _stamp(t: float) -> TimeMsg:
    sec, nanosec = _seconds(t)
    return TimeMsg(sec=sec, nanosec=nanosec)


_ZERO9 = np.zeros(9)  # an Imu covariance: unknown


def _vec(v: np.ndarray) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _point(v: np.ndarray) -> Point:
    return Point(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _quat(q: np.ndarray) -> Quaternion:
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


class SimulatorNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._binding = ParameterBinding(self, SPECS, SimParams.from_values, self._on_change)
        p = self._binding.params
        try:
            self._sim = make_simulation(p)
        except (OSError, ValueError) as err:
            raise ParameterError(f"cannot load the robot: {err}") from None
        qos = QoSProfile(depth=10)
        self._pub_clock = self.create_publisher(ClockMsg, "/clock", qos)
        self._pub_joints = self.create_publisher(JointState, "joint_states", qos)
        self._pub_imu = self.create_publisher(Imu, "imu", qos)
        self._pub_wrench = {
            s: self.create_publisher(WrenchStamped, f"{s.label}_foot_wrench", qos) for s in SIDES
        }
        self._pub_base = self.create_publisher(PoseStamped, "ground_truth/base_pose", qos)
        self._pub_com = self.create_publisher(PointStamped, "ground_truth/com", qos)
        self._pub_zmp = self.create_publisher(PointStamped, "ground_truth/zmp", qos)
        self._pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", qos)
        self.create_subscription(
            JointState, "joint_command", self._on_command, QoSProfile(depth=100), raw=True
        )
        self._sole_frames = {Side.LEFT: p.left_foot_frame, Side.RIGHT: p.right_foot_frame}
        self._truth_publishers = (self._pub_base, self._pub_com, self._pub_zmp)
        # raw CDR (see the module docstring): the writers of each topic, the command's reader
        self._joint_names = list(self._sim.sm.joint_names)
        self._write_joints = JointStateWriter(self._joint_names)
        self._write_imu = StampedDoubles(p.imu_frame, IMU_DOUBLES)
        self._write_wrench = {
            s: StampedDoubles(self._sole_frames[s], WRENCH_DOUBLES) for s in SIDES
        }
        self._write_pose = StampedDoubles(p.frame_id, POSE_DOUBLES)
        self._write_point = StampedDoubles(p.frame_id, POINT_DOUBLES)
        self._read_command = JointStateReader()
        self._command_names: tuple[str, ...] | None = None  # of the last command taken
        self._command_index = np.zeros(0, dtype=int)
        self._command_complete = False  # whether it names every joint
        self._raw = self._raw_reads_back()
        self._rejected = 0
        self._stats = TickStats()
        self._throttle = Throttle(5.0)  # [s] between two warnings of one kind
        self._schedule_push(p)
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self._wall = wall
        self._periods = 0  # publish periods simulated (the simulation starts at time 0)
        self._anchor = (wall.now().nanoseconds * 1e-9, 0)  # (wall time, periods) pacing origin
        period = 1.0 / p.rate
        self.create_timer(period / p.real_time_factor, self._tick, clock=wall)
        self.create_timer(1.0, self._publish_diagnostics, clock=wall)
        sm = self._sim.sm
        self.get_logger().info(
            f"simulating {len(sm.joint_names)} joints, {sm.mass:.2f} kg at "
            f"{p.real_time_factor:g}x real time, servo at {1.0 / p.timestep:.0f} Hz"
        )

    def _on_change(self, new: SimParams, changed: set[str]) -> str | None:
        fixed = changed - LIVE_PARAMETERS
        if fixed:
            return f"{', '.join(sorted(fixed))}: apply at start-up; restart the node"
        self._schedule_push(new)
        return None

    def _schedule_push(self, p: SimParams) -> None:
        impulse = np.array([p.push_impulse_x, p.push_impulse_y, 0.0])
        if impulse.any():
            start = max(p.push_time, self._sim.time)
            self._sim.push(Push(start, p.push_duration, impulse / p.push_duration))

    def _on_command(self, data: bytes) -> None:
        try:
            if cdr.is_plain_little_endian(data):
                names, *values = self._read_command.read(data)
            else:  # another encoding: through rclpy
                try:
                    msg = deserialize_message(data, JointState)
                except RuntimeError as err:  # rclpy's RMWError: bytes it cannot read
                    raise ValueError(f"not a JointState ({len(data)} bytes): {err}") from None
                names = tuple(msg.name)
                values = [np.asarray(f, dtype=float) for f in (msg.position, msg.velocity,
                                                               msg.effort)]
            index, complete = self._command_order(names)
            n = len(names)
            position, velocity, effort = values
            if len(position) != n or len(velocity) not in (0, n) or len(effort) not in (0, n):
                raise ValueError("position, velocity, effort sizes do not match name")
            fields = [f if len(f) else np.zeros(n) for f in values]
            if not all(np.isfinite(f).all() for f in fields):
                raise ValueError("non-finite values")
        except (KeyError, ValueError) as err:
            self._rejected += 1
            if self._throttle.ready("joint_command"):
                self.get_logger().warn(f"rejected a joint_command: {err}")
            return
        if complete:  # every target is in the command
            q, v, tau = (np.empty(len(self._joint_names)) for _ in range(3))
        else:
            q, v, tau = (target.copy() for target in self._sim.servo.targets(self._sim.time))
        q[index], v[index], tau[index] = fields
        self._sim.command(JointCommand(self._sim.time, q, v, tau))

    def _command_order(self, names: tuple[str, ...]) -> tuple[np.ndarray, bool]:
        """Simulator index of each name (``KeyError`` for an unknown one), and whether they
        name every joint; kept while the names stay the same."""
        if names != self._command_names:
            index = self._sim.order(names)
            self._command_names, self._command_index = names, index
            self._command_complete = np.unique(index).size == len(self._joint_names)
        return self._command_index, self._command_complete

    def _tick(self) -> None:
        """Simulate and publish every period now due (at most ``MAX_CATCH_UP``)."""
        p, sim = self._binding.params, self._sim
        start = self._wall.now().nanoseconds * 1e-9
        wall0, k0 = self._anchor
        due = k0 + int((start - wall0) * p.real_time_factor * p.rate) - self._periods
        if due > MAX_CATCH_UP:  # cannot keep up: run slower than asked instead of spiralling
            self._stats.missed(due - MAX_CATCH_UP)
            due = MAX_CATCH_UP
            self._anchor = (start, self._periods + due)
        for _ in range(due):
            self._periods += 1
            sim.step_until(self._periods / p.rate)
            self._publish()
        self._stats.tick(start, self._wall.now().nanoseconds * 1e-9 - start)

    def _publish(self) -> None:
        sim = self._sim
        t = sim.time
        imu = sim.imu()
        wrenches = {side: sim.foot_wrench(side) for side in SIDES}
        truth = sim.truth(feet=False) if any(
            pub.get_subscription_count() for pub in self._truth_publishers) else None
        build = self._raw_outputs if self._raw else self._messages
        for publisher, msg in build(t, sim.joint_state(), imu, wrenches, truth):
            publisher.publish(msg)

    def _raw_outputs(
        self,
        t: float,
        joints: tuple[np.ndarray, np.ndarray, np.ndarray],
        imu: ImuReading,
        wrenches: dict[Side, FootWrench],
        truth: GroundTruth | None,
    ) -> list[tuple[Publisher, bytes]]:
        """What ``_messages`` publishes, as raw CDR."""
        stamp = _seconds(t)
        out = [
            (self._pub_clock, clock(stamp)),
            (self._pub_joints, self._write_joints.write(stamp, "", *joints)),
            (self._pub_imu, self._write_imu.write(stamp, np.concatenate((
                imu.orientation, _ZERO9, imu.angular_velocity, _ZERO9,
                imu.linear_acceleration, _ZERO9)))),
        ]
        out += [(self._pub_wrench[s], self._write_wrench[s].write(
            stamp, np.concatenate((w.force, w.torque)))) for s, w in wrenches.items()]
        if truth is not None:
            out.append((self._pub_base, self._write_pose.write(
                stamp, np.concatenate((truth.base_position, truth.base_orientation)))))
            out.append((self._pub_com, self._write_point.write(stamp, truth.com)))
            if truth.zmp is not None:
                out.append((self._pub_zmp, self._write_point.write(stamp, truth.zmp)))
        return out

    def _messages(
        self,
        t: float,
        joints: tuple[np.ndarray, np.ndarray, np.ndarray],
        imu: ImuReading,
        wrenches: dict[Side, FootWrench],
        truth: GroundTruth | None,
    ) -> list[tuple[Publisher, Any]]:
        """The messages of one period: clock, joint states, sensors, the ground truth."""
        p = self._binding.params
        stamp = _stamp(t)
        q, v, tau = joints
        out: list[tuple[Publisher, Any]] = [
            (self._pub_clock, ClockMsg(clock=stamp)),
            (self._pub_joints, JointState(
                header=Header(stamp=stamp), name=self._joint_names, position=q.tolist(),
                velocity=v.tolist(), effort=tau.tolist())),
            (self._pub_imu, Imu(
                header=Header(stamp=stamp, frame_id=p.imu_frame),
                orientation=_quat(imu.orientation),
                angular_velocity=_vec(imu.angular_velocity),
                linear_acceleration=_vec(imu.linear_acceleration))),
        ]
        out += [(self._pub_wrench[side], WrenchStamped(
            header=Header(stamp=stamp, frame_id=self._sole_frames[side]),
            wrench=Wrench(force=_vec(w.force), torque=_vec(w.torque))))
            for side, w in wrenches.items()]
        if truth is not None:
            world = Header(stamp=stamp, frame_id=p.frame_id)
            out.append((self._pub_base, PoseStamped(header=world, pose=Pose(
                position=_point(truth.base_position),
                orientation=_quat(truth.base_orientation)))))
            out.append((self._pub_com, PointStamped(header=world, point=_point(truth.com))))
            if truth.zmp is not None:
                out.append((self._pub_zmp, PointStamped(header=world, point=_point(truth.zmp))))
        return out

    def _raw_reads_back(self) -> bool:
        """Whether this middleware reads the raw bytes of the present state back as the
        messages (``_messages``) they stand for."""
        sim = self._sim
        readings = (sim.time, sim.joint_state(), sim.imu(),
                    {side: sim.foot_wrench(side) for side in SIDES}, sim.truth())
        messages = self._messages(*readings)
        raw = self._raw_outputs(*readings)
        same = len(raw) == len(messages) and all(
            pub_a is pub_b and deserialize_message(data, type(msg)) == msg
            for (pub_a, data), (pub_b, msg) in zip(raw, messages, strict=True))
        if not same:
            self.get_logger().warn(
                "this middleware does not read plain little-endian CDR back as written: "
                "the simulator publishes messages (slower)")
        return same

    def _publish_diagnostics(self) -> None:
        sim = self._sim
        fallen = sim.fallen()
        values = {
            **self._stats.summary(),
            "sim_time": round(sim.time, 3),
            "base_height": round(sim.base_height(), 4),
            "rejected_commands": self._rejected,
        }
        self._pub_diag.publish(
            diagnostic_array(
                self,
                "physics",
                ERROR if fallen else OK,
                "fallen (base below fall_height)" if fallen else "standing",
                values,
                stamp=_stamp(sim.time),
            )
        )


def main() -> None:
    raise SystemExit(run(SimulatorNode, NODE_NAME, events_executor=True))
