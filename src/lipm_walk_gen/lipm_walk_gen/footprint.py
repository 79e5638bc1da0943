"""Sole rectangles seen from above: corners, support polygons, rectangle-to-rectangle distance.

A sole is a foot_length x foot_width rectangle centred on the ankle's ground projection and
turned by the foot's yaw (Talos: the sole box sits under the ankle). The array functions are
vectorised over leading axes, for the checks of every sample of a walk; ``rectangle_gap``,
``relative_separation_bound`` and ``lateral_clearance`` work on plain floats, for the swing
fit.
"""

from __future__ import annotations

import math

import numpy as np

_UNIT_CORNERS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]) * 0.5


def corners(xy: np.ndarray, yaw: np.ndarray, length: float, width: float) -> np.ndarray:
    """Corners (..., 4, 2), counter-clockwise, of rectangles at ``xy`` (..., 2), ``yaw`` (...)."""
    xy, yaw = np.asarray(xy, dtype=float), np.asarray(yaw, dtype=float)
    local = _UNIT_CORNERS * np.array([length, width])
    c, s = np.cos(yaw)[..., None], np.sin(yaw)[..., None]
    x = xy[..., None, 0] + c * local[:, 0] - s * local[:, 1]
    y = xy[..., None, 1] + s * local[:, 0] + c * local[:, 1]
    return np.stack([x, y], axis=-1)


def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, axis=-1) / np.sum(ab * ab, axis=-1), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def _separated(ca: np.ndarray, cb: np.ndarray) -> np.ndarray:
    """Separating-axis test for convex quadrilaterals (..., 4, 2): True where disjoint."""
    out = np.zeros(ca.shape[:-2], dtype=bool)
    for poly in (ca, cb):
        for k in range(2):
            edge = poly[..., k + 1, :] - poly[..., k, :]
            axis = np.stack([-edge[..., 1], edge[..., 0]], axis=-1)[..., None, :]
            pa, pb = np.sum(ca * axis, axis=-1), np.sum(cb * axis, axis=-1)
            out |= (pa.max(-1) < pb.min(-1)) | (pb.max(-1) < pa.min(-1))
    return out


def rectangle_distance(
    xy_a: np.ndarray,
    yaw_a: np.ndarray,
    xy_b: np.ndarray,
    yaw_b: np.ndarray,
    length: float,
    width: float,
) -> np.ndarray:
    """Distance between two sole rectangles seen from above (0 where they overlap)."""
    ca, cb = corners(xy_a, yaw_a, length, width), corners(xy_b, yaw_b, length, width)
    ea, eb = np.roll(ca, -1, axis=-2), np.roll(cb, -1, axis=-2)
    d_ab = _point_segment_distance(ca[..., :, None, :], cb[..., None, :, :], eb[..., None, :, :])
    d_ba = _point_segment_distance(cb[..., :, None, :], ca[..., None, :, :], ea[..., None, :, :])
    flat = (*ca.shape[:-2], 16)
    d = np.minimum(d_ab.reshape(flat).min(-1), d_ba.reshape(flat).min(-1))
    return np.where(_separated(ca, cb), d, 0.0)


def rectangle_gap(
    x_a: float, y_a: float, yaw_a: float, x_b: float, y_b: float, yaw_b: float, length: float,
    width: float,
) -> float:
    """``rectangle_distance`` of one pair, on plain floats: the swing detour's per-point check,
    where numpy's per-call cost dominates. Exact replacement of ``rectangle_distance``, proven
    by test_rectangle_gap_is_the_distance.

    Two rectangles overlap exactly when none of their four edge axes separates them
    (``separation_lower_bound`` <= 0). Disjoint convex polygons are nearest at a corner of one
    of them, so the distance is the smallest distance from a corner of either sole to the other,
    filled, rectangle.
    """
    if separation_lower_bound(x_a, y_a, yaw_a, x_b, y_b, yaw_b, length, width) <= 0.0:
        return 0.0
    hl, hw = 0.5 * length, 0.5 * width
    return min(_nearest_corner(x_a, y_a, yaw_a, x_b, y_b, yaw_b, hl, hw),
               _nearest_corner(x_b, y_b, yaw_b, x_a, y_a, yaw_a, hl, hw))


def _nearest_corner(
    x: float, y: float, yaw: float, x_to: float, y_to: float, yaw_to: float, hl: float, hw: float
) -> float:
    """The smallest distance from a corner of the sole at (x, y, yaw) to the filled sole at
    (x_to, y_to, yaw_to), both of half-sides hl, hw.

    In the second sole's frame the corners are the first's centre (u, v) plus R(yaw - yaw_to)
    applied to (+-hl, +-hw); a corner at (cu, cv) is max(|cu| - hl, 0) and max(|cv| - hw, 0)
    beyond the sides of the box.
    """
    c, s = math.cos(yaw_to), math.sin(yaw_to)
    dx, dy = x - x_to, y - y_to
    u, v = c * dx + s * dy, c * dy - s * dx
    cr, sr = math.cos(yaw - yaw_to), math.sin(yaw - yaw_to)
    lu, lv = cr * hl, sr * hl  # the half-length axis of the first sole
    wu, wv = -sr * hw, cr * hw  # its half-width axis
    nearest = math.inf
    for cu, cv in ((u + lu + wu, v + lv + wv), (u + lu - wu, v + lv - wv),
                   (u - lu + wu, v - lv + wv), (u - lu - wu, v - lv - wv)):
        nearest = min(nearest, math.hypot(max(abs(cu) - hl, 0.0), max(abs(cv) - hw, 0.0)))
    return nearest


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (K, 2) of points (M, 2) (Andrew's monotone chain)."""
    pts = sorted({(float(x), float(y)) for x, y in np.asarray(points)})
    if len(pts) < 3:
        return np.array(pts)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        chain: list[tuple[float, float]] = []
        for p in seq:
            while len(chain) >= 2:
                (ox, oy), (ax, ay) = chain[-2], chain[-1]
                if (ax - ox) * (p[1] - oy) - (ay - oy) * (p[0] - ox) > 0.0:
                    break
                chain.pop()
            chain.append(p)
        return chain

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def convex_margin(hull: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Signed distance from points (..., 2) to the boundary of a CCW hull: > 0 inside."""
    a, b = hull, np.roll(hull, -1, axis=0)
    edge = b - a
    normal = np.stack([-edge[:, 1], edge[:, 0]], axis=-1) / np.linalg.norm(edge, axis=-1)[:, None]
    rel = np.asarray(points, dtype=float)[..., None, :] - a
    return np.min(np.sum(rel * normal, axis=-1), axis=-1)


def support_polygon(
    feet: list[tuple[float, float, float]], length: float, width: float
) -> np.ndarray:
    """Convex hull of the sole rectangles of the given feet (x, y, yaw)."""
    pts = np.concatenate(
        [corners(np.array([x, y]), np.array(yaw), length, width) for x, y, yaw in feet]
    )
    return convex_hull(pts)


def lateral_clearance(relative_yaw: float, length: float, width: float, separation: float) -> float:
    """Smallest lateral ankle offset, in the support foot's frame, that keeps the soles apart.

    A foot turned by ``relative_yaw`` reaches (L/2)|sin| + (W/2)|cos| to the side; if its ankle
    is at least W/2 + separation beyond that from the support ankle, a line parallel to the
    support sole separates the two with a gap >= separation, whatever the forward offset.
    """
    reach = 0.5 * length * abs(math.sin(relative_yaw)) + 0.5 * width * abs(math.cos(relative_yaw))
    return 0.5 * width + separation + reach


def separation_lower_bound(
    x_a: float, y_a: float, yaw_a: float, x_b: float, y_b: float, yaw_b: float, length: float,
    width: float,
) -> float:
    """The widest gap between two soles along the four edge axes (plain floats).

    Projected on an axis at angle alpha, a rectangle at yaw phi covers its centre's projection
    +- (L/2)|cos(phi - alpha)| + (W/2)|sin(phi - alpha)|; an axis with a gap g between the two
    intervals is a separating slab of width g, so the distance is at least g. No edge axis with
    a positive gap: the soles overlap (separating-axis theorem).
    """
    c, s = math.cos(yaw_b), math.sin(yaw_b)
    dx, dy = x_a - x_b, y_a - y_b
    rel = yaw_a - yaw_b
    return relative_separation_bound(
        c * dx + s * dy, c * dy - s * dx, math.cos(rel), math.sin(rel), length, width
    )


def relative_separation_bound(
    u: float, v: float, cos_rel: float, sin_rel: float, length: float, width: float
) -> float:
    """``separation_lower_bound`` with sole A at (u, v) in sole B's frame, turned by an angle of
    cosine ``cos_rel`` and sine ``sin_rel`` from it.

    On the edge axes of either sole the two half-extents add up to the same two sums of
    |cos|, |sin| of the relative yaw; the centre offset projects on B's axes as (u, v) and on
    A's as (cos u + sin v, cos v - sin u).
    """
    ac, as_ = abs(cos_rel), abs(sin_rel)
    along = 0.5 * (length * (1.0 + ac) + width * as_)
    across = 0.5 * (length * as_ + width * (1.0 + ac))
    return max(
        abs(u) - along,
        abs(v) - across,
        abs(cos_rel * u + sin_rel * v) - along,
        abs(cos_rel * v - sin_rel * u) - across,
    )
