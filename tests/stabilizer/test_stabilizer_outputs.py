"""stabilizer's outputs for the stacks around it, through ROS: /tf and odom of the commanded
base (REP-105/120), and the joint command on each ros2_control interface."""

from __future__ import annotations

import signal
from itertools import pairwise

import numpy as np
import pinocchio as pin
import pytest
from geometry_msgs.msg import PoseStamped
from lipm_msgs.msg import WalkTarget
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, Header
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectory

from lipm_common.step_command import StepCommand
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.messages import fill_walk_target, pattern_stamp
from lipm_walk_gen.params import WalkParams

pytestmark = pytest.mark.ros

ORIGIN_NS = 1_000_000_000_000
RATE = 200.0


def _targets(count: int) -> list[WalkTarget]:
    """A walk from rest that strides forward, sideways and turns, as the walk generator would
    publish it."""
    gen = WalkGenerator(WalkParams.defaults())
    gen.set_command(StepCommand(walk=True, stride_x=0.15, stride_y=0.03, turn=0.2))
    out = []
    for k in range(count):
        t = k / RATE
        header = Header(stamp=pattern_stamp(ORIGIN_NS, t), frame_id="odom")
        out.append(fill_walk_target(WalkTarget(), header, gen.sample(t), ORIGIN_NS))
    return out


def _stamp(msg) -> int:
    """[ns] of a message's header (a TFMessage's: its first transform's)."""
    header = msg.transforms[0].header if isinstance(msg, TFMessage) else msg.header
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def _pose(p, q) -> pin.SE3:
    return pin.XYZQUATToSE3(np.array([p.x, p.y, p.z, q.x, q.y, q.z, q.w]))


def _feed(ros, pub, targets: list[WalkTarget]) -> None:
    for msg in targets:
        pub.publish(msg)
        ros.spin_for(0.004)


def test_tf_and_odometry_are_the_commanded_base(ros, nodes):
    tf = ros.subscribe(TFMessage, "/tf")
    odom = ros.subscribe(Odometry, "odom")
    base = ros.subscribe(PoseStamped, "base_pose")
    joints = ros.subscribe(JointState, "joint_states")
    proc = nodes.start("lipm_stabilizer", "stabilizer")
    pub = ros.publisher(WalkTarget, "walk_target", depth=400)
    assert ros.wait_for_subscriber(pub, timeout=30.0), proc.output()
    assert ros.wait_for(lambda: proc.popen.poll() is None and all(
        ros.node.count_publishers(t) for t in ("/tf", "odom", "base_pose", "joint_states")))
    streams = (tf, odom, base, joints)
    assert ros.wait_for(lambda: all(r.matched() for r in streams))
    # Walk on until every stream has carried 300 samples: the node's reader may match the
    # walk_target writer seconds late (discovery runs per direction) and miss the first ones.
    targets = []
    for msg in _targets(2000):
        pub.publish(msg)
        targets.append(msg)
        ros.spin_for(0.004)
        if min(map(len, streams)) >= 300:
            break
    last = _stamp(targets[-1])
    assert ros.wait_for(lambda: all(r.messages and _stamp(r.messages[-1]) == last
                                    for r in streams)), (
        f"{len(tf)} tf, {len(odom)} odom, {len(base)} base_pose, {len(joints)} joint_states "
        f"of {len(targets)}\n{proc.output()}")

    # From the first stamp all of them carry, every one carries on, one /tf message per joint
    # state (the node publishes /tf, odom and base_pose once it sees a listener).
    start = max(_stamp(received.messages[0]) for received in streams)
    assert sum(_stamp(m) >= start for m in joints.messages) >= 250, "too little of the walk"
    tf_messages = [m for m in tf.messages if _stamp(m) >= start]
    assert [_stamp(m) for m in tf_messages] == [
        _stamp(m) for m in joints.messages if _stamp(m) >= start]
    poses = {_stamp(m): _pose(m.pose.position, m.pose.orientation) for m in base.messages
             if _stamp(m) >= start}
    worst = 0.0
    for msg in tf_messages:
        to_base, to_floor = msg.transforms
        assert (to_base.header.frame_id, to_base.child_frame_id) == ("odom", "base_link")
        assert (to_floor.header.frame_id, to_floor.child_frame_id) == ("base_link",
                                                                       "base_footprint")
        assert _stamp(to_base) == _stamp(to_floor)
        t = to_base.transform
        in_odom = _pose(t.translation, t.rotation)
        worst = max(worst, np.abs(pin.log6(in_odom.actInv(poses[_stamp(to_base)])).vector).max())
        f = to_floor.transform
        floor = in_odom * _pose(f.translation, f.rotation)
        assert abs(floor.translation[2]) < 1e-6  # the soles stand on z = 0
        assert np.allclose(floor.translation[:2], in_odom.translation[:2], atol=1e-9)
        assert np.allclose(floor.rotation[:, 2], [0.0, 0.0, 1.0], atol=1e-9)
    assert worst < 1e-9

    # Odometry: the base pose, and a twist (base frame) that carries each pose to the next
    by_stamp = {_stamp(m): m for m in odom.messages if _stamp(m) >= start}
    stamps = sorted(by_stamp)
    assert stamps == sorted(poses)
    moved = worst_twist = 0.0
    for before, now in pairwise(stamps):
        prev, cur = by_stamp[before], by_stamp[now]
        assert (cur.header.frame_id, cur.child_frame_id) == ("odom", "base_link")
        m0, m1 = (_pose(m.pose.pose.position, m.pose.pose.orientation) for m in (prev, cur))
        assert np.abs(pin.log6(m1.actInv(poses[now])).vector).max() < 1e-9
        tw = cur.twist.twist
        twist = np.array([tw.linear.x, tw.linear.y, tw.linear.z,
                          tw.angular.x, tw.angular.y, tw.angular.z])
        finite = pin.log6(m0.actInv(m1)).vector / ((now - before) * 1e-9)
        worst_twist = max(worst_twist, np.abs(twist - finite).max())
        moved = max(moved, np.abs(twist).max())
    assert worst_twist < 1e-6  # the poses on the wire are rounded to double, the stamps to ns
    assert moved > 0.1, "the base never moved"


LEG_ORDER = [f"leg_{side}_{i}_joint" for side in ("right", "left") for i in range(6, 0, -1)]
"""Not the model's order: both legs, right first, ankle to hip."""

INTERFACES = {  # stream: (message, command_interface, its output's topic, extra parameters)
    "joint_states": (JointState, "joint_states", "joint_states", ()),
    "trajectory": (JointTrajectory, "joint_trajectory", "joint_trajectory", ()),
    "with_efforts": (JointTrajectory, "joint_trajectory", "joint_trajectory",
                     ("trajectory_efforts:=true",)),
    "positions": (Float64MultiArray, "forward_command", "commands", ()),
    "efforts": (Float64MultiArray, "forward_command", "commands",
                ("forward_command_interface:=effort",)),
}
ATTEMPTS = 3


def _walk_on_every_interface(ros, nodes, targets: list[WalkTarget], attempt: int):
    """One stabilizer per stream of ``INTERFACES``, all fed ``targets``: the streams, or None
    when some node's stream is incomplete (its start lost to discovery, see the caller)."""
    streams, procs = {}, []
    for name, (msg_type, interface, topic, extra) in INTERFACES.items():
        own = f"{name}_{attempt}"
        streams[name] = ros.subscribe(msg_type, own)
        ros_args = ["-r", f"__node:=stab_{own}", "-r", f"walk_target:=walk_target_{attempt}",
                    "-r", f"{topic}:={own}", "-r", f"stance:=stance_{own}",
                    "-p", f"command_interface:={interface}"]
        if interface != "joint_states":
            ros_args += ["-p", f"joints:={LEG_ORDER!r}"]
        for setting in extra:
            ros_args += ["-p", setting]
        procs.append(nodes.start("lipm_stabilizer", "stabilizer", ros_args=tuple(ros_args)))
    pub = ros.publisher(WalkTarget, f"walk_target_{attempt}", depth=len(targets))
    log = lambda: "\n".join(p.output() for p in procs)  # noqa: E731
    assert ros.wait_for(lambda: pub.get_subscription_count() >= len(procs) and all(
        s.matched() for s in streams.values()), timeout=90.0), log()
    ros.spin_for(1.0)
    _feed(ros, pub, targets)
    complete = ros.wait_for(lambda: all(len(s) >= len(targets) for s in streams.values()))
    for proc in procs:
        proc.signal(signal.SIGINT)
    if not complete:
        for proc in procs:
            proc.wait(10.0)
        print(f"attempt {attempt}: {[len(s) for s in streams.values()]} of {len(targets)}\n"
              f"{log()}")
        return None
    return streams


def test_every_command_interface_carries_the_joint_states_values(ros, nodes):
    # Every stream must hold every target's command for the values to be compared one to one.
    # Discovery runs per direction: a node's reader may match the walk_target writer seconds
    # after the writer matched it, and a volatile reader then misses what came before; nothing
    # outside the node can see that, so an incomplete attempt is run again with new nodes.
    targets = _targets(200)
    for attempt in range(ATTEMPTS):
        if (streams := _walk_on_every_interface(ros, nodes, targets, attempt)) is not None:
            break
    else:
        pytest.fail(f"no attempt of {ATTEMPTS} delivered every command (see the output)")
    assert all(len(s) == len(targets) for s in streams.values())
    stamps = [_stamp(m) for m in targets]
    for name in ("joint_states", "trajectory", "with_efforts"):
        assert [_stamp(m) for m in streams[name].messages] == stamps

    state = streams["joint_states"].messages
    chosen = [state[0].name.index(j) for j in LEG_ORDER]
    q, v, tau = (np.array([getattr(m, field) for m in state])[:, chosen]
                 for field in ("position", "velocity", "effort"))
    assert np.ptp(q, axis=0).max() > 0.05 and np.abs(tau).max() > 1.0  # the legs worked
    trajectories = streams["trajectory"].messages + streams["with_efforts"].messages
    for m in trajectories:
        assert m.joint_names == LEG_ORDER and len(m.points) == 1
        assert (m.points[0].time_from_start.sec, m.points[0].time_from_start.nanosec) == (
            0, 10_000_000)
    point = [m.points[0] for m in streams["trajectory"].messages]
    assert np.array_equal([p.positions for p in point], q)
    assert np.array_equal([p.velocities for p in point], v)
    assert all(len(p.effort) == 0 for p in point)  # a position controller refuses efforts
    assert np.array_equal([m.points[0].effort for m in streams["with_efforts"].messages], tau)
    assert np.array_equal([m.data for m in streams["positions"].messages], q)
    assert np.array_equal([m.data for m in streams["efforts"].messages], tau)


def test_a_joint_the_model_lacks_stops_the_node_naming_it(ros, nodes):
    joints = ("-p", "joints:=['leg_left_1_joint', 'arm_left_9_joint']")
    proc = nodes.start("lipm_stabilizer", "stabilizer",
                       ros_args=("-p", "command_interface:=forward_command", *joints))
    # a JointState names every joint itself: the controllers' list does not concern it
    unused = nodes.start("lipm_stabilizer", "stabilizer", ros_args=("-r", "__node:=js", *joints))
    assert proc.wait(60.0) not in (None, 0), proc.output()
    assert "the robot model has no joint 'arm_left_9_joint'" in proc.output()
    assert ros.wait_for_publisher("joint_states", timeout=30.0), unused.output()
    assert unused.popen.poll() is None, unused.output()
