"""Directional relations on a support: closest edge, relation axes, the directional field.

The support (a table top) is a rectangle with its own frame: origin at its centre, **x towards
its back, y towards its left**, yaw ``support_yaw_rad`` about the world z axis (reference 5).
A viewer is imagined standing at the support edge closest to the reference object, facing
into the support; "left-of", "behind", ... are meant from that viewer (reference 5.2).

* :func:`closest_edge` -- which edge that viewer stands at (reference 5.1);
* :func:`relation_axis` -- the support-frame axis and half-plane of a relation (5.2);
* :func:`directional_field` -- the ``|cos|`` potential field of reference 5.3, vectorised.
"""

from __future__ import annotations

import math
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from ..typing import AXES, DIRECTIONAL_RELATIONS, EDGES, PREDICATES, Axis, Edge, Predicate
from ._checks import choice, finite, size_xy, xy

_AXIS_TABLE: MappingProxyType[tuple[str, str], tuple[Axis, Predicate]] = MappingProxyType(
    {
        # edge: left-of, right-of, behind, in-front-of
        ("front", "left-of"): ("y", ">"),
        ("front", "right-of"): ("y", "<"),
        ("front", "behind"): ("x", ">"),
        ("front", "in-front-of"): ("x", "<"),
        ("back", "left-of"): ("y", "<"),
        ("back", "right-of"): ("y", ">"),
        ("back", "behind"): ("x", "<"),
        ("back", "in-front-of"): ("x", ">"),
        ("right", "left-of"): ("x", "<"),
        ("right", "right-of"): ("x", ">"),
        ("right", "behind"): ("y", ">"),
        ("right", "in-front-of"): ("y", "<"),
        ("left", "left-of"): ("x", ">"),
        ("left", "right-of"): ("x", "<"),
        ("left", "behind"): ("y", "<"),
        ("left", "in-front-of"): ("y", ">"),
    }
)
"""Reference 5.2: (edge, relation) -> (support-frame axis, predicate)."""

_COS_EPSILON = 1e-12
"""``|cos|`` values at or below this count as 0 in the field (rotation round-off guard)."""


def to_support_frame(
    point_xy_in_world: ArrayLike, support_center_xy: ArrayLike, support_yaw_rad: float
) -> tuple[float, float]:
    """Express a world point (m) in the support frame (m).

    Args:
        point_xy_in_world: ``(x, y)`` (a z is ignored), metres.
        support_center_xy: The support frame's origin in the world, metres.
        support_yaw_rad: The support frame's rotation about world z, radians.
    """
    px, py = xy(point_xy_in_world, "point_xy_in_world")
    cx, cy = xy(support_center_xy, "support_center_xy")
    yaw = finite(support_yaw_rad, "support_yaw_rad")
    dx, dy = px - cx, py - cy
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * dx + s * dy, -s * dx + c * dy)


def closest_edge(
    point_xy_in_world: ArrayLike,
    support_center_xy: ArrayLike,
    support_yaw_rad: float,
    support_size_xy: ArrayLike,
) -> Edge:
    """Return the support edge closest to a point, preferring the longer edges (reference 5.1).

    With half extents ``(dx, dy)`` the distances to the short edges are inflated by the
    aspect ratio (``dx / dy`` or ``dy / dx``, the longer over the shorter). The point's
    quadrant picks two candidate edges (``x > 0``: back, else front; ``y > 0``: left, else
    right; so 0 counts as front / right); the back/front edge wins only when its scaled
    distance is strictly smaller, ties go to left/right.

    Args:
        point_xy_in_world: The point, e.g. the reference object's position, metres.
        support_center_xy: The support's centre in the world, metres.
        support_yaw_rad: The support's yaw about world z, radians.
        support_size_xy: The support's extents along its own x and y, metres (> 0).

    Returns:
        ``"front"`` (the -x edge), ``"back"`` (+x), ``"left"`` (+y) or ``"right"`` (-y).
    """
    sx, sy = size_xy(support_size_xy, "support_size_xy")
    x, y = to_support_frame(point_xy_in_world, support_center_xy, support_yaw_rad)
    dx, dy = 0.5 * sx, 0.5 * sy
    if dx > dy:
        rx, ry = dx / dy, 1.0
    else:
        rx, ry = 1.0, dy / dx
    to_x_edge = (dx - x) if x > 0 else (dx + x)
    to_y_edge = (dy - y) if y > 0 else (dy + y)
    if to_x_edge * rx < to_y_edge * ry:
        return "back" if x > 0 else "front"
    return "left" if y > 0 else "right"


def relation_axis(relation: str, edge: str) -> tuple[Axis, Predicate]:
    """Return the support-frame axis and predicate of a directional relation (ref. 5.2).

    Args:
        relation: ``"left-of"``, ``"right-of"``, ``"behind"`` or ``"in-front-of"``.
        edge: The edge the viewer stands at (see :func:`closest_edge`).

    Returns:
        ``(axis, predicate)``: the relation holds where ``coordinate_axis <predicate> 0`` in
        a frame at the reference object with the support's orientation.

    Raises:
        UnknownNameError: For an unknown relation or edge (the message lists the valid ones).
    """
    choice(relation, DIRECTIONAL_RELATIONS, "directional relation")
    choice(edge, EDGES, "support edge")
    return _AXIS_TABLE[(edge, relation)]


def directional_field(
    xs: ArrayLike,
    ys: ArrayLike,
    ref_xy: ArrayLike,
    frame_yaw_rad: float,
    axis: str,
    predicate: str,
    threshold: float = 0.0,
) -> NDArray[np.floating]:
    """Evaluate the directional potential field of reference 5.3 at world points.

    In the frame F at ``ref_xy`` rotated by ``frame_yaw_rad`` (the support's yaw), a point
    has coordinates ``(u, v)``; with ``c`` the ``axis`` coordinate and ``m = hypot(u, v)`` the
    value is ``|c / m|`` (the ``|cos|`` of the angle to the axis) where ``c <predicate> 0``
    and ``|c / m| > threshold``, else 0. It is 0 at the reference point itself (no division
    by zero); values at or below 1e-12 count as 0 so that round-off of the rotation never
    leaves a stray non-zero cell on the boundary line.

    Args:
        xs: World x (m), any shape broadcasting with ``ys``, e.g. ``(1, cols)``.
        ys: World y (m), e.g. ``(rows, 1)``.
        ref_xy: The reference object's position, metres.
        frame_yaw_rad: Yaw of the frame, radians.
        axis: ``"x"`` or ``"y"`` (frame axis).
        predicate: ``">"`` or ``"<"``.
        threshold: ``|cos|`` cut-off in [0, 1] (thesis 0.0; later CRAM 0.2).

    Returns:
        A new float array of the broadcast shape, values in [0, 1] (float32 when both inputs
        are float32, else float64).
    """
    choice(axis, AXES, "axis")
    choice(predicate, PREDICATES, "predicate")
    rx, ry = xy(ref_xy, "ref_xy")
    yaw = finite(frame_yaw_rad, "frame_yaw_rad")
    thr = finite(threshold, "threshold")
    if not 0.0 <= thr <= 1.0:
        raise InvalidInputError(f"threshold must be in [0, 1], got {threshold!r}")
    x = np.asarray(xs)
    y = np.asarray(ys)
    dtype = np.result_type(x, y, np.float32)
    try:
        dx = x.astype(dtype, copy=False) - dtype.type(rx)
        dy = y.astype(dtype, copy=False) - dtype.type(ry)
        np.broadcast_shapes(dx.shape, dy.shape)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"xs and ys must be broadcastable numeric arrays: {e}") from e
    c, s = dtype.type(math.cos(yaw)), dtype.type(math.sin(yaw))
    coord = np.asarray(c * dx + s * dy if axis == "x" else c * dy - s * dx)
    if predicate == "<":
        np.negative(coord, out=coord)  # now the half-plane is coord > 0 and |c| = coord
    m = np.asarray(dx * dx + dy * dy)
    np.sqrt(m, out=m)
    # |c| / m > threshold  <=>  c > threshold * m  (for m > 0; at the reference c = m = 0)
    keep = coord > dtype.type(max(thr, _COS_EPSILON)) * m
    with np.errstate(divide="ignore"):  # an offset below ~1e-154 m squares to m = 0: inf -> 1
        out = np.divide(coord, m, out=np.zeros(keep.shape, dtype), where=keep)
    return np.minimum(out, dtype.type(1.0), out=out)  # round-off may give 1 + 1 ulp
