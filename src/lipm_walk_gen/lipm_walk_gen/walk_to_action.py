"""The WalkTo action of ``walk_generator``: goals become footstep plans (``walk_to.plan_to``).

A goal that arrives at rest is planned at once and handed to the generator as a plan
(``sources`` for who wins over whom). One that arrives while the robot walks stops it first,
the stop of today, and is planned from the stance the stop ends in once its footholds are
fixed: a plan that turned a moving CoM sharply could ask more of the ZMP than the sole holds.
Feedback is published at every touch-down; the goal ends when the walk is at rest on the
plan's last footholds: succeeded within the tolerances, else aborted, with the final error
either way. Cancel is the empty plan: the walk stops at the next possible foothold, the stop
of today, and the goal ends canceled once at rest.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from lipm_msgs.action import WalkTo
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.node import Node
from rclpy.task import Future

from lipm_common.step_command import STOP
from lipm_walk_gen.footstep_plan import PlannedStep
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.messages import yaw_of
from lipm_walk_gen.swing import Pose2
from lipm_walk_gen.walk_to import compose, plan_to, pose_error, walking_frame

BASE_FRAME = "base_link"
DEFAULT_POSITION_TOLERANCE = 0.02  # [m]
DEFAULT_YAW_TOLERANCE = math.radians(2.0)  # [rad]


@dataclass
class _Run:
    """The goal being walked."""

    handle: ServerGoalHandle
    goal: Pose2
    position_tolerance: float
    yaw_tolerance: float
    first_step: int
    done: Future = field(default_factory=Future)
    canceling: bool = False
    pending: bool = False
    """Waiting for the stop's footholds to be fixed, to plan from the stance they end in."""
    last_step: int = -1


class WalkToServer:
    """The action server; ``tick`` runs in the node's 200 Hz tick, after the sample."""

    def __init__(
        self, node: Node, generator: Callable[[], WalkGenerator], frame_id: str,
        started: Callable[[], bool], taken_over: Callable[[], None],
    ) -> None:
        """``generator``: the node's generator now; ``started``: whether its pattern clock
        runs (goals before are refused); ``taken_over``: called when a goal takes the walk."""
        self._node = node
        self._gen = generator
        self._started = started
        self._taken_over = taken_over
        self._runs: dict[bytes, _Run] = {}  # accepted, not yet executed
        self._frame_id = frame_id
        self._run: _Run | None = None
        self._accepted: tuple[WalkTo.Goal, Pose2, list[PlannedStep] | None] | None = None
        self.refused = 0
        ActionServer(
            node, WalkTo, "walk_to", execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=self._on_cancel,
            handle_accepted_callback=self._on_accepted,
        )

    @property
    def active(self) -> bool:
        return self._run is not None

    def _goal_pose(self, request: WalkTo.Goal) -> Pose2:
        """The goal in the walk frame; ``ValueError`` if it cannot be read."""
        frame = request.pose.header.frame_id
        p = request.pose.pose.position
        if not (math.isfinite(p.x) and math.isfinite(p.y)):
            raise ValueError("position not finite")
        local = (p.x, p.y, yaw_of(request.pose.pose.orientation))
        if frame == self._frame_id:
            return local
        if frame == BASE_FRAME:
            return compose(walking_frame(self._gen().stance_after_fixed()[0]), local)
        raise ValueError(f"frame '{frame}' is neither '{self._frame_id}' nor '{BASE_FRAME}'")

    def _on_goal(self, request: WalkTo.Goal) -> GoalResponse:
        """Accept a goal that can be read and planned (the plan is kept for ``_on_accepted``,
        which follows in the same executor turn)."""
        tolerances = (request.position_tolerance, request.yaw_tolerance)
        gen = self._gen()
        try:
            if not self._started():
                raise ValueError("the pattern has not started: waiting for a stance")
            if not all(math.isfinite(t) and t >= 0.0 for t in tolerances):
                raise ValueError("tolerances must be finite and >= 0")
            goal = self._goal_pose(request)
            steps = plan_to(goal, gen.feet, None, gen.params) if gen.is_at_rest else None
        except ValueError as err:  # PlanError is one
            self.refused += 1
            self._node.get_logger().error(f"refused a walk_to goal: {err}")
            return GoalResponse.REJECT
        self._accepted = (request, goal, steps)
        return GoalResponse.ACCEPT

    def _on_accepted(self, handle: ServerGoalHandle) -> None:
        assert self._accepted is not None and self._accepted[0] is handle.request
        request, goal, steps = self._accepted
        gen = self._gen()
        self.preempt("preempted by a new goal")
        self._taken_over()
        self._run = _Run(handle, goal, request.position_tolerance or DEFAULT_POSITION_TOLERANCE,
                         request.yaw_tolerance or DEFAULT_YAW_TOLERANCE, gen.footsteps_landed)
        self._runs[bytes(handle.goal_id.uuid)] = self._run
        x, y, yaw = goal
        where = f"walk_to ({x:.3f}, {y:.3f}, {yaw:.3f} rad) in '{self._frame_id}'"
        if steps is None:
            gen.set_command(STOP)
            self._run.pending = True
            self._node.get_logger().info(f"{where}: stopping the walk first")
        else:
            gen.set_plan(steps)
            self._node.get_logger().info(f"{where}: {len(steps)} footholds")
        handle.execute()

    def _on_cancel(self, handle: ServerGoalHandle) -> CancelResponse:
        run = self._run
        if run is None or run.handle is not handle:
            return CancelResponse.REJECT
        run.canceling = True
        run.pending = False  # no plan to wait for: the stop is the cancel
        self._gen().set_plan([])
        return CancelResponse.ACCEPT

    async def _execute(self, handle: ServerGoalHandle) -> WalkTo.Result:
        run = self._runs.pop(bytes(handle.goal_id.uuid))  # the current one, or already ended
        outcome, message = await run.done
        result = self._result(run, message)
        if outcome == "succeed":
            handle.succeed()
        elif outcome == "cancel":
            handle.canceled()
        else:
            handle.abort()
        self._node.get_logger().info(
            f"walk_to ended: {message} (error {result.position_error:.4f} m, "
            f"{result.yaw_error:+.4f} rad, {result.steps_taken} footholds)")
        return result

    def _result(self, run: _Run, message: str) -> WalkTo.Result:
        gen = self._gen()
        distance, yaw = pose_error(walking_frame(gen.feet), run.goal)
        return WalkTo.Result(position_error=distance, yaw_error=yaw,
                             steps_taken=gen.footsteps_landed - run.first_step, message=message)

    def preempt(self, reason: str) -> None:
        """End the goal in progress, aborted for ``reason`` (a plan or command took over)."""
        if self._run is not None:
            run, self._run = self._run, None
            run.done.set_result(("abort", reason))

    def tick(self) -> None:
        """Feedback at each touch-down; the end of the goal once at rest."""
        run = self._run
        if run is None:
            return
        gen = self._gen()
        if run.pending:
            feet, first_side = gen.stance_after_fixed()
            if first_side is not None:
                return  # the stop's footholds are not fixed yet
            run.pending = False
            try:
                steps = plan_to(run.goal, feet, None, gen.params)
            except ValueError as err:
                self._run = None
                run.done.set_result(("abort", f"cannot plan the goal: {err}"))
                return
            gen.set_plan(steps)
            self._node.get_logger().info(f"walk_to: stopped, {len(steps)} footholds to go")
        landed = gen.footsteps_landed
        if landed != run.last_step:
            run.last_step = landed
            distance, yaw = pose_error(walking_frame(gen.feet), run.goal)
            run.handle.publish_feedback(WalkTo.Feedback(
                distance_remaining=distance, yaw_remaining=yaw,
                steps_taken=landed - run.first_step, steps_remaining=gen.plan_remaining))
        if gen.is_at_rest and not gen.following_plan and not run.pending:
            self._run = None
            if run.canceling:
                run.done.set_result(("cancel", "canceled"))
                return
            distance, yaw = pose_error(walking_frame(gen.feet), run.goal)
            reached = distance <= run.position_tolerance and abs(yaw) <= run.yaw_tolerance
            run.done.set_result(("succeed", "reached") if reached
                                else ("abort", "stopped outside the tolerance"))
