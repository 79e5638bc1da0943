"""The plots take plain arrays and label what they show."""

from __future__ import annotations

import matplotlib.colors
import numpy as np
import pytest

from lipm_analysis.plotting import SIDE_COLOURS, plot_time_series, plot_top_view
from lipm_analysis.recording import WalkRecording
from lipm_common.sides import Side
from lipm_common.step_command import StepCommand
from lipm_walk_gen import scenarios
from lipm_walk_gen.footprint import corners
from lipm_walk_gen.generator import WalkGenerator
from lipm_walk_gen.params import WalkParams

pytestmark = pytest.mark.unit

P = WalkParams.defaults()


def _recording() -> WalkRecording:
    gen = WalkGenerator(P)
    samples = scenarios.run(gen, scenarios.per_step_commands(P, [StepCommand(True, 0.2)] * 3),
                            scenarios.walk_duration(P, 5))
    return WalkRecording.from_samples(samples)


def test_top_view_draws_every_sole_with_units_and_legend() -> None:
    rec = _recording()
    footholds = np.array([[0.0, 0.085, 0.0, 1], [0.0, -0.085, 0.0, 2], [0.2, 0.085, 0.3, 1]])
    ax = plot_top_view(rec, footholds, P.foot_length, P.foot_width, "t").axes[0]
    assert len(ax.patches) == 3
    assert ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "y [m]"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"CoM", "left sole", "right sole"} <= set(labels)


def test_planned_footholds_are_dashed_outlines_of_their_soles() -> None:
    rec = _recording()
    walked = np.array([[0.0, 0.085, 0.0, 1], [0.0, -0.085, 0.0, 2]])
    planned = np.array([[0.2, -0.1, -0.3, 2], [0.35, 0.1, -0.5, 1]])
    ax = plot_top_view(rec, walked, P.foot_length, P.foot_width, "t", planned=planned).axes[0]
    filled = [p for p in ax.patches if p.get_fill()]
    outlined = [p for p in ax.patches if not p.get_fill()]
    assert len(filled) == 2 and len(outlined) == 2
    for patch, (x, y, yaw, side) in zip(outlined, planned, strict=True):
        sole = corners(np.array([x, y]), np.array(yaw), P.foot_length, P.foot_width)
        assert np.allclose(patch.get_xy()[:4], sole)  # the closed polygon repeats its start
        assert patch.get_linestyle() == "--"
        assert np.allclose(patch.get_edgecolor()[:3],
                           matplotlib.colors.to_rgb(SIDE_COLOURS[Side(int(side))]))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "planned sole (footstep_plan), outlined in its side's colour" in labels
    plain = plot_top_view(rec, walked, P.foot_length, P.foot_width, "t").axes[0]
    assert all(p.get_fill() for p in plain.patches)
    assert not any(t.get_text().startswith("planned sole")
                   for t in plain.get_legend().get_texts())


def test_time_series_shades_support_phases() -> None:
    rec = _recording()
    pos, vel = plot_time_series(rec, "t").axes
    changes = int(np.count_nonzero(np.diff(rec.support))) + 1
    assert len(pos.patches) == changes
    assert "[m]" in pos.get_ylabel() and "[m/s]" in vel.get_ylabel()
    assert vel.get_xlabel() == "time [s]"
