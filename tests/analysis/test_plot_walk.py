"""plot_walk: pictures and summary from a bag, also from one without the demo's extra topic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from walk_bags import STEPS

from lipm_analysis import plot_walk
from lipm_analysis.bag_io import read_bag
from lipm_analysis.plot_walk import main, planned_rows, write_outputs

pytestmark = pytest.mark.unit

PICTURES = ("walk_topview.png", "walk_timeseries.png", "walk_robot.png")


def test_all_outputs_from_a_demo_bag(walk_bag: Path, tmp_path: Path):
    written = write_outputs(walk_bag, tmp_path, "test walk")
    assert [p.name for p in written] == [*PICTURES, "summary.txt"]
    for name in PICTURES:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = (tmp_path / "summary.txt").read_text()
    assert f"steps taken: {STEPS}" in text
    assert "IK residuals, FK of joint_states vs walk_target" in text
    assert "base from base_pose" in text


def test_cli_on_a_bag_of_the_contract_topics_only(contract_bag: Path, tmp_path: Path, capsys):
    assert main([str(contract_bag), "--output", str(tmp_path)]) == 0
    assert all((tmp_path / name).is_file() for name in PICTURES)
    assert "base from the support sole" in (tmp_path / "summary.txt").read_text()
    assert str(tmp_path / "summary.txt") in capsys.readouterr().out


def test_a_bag_without_joint_states_gives_what_it_can(tmp_path: Path, capsys):
    from walk_bags import write_walk_bag

    from lipm_analysis.bag_io import WALK_TOPICS

    bag = tmp_path / "walk_only"
    write_walk_bag(bag, {"walk_target": WALK_TOPICS["walk_target"]})
    written = write_outputs(bag, tmp_path / "out")
    assert [p.name for p in written] == ["walk_topview.png", "walk_timeseries.png",
                                         "summary.txt"]
    assert "no joint_states" in capsys.readouterr().err
    text = (tmp_path / "out" / "summary.txt").read_text()
    assert "latency: needs joy and step_command" in text


def test_a_simulated_run_draws_the_simulated_robot(sim_bag: Path, tmp_path: Path):
    written = write_outputs(sim_bag, tmp_path, "test sim walk")
    assert [p.name for p in written] == [*PICTURES, "summary.txt"]
    text = (tmp_path / "summary.txt").read_text()
    # the stabilizer's output, not the measured joints, against the targets
    assert "IK residuals, FK of joint_command vs walk_target" in text
    assert "base from base_pose" in text and "fell: no" in text


def test_check_passes_the_generators_walk_and_catches_a_broken_one(
    walk_bag: Path, tmp_path: Path, capsys
) -> None:
    from walk_bags import write_walk_bag

    from lipm_analysis.bag_io import WALK_TOPICS

    assert main([str(walk_bag), "--check"]) == 0
    assert "every physical check of the walk holds" in capsys.readouterr().out

    def jump(k: int, msg: object) -> None:
        if k == 600:  # in the walk: the ZMP a metre away, out of every support polygon
            msg.zmp.y += 1.0  # type: ignore[attr-defined]

    broken = tmp_path / "broken"
    write_walk_bag(broken, {"walk_target": WALK_TOPICS["walk_target"]}, tamper=jump)
    params = tmp_path / "walk.yaml"
    # as ros2 param dump writes it: the node's name absolute, with rclpy's own parameters
    params.write_text("/walk_generator:\n  ros__parameters:\n    foot_width: 0.13\n"
                      "    use_sim_time: false\n")
    assert main([str(broken), "--check", "--params", str(params)]) == 1
    assert "the ZMP leaves the support polygon by 0.9" in capsys.readouterr().out
    params.write_text("stabilizer:\n  ros__parameters:\n    rate: 200.0\n")
    with pytest.raises(SystemExit):
        main([str(broken), "--check", "--params", str(params)])
    assert "no walk_generator" in capsys.readouterr().err


def test_the_top_view_outlines_the_recorded_plan_over_the_walked_soles(
    plan_bag: Path, walk_bag: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    drawn = []

    def keep(*args, **kwargs):
        drawn.append(plot_top_view(*args, **kwargs))
        return drawn[-1]

    plot_top_view = plot_walk.plot_top_view
    monkeypatch.setattr(plot_walk, "plot_top_view", keep)
    write_outputs(plan_bag, tmp_path, "plan walk")
    ax = drawn[0].axes[0]
    planned = planned_rows(read_bag(plan_bag))
    assert planned is not None and len(planned) == 5
    outlines = [p.get_xy()[:4] for p in ax.patches if not p.get_fill()]
    soles = [p.get_xy()[:4] for p in ax.patches if p.get_fill()]
    assert len(outlines) == len(planned) and len(soles) == len(planned) + 2  # + the start
    for outline in outlines:  # each planned sole is where a sole was walked
        assert any(np.allclose(outline, sole, atol=1e-9) for sole in soles)
    assert "dashed: the 5 footholds of 1 footstep plan" in ax.get_title().replace("\n", " ")
    assert planned_rows(read_bag(walk_bag)) is None
