"""Scenario files: parsing, refusal with line numbers, rendering, and the shipped scenarios."""

import itertools
import math

import pytest

from lipm_common.sides import Side
from lipm_teleop.mapping import Teleop
from lipm_teleop.params import CONFIG_DIR, TeleopParams, load_params
from lipm_teleop.scenario import (
    PAD_SIZES,
    RATE,
    Cancel,
    Foothold,
    Goal,
    Plan,
    ScenarioError,
    load_scenario,
    parse_scenario,
    render,
)
from lipm_walk_gen.footstep_plan import PlannedStep, check_plan, relative
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.walk_to import plan_to, walking_frame

pytestmark = pytest.mark.unit

SCENARIOS = CONFIG_DIR / "scenarios"
PROFILES = ("game_controller", "xbox", "ps4", "f710")


def commands(name: str, profile: str):
    params = load_params({"profile": profile})
    teleop = Teleop(params)
    samples = list(render(load_scenario(SCENARIOS / f"{name}.yaml"), params))
    return params, samples, [(s.time, teleop.on_joy(s.time, s.axes, s.buttons)) for s in samples]


@pytest.mark.parametrize("profile", PROFILES)
def test_paper_experiment_through_the_mapping(profile: str) -> None:
    _, samples, cmds = commands("paper_experiment", profile)
    assert samples[0].time == 0.0 and samples[-1].time == pytest.approx(19.0)
    assert len(samples) == 19 * RATE + 1
    assert all(len(s.axes) == PAD_SIZES[profile][0] for s in samples)
    assert all(len(s.buttons) == PAD_SIZES[profile][1] for s in samples)
    walking = [(t, c) for t, c in cmds if c.walk]
    assert walking[0][0] == pytest.approx(0.5)
    assert walking[-1][0] < 14.1 and cmds[-1][1].walk is False
    # 17 footholds of 0.8 s while walking; the stop adds the capture and the closing step: 19
    assert 13.0 < walking[-1][0] - walking[0][0] < 14.0
    first_forward = next(t for t, c in walking if c.stride_x > 0.0)
    first_turn = next(t for t, c in walking if c.turn != 0.0)
    first_back = next(t for t, c in walking if c.stride_x < 0.0)
    assert first_forward < first_turn < first_back
    assert all(c.turn <= 0.0 for _, c in walking), "the paper's turn is to the right"
    assert min(c.turn for _, c in walking) == pytest.approx(-0.34)
    assert all(c.turn == 0.0 for t, c in walking if t >= first_back)
    assert max(c.stride_x for _, c in walking) == pytest.approx(0.25)
    assert min(c.stride_x for _, c in walking) == pytest.approx(-0.25)
    assert all(-0.25 <= c.stride_x <= 0.25 and c.stride_y == 0.0 for _, c in walking)
    assert len({round(c.stride_x, 3) for _, c in walking}) > 10, "strides ramp, not steps"


@pytest.mark.parametrize("profile", PROFILES)
def test_circle_is_pi_over_10_per_step_for_20_steps_or_more(profile: str) -> None:
    _, _, cmds = commands("circle", profile)
    walking = [(t, c) for t, c in cmds if c.walk]
    held = [c for t, c in walking if 0.6 <= t <= 17.6]
    assert all(c.turn == pytest.approx(3.14159265 / 10, abs=1e-3) for c in held)
    assert all(c.stride_x == pytest.approx(0.15) for c in held)
    assert (walking[-1][0] - walking[0][0]) / 0.8 >= 20


def test_ramps_interpolate_and_buttons_hold_until_the_next_list() -> None:
    text = """
frames:
  - time: 0.0
    buttons: [enable, 7]
  - time: 1.0
    sticks: {stride_x: 0.0}
    axes: {5: -1.0}
  - time: 2.0
    sticks: {stride_x: 1.0}
    axes: {5: 1.0}
  - time: 3.0
    buttons: []
"""
    params = TeleopParams.from_values({"deadzone": 0.0, "profile": "custom"})
    samples = {round(s.time, 3): s for s in render(parse_scenario(text, "t.yaml"), params)}
    assert samples[0.5].axes[1] == 0.0 and samples[0.5].axes[5] == 0.0  # before first key
    assert samples[1.5].axes[1] == pytest.approx(0.5)
    assert samples[1.5].axes[5] == pytest.approx(0.0)
    assert samples[3.0].axes[1] == 1.0  # held after the last key
    assert samples[2.98].buttons[9] == 1 and samples[2.98].buttons[7] == 1
    assert samples[3.0].buttons == (0,) * len(samples[3.0].buttons)
    assert max(samples) == 3.0


def test_logical_sticks_undo_the_deadzone_and_follow_the_scale_sign() -> None:
    text = "frames:\n  - time: 0.0\n    sticks: {stride_x: 0.5, turn: -0.5}\n"
    params = TeleopParams.from_values({"deadzone": 0.2, "scale_turn": -0.3})
    (sample,) = render(parse_scenario(text, "t.yaml"), params)
    assert sample.axes[1] == pytest.approx(0.2 + 0.5 * 0.8)
    assert sample.axes[2] == pytest.approx(0.6)  # flipped: scale_turn is negative


BAD = [
    ("frames: [\n", 2, "not valid YAML"),
    ("", 1, "empty scenario"),
    ("frame: []\n", 1, "unknown key 'frame'"),
    ("frames: []\n", 1, "non-empty list"),
    ("frames:\n  - time: 1.0\n  - time: 0.5\n", 3, "not after"),
    ("frames:\n  - sticks: {turn: 0.1}\n", 2, "without 'time'"),
    ("frames:\n  - time: 0.0\n    sticks:\n      turn: 2.0\n", 4, "within [-1.0, 1.0]"),
    ("frames:\n  - time: 0.0\n    sticks: {yaw: 0.1}\n", 3, "unknown key 'yaw'"),
    ("frames:\n  - time: 0.0\n    buttons: [enable, jump]\n", 3, "unknown button 'jump'"),
    ("frames:\n  - time: 0.0\n    buttons: enable\n", 3, "must be a list"),
    ("frames:\n  - time: x\n", 2, "time must be a number"),
    ("frames:\n  - time: 0.0\n    axes: {-1: 0.5}\n", 3, "index >= 0"),
    ("duration: 1.0\nframes:\n  - time: 2.0\n", 1, "ends before the last frame"),
    ("frames:\n  - time: 0.0\n    plan: []\n", 3, "non-empty list of footholds"),
    ("frames:\n  - time: 0.0\n    plan:\n      - {side: left, x: 0.1}\n", 4,
     "foothold without 'y'"),
    ("frames:\n  - time: 0.0\n    plan:\n      - {side: up, x: 0.1, y: 0.0}\n", 4,
     "side must be left or right"),
    ("frames:\n  - time: 0.0\n    plan:\n      - {side: left, x: 0.1, y: 0.1}\n"
     "      - {side: left, x: 0.2, y: 0.1}\n", 5, "left foot twice in a row"),
    ("frames:\n  - time: 0.0\n    plan:\n      - {side: left, x: 0.1, y: 0.1, yaw: 90}\n", 4,
     "yaw [rad] must be within"),
    ("frames:\n  - time: 0.0\n    plan:\n      - {side: left, x: 0.1, y: 0.1, z: 0.0}\n", 4,
     "unknown key 'z' in a foothold"),
    ("frames:\n  - time: 0.0\n    goal: {x: 1.0, y: 0.0}\n", 3, "goal without 'frame'"),
    ("frames:\n  - time: 0.0\n    goal: {x: 1.0, y: 0.0, frame: map}\n", 3,
     "frame must be odom or base_link"),
    ("frames:\n  - time: 0.0\n    goal:\n      x: 1.0\n      y: 0.0\n      frame: odom\n"
     "      position_tolerance: -0.1\n", 7, "position_tolerance must be within [0.0, inf]"),
    ("frames:\n  - time: 0.0\n    goal: {x: .nan, y: 0.0, frame: odom}\n", 3,
     "x must be within"),
    ("frames:\n  - time: 0.0\n    goal: {x: 1.0, y: 0.0, frame: odom}\n    cancel: true\n",
     4, "a frame carries one event, not goal and cancel"),
    ("frames:\n  - time: 0.0\n    goal: {x: 1.0, y: 0.0, frame: odom}\n  - time: 1.0\n"
     "    cancel: false\n", 5, "cancel must be true"),
    ("frames:\n  - time: 0.0\n    cancel: true\n", 2, "cancel before any goal"),
]


@pytest.mark.parametrize(("text", "line", "reason"), BAD)
def test_malformed_scenario_is_refused_with_file_and_line(text: str, line: int, reason) -> None:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "bad.yaml")
    message = str(info.value)
    assert message.startswith(f"bad.yaml:{line}: "), message
    assert reason in message


def test_profile_dependent_errors_name_the_line(tmp_path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("frames:\n  - time: 0.0\n  - time: 1.0\n    axes: {2: 0.5}\n")
    scenario = load_scenario(path)
    with pytest.raises(ScenarioError, match=rf"{path}:3: axis 2 is stick turn"):
        list(render(scenario, load_params({})))
    list(render(scenario, load_params({"profile": "xbox"})))  # axis 2 is LT there: fine
    path.write_text("frames:\n  - time: 0.0\n    sticks: {stride_y: 1.0}\n")
    with pytest.raises(ScenarioError, match=r":2: .*maps no axis to stride_y"):
        list(render(load_scenario(path), TeleopParams.from_values({"axis_stride_y": -1})))
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "missing.yaml")


EVENTS = """\
frames:
  - time: 0.0
    buttons: [enable]
  - time: 1.0
    plan:
      - {side: right, x: 0.1, y: -0.085, yaw: -0.1}
      - {side: left, x: 0.1, y: 0.085, duration: 0.9}
  - time: 2.0
    sticks: {stride_x: 0.5}
    goal: {x: 1.0, y: -0.5, yaw: 1.5, frame: base_link, yaw_tolerance: 0.1}
  - time: 3.0
    cancel: true
"""


def test_plan_goal_and_cancel_events_at_their_frames() -> None:
    scenario = parse_scenario(EVENTS, "events.yaml")
    assert [(f.time, f.line, f.event) for f in scenario.events] == [
        (1.0, 4, Plan((Foothold(Side.RIGHT, 0.1, -0.085, -0.1),
                       Foothold(Side.LEFT, 0.1, 0.085, 0.0, 0.9)))),
        (2.0, 8, Goal(1.0, -0.5, 1.5, "base_link", position_tolerance=0.0, yaw_tolerance=0.1)),
        (3.0, 11, Cancel()),
    ]
    assert scenario.has(Plan) and scenario.has(Goal) and scenario.has(Cancel)
    # an event's frame is still a key frame of the pad
    samples = {round(s.time, 3): s for s in render(scenario, load_params({}))}
    assert samples[2.5].axes[1] > 0.0 and samples[0.5].buttons[9] == 1


@pytest.mark.parametrize("name", ["paper_experiment", "circle"])
def test_the_gamepad_scenarios_carry_no_events(name: str) -> None:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    assert scenario.events == ()
    assert not any(scenario.has(kind) for kind in (Plan, Goal, Cancel))


PARAMS = WalkParams.defaults()


def _planned(plan: Plan) -> list[PlannedStep]:
    return [PlannedStep(f.side, (f.x, f.y, f.yaw), f.duration or None) for f in plan.footholds]


def _walk_until_at_rest(gen: WalkGenerator, t: float) -> float:
    """Sample at the node's rate from t on; the pattern time at which the walk is at rest."""
    k = math.ceil(t * PARAMS.rate)
    while True:
        gen.sample(k / PARAMS.rate)
        if gen.is_at_rest:
            return k / PARAMS.rate
        k += 1


def _in_odom(goal: Goal, frame: tuple[float, float, float]) -> tuple[float, float, float]:
    if goal.frame == "odom":
        return goal.x, goal.y, goal.yaw
    x, y, yaw = frame
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * goal.x - s * goal.y, y + s * goal.x + c * goal.y, yaw + goal.yaw


def test_plans_and_goals_is_walkable_and_each_event_finds_the_walk_at_rest() -> None:
    """The shipped demo's plan passes check_plan from the start stance (the walk generator would
    refuse it otherwise), and on the pattern clock each event comes after the walk that the one
    before set off has come to rest, so no goal cuts the plan or the other goal short."""
    scenario = load_scenario(SCENARIOS / "plans_and_goals.yaml")
    events = scenario.events
    assert [type(f.event) for f in events] == [Plan, Goal, Goal]
    plan = events[0].event
    assert isinstance(plan, Plan) and len(plan.footholds) == 12
    steps = _planned(plan)
    gen = WalkGenerator(PARAMS)  # at rest at the origin, as walk_demo starts it
    feet, first_side = gen.stance_after_fixed()
    assert feet == {Side.LEFT: (0.0, 0.085, 0.0), Side.RIGHT: (0.0, -0.085, 0.0)}
    check_plan(steps, feet, first_side, PARAMS)
    yaws = [step.pose[2] for step in steps]
    assert max(yaws) >= 0.5 and yaws[-1] == 0.0  # turns left, then back right
    sideways = [abs(relative(a.pose, b.pose)[1]) for a, b in itertools.pairwise(steps)]
    assert max(sideways) > PARAMS.step_width + PARAMS.max_stride_y  # a sidestep out
    (lx, ly, _), (rx, ry, _) = (s.pose for s in steps[-2:])
    assert math.hypot(lx - rx, ly - ry) == pytest.approx(PARAMS.step_width)  # side by side
    at_rest = 0.0
    for frame in events:
        assert frame.time > at_rest, f"line {frame.line}: the walk is still going"
        gen.sample(frame.time)
        feet, first_side = gen.stance_after_fixed()
        assert gen.is_at_rest and first_side is None
        if isinstance(frame.event, Plan):
            gen.set_plan(_planned(frame.event))
        else:
            assert isinstance(frame.event, Goal)
            goal = _in_odom(frame.event, walking_frame(feet))
            gen.set_plan(plan_to(goal, feet, None, PARAMS))
        at_rest = _walk_until_at_rest(gen, frame.time)
    assert at_rest < scenario.duration
