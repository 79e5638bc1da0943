"""ROS 2 node `walk_generator`: the pattern generator core on a 200 Hz pattern clock.

Only converts: StepCommand / Twist / FootstepPlan and WalkTo goals in, core samples out as
WalkTarget, PointStamped, Footsteps, MarkerArray and diagnostics. The walking itself is
`lipm_walk_gen.generator`; which input drives it, `lipm_walk_gen.sources`; the action,
`lipm_walk_gen.walk_to_action`.

Pattern clock: sample k describes the instant start + k / rate and carries that stamp. The
timer normally publishes k, k + 1, ...; when it fires a whole period or more late it publishes
the sample of the current instant instead, skips the missed ones and counts them.

Start: a stabilizer already running publishes the soles of its last output on `stance`
(transient local). For up to `stance_wait` the node waits for them and starts the pattern at
rest on those soles, so that a restarted walk generator carries on where the robot stands;
without them it starts at the origin of `frame_id`. The pattern clock starts then, after the
garbage collector has frozen what start-up made (``lipm_common.gc_pauses``: a full collection
in the 200 Hz loop would take two periods); /diagnostics reports the collections' pauses.
"""

from __future__ import annotations

import math
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseArray, Twist
from lipm_msgs.msg import Footstep as FootstepMsg
from lipm_msgs.msg import FootstepPlan, Footsteps, StepCommand, WalkTarget
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.time import Time
from std_msgs.msg import Header
from visualization_msgs.msg import MarkerArray

from lipm_common import gc_pauses
from lipm_common.diagnostics import ERROR, OK, WARN, diagnostic_array
from lipm_common.node_main import run
from lipm_common.param_spec import Value
from lipm_common.ros_params import ParameterBinding
from lipm_common.sides import SIDES, Side
from lipm_common.step_command import STOP
from lipm_common.step_command import StepCommand as CoreCommand
from lipm_common.throttle import Throttle
from lipm_common.tick_stats import TickStats
from lipm_walk_gen.footstep_plan import PlanError
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.markers import footstep_markers, support_markers
from lipm_walk_gen.messages import (
    fill_walk_target,
    footstep_msg,
    pattern_stamp,
    plan_from_msg,
    point,
)
from lipm_walk_gen.params import SPECS, WalkParams
from lipm_walk_gen.pattern import PatternSample
from lipm_walk_gen.rotation import heading
from lipm_walk_gen.sources import CommandFilter
from lipm_walk_gen.swing import Pose2
from lipm_walk_gen.walk_to_action import WalkToServer

NODE_NAME = "walk_generator"
# Parameters a walking generator can take at once; the others change the pattern's timing or
# geometry and are refused while walking (applied at rest, where the pattern restarts).
LIVE_PARAMETERS = {"max_stride_x", "max_stride_y", "max_turn", "command_timeout"}
# Landed footholds in each Footsteps message (and as markers): enough to see the recent walk
# without rebuilding a long history once a step inside the 200 Hz loop.
PUBLISHED_HISTORY = 8
MARKER_RATE = 20.0  # [Hz] support polygon, ZMP and CoM markers (enough for a viewer)


class WalkGeneratorNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        self._binding = ParameterBinding(self, SPECS, WalkParams.from_values, self._on_change)
        p = self._binding.params
        self._gen = WalkGenerator(p)
        qos = QoSProfile(depth=10)
        self._pub_target = self.create_publisher(WalkTarget, "walk_target", qos)
        self._pub_com = self.create_publisher(PointStamped, "com", qos)
        self._pub_zmp = self.create_publisher(PointStamped, "zmp", qos)
        self._pub_steps = self.create_publisher(Footsteps, "footsteps", qos)
        self._pub_markers = self.create_publisher(MarkerArray, "footstep_markers", qos)
        self._pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", qos)
        self.create_subscription(StepCommand, "step_command", self._on_step_command, qos)
        self.create_subscription(Twist, "cmd_vel", self._on_cmd_vel, qos)
        self.create_subscription(FootstepPlan, "footstep_plan", self._on_plan, qos)
        self._commands = {source: CommandFilter() for source in ("step_command", "cmd_vel")}
        self._walk_to = WalkToServer(
            self, lambda: self._gen, p.frame_id, lambda: self._stance_sub is None,
            self._taken_over)
        self._rejected_plans = 0
        self._shortfalls_seen = 0
        self._last_refusal = ""
        self._stance_sub = None
        if p.stance_wait > 0.0:
            self._stance_sub = self.create_subscription(
                PoseArray,
                "stance",
                self._on_stance,
                QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL),
            )

        self._stats = TickStats()
        self._gc = gc_pauses.GcPauses()
        self._last_tick = (time.perf_counter(), time.thread_time())  # wall, this thread's CPU
        self._busy_misses = 0  # missed while this thread was running, not waiting for a CPU
        self._busy_misses_seen = 0
        self._throttle = Throttle(2.0)  # [s] between two warnings of one kind
        self._start: Time = self.get_clock().now()
        self._k = -1  # last published sample
        self._last_command: Time | None = None
        self._timed_out = True
        self._footsteps_key: tuple | None = None
        self._placed_msgs: dict[int, FootstepMsg] = {}  # by step index
        self._marker_every = max(1, round(p.rate / MARKER_RATE))
        self._target = WalkTarget()
        self.create_timer(1.0 / p.rate, self._on_tick)
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(
            f"walking pattern at {p.rate:g} Hz: T_s {p.single_support_time:g} s + "
            f"T_dbl {p.double_support_time:g} s per step, z_c {p.com_height:g} m, "
            f"step width {p.step_width:g} m, frame '{p.frame_id}'"
        )
        if self._stance_sub is None:  # no stance to wait for: the pattern clock starts now
            gc_pauses.freeze()
            self._start = self.get_clock().now()

    # --- parameters ------------------------------------------------------------------------
    def _on_change(self, new: WalkParams, changed: set[str]) -> str | None:
        structural = changed - LIVE_PARAMETERS
        if structural and not self._gen.is_at_rest:
            return (
                f"{', '.join(sorted(structural))} cannot change while walking: "
                "stop the walk (walk=false) and set it again at rest"
            )
        if structural:
            self._gen = self._gen.restarted_with(new, self._gen_time())
        else:
            self._gen.params = new  # only the command limits: they apply to the next command
        return None

    def _gen_time(self) -> float:
        return max(self._k, 0) / self._binding.params.rate

    # --- commands --------------------------------------------------------------------------
    def _command(
        self, source: str, walk: bool, stride_x: float, stride_y: float, turn: float
    ) -> None:
        command = CoreCommand(walk, stride_x, stride_y, turn)
        if not self._commands[source].admits(command):
            return
        accepted = self._gen.set_command(command)
        if not accepted:
            if self._throttle.ready("command"):
                self.get_logger().warn("rejected a non-finite command; the previous one stays")
            return
        self._walk_to.preempt("preempted by a velocity command")
        self._last_command = self.get_clock().now()
        if self._timed_out and walk:
            self.get_logger().info("command input alive")
        self._timed_out = False

    def _on_step_command(self, msg: StepCommand) -> None:
        self._command("step_command", msg.walk, msg.stride_x, msg.stride_y, msg.turn)

    def _on_cmd_vel(self, msg: Twist) -> None:
        # Velocities become per-step displacements over one step period (T_s + T_dbl).
        period = self._binding.params.step_period
        moving = any(v != 0.0 for v in (msg.linear.x, msg.linear.y, msg.angular.z))
        self._command(
            "cmd_vel", moving, msg.linear.x * period, msg.linear.y * period, msg.angular.z * period
        )

    def _on_plan(self, msg: FootstepPlan) -> None:
        p = self._binding.params
        try:
            if self._stance_sub is not None:
                raise PlanError(None, "the pattern has not started: waiting for a stance")
            self._gen.set_plan(plan_from_msg(msg, p.frame_id))
        except PlanError as err:
            self._rejected_plans += 1
            self._last_refusal = str(err)
            self.get_logger().error(f"refused a footstep_plan, the walk goes on: {err}")
            self._pub_diag.publish(diagnostic_array(
                self, "footstep plan", ERROR, f"refused: {err}",
                {"rejected_plans": self._rejected_plans,
                 "bad_foothold": "none" if err.index is None else err.index}))
            return
        self._walk_to.preempt("replaced by a footstep plan")
        self._taken_over()
        count = len(msg.footsteps)
        self.get_logger().info(
            f"footstep plan of {count} footholds" if count else "empty footstep plan: stopping")

    def _taken_over(self) -> None:
        """A plan or a goal took the walk: the velocity sources are held back
        (``lipm_walk_gen.sources``), and no longer timed."""
        for source in self._commands.values():
            source.hold()
        self._last_command = None

    def _check_command_timeout(self, now: Time) -> None:
        # a plan or a goal needs no command stream (lipm_walk_gen.sources)
        if self._timed_out or self._last_command is None:
            return
        timeout = self._binding.params.command_timeout
        if (now - self._last_command).nanoseconds * 1e-9 > timeout:
            self._timed_out = True
            self._gen.set_command(STOP)
            self.get_logger().warn(f"no command for {timeout:g} s: stopping the walk")

    # --- start -----------------------------------------------------------------------------
    def _on_stance(self, msg: PoseArray) -> None:
        frame_id = self._binding.params.frame_id
        stance = stance_of(msg, frame_id)
        if stance is None:
            if self._throttle.ready("stance"):
                self.get_logger().warn(
                    f"ignored a stance that is not two finite soles in '{frame_id}'"
                )
            return
        self._begin(stance)

    def _begin(self, stance: dict[Side, Pose2] | None) -> None:
        """Start the pattern clock, at rest on ``stance`` (or at the origin), with the command
        that came in meanwhile."""
        if self._stance_sub is not None:
            self.destroy_subscription(self._stance_sub)
            self._stance_sub = None
        command = self._gen.command
        self._gen = WalkGenerator(self._binding.params, stance)
        self._gen.set_command(command)
        gc_pauses.freeze()  # start-up is over: later collections walk only what comes after
        self._start = self.get_clock().now()
        self._k = -1
        if stance is None:
            self.get_logger().info("no stance from a stabilizer: the pattern starts at the origin")
        else:
            soles = ", ".join(
                f"{side.label} ({x:.3f}, {y:.3f}, {yaw:.3f} rad)"
                for side, (x, y, yaw) in stance.items()
            )
            self.get_logger().info(f"the pattern starts where the robot stands: {soles}")

    # --- the 200 Hz tick -------------------------------------------------------------------
    def _on_tick(self) -> None:
        began, ran = time.perf_counter(), time.thread_time()
        since = (began - self._last_tick[0], ran - self._last_tick[1])
        self._last_tick = (began, ran)
        now = self.get_clock().now()
        if self._stance_sub is not None:  # still waiting for a stance
            if (now - self._start).nanoseconds * 1e-9 < self._binding.params.stance_wait:
                return
            self._begin(None)
            now = self._start
            began = time.perf_counter()  # the start (and its collection) is no tick's work
            self._last_tick = (began, time.thread_time())
        self._check_command_timeout(now)
        rate = self._binding.params.rate
        k_now = math.floor((now - self._start).nanoseconds * 1e-9 * rate)
        k = self._k + 1
        if k_now > k:  # a whole period or more late: publish the present, count the skipped
            self._stats.missed(k_now - k)
            if since[1] > 0.5 * since[0]:  # this thread ran most of the time since the last
                self._busy_misses += k_now - k  # tick: the node's own work made it late
            k = k_now
        self._k = k
        t = k / rate
        sample = self._gen.sample(t)
        origin = self._start.nanoseconds
        header = Header(stamp=pattern_stamp(origin, t), frame_id=self._binding.params.frame_id)
        self._pub_target.publish(fill_walk_target(self._target, header, sample, origin))
        self._walk_to.tick()
        # The plotting and viewing topics cost only when someone listens.
        if self._pub_com.get_subscription_count() > 0:
            self._pub_com.publish(PointStamped(header=header, point=point(sample.com)))
        if self._pub_zmp.get_subscription_count() > 0:
            self._pub_zmp.publish(PointStamped(header=header, point=point(sample.zmp)))
        if self._plan_changed(sample):
            self._publish_footsteps(header, sample)  # with the support markers
        elif k % self._marker_every == 0 and self._pub_markers.get_subscription_count() > 0:
            support = support_markers(header, sample, self._binding.params)
            self._pub_markers.publish(MarkerArray(markers=support))
        self._stats.tick(now.nanoseconds * 1e-9, time.perf_counter() - began)

    def _plan_changed(self, sample: PatternSample) -> bool:
        """Whether the plan changed since the last call (a landing or a new foothold)."""
        nxt = sample.next_footstep
        key = (sample.step_index, nxt.index, tuple(nxt.pose.position), self._gen.plan_version)
        changed, self._footsteps_key = key != self._footsteps_key, key
        return changed

    def _publish_footsteps(self, header: Header, sample: PatternSample) -> None:
        """Footsteps and markers of the plan (when it changed)."""
        placed, planned = self._gen.footsteps()
        origin = self._start.nanoseconds
        # Landed footholds never change: convert each once, and publish a short history.
        cache = self._placed_msgs
        self._placed_msgs = {
            f.index: cache.get(f.index) or footstep_msg(f, origin)
            for f in placed[-PUBLISHED_HISTORY:]
        }
        placed_msgs = list(self._placed_msgs.values())
        msg = Footsteps(
            header=header,
            placed=placed_msgs,
            planned=[footstep_msg(f, origin) for f in planned],
        )
        self._pub_steps.publish(msg)
        if self._pub_markers.get_subscription_count():
            p = self._binding.params
            markers = footstep_markers(header, msg, p) + support_markers(header, sample, p)
            self._pub_markers.publish(MarkerArray(markers=markers))

    def _publish_diagnostics(self) -> None:
        summary = self._stats.summary()
        values: dict[str, Value] = {
            **summary,
            "deadline_misses_busy": self._busy_misses,
            "deadline_misses_busy_last_s": self._busy_misses - self._busy_misses_seen,
            **self._gc.window(),
            "rejected_commands": self._gen.rejected_commands,
            "rejected_plans": self._rejected_plans,
            "last_refused_plan": self._last_refusal,
            "rejected_goals": self._walk_to.refused,
            "following_plan": self._gen.following_plan,
            "plan_shortfalls": self._gen.plan_shortfalls,
            "walking": self._gen.is_walking,
            "command_timed_out": self._timed_out,
        }
        self._busy_misses_seen = self._busy_misses
        late = summary["deadline_misses_last_s"] > 0
        if self._gen.plan_shortfalls > self._shortfalls_seen:
            self._shortfalls_seen = self._gen.plan_shortfalls
            self.get_logger().warn(
                "the footstep plan asks more than the CoM can follow: the ZMP stands at the "
                f"sole's edge ({self._shortfalls_seen} footholds so far)")
        self._pub_diag.publish(
            diagnostic_array(
                self,
                "pattern clock",
                WARN if late else OK,
                "walking" if self._gen.is_walking else "standing",
                values,
            )
        )


def stance_of(msg: PoseArray, frame_id: str) -> dict[Side, Pose2] | None:
    """The soles (x, y, heading) of a stance message: two finite poses, left then right, in
    ``frame_id``; None otherwise."""
    if msg.header.frame_id != frame_id or len(msg.poses) != 2:
        return None
    stance = {}
    for side, pose in zip(SIDES, msg.poses, strict=True):
        p, o = pose.position, pose.orientation
        yaw = float(heading(np.array((o.x, o.y, o.z, o.w))))
        values = (p.x, p.y, yaw)
        if not all(map(math.isfinite, (*values, o.x, o.y, o.z, o.w))):
            return None
        stance[side] = values
    return stance


def main() -> None:
    raise SystemExit(run(WalkGeneratorNode, NODE_NAME, events_executor=True))
