"""Directional relations from an explicit point of view (beyond the thesis).

The thesis measured left/right/front/behind from an imagined viewer at the support edge
closest to the reference object (:mod:`.geometry`) and named an explicit point of view as
future work. Here the viewer is given: a position ``viewer_xy`` **facing the reference object**.
Then, with the frame at the reference whose x axis points from the viewer to the reference:

* ``in-front-of`` -- between the reference and the viewer (towards the viewer): x < 0;
* ``behind`` -- beyond the reference, away from the viewer: x > 0;
* ``left-of`` -- on the viewer's left: y > 0;
* ``right-of`` -- on the viewer's right: y < 0.

This is the support-edge rule with the viewer standing at a "front" edge whose frame is turned
towards the reference, so :func:`viewpoint_axis` plugs straight into
:func:`~spatial_designators.relations.geometry.directional_field`.
"""

from __future__ import annotations

import math

from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..typing import Axis, Predicate
from ._checks import xy
from .geometry import relation_axis


def viewpoint_axis(
    relation: str, viewer_xy: ArrayLike, ref_xy: ArrayLike
) -> tuple[float, Axis, Predicate]:
    """Return the field frame and half-plane of a relation for a viewer facing the reference.

    Args:
        relation: ``"left-of"``, ``"right-of"``, ``"behind"`` or ``"in-front-of"``.
        viewer_xy: Where the viewer stands, metres (world).
        ref_xy: The reference object's position, metres (world).

    Returns:
        ``(frame_yaw_rad, axis, predicate)``: the yaw of the viewer's line of sight
        (``atan2`` of reference minus viewer, radians) and the frame axis and predicate; use
        them with ``directional_field(xs, ys, ref_xy, frame_yaw_rad, axis, predicate)``.

    Raises:
        UnknownNameError: For an unknown relation.
        InvalidInputError: When the viewer stands on the reference (no line of sight).
    """
    axis, predicate = relation_axis(relation, "front")
    vx, vy = xy(viewer_xy, "viewer_xy")
    rx, ry = xy(ref_xy, "ref_xy")
    if vx == rx and vy == ry:
        raise InvalidInputError(
            f"viewer_xy {(vx, vy)!r} coincides with ref_xy: the line of sight is undefined"
        )
    return (math.atan2(ry - vy, rx - vx), axis, predicate)
