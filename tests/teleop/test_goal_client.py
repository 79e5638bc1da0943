"""virtual_gamepad's GoalClient without ROS: which goal a scenario's cancel reaches, and which
outcomes count as a goal that did not do what the scenario asked."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from action_msgs.msg import GoalStatus
from lipm_msgs.action import WalkTo
from rclpy.task import Future
from rclpy.time import Time

from lipm_teleop.scenario import Goal
from lipm_teleop.virtual_gamepad_node import GoalClient

pytestmark = pytest.mark.unit


class _Logger:
    def info(self, _: str) -> None: ...
    def warn(self, _: str) -> None: ...


class _Handle:
    def __init__(self, accepted: bool = True) -> None:
        self.accepted = accepted
        self.canceled = 0
        self.result = Future()

    def cancel_goal_async(self) -> None:
        self.canceled += 1

    def get_result_async(self) -> Future:
        return self.result

    def end(self, status: int) -> None:
        self.result.set_result(SimpleNamespace(status=status, result=WalkTo.Result()))


class _Client:
    """send_goal_async hands out futures the test answers."""

    def __init__(self) -> None:
        self.answers: list[Future] = []

    def send_goal_async(self, _request, feedback_callback=None) -> Future:
        self.answers.append(Future())
        return self.answers[-1]


def _goals() -> tuple[GoalClient, _Client]:
    client = _Client()
    node = SimpleNamespace(get_logger=_Logger)
    return GoalClient(node, client), client  # type: ignore[arg-type]


def _send(goals: GoalClient, line: int) -> None:
    goals.send(SimpleNamespace(line=line), Goal(1.0, 0.0, 0.0, "odom"), Time())  # type: ignore[arg-type]


def test_a_cancel_before_the_answer_reaches_its_own_goal_not_the_next() -> None:
    goals, client = _goals()
    _send(goals, 3)
    assert goals.cancel()  # goal A not answered yet
    _send(goals, 5)  # goal B, sent before A's answer came
    a, b = _Handle(), _Handle()
    client.answers[0].set_result(a)
    client.answers[1].set_result(b)
    assert (a.canceled, b.canceled) == (1, 0)
    a.end(GoalStatus.STATUS_CANCELED)
    b.end(GoalStatus.STATUS_SUCCEEDED)
    assert goals.pending == 0 and goals.failures == []  # both did what the scenario asked


def test_rejected_aborted_and_given_up_goals_are_failures() -> None:
    goals, client = _goals()
    for line in (3, 5, 7):
        _send(goals, line)
    rejected, aborted, given_up = _Handle(accepted=False), _Handle(), _Handle()
    for answer, handle in zip(client.answers, (rejected, aborted, given_up), strict=True):
        answer.set_result(handle)
    aborted.end(GoalStatus.STATUS_ABORTED)
    assert goals.cancel(asked=False)  # the gamepad gives up on the last one's result
    given_up.end(GoalStatus.STATUS_CANCELED)
    assert given_up.canceled == 1 and goals.pending == 0
    assert len(goals.failures) == 3
    assert "line 3" in goals.failures[0] and "rejected" in goals.failures[0]
