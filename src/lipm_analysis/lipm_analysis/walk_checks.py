"""The physical invariants every walk of the pattern generator satisfies at every sample.

``violations`` lists those a ``WalkRecording`` breaks (from the generator, or read from any bag
of ``walk_target``: ``plot_walk --check``); each measure is also usable alone. Vectorised over
the samples. The invariants: the horizontal CoM obeys the LIPM with the published ZMP (eq. 9-10);
the ZMP is inside the support polygon; CoM position and velocity, and the feet, are continuous;
inside a phase the ZMP moves smoothly; the swing foot lifts off and lands at rest, reaches its
apex height and never goes below the ground; the soles keep their separation; the CoM is on
the constraint plane (eq. 3).
"""

from __future__ import annotations

import numpy as np

from lipm_analysis.recording import WalkRecording
from lipm_common.sides import Support
from lipm_walk_gen.footprint import convex_margin, rectangle_distance, support_polygon
from lipm_walk_gen.params import WalkParams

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
    for side, code in ((rec.left, Support.LEFT), (rec.right, Support.RIGHT)):
        sel = rec.support == code
        yaw = rec.left_yaw if code == Support.LEFT else rec.right_yaw
        c, s = np.cos(yaw[sel]), np.sin(yaw[sel])
        d = rec.zmp[sel, :2] - side[sel, :2]
        lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
        margins[sel] = np.minimum(0.5 * length - np.abs(lx), 0.5 * width - np.abs(ly))
    double = np.flatnonzero(rec.support == Support.DOUBLE)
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
    single = rec.support != Support.DOUBLE
    edges = np.flatnonzero(np.diff(np.concatenate([[0], single.astype(int), [0]])))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        foot = rec.right if rec.support[a] == Support.LEFT else rec.left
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
    """Highest height above the ground of the swing foot in each complete single support (one
    the recording holds from lift-off to touch-down)."""
    ground = np.array([params.plane_slope_x, params.plane_slope_y])
    apexes = []
    for a, b, foot in _swing_windows(rec):
        if a > 0 and b + 1 < len(rec.t):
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


def violations(rec: WalkRecording, params: WalkParams) -> list[str]:
    """Each invariant ``rec`` breaks, with the extent of the breach (empty: every one holds)."""
    found: list[str] = []

    def require(holds: bool, text: str) -> None:
        if not holds:
            found.append(text)

    arrays = [rec.com, rec.com_velocity, rec.com_acceleration, rec.zmp, rec.left, rec.right]
    if not all(np.all(np.isfinite(a)) for a in arrays):
        return ["non-finite values in the walk"]
    residual = lipm_residual(rec, params)
    require(residual < 1e-6, f"the CoM leaves the LIPM by {residual:.3g} m/s^2")
    margin = zmp_polygon_margin(rec, params)
    require(margin > -TOL, f"the ZMP leaves the support polygon by {-margin:.4g} m")
    pos_jump, vel_jump = com_jumps(rec)
    require(pos_jump < 1e-5, f"the CoM position jumps by {pos_jump:.3g} m")
    require(vel_jump < 1e-3, f"the CoM velocity jumps by {vel_jump:.3g} m/s")
    zmp_step = zmp_step_within_phase(rec)
    require(zmp_step < 0.01, f"the ZMP jumps by {zmp_step:.3g} m inside a phase")
    move, turn = foot_steps(rec)
    require(move < 0.02 and turn < 0.05, f"a foot jumps by {move:.3g} m / {turn:.3g} rad")
    down, up = touchdown_speeds(rec)
    require(down < 0.01, f"a swing foot lands at {down:.3g} m/s")
    require(up < 0.01, f"a swing foot lifts off at {up:.3g} m/s")
    lowest = lowest_foot(rec, params)
    require(lowest > -TOL, f"a foot goes {-lowest:.3g} m below the ground")
    apex = swing_apexes(rec, params)
    worst = float(np.max(np.abs(apex - params.swing_height))) if apex.size else 0.0
    require(worst < 1e-3, f"a swing apex is {worst:.3g} m off swing_height")
    gap = float(foot_separation(rec, params).min())
    require(gap >= params.min_foot_separation - TOL, f"the soles come {gap:.4g} m apart")
    plane = rec.com[:, :2] @ np.array([params.plane_slope_x, params.plane_slope_y])
    off = float(np.max(np.abs(rec.com[:, 2] - plane - params.com_height)))
    require(off <= 1e-12, f"the CoM is {off:.3g} m off the constraint plane")
    return found
