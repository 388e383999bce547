"""``(next-to R)`` and ``(away-from R)``: beside R's footprint, or outside R's near ring.

``(next-to R)``: beside R on any side, the two footprints not overlapping and at most R's
padding (knowledge base) apart. Footprints are those of :mod:`.footprint` (a disc for a round
object, the convex hull of the collision geometry otherwise); R's is taken at its pose in the
world, the placed object's at the candidate pose (its yaw included). The **gap** is the
distance between the two outlines (each a convex hull grown by a radius: the distance of the
hulls minus both radii), negative when they overlap.

* Score: ``soft_at_most(gap, p_R)`` for ``gap >= 0`` (0.5 at ``gap = p_R``), 0 when the
  footprints overlap; touching (``gap = 0``) counts as beside, as the collision validator lets
  objects touch.
* Costmap, over the placed object's frame position with ``r_R`` R's radius (0 for a
  polygon), ``i_F`` the distance from the placed object's frame to its outline (its inradius
  about the frame; a centred disc: its radius) and ``e_F`` its reach (:attr:`Footprint.reach_m`):
  the band ``r_R + i_F < d <= r_R + e_F + p_R`` of the distance ``d`` to R's hull. For a round R
  that is an annulus of two :class:`~spatial_designators.costmaps.RangeCost` (for a round,
  centred placed object exactly ``r_R + r_F < d <= r_R + r_F + p_R``); for any other R one
  :class:`~spatial_designators.costmaps.FunctionCost` of the distance to R's convex outline (a
  rounded band around a rectangle), bounded by R's box grown by the band. The band holds every
  pose that is next to R at some yaw; the ``relations-hold`` validator keeps those whose gap
  at their yaw is right.

``(away-from R)``: the negation of ``near``: the centres at least the near annulus's outer
radius ``r_max`` apart (:func:`.rules_distance.radii_for`). Costmap: the inverted disc
``d > r_max``; score ``soft_at_least(d, r_max)``.

Both hold at the knowledge base's ``relation_holds_threshold`` (0.5), have no sampler hint
(any cell of the band or of the outside is as good) and are locating: the placed object stands
on R's support.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from ..costmaps import FunctionCost, RangeCost
from .contract import Relation, Subject, refuse_itself, soft_at_least, soft_at_most
from .footprint import Footprint, placed_footprint
from .rules_distance import RANGE_SCORE, radii_for

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator
    from ..pose import Pose
    from .context import RelationContext

#: Evaluation order of the band around a polygonal reference (after the cheap discs).
BAND_SCORE = 1.5


@dataclass(frozen=True)
class Outline:
    """A footprint placed in the world: a convex hull grown by a radius, m.

    Attributes:
        hull: The convex hull of the footprint's points in the world (a shapely Point for a
            round footprint, else usually a Polygon).
        radius_m: The radius the hull is grown by (a disc's radius; 0 for a polygon).
    """

    hull: Any
    radius_m: float

    @property
    def vertices_xy_in_world(self) -> np.ndarray:
        """The hull's vertices ``(M, 2)``, counter-clockwise for a polygon, m."""
        if isinstance(self.hull, shapely.Polygon):
            ring = shapely.geometry.polygon.orient(self.hull, 1.0).exterior
            return np.asarray(ring.coords, dtype=float)[:-1]
        return np.asarray(self.hull.coords, dtype=float).reshape(-1, 2)


def outline_at(footprint: Footprint, pose_in_world: Pose) -> Outline:
    """The footprint of an object whose frame is at ``pose_in_world`` (its x, y and yaw)."""
    c, s = math.cos(pose_in_world.yaw), math.sin(pose_in_world.yaw)
    pts = footprint.points_xy_m
    world = np.column_stack(
        [
            pose_in_world.x + c * pts[:, 0] - s * pts[:, 1],
            pose_in_world.y + s * pts[:, 0] + c * pts[:, 1],
        ]
    )
    return Outline(shapely.MultiPoint(world).convex_hull, footprint.radius_m)


def reference_outline(ctx: RelationContext, ref_name: str) -> Outline:
    """The footprint of the world object ``ref_name`` where it stands.

    Raises:
        UnknownObjectError: no such object (the message lists the world's objects).
    """
    from ..designators import LocationDesignator

    ctx.reference(ref_name)  # exists, or the error lists the objects
    info = ctx.placed(LocationDesignator([("for", ref_name)]))
    return outline_at(placed_footprint(ctx, info), ctx.world.object(ref_name).pose_in_world)


def gap_m(a: Outline, b: Outline) -> float:
    """The distance between two outlines, m; negative when they overlap.

    Apart: the distance of the hulls minus both radii (exact). Hulls that touch or overlap:
    minus the radii and minus the square root of the hulls' common area (a measure of the
    overlap, not a penetration depth), so two polygons touching along an edge have gap 0.
    """
    d = float(a.hull.distance(b.hull))
    if d > 0.0:
        return d - a.radius_m - b.radius_m
    common = float(a.hull.intersection(b.hull).area)
    return -a.radius_m - b.radius_m - math.sqrt(common)


def inradius_m(footprint: Footprint) -> float:
    """The distance from the frame origin to the footprint's outline, m (0 outside it)."""
    pts = footprint.points_xy_m
    if footprint.is_round:
        return max(footprint.radius_m - float(np.hypot(pts[:, 0], pts[:, 1]).min()), 0.0)
    hull = shapely.MultiPoint(pts).convex_hull
    origin = shapely.Point(0.0, 0.0)
    if not isinstance(hull, shapely.Polygon) or not hull.contains(origin):
        return 0.0
    return float(hull.exterior.distance(origin))


def distance_to_convex(vertices_xy: np.ndarray, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
    """Distance (m) from points to a convex polygon (0 inside), or to a segment or a point.

    Args:
        vertices_xy: The outline's vertices ``(M, 2)``, counter-clockwise, m; one vertex is a
            point, two a segment.
        x_m: Point x coordinates, m (any shape broadcastable with ``y_m``).
        y_m: Point y coordinates, m.
    """
    x = np.asarray(x_m, dtype=float)
    y = np.asarray(y_m, dtype=float)
    m = len(vertices_xy)
    if m == 1:
        return np.hypot(x - vertices_xy[0, 0], y - vertices_xy[0, 1])
    d2 = np.full(np.broadcast_shapes(x.shape, y.shape), np.inf)
    inside = np.full(d2.shape, m >= 3)
    for k in range(m if m >= 3 else 1):
        ax, ay = vertices_xy[k]
        bx, by = vertices_xy[(k + 1) % m]
        ex, ey = bx - ax, by - ay
        px, py = x - ax, y - ay
        t = np.clip((px * ex + py * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        dx, dy = px - t * ex, py - t * ey
        np.minimum(d2, dx * dx + dy * dy, out=d2)
        inside &= ex * py - ey * px >= 0.0
    return np.where(inside, 0.0, np.sqrt(d2))


class NextTo(Relation):
    """``(next-to R)``: beside R, footprints at most R's padding (at least a cell) apart."""

    key = "next-to"

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The band around R's footprint where the placed object may stand beside it.

        Raises:
            InvalidInputError: the placed object is R.
            UnknownObjectError: R is not in the world.
            OutsideCostmapError: R lies off the costmap's grid.
        """
        name = refs[0]
        refuse_itself(self.key, (name,), designator)
        ref = ctx.reference_on(name, costmap)
        outline = reference_outline(ctx, name)
        shape = placed_footprint(ctx, ctx.placed(designator))
        lo = outline.radius_m + inradius_m(shape)
        hi = outline.radius_m + shape.reach_m + gap_limit_m(ctx, ref.padding_m)
        vertices = outline.vertices_xy_in_world
        if len(vertices) == 1:
            centre = (float(vertices[0, 0]), float(vertices[0, 1]))
            return (
                RangeCost(centre, hi, name=f"next-to-max-{name}", score=RANGE_SCORE),
                RangeCost(centre, lo, invert=True, name=f"next-to-min-{name}", score=RANGE_SCORE),
            )
        xmin, ymin, xmax, ymax = outline.hull.bounds

        def values(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
            d = distance_to_convex(vertices, x_m, y_m)
            return ((d > lo) & (d <= hi)).astype(np.float32)

        bounds = (xmin - hi, ymin - hi, xmax + hi, ymax + hi)
        return (FunctionCost(f"next-to-{name}", BAND_SCORE, values, bounds),)

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``soft_at_most(gap, max(p_R, a costmap cell))``, 0 when the footprints overlap."""
        name = refs[0]
        padding = gap_limit_m(ctx, ctx.reference(name).padding_m)
        mine = outline_at(placed_footprint(ctx, subject.placed), subject.pose_in_world)
        gap = gap_m(reference_outline(ctx, name), mine)
        return 0.0 if gap < 0.0 else soft_at_most(gap, padding)


def gap_limit_m(ctx: RelationContext, padding_m: float) -> float:
    """The largest gap (m) of ``next-to``: R's padding, but at least one costmap cell.

    A fork's padding (5 mm) is narrower than the 1 cm grid: whether a cell centre fell into
    so thin a band would depend on where R stands within its cell.
    """
    return max(padding_m, ctx.knowledge.settings.costmap_resolution_m)


class AwayFrom(Relation):
    """``(away-from R)``: outside R's near ring (module docstring)."""

    key = "away-from"

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The inverted disc ``d > r_max`` of ``(near R)``.

        Raises:
            InvalidInputError: the placed object is R.
            UnknownObjectError: R is not in the world.
            OutsideCostmapError: R lies off the costmap's grid.
        """
        name = refs[0]
        refuse_itself(self.key, (name,), designator)
        centre = ctx.reference_on(name, costmap).center_xy_in_world
        r = radii_for(ctx, "near", name, ctx.placed(designator))
        return (
            RangeCost(centre, r.max_m, invert=True, name=f"away-from-{name}", score=RANGE_SCORE),
        )

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``min(soft_at_least(distance, r_max of near), 1 - next-to's score)``.

        The negation of both: a fork beside a long box can be farther than near's radius
        (sizes are a rectangle's smaller side) and still next to it; then it is not away.
        """
        name = refs[0]
        r = radii_for(ctx, "near", name, subject.placed)
        d = math.dist(subject.centre_xy_in_world, ctx.reference(name).center_xy_in_world)
        return min(soft_at_least(d, r.max_m), 1.0 - NextTo().score(ctx, refs, subject))
