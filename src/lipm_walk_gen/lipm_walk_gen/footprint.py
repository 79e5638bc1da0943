"""Sole rectangles seen from above: corners, support polygons, rectangle-to-rectangle distance.

A sole is a foot_length x foot_width rectangle centred on the ankle's ground projection and
turned by the foot's yaw (Talos: the 0.21 x 0.13 m sole box sits under the ankle). Functions
are vectorised over leading array axes because the tests check every 200 Hz sample at once.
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
) -> tuple[float, float, float]:
    """``rectangle_distance`` of one pair on plain floats, and the direction it is measured in.

    Returns (distance, n_x, n_y): n is the unit vector from the nearest point of B to the
    nearest point of A, i.e. the gradient of the distance when A translates ((0, 0) where they
    overlap). Overlap is decided on the four edge axes (separating-axis theorem, as
    ``_separated``); disjoint convex polygons are nearest at a vertex of one of them, so the
    distance is the smallest distance from a corner of either sole to the other, filled,
    rectangle: in that rectangle's frame max(|u| - L/2, 0) and max(|v| - W/2, 0) are the offsets
    from it. The widest edge-axis gap is a lower bound of the distance; it is the distance when
    the corner reaching furthest across that axis lies within the length of the edge (then
    only that corner is computed). The swing detour's inner loop calls this, where numpy's
    per-call cost dominates.
    """
    hl, hw = 0.5 * length, 0.5 * width
    rel = yaw_a - yaw_b
    cr, sr = math.cos(rel), math.sin(rel)
    acr, asr = abs(cr), abs(sr)
    cb, sb = math.cos(yaw_b), math.sin(yaw_b)
    dx, dy = x_a - x_b, y_a - y_b
    # A's centre in B's frame (u, v); B's centre in A's frame is -(ua, va).
    u, v = cb * dx + sb * dy, cb * dy - sb * dx
    ua, va = cr * u + sr * v, cr * v - sr * u
    along = hl * (1.0 + acr) + hw * asr
    across = hl * asr + hw * (1.0 + acr)
    gaps = (abs(u) - along, abs(v) - across, abs(ua) - along, abs(va) - across)
    best = max(gaps)
    if best <= 0.0:
        return 0.0, 0.0, 0.0
    # Corners of A in B's frame: (u, v) + R(rel)(+-hl, +-hw); corners of B in A's frame:
    # -(ua, va) + R(-rel)(+-hl, +-hw). Each against the +-hl x +-hw rectangle.
    axis = gaps.index(best)
    from_b = axis < 2
    cu, cv, k_s = (u, v, sr) if from_b else (-ua, -va, -sr)
    # Half-axes of the sole with the corners: (cr hl, k_s hl), (-k_s hw, cr hw); signs of
    # k_s and cr pick the corner nearest across the gap's axis.
    s_k, s_c = math.copysign(1.0, k_s), math.copysign(1.0, cr)
    if axis % 2:  # across the edge: that corner's position along it
        side = math.copysign(1.0, cv)
        contact = abs(cu - side * (s_k * cr * hl - s_c * k_s * hw)) <= hl
        best_u, best_v = 0.0, side * best
    else:  # along: its position across
        side = math.copysign(1.0, cu)
        contact = abs(cv - side * (s_c * k_s * hl - s_k * cr * hw)) <= hw
        best_u, best_v = side * best, 0.0
    if not contact:
        best, best_u, best_v, from_b = _nearest_corner(u, v, ua, va, cr, sr, hl, hw)
    # (best_u, best_v): from the nearest point of the rectangle to the corner, in its frame.
    if from_b:  # a corner of A off B: B -> A, rotate by yaw_b
        return best, (cb * best_u - sb * best_v) / best, (sb * best_u + cb * best_v) / best
    ca, sa = math.cos(yaw_a), math.sin(yaw_a)  # a corner of B off A: A -> B, reversed
    return best, -(ca * best_u - sa * best_v) / best, -(sa * best_u + ca * best_v) / best


def _nearest_corner(
    u: float, v: float, ua: float, va: float, cr: float, sr: float, hl: float, hw: float
) -> tuple[float, float, float, bool]:
    """(distance, offset u, offset v, True if a corner of A) of the corner of either sole
    nearest the other (``rectangle_gap``'s frames), every corner computed."""
    best, best_u, best_v, from_b = math.inf, 0.0, 0.0, True
    for cu, cv, k_s, in_b in ((u, v, sr, True), (-ua, -va, -sr, False)):
        ax, ay, bx, by = cr * hl, k_s * hl, -k_s * hw, cr * hw
        for pu, pv in (
            (cu + ax + bx, cv + ay + by), (cu + ax - bx, cv + ay - by),
            (cu - ax + bx, cv - ay + by), (cu - ax - bx, cv - ay - by),
        ):
            ou, ov = abs(pu) - hl, abs(pv) - hw
            if ou > 0.0:
                if ov > 0.0:
                    d = math.hypot(ou, ov)
                else:
                    d, ov = ou, 0.0
            elif ov > 0.0:
                d, ou = ov, 0.0
            else:
                continue
            if d < best:
                best, best_u, best_v, from_b = d, math.copysign(ou, pu), math.copysign(ov, pv), in_b
    return best, best_u, best_v, from_b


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
    xy_a: np.ndarray, yaw_a: np.ndarray, xy_b: np.ndarray, yaw_b: float, length: float,
    width: float,
) -> np.ndarray:
    """A cheap lower bound of ``rectangle_distance``: the widest gap along the four edge axes.

    Projected on an axis at angle alpha, a rectangle at yaw phi covers its centre's projection
    +- (L/2)|cos(phi - alpha)| + (W/2)|sin(phi - alpha)|; any axis with a gap g between the two
    intervals is a separating slab of width g, so the distance is at least g. On the edge axes
    of either sole the two half-extents add up to the same two sums of |cos|, |sin| of the
    relative yaw.
    """
    d = np.asarray(xy_a, dtype=float) - np.asarray(xy_b, dtype=float)
    yaw_a = np.asarray(yaw_a, dtype=float)
    rel = yaw_a - yaw_b
    cd, sd = np.abs(np.cos(rel)), np.abs(np.sin(rel))
    along = 0.5 * (length * (1.0 + cd) + width * sd)
    across = 0.5 * (length * sd + width * (1.0 + cd))
    ca, sa = np.cos(yaw_a), np.sin(yaw_a)
    cb, sb = math.cos(yaw_b), math.sin(yaw_b)
    dx, dy = d[..., 0], d[..., 1]
    gaps = (
        np.abs(dx * ca + dy * sa) - along,
        np.abs(dy * ca - dx * sa) - across,
        np.abs(dx * cb + dy * sb) - along,
        np.abs(dy * cb - dx * sb) - across,
    )
    return np.maximum(np.maximum(gaps[0], gaps[1]), np.maximum(gaps[2], gaps[3]))
