"""RViz markers of the walk on ``footstep_markers``: soles placed and planned, the support
polygon of the current instant, the ZMP and the CoM."""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Point, Pose, Vector3
from lipm_msgs.msg import Footsteps
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker

from lipm_common.sides import Side
from lipm_walk_gen.footprint import support_polygon
from lipm_walk_gen.messages import point
from lipm_walk_gen.params import WalkParams
from lipm_walk_gen.pattern import PatternSample
from lipm_walk_gen.rotation import heading

LEFT_COLOR = (0.15, 0.45, 0.95)
RIGHT_COLOR = (0.95, 0.35, 0.15)
ZMP_COLOR = ColorRGBA(r=0.1, g=0.7, b=0.2, a=1.0)
COM_COLOR = ColorRGBA(r=0.1, g=0.1, b=0.1, a=1.0)


def footstep_markers(header: Header, steps: Footsteps, p: WalkParams) -> list[Marker]:
    """Every sole of ``steps`` (placed faint, planned bold), after clearing the old ones."""
    markers = [Marker(header=header, action=Marker.DELETEALL)]
    for ns, group, alpha in (("placed", steps.placed, 0.35), ("planned", steps.planned, 0.9)):
        for i, f in enumerate(group):
            r, g, b = LEFT_COLOR if f.side == Side.LEFT else RIGHT_COLOR
            markers.append(
                Marker(
                    header=header,
                    ns=ns,
                    id=i,
                    type=Marker.CUBE,
                    action=Marker.ADD,
                    pose=f.pose,
                    scale=Vector3(x=p.foot_length, y=p.foot_width, z=0.005),
                    color=ColorRGBA(r=r, g=g, b=b, a=alpha),
                )
            )
    return markers


def _sphere(header: Header, ns: str, position: np.ndarray, color: ColorRGBA) -> Marker:
    return Marker(
        header=header,
        ns=ns,
        type=Marker.SPHERE,
        action=Marker.ADD,
        pose=Pose(position=point(position)),
        scale=Vector3(x=0.03, y=0.03, z=0.03),
        color=color,
    )


def support_markers(header: Header, s: PatternSample, p: WalkParams) -> list[Marker]:
    """The support polygon of this instant (the stance sole, or the hull of both), ZMP, CoM."""
    feet = [
        f
        for side, f in ((Side.LEFT, s.left_foot), (Side.RIGHT, s.right_foot))
        if s.support.carries(side)
    ]
    hull = support_polygon(
        [(f.position[0], f.position[1], float(heading(f.quaternion))) for f in feet],
        p.foot_length,
        p.foot_width,
    )
    ring = np.vstack([hull, hull[:1]])
    z = p.plane_slope_x * ring[:, 0] + p.plane_slope_y * ring[:, 1] + 0.002
    polygon = Marker(
        header=header,
        ns="support_polygon",
        type=Marker.LINE_STRIP,
        action=Marker.ADD,
        pose=Pose(),
        scale=Vector3(x=0.006),
        color=ColorRGBA(r=0.2, g=0.8, b=0.3, a=0.9),
        points=[
            Point(x=float(x), y=float(y), z=float(zz)) for (x, y), zz in zip(ring, z, strict=True)
        ],
    )
    return [
        polygon,
        _sphere(header, "zmp", s.zmp, ZMP_COLOR),
        _sphere(header, "com", s.com, COM_COLOR),
    ]
