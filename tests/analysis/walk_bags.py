"""A short walk recorded into a rosbag2 bag as the demo's recorder would: the walk generator
core sampled at 200 Hz, the stabilizer core solving each sample, messages serialised by rclpy
and written with ``BagWriter`` (receive time = stamp + 1 ms).

With ``plan`` the walk is that footstep plan's instead, published on ``footstep_plan`` when the
generator takes it (at ``PLAN_TIME``, the pad idle). With ``sim`` it is recorded as
``walk_demo --sim`` records: stamps on a simulated clock from 0 (receive times still on the wall
clock), the stabilizer's output on ``joint_command`` and a made-up simulation on
``SIM_TOPICS``: measured joints and ground-truth base as commanded, the ground-truth CoM
``COM_OFFSET`` off the reference, the measured ZMP ``ZMP_OFFSET`` off it."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from geometry_msgs.msg import Point, PointStamped, Pose, PoseStamped, Quaternion
from lipm_msgs.msg import FootstepPlan, Footsteps, PlannedFootstep, WalkTarget
from lipm_msgs.msg import StepCommand as StepCommandMsg
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState, Joy
from std_msgs.msg import Header

from lipm_analysis.bag_io import WALK_TOPICS, bag_writer
from lipm_common.step_command import StepCommand
from lipm_stabilizer.params import StabilizerParams
from lipm_stabilizer.stabilizer import Stabilizer
from lipm_stabilizer.stabilizer_node import target_from_msg
from lipm_walk_gen import scenarios
from lipm_walk_gen.footstep_plan import PlannedStep
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.messages import fill_walk_target, footstep_msg, pattern_stamp
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.rotation import yaw_quaternion

ORIGIN_NS = 1_700_000_000_000_000_000
RECEIVE_DELAY_NS = 1_000_000
STRIDES = (0.1, 0.2, 0.2)  # three forward steps, then the two of the stop
STEPS = len(STRIDES) + scenarios.STOP_STEPS
COM_OFFSET = np.array([0.002, 0.0, 0.0])  # [m] ground truth - reference, in the sim bag
ZMP_OFFSET = np.array([0.0, 0.005, 0.0])  # [m] measured - reference, in the sim bag
PLAN_TIME = 0.5  # [s] when a plan bag's plan is taken


def _stamp_ns(stamp: TimeMsg) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def write_walk_bag(
    path: Path, topics: Mapping[str, str] = WALK_TOPICS, sim: bool = False,
    tamper: Callable[[int, WalkTarget], None] | None = None,
    plan: list[PlannedStep] | None = None,
) -> None:
    """Record the short walk's ``topics`` (a subset of ``WALK_TOPICS``, ``PLAN_TOPICS`` and
    ``SIM_TOPICS``) into ``path``; ``sim``: as a simulated run, ``plan``: walking a plan (see the
    module's note); ``tamper(k, msg)`` may change the k-th walk target before it is written."""
    params = WalkParams.defaults()
    gen = WalkGenerator(params)
    stabilizer = Stabilizer(StabilizerParams.from_values({}))
    strides = [] if plan is not None else [StepCommand(True, s) for s in STRIDES]
    schedule = sorted(
        scenarios.per_step_commands(params, strides, start=PLAN_TIME) if strides else (),
        key=lambda item: item[0],
    )
    steps = STEPS if plan is None else len(plan)
    duration = scenarios.walk_duration(params, steps) + PLAN_TIME
    command = StepCommand(False)
    footsteps_key = None
    pending_plan = plan
    stamp_origin = 0 if sim else ORIGIN_NS
    with bag_writer(path, topics) as bag:

        def put(topic: str, stamp_ns: int, msg: object) -> None:
            if topic in topics:
                receive_ns = stamp_ns - stamp_origin + ORIGIN_NS + RECEIVE_DELAY_NS
                bag.write(topic, receive_ns, serialize_message(msg))

        for k in range(round(duration * params.rate) + 1):
            t = k / params.rate
            stamp = pattern_stamp(stamp_origin, t)
            header = Header(stamp=stamp, frame_id="odom")
            if k % 4 == 0:  # Joy at 50 Hz: stick on stride_x as the command, walk button held
                put("joy", _stamp_ns(stamp), Joy(header=header, axes=[0.0, command.stride_x * 4],
                                                 buttons=[int(command.walk)]))
            if pending_plan is not None and t >= PLAN_TIME:
                gen.set_plan(pending_plan)
                put("footstep_plan", _stamp_ns(stamp), FootstepPlan(header=header, footsteps=[
                    PlannedFootstep(side=int(step.side), pose=_ground_pose(step.pose))
                    for step in pending_plan]))
                pending_plan = None
            while schedule and schedule[0][0] <= t:
                command = schedule.pop(0)[1]
                gen.set_command(command)
                put("step_command", _stamp_ns(stamp), StepCommandMsg(
                    header=header, walk=command.walk, stride_x=command.stride_x))
            sample = gen.sample(t)
            target = fill_walk_target(WalkTarget(), header, sample, stamp_origin)
            if tamper is not None:
                tamper(k, target)
            put("walk_target", _stamp_ns(stamp), target)
            nxt = sample.next_footstep  # published when the plan changes, as the node does
            key = (sample.step_index, nxt.index, tuple(nxt.pose.position))
            if key != footsteps_key:
                footsteps_key = key
                placed, planned = gen.footsteps()
                put("footsteps", _stamp_ns(stamp), Footsteps(
                    header=header,
                    placed=[footstep_msg(f, stamp_origin) for f in placed],
                    planned=[footstep_msg(f, stamp_origin) for f in planned],
                ))
            out = stabilizer.update(target_from_msg(target))
            joints = JointState(header=header, name=out.joint_names, position=out.q.tolist(),
                                velocity=out.v.tolist(), effort=out.tau.tolist())
            p, q = np.asarray(out.base_position, float), np.asarray(out.base_orientation, float)
            base = PoseStamped(header=header, pose=Pose(
                position=Point(x=p[0], y=p[1], z=p[2]),
                orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])))
            put("joint_command" if sim else "joint_states", _stamp_ns(stamp), joints)
            put("base_pose", _stamp_ns(stamp), base)
            if sim:
                _put_simulation(put, header, joints, base, sample.com, sample.zmp)


def _ground_pose(pose: tuple[float, float, float]) -> Pose:
    x, y, yaw = pose
    qx, qy, qz, qw = yaw_quaternion(yaw)
    return Pose(position=Point(x=x, y=y), orientation=Quaternion(x=qx, y=qy, z=qz, w=qw))


def _put_simulation(put: Callable[[str, int, object], None], header: Header,
                    joints: JointState, base: PoseStamped, com: np.ndarray, zmp: np.ndarray
                    ) -> None:
    """The simulator's and the stabilizer's measurements of a made-up simulation."""
    stamp_ns = _stamp_ns(header.stamp)
    # measured as commanded, in another joint order (the simulator's is not the stabilizer's)
    put("joint_states", stamp_ns, JointState(
        header=header, name=joints.name[::-1], position=joints.position[::-1],
        velocity=joints.velocity[::-1], effort=joints.effort[::-1]))
    put("ground_truth/base_pose", stamp_ns, base)
    for topic, value in (("ground_truth/com", com + COM_OFFSET), ("measured_zmp", zmp + ZMP_OFFSET),
                         ("ground_truth/zmp", zmp)):
        put(topic, stamp_ns, PointStamped(header=header, point=Point(
            x=float(value[0]), y=float(value[1]), z=float(value[2]))))
