"""Plots of a walk from plain arrays (matplotlib only, no ROS, no generator).

``plot_top_view`` is the paper's Fig. 12 (CoM path, footholds, ZMP seen from above) and
``plot_time_series`` its Fig. 5 (x/y position and velocity against time, support phases
shaded). Both take a ``WalkRecording`` (arrays, fillable from a rosbag of walk_target) and the
footholds as (x, y, yaw, side) rows, so a ``plot_walk`` tool can feed them from a bag (the top
view also the footholds a footstep plan asked for, outlined over those walked); a
simulated walk adds measured ``Trace``s beside the references (the ZMP from the foot wrenches,
the ground-truth CoM). They build ``Figure`` objects without pyplot, so no backend is chosen
behind the caller's back.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from lipm_analysis.recording import WalkRecording
from lipm_common.sides import Side, Support
from lipm_walk_gen.footprint import corners

SIDE_COLOURS = {Side.LEFT: "tab:blue", Side.RIGHT: "tab:red"}
SUPPORT_COLOURS = {Support.DOUBLE: "0.85", Support.LEFT: "#cfe0f3", Support.RIGHT: "#f6d0d0"}
MEASURED_ZMP: dict[str, Any] = {"color": "tab:purple", "alpha": 0.7}
TRUE_COM: dict[str, Any] = {"color": "tab:orange"}
PLANNED_SOLE: dict[str, Any] = {"fill": False, "ls": "--", "lw": 1.3}
"""A planned foothold: only the outline, so the sole walked shows through where they agree."""


@dataclass(frozen=True)
class Trace:
    """A measured point series drawn beside the references: times [s], (N, 3) positions."""

    t: np.ndarray
    xyz: np.ndarray


def plot_top_view(
    rec: WalkRecording,
    footholds: np.ndarray,
    foot_length: float,
    foot_width: float,
    title: str,
    measured_zmp: Trace | None = None,
    true_com: Trace | None = None,
    planned: np.ndarray | None = None,
) -> Figure:
    """CoM path, ZMP and sole rectangles seen from above (left blue, right red), and the
    measured ZMP, ground-truth CoM and planned footholds (dashed outlines) when given.

    ``footholds``: (K, 4) rows (x, y, yaw, side) with side 1 = LEFT, 2 = RIGHT, including the
    feet at the start if they should be drawn; ``planned``: rows of the same layout.
    """
    fig = Figure(figsize=(8.0, 7.0), layout="constrained")
    ax = fig.subplots()
    for k, (x, y, yaw, side) in enumerate(footholds):
        colour = SIDE_COLOURS[Side(int(side))]
        ax.add_patch(Polygon(_sole(x, y, yaw, foot_length, foot_width), closed=True,
                             facecolor=colour, alpha=0.18, edgecolor=colour, lw=1.0))
        ax.annotate(str(k), (x, y), ha="center", va="center", fontsize=7, color=colour)
    for x, y, yaw, side in planned if planned is not None else ():
        ax.add_patch(Polygon(_sole(x, y, yaw, foot_length, foot_width), closed=True,
                             edgecolor=SIDE_COLOURS[Side(int(side))], **PLANNED_SOLE))
    ax.plot(rec.zmp[:, 0], rec.zmp[:, 1], color="tab:green", lw=0.9, label="ZMP (reference)")
    if measured_zmp is not None:
        ax.plot(measured_zmp.xyz[:, 0], measured_zmp.xyz[:, 1], lw=0.6,
                label="ZMP (measured, foot wrenches)", **MEASURED_ZMP)
    ax.plot(rec.com[:, 0], rec.com[:, 1], color="black", lw=2.0,
            label="CoM" if true_com is None else "CoM (reference)")
    if true_com is not None:
        ax.plot(true_com.xyz[:, 0], true_com.xyz[:, 1], lw=1.2, ls="--",
                label="CoM (ground truth)", **TRUE_COM)
    ax.plot([], [], color=SIDE_COLOURS[Side.LEFT], lw=6, alpha=0.3, label="left sole")
    ax.plot([], [], color=SIDE_COLOURS[Side.RIGHT], lw=6, alpha=0.3, label="right sole")
    if planned is not None and len(planned):
        ax.plot([], [], color="0.3", ls=PLANNED_SOLE["ls"], lw=PLANNED_SOLE["lw"],
                label="planned sole (footstep_plan), outlined in its side's colour")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(_wrapped(title, 75))
    ax.grid(True, lw=0.3)
    ax.legend(loc="best", fontsize=9)
    return fig


def _sole(x: float, y: float, yaw: float, foot_length: float, foot_width: float) -> np.ndarray:
    return corners(np.array([x, y]), np.array(yaw), foot_length, foot_width)


def _wrapped(title: str, width: int) -> str:
    """A title folded to fit over the axes (long scenario names otherwise run off the figure)."""
    return "\n".join(textwrap.fill(line, width) for line in title.split("\n"))


def _shade_supports(ax: Axes, t: np.ndarray, support: np.ndarray) -> None:
    edges = np.flatnonzero(np.diff(support)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(t) - 1]])
    for a, b in zip(starts, ends, strict=True):
        ax.axvspan(t[a], t[b], color=SUPPORT_COLOURS[Support(int(support[a]))], lw=0, zorder=0)


def plot_time_series(
    rec: WalkRecording,
    title: str,
    measured_zmp: Trace | None = None,
    true_com: Trace | None = None,
) -> Figure:
    """x and y of CoM and ZMP, and CoM velocity, against time; support phases shaded; the
    measured ZMP and ground-truth CoM positions beside the references when given."""
    fig = Figure(figsize=(10.0, 6.5), layout="constrained")
    pos, vel = fig.subplots(2, 1, sharex=True)
    for ax in (pos, vel):
        _shade_supports(ax, rec.t, rec.support)
        ax.grid(True, lw=0.3)
    pos.plot(rec.t, rec.com[:, 0], color="black", lw=2.0, label="CoM x")
    pos.plot(rec.t, rec.com[:, 1], color="black", lw=1.0, label="CoM y")
    pos.plot(rec.t, rec.zmp[:, 0], color="tab:green", lw=1.6, ls="--", label="ZMP x")
    pos.plot(rec.t, rec.zmp[:, 1], color="tab:green", lw=0.8, ls="--", label="ZMP y")
    if measured_zmp is not None:
        pos.plot(measured_zmp.t, measured_zmp.xyz[:, 0], lw=1.0, label="ZMP x measured",
                 **MEASURED_ZMP)
        pos.plot(measured_zmp.t, measured_zmp.xyz[:, 1], lw=0.5, label="ZMP y measured",
                 **MEASURED_ZMP)
    if true_com is not None:
        pos.plot(true_com.t, true_com.xyz[:, 0], lw=1.6, ls=":", label="CoM x ground truth",
                 **TRUE_COM)
        pos.plot(true_com.t, true_com.xyz[:, 1], lw=0.9, ls=":", label="CoM y ground truth",
                 **TRUE_COM)
    vel.plot(rec.t, rec.com_velocity[:, 0], color="black", lw=2.0, label="CoM vx")
    vel.plot(rec.t, rec.com_velocity[:, 1], color="black", lw=1.0, label="CoM vy")
    for support in Support:
        vel.fill_between([], [], color=SUPPORT_COLOURS[support],
                         label=f"{support.name.lower()} support")
    pos.set_ylabel("position in odom [m]")
    vel.set_ylabel("velocity [m/s]")
    vel.set_xlabel("time [s]")
    pos.set_title(_wrapped(title, 110))
    pos.legend(loc="upper left", fontsize=8, ncol=2)
    vel.legend(loc="upper left", fontsize=8, ncol=5)
    return fig
