"""The robot at several instants of a walk, side by side: stick figures of its forward
kinematics (``robot_replay``) standing on its footprints (matplotlib, no pyplot)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from lipm_analysis.plotting import SIDE_COLOURS
from lipm_analysis.robot_replay import BODY, LEFT_LIMB, RIGHT_LIMB, Kinematics
from lipm_common.sides import Side
from lipm_walk_gen.footprint import corners

LIMB_COLOURS = {
    BODY: "0.2", LEFT_LIMB: SIDE_COLOURS[Side.LEFT], RIGHT_LIMB: SIDE_COLOURS[Side.RIGHT]
}
HALF_VIEW = 0.7  # [m] half width of the ground square around the robot in each panel
VIEW_ELEVATION = 14.0  # [deg]
VIEW_AZIMUTH = -50.0  # [deg] from the robot's heading: seen from the front, on its right


def _heading(kin: Kinematics) -> float:
    """Yaw of the mean of the two soles' x axes."""
    x = kin.left_sole.rotation[:, 0] + kin.right_sole.rotation[:, 0]
    return float(np.arctan2(x[1], x[0]))


def _footprint(ax: Any, x: float, y: float, yaw: float, side: Side, length: float,
               width: float, alpha: float) -> None:
    sole = corners(np.array([x, y]), np.array(yaw), length, width)
    poly = np.column_stack([sole, np.zeros(len(sole))])
    colour = SIDE_COLOURS[side]
    ax.add_collection3d(Poly3DCollection([poly], facecolor=colour, edgecolor=colour,
                                         alpha=alpha, lw=0.8))


def plot_robot_snapshots(
    snapshots: Sequence[Kinematics],
    captions: Sequence[str],
    footholds: np.ndarray,
    foot_length: float,
    foot_width: float,
    title: str,
) -> Figure:
    """One 3D panel per snapshot, centred on the robot; ``footholds`` (K, 4) rows (x, y, yaw,
    side) are drawn on the ground where they fall in a panel."""
    n = len(snapshots)
    fig = Figure(figsize=(max(3.0 * n, 10.0), 4.6), layout="constrained")
    for i, (kin, caption) in enumerate(zip(snapshots, captions, strict=True)):
        ax = fig.add_subplot(1, n, i + 1, projection="3d")
        cx, cy = kin.com[:2]
        near = np.all(np.abs(footholds[:, :2] - (cx, cy)) < HALF_VIEW, axis=1)
        for x, y, yaw, side in footholds[near]:
            _footprint(ax, x, y, yaw, Side(int(side)), foot_length, foot_width, 0.15)
        for (a, b), limb in zip(kin.segments, kin.limbs, strict=True):
            ax.plot(*np.column_stack([a, b]), color=LIMB_COLOURS[int(limb)],
                    lw=2.6 if limb != BODY else 3.2, solid_capstyle="round")
        ax.scatter(*kin.head, s=160, color="0.35")
        ax.scatter(*kin.com, s=30, color="black", marker="x")
        ax.plot([kin.com[0]] * 2, [kin.com[1]] * 2, [0.0, kin.com[2]], color="black",
                lw=0.6, ls=":")
        ax.set_xlim(cx - HALF_VIEW, cx + HALF_VIEW)
        ax.set_ylim(cy - HALF_VIEW, cy + HALF_VIEW)
        ax.set_zlim(0.0, 1.6)
        ax.set_box_aspect((1.0, 1.0, 1.6 / (2 * HALF_VIEW)))
        ax.view_init(elev=VIEW_ELEVATION, azim=np.degrees(_heading(kin)) + VIEW_AZIMUTH)
        ax.set_xlabel("x [m]", fontsize=8, labelpad=-2)
        ax.set_ylabel("y [m]", fontsize=8, labelpad=-2)
        ax.set_zlabel("z [m]", fontsize=8, labelpad=-2)
        ax.tick_params(labelsize=6, pad=0)
        for axis in (ax.xaxis, ax.yaxis):
            axis.set_major_locator(MaxNLocator(3))
        ax.set_title(caption, fontsize=9)
    handles = [
        fig.axes[0].plot([], [], color=LIMB_COLOURS[LEFT_LIMB], lw=2.6, label="left limbs")[0],
        fig.axes[0].plot([], [], color=LIMB_COLOURS[RIGHT_LIMB], lw=2.6, label="right limbs")[0],
        fig.axes[0].plot([], [], color=LIMB_COLOURS[BODY], lw=3.2, label="pelvis, torso, head")[0],
        fig.axes[0].plot([], [], "kx", label="CoM (FK)")[0],
        fig.axes[0].plot([], [], color=SIDE_COLOURS[Side.LEFT], lw=6, alpha=0.3,
                         label="footholds (left / right)")[0],
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=8)
    fig.suptitle(title, fontsize=11)
    return fig
