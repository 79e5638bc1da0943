"""Invariants every walk must satisfy at every sample (issue 3, "Tests"), vectorised.

``check_walk`` asserts all of them on a ``WalkRecording``; each check is also usable alone so
that a test can show it fails on a broken recording.
"""

from __future__ import annotations

import numpy as np

from lipm_walk_gen.footprint import convex_margin, corners, rectangle_distance, support_polygon
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import SUPPORT_DOUBLE, SUPPORT_LEFT, SUPPORT_RIGHT
from lipm_walk_gen.recording import WalkRecording

TOL = 1e-9


def lipm_residual(rec: WalkRecording, params: WalkParams) -> float:
    """max |com_acc - (g / z_c)(com - zmp)| over the horizontal axes."""
    w2 = params.gravity / params.com_height
    res = rec.com_acceleration[:, :2] - w2 * (rec.com[:, :2] - rec.zmp[:, :2])
    return float(np.abs(res).max())


def zmp_polygon_margin(rec: WalkRecording, params: WalkParams) -> float:
    """Smallest signed distance of the ZMP inside the support polygon (< 0: outside)."""
    length, width = params.foot_length, params.foot_width
    margins = np.empty(len(rec.t))
    for side, code in ((rec.left, SUPPORT_LEFT), (rec.right, SUPPORT_RIGHT)):
        sel = rec.support == code
        yaw = rec.left_yaw if code == SUPPORT_LEFT else rec.right_yaw
        c, s = np.cos(yaw[sel]), np.sin(yaw[sel])
        d = rec.zmp[sel, :2] - side[sel, :2]
        lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        margins[sel] = np.minimum(0.5 * length - np.abs(lx), 0.5 * width - np.abs(ly))
    double = np.flatnonzero(rec.support == SUPPORT_DOUBLE)
    feet = np.column_stack([rec.left[:, :2], rec.left_yaw, rec.right[:, :2], rec.right_yaw])
    keys = np.round(feet[double], 9)
    _, first, groups = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    for g, k in enumerate(first):
        lx, ly, lyaw, rx, ry, ryaw = feet[double[k]]
        hull = support_polygon([(lx, ly, lyaw), (rx, ry, ryaw)], length, width)
        members = double[groups.ravel() == g]
        margins[members] = convex_margin(hull, rec.zmp[members, :2])
    return float(margins.min())


def phase_change(rec: WalkRecording) -> np.ndarray:
    """(N-1,) True where a support phase ends between samples k and k + 1."""
    return (np.diff(rec.support) != 0) | (np.diff(rec.phase) < 0) | (np.diff(rec.step_index) != 0)


def com_jumps(rec: WalkRecording) -> tuple[float, float]:
    """Largest position / velocity increments not explained by the sampled derivatives.

    Over one tick, x1 - x0 - dt (v0 + v1) / 2 is O(dt^2 |a1 - a0|) even across an
    acceleration step, and the same holds one derivative down; what is left beyond that
    bound is a jump.
    """
    dt = np.diff(rec.t)[:, None]
    da = np.abs(np.diff(rec.com_acceleration, axis=0))
    dx = np.diff(rec.com, axis=0) - 0.5 * dt * (rec.com_velocity[1:] + rec.com_velocity[:-1])
    dv = np.diff(rec.com_velocity, axis=0) - 0.5 * dt * (
        rec.com_acceleration[1:] + rec.com_acceleration[:-1]
    )
    pos = np.abs(dx) - 0.25 * dt**2 * da
    vel = np.abs(dv) - 0.5 * dt * da
    return float(pos.max()), float(vel.max())


def zmp_step_within_phase(rec: WalkRecording) -> float:
    """Largest ZMP move between consecutive samples of the same phase [m]."""
    step = np.linalg.norm(np.diff(rec.zmp[:, :2], axis=0), axis=1)
    inside = ~phase_change(rec)
    return float(step[inside].max()) if np.any(inside) else 0.0


def foot_steps(rec: WalkRecording) -> tuple[float, float]:
    """Largest per-tick foot displacement [m] and yaw change [rad] (continuity)."""
    moves = [np.linalg.norm(np.diff(f, axis=0), axis=1) for f in (rec.left, rec.right)]
    turns = [np.abs(np.diff(np.unwrap(y))) for y in (rec.left_yaw, rec.right_yaw)]
    return float(max(m.max() for m in moves)), float(max(t.max() for t in turns))


def _swing_windows(rec: WalkRecording) -> list[tuple[int, int, np.ndarray]]:
    """(first, last sample index, foot positions) of each single support, swing foot."""
    out = []
    single = rec.support != SUPPORT_DOUBLE
    edges = np.flatnonzero(np.diff(np.concatenate([[0], single.astype(int), [0]])))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        foot = rec.right if rec.support[a] == SUPPORT_LEFT else rec.left
        out.append((a, b - 1, foot))
    return out


def touchdown_speeds(rec: WalkRecording) -> tuple[float, float]:
    """Largest swing-foot speed over the tick before touch-down / after lift-off [m/s]."""
    down, up = 0.0, 0.0
    for a, b, foot in _swing_windows(rec):
        if b + 1 < len(rec.t):
            down = max(down, np.linalg.norm(foot[b + 1] - foot[b]) / (rec.t[b + 1] - rec.t[b]))
        if a > 0:
            up = max(up, np.linalg.norm(foot[a] - foot[a - 1]) / (rec.t[a] - rec.t[a - 1]))
    return float(down), float(up)


def swing_apexes(rec: WalkRecording, params: WalkParams) -> np.ndarray:
    """Highest height above the ground of the swing foot in each complete single support."""
    ground = np.array([params.plane_slope_x, params.plane_slope_y])
    apexes = []
    for a, b, foot in _swing_windows(rec):
        if b + 1 < len(rec.t):
            apexes.append(np.max(foot[a : b + 1, 2] - foot[a : b + 1, :2] @ ground))
    return np.array(apexes)


def lowest_foot(rec: WalkRecording, params: WalkParams) -> float:
    """Smallest foot height above the ground plane [m] (never negative)."""
    ground = np.array([params.plane_slope_x, params.plane_slope_y])
    return float(min(np.min(f[:, 2] - f[:, :2] @ ground) for f in (rec.left, rec.right)))


def foot_separation(rec: WalkRecording, params: WalkParams) -> np.ndarray:
    """(N,) distance between the two sole rectangles seen from above."""
    return rectangle_distance(
        rec.left[:, :2], rec.left_yaw, rec.right[:, :2], rec.right_yaw,
        params.foot_length, params.foot_width,
    )


def check_walk(rec: WalkRecording, params: WalkParams) -> None:
    """Assert every per-sample invariant of issue 3 on a recording."""
    arrays = [rec.com, rec.com_velocity, rec.com_acceleration, rec.zmp, rec.left, rec.right]
    assert all(np.all(np.isfinite(a)) for a in arrays), "non-finite output"
    assert lipm_residual(rec, params) < 1e-6
    margin = zmp_polygon_margin(rec, params)
    assert margin > -TOL, f"ZMP leaves the support polygon by {-margin:.4g} m"
    pos_jump, vel_jump = com_jumps(rec)
    assert pos_jump < 1e-5, f"CoM position jump {pos_jump:.3g} m"
    assert vel_jump < 1e-3, f"CoM velocity jump {vel_jump:.3g} m/s"
    assert zmp_step_within_phase(rec) < 0.01, "ZMP jumps inside a phase"
    move, turn = foot_steps(rec)
    assert move < 0.02 and turn < 0.05, f"foot jump {move:.3g} m / {turn:.3g} rad"
    down, up = touchdown_speeds(rec)
    assert down < 0.01, f"swing foot lands at {down:.3g} m/s"
    assert up < 0.01, f"swing foot lifts off at {up:.3g} m/s"
    assert lowest_foot(rec, params) > -TOL, "foot below the ground"
    apex = swing_apexes(rec, params)
    assert np.all(np.abs(apex - params.swing_height) < 1e-3), f"swing apexes {apex}"
    gap = foot_separation(rec, params).min()
    assert gap >= params.min_foot_separation - TOL, f"soles {gap:.4g} m apart"
    z = rec.com[:, :2] @ np.array([params.plane_slope_x, params.plane_slope_y])
    assert np.allclose(rec.com[:, 2], z + params.com_height, atol=1e-12, rtol=0.0)


def sole_corners(rec: WalkRecording, params: WalkParams) -> tuple[np.ndarray, np.ndarray]:
    """Corners (N, 4, 2) of the left and right soles (for the plots' cross-checks)."""
    return (
        corners(rec.left[:, :2], rec.left_yaw, params.foot_length, params.foot_width),
        corners(rec.right[:, :2], rec.right_yaw, params.foot_length, params.foot_width),
    )
