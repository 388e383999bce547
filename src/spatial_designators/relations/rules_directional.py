"""``left-of``, ``right-of``, ``in-front-of``, ``behind`` REF: the directional |cos| field.

The viewer stands at the edge of REF's support closest to REF (longer edges preferred,
cram-reference 5.1) facing into the surface; that edge gives the axis and the half-plane
(table 5.2) and the field is ``|cos|`` of the angle between the offset from REF and that axis,
zero on the other half-plane (5.3), in the support's frame. REF is measured from the centre of
its bounding box. On a support that is not a rectangle (a round table, an L-shaped counter)
the viewer stands at the region's closest outline segment (longer edges preferred, the long
axis from its minimum-area bounding rectangle; a disc's viewer faces its centre) and the
relations are meant in the frame facing into the region from there. A REF standing on no
surface uses the world axes, viewed from the front
(world -x), as in CRAM HEAD.

Beyond the thesis: ``(viewpoint V)`` with V an object name, ``robot``, or a point ``(x y)``
defines the directions from a viewer at V looking at REF instead
(:func:`~spatial_designators.relations.viewpoint.viewpoint_axis`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import FunctionCost
from ..errors import InvalidInputError
from .context import RelationContext
from .contract import Relation, Subject, refuse_itself
from .geometry import closest_edge, directional_field, relation_axis
from .orientation import viewer_yaw_rad
from .properties import single
from .viewpoint import viewpoint_axis

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator

DIRECTIONS = ("left-of", "right-of", "in-front-of", "behind")
#: CRAM 2012 "field-generator" score.
FIELD_SCORE = 7.0


def viewer_xy(ctx: RelationContext, viewpoint: object) -> tuple[float, float]:
    """The (x, y) of a ``(viewpoint V)`` value: an object, ``robot``, or a point (m)."""
    if isinstance(viewpoint, tuple) and len(viewpoint) in (2, 3):
        try:
            x, y = float(viewpoint[0]), float(viewpoint[1])
        except (TypeError, ValueError) as e:
            raise InvalidInputError(f"(viewpoint {viewpoint!r}): expected (x y)") from e
        return (x, y)
    if viewpoint == "robot":
        if ctx.world.robot is None:
            raise InvalidInputError("(viewpoint robot): the world has no robot")
        base = ctx.world.robot_base
        return (float(base[0]), float(base[1]))
    if isinstance(viewpoint, str):
        return ctx.reference(viewpoint).center_xy_in_world
    raise InvalidInputError(f"(viewpoint {viewpoint!r}): expected an object name, robot, or (x y)")


def field_frame(
    ctx: RelationContext, relation: str, ref_name: str, designator: Designator
) -> tuple[tuple[float, float], float, str, str]:
    """``(ref_xy, frame_yaw, axis, predicate)`` of a directional relation of a designator."""
    return frame(ctx, relation, ref_name, single(designator, "viewpoint"))


def frame(
    ctx: RelationContext, relation: str, ref_name: str, viewpoint: object
) -> tuple[tuple[float, float], float, str, str]:
    """``(ref_xy, frame_yaw, axis, predicate)`` of a directional relation, from a viewpoint.

    Without one (None) the viewer stands at the edge of the reference's support closest to it.
    """
    ref = ctx.reference(ref_name)
    if viewpoint is not None:
        frame_yaw, axis, predicate = viewpoint_axis(
            relation, viewer_xy(ctx, viewpoint), ref.center_xy_in_world
        )
        return ref.center_xy_in_world, float(frame_yaw), axis, predicate
    if ref.support is None:
        axis, predicate = relation_axis(relation, "front")
        return ref.center_xy_in_world, 0.0, axis, predicate
    s = ref.support
    if s.shape != "box":  # the viewer at the region's closest edge, facing into it
        axis, predicate = relation_axis(relation, "front")
        return ref.center_xy_in_world, viewer_yaw_rad(s, *ref.center_xy_in_world), axis, predicate
    edge = closest_edge(ref.center_xy_in_world, s.center_xy_in_world, s.yaw_rad, s.size_xy_m)
    axis, predicate = relation_axis(relation, edge)
    return ref.center_xy_in_world, s.yaw_rad, axis, predicate


def field(
    ctx: RelationContext, relation: str, ref_name: str, designator: Designator, costmap: object
) -> FunctionCost:
    """The directional field of ``(relation ref_name)`` as a cost function.

    Raises:
        OutsideCostmapError: the reference lies off ``costmap``'s grid (the field would put
            its best cells at the map's border).
    """
    ctx.reference_on(ref_name, costmap)
    refuse_itself(relation, (ref_name,), designator)
    ref_xy, yaw, axis, predicate = field_frame(ctx, relation, ref_name, designator)
    threshold = ctx.knowledge.settings.directional_field_threshold

    def values(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        return directional_field(x_m, y_m, ref_xy, yaw, axis, predicate, threshold)

    return FunctionCost(f"{relation}-{ref_name}", FIELD_SCORE, values)


class Directional(Relation):
    """``left-of``, ``right-of``, ``in-front-of``, ``behind`` REF (see the module docstring).

    Score: the ``|cos|`` of the angle between the offset from REF's centre and the relation's
    axis, on its half-plane (0 on the other); it holds within the knowledge base's
    ``directional_cone_rad`` of the axis (60 deg: a fork 5 mm farther than its plate is
    left-of, not also behind, while a cup right of and behind a plate at 45 deg is both).
    """

    sampler = "priority"

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The directional field."""
        return (field(ctx, self.key, refs[0], designator, costmap),)

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``|cos|`` on the relation's half-plane at the subject's centre."""
        ref_xy, yaw, axis, predicate = frame(ctx, self.key, refs[0], subject.viewpoint)
        x, y = subject.centre_xy_in_world
        value = directional_field(np.array([x]), np.array([y]), ref_xy, yaw, axis, predicate)
        return float(value[0])

    def threshold(self, ctx: RelationContext) -> float:
        """``cos(directional_cone_rad)``."""
        return math.cos(ctx.knowledge.settings.directional_cone_rad)


class LeftOf(Directional):
    """``(left-of REF)``."""

    key = "left-of"


class RightOf(Directional):
    """``(right-of REF)``."""

    key = "right-of"


class InFrontOf(Directional):
    """``(in-front-of REF)``."""

    key = "in-front-of"


class Behind(Directional):
    """``(behind REF)``."""

    key = "behind"
