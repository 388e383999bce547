"""The placed object's true footprint, and where its frame may go so that it stays on a support.

``(on SURFACE)`` (and the support of every relation) keeps the placed object's whole footprint
on the surface rectangle. The footprint is the object's outline in the (x, y) plane of its own
frame:

* **round** objects (shape class ``circle`` in the knowledge base: plate, bowl, cup, bottle) are
  a disc of their radius (half the larger footprint extent, 0.13 m for a plate) centred on their
  bounding-box centre: the yaw does not matter;
* every other object is the convex hull of its collision geometry (``points_in_object`` of its
  type), or the rectangle of its nominal extents for a type known only to the knowledge base.
  Its extent along the support's axes depends on its yaw, so the allowed region is computed
  for the **yaws the designator tries** (:func:`placed_yaws`): a frame position is allowed
  when the footprint fits at every one of them. That is exact for one yaw and for the yaws
  sampled about a reference-aligned edge; for ``(on SURFACE)`` alone (the edge, hence the yaw,
  depends on the cell) the four edges' yaws are all required, which is conservative.

The allowed frame positions form a rectangle in the support frame (the intersection, over the
yaws, of the surface rectangle shrunk by the rotated footprint's extents and shifted by its
offset from the frame): :func:`allowed_frame_box`. Units: metres, radians.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps.generators import yaw_offsets
from .orientation import edge_yaws_rad
from .rules_placed import reference_base_yaw

if TYPE_CHECKING:
    from ..designators import Designator
    from ..world import Surface
    from ..world.regions import SurfaceRegion
    from .context import PlacedInfo, RelationContext


#: Relations that set the placed object's yaw themselves (any yaw may come out of them).
TURNING_KEYS = frozenset({"facing", "aligned-with"})
#: Yaws standing for "any yaw" in the footprint's erosion (conservative between them).
ANY_YAW_SAMPLES = 16


@dataclass(frozen=True)
class Footprint:
    """An object's outline in the (x, y) plane of its frame, m.

    Attributes:
        points_xy_m: Convex-hull (or rectangle corner) points ``(N, 2)`` in the object frame;
            for a round object, its centre only ``(1, 2)``.
        radius_m: For a round object, the disc radius; 0 for a polygon.
    """

    points_xy_m: np.ndarray
    radius_m: float = 0.0

    @property
    def is_round(self) -> bool:
        """Whether the footprint is a disc (its extents do not depend on the yaw)."""
        return self.radius_m > 0.0

    def extents_at(self, yaw_rad: float) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` of the footprint turned by ``yaw_rad`` about its frame.

        The bounds are in a frame at the object's frame origin whose axes are the object's
        turned by ``-yaw_rad`` (so ``yaw_rad`` is the object's yaw relative to that frame), m.
        """
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        pts = self.points_xy_m
        u = c * pts[:, 0] - s * pts[:, 1]
        v = s * pts[:, 0] + c * pts[:, 1]
        r = self.radius_m
        return (float(u.min()) - r, float(u.max()) + r, float(v.min()) - r, float(v.max()) + r)

    @property
    def reach_m(self) -> float:
        """How far the footprint reaches from the frame origin in any direction, m."""
        return float(np.hypot(self.points_xy_m[:, 0], self.points_xy_m[:, 1]).max()) + (
            self.radius_m
        )


def disc(radius_m: float, centre_xy_m: Sequence[float] = (0.0, 0.0)) -> Footprint:
    """A round footprint of ``radius_m`` centred at ``centre_xy_m`` in the object frame, m."""
    return Footprint(np.array([[float(centre_xy_m[0]), float(centre_xy_m[1])]]), float(radius_m))


def rectangle(extents_xy_m: Sequence[float]) -> Footprint:
    """A rectangular footprint of the given full extents centred on the frame origin, m."""
    hx, hy = 0.5 * float(extents_xy_m[0]), 0.5 * float(extents_xy_m[1])
    return Footprint(np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]))


@dataclass(frozen=True)
class AllowedBox:
    """The frame positions at which a footprint fits on a surface, m (world frame).

    Attributes:
        centre_xy_in_world: The rectangle's centre.
        yaw_rad: Its orientation (the surface's yaw), radians.
        half_size_xy_m: Its half extents along the surface's x and y; a negative value means
            that no position fits.
    """

    centre_xy_in_world: tuple[float, float]
    yaw_rad: float
    half_size_xy_m: tuple[float, float]

    @property
    def empty(self) -> bool:
        """Whether no frame position fits."""
        return self.half_size_xy_m[0] < 0.0 or self.half_size_xy_m[1] < 0.0


def allowed_frame_box(
    surface: Surface, footprint: Footprint, yaws_in_world_rad: Iterable[float]
) -> AllowedBox:
    """Where the frame of an object with ``footprint`` may go so that it is on ``surface``.

    A position is allowed when the footprint, at every yaw of ``yaws_in_world_rad`` (world
    frame, radians), lies inside the surface rectangle (boundary included).
    """
    hx_s, hy_s = 0.5 * surface.size_xy_m[0], 0.5 * surface.size_xy_m[1]
    lo_x, hi_x, lo_y, hi_y = -hx_s, hx_s, -hy_s, hy_s
    for yaw in yaws_in_world_rad:
        xmin, xmax, ymin, ymax = footprint.extents_at(yaw - surface.yaw_rad)
        lo_x, hi_x = max(lo_x, -hx_s - xmin), min(hi_x, hx_s - xmax)
        lo_y, hi_y = max(lo_y, -hy_s - ymin), min(hi_y, hy_s - ymax)
    mx, my = 0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y)
    c, s = math.cos(surface.yaw_rad), math.sin(surface.yaw_rad)
    cx, cy = surface.center_xy_in_world
    return AllowedBox(
        (cx + c * mx - s * my, cy + s * mx + c * my),
        surface.yaw_rad,
        (0.5 * (hi_x - lo_x), 0.5 * (hi_y - lo_y)),
    )


def turned_xy(points_xy: np.ndarray, yaw_rad: float) -> np.ndarray:
    """Points ``(N, 2)`` turned by ``yaw_rad`` about the origin (an object frame's), m."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    pts = np.asarray(points_xy, dtype=float)
    return np.column_stack([c * pts[:, 0] - s * pts[:, 1], s * pts[:, 0] + c * pts[:, 1]])


def allowed_in(
    region: SurfaceRegion, footprint: Footprint, yaws_in_world_rad: Iterable[float]
) -> Any:
    """Where the frame of an object with ``footprint`` may go so that it stays in ``region``.

    The region eroded by the footprint (:func:`~..world.regions.allowed_region`), a shapely
    geometry in the world, m: a round footprint (yaw-free but for its centre's offset) at every
    yaw, intersected; any other by the convex hull of its outlines at all the yaws, exact for
    one yaw and conservative between several.
    """
    import shapely

    from ..world.regions import allowed_region

    yaws = list(yaws_in_world_rad) or [0.0]
    if footprint.is_round:
        fits = None
        for yaw in dict.fromkeys(yaws):
            one = allowed_region(region, turned_xy(footprint.points_xy_m, yaw), footprint.radius_m)
            fits = one if fits is None else fits.intersection(one)
        return fits if fits is not None else shapely.Polygon()
    turned = [turned_xy(footprint.points_xy_m, yaw) for yaw in yaws]
    return allowed_region(region, np.concatenate(turned))


def allowed_frame_region(
    surface: Surface, footprint: Footprint, yaws_in_world_rad: Iterable[float]
) -> SurfaceRegion:
    """Where the frame of an object with ``footprint`` may go on a surface of any shape.

    :func:`allowed_in` its region, as a region of kind ``"union"`` (possibly empty), m.
    """
    from ..world.regions import SurfaceRegion

    allowed = allowed_in(surface.region, footprint, yaws_in_world_rad)
    return SurfaceRegion(allowed, "union", surface.top_z_m)


def footprint_in_world(footprint: Footprint, x_m: float, y_m: float, yaw_rad: float) -> Any:
    """The footprint of an object whose frame is at (x, y) with yaw ``yaw_rad``, m.

    A shapely shape in the world (a circumscribed polygon for a disc).
    """
    from ..world.regions import footprint_shape

    world = turned_xy(footprint.points_xy_m, yaw_rad) + np.array([x_m, y_m])
    return footprint_shape(world, footprint.radius_m)


def placed_footprint(ctx: RelationContext, placed: PlacedInfo) -> Footprint:
    """The footprint of a designator's placed object (see the module docstring)."""
    info = placed.type_info
    round_ = info is None or info.shape == "circle"
    registry = ctx.world.object_types
    known = placed.type if placed.type is not None and placed.type in registry.names else None
    if round_:
        if known is not None:
            box = registry.shape(known).box_in_object
            hx, hy = box.half_extents_m[:2]
            return disc(max(hx, hy), box.center.position[:2])
        return disc(0.5 * max(placed.extents_xy_m))
    if known is not None:
        points = registry.shape(known).points_in_object
        return Footprint(np.ascontiguousarray(points[:, :2], dtype=float))
    return rectangle(placed.extents_xy_m)


def placed_yaws(ctx: RelationContext, designator: Designator, surface: Surface) -> list[float]:
    """The world yaws (rad) the designator may give its placed object (:mod:`.rules_placed`).

    Yaw 0 for objects whose orientation does not matter or that are symmetric; otherwise the
    sampled yaws about each relation reference's aligned edge (or the viewpoint's line of
    sight), or, with no relation, about each edge of ``surface``.
    """
    placed = ctx.placed(designator)
    if placed.rotationally_symmetric:
        return [0.0]
    if any(key in TURNING_KEYS for key in designator.property_keys()):  # a mug turned by facing
        return [k * 2.0 * math.pi / ANY_YAW_SAMPLES for k in range(ANY_YAW_SAMPLES)]
    if not placed.orientation_matters:
        return [0.0]
    s = ctx.knowledge.settings
    offsets = yaw_offsets(s.relation_orientation_samples, s.relation_orientation_step_rad)
    references = ctx.locating_references(designator)  # each once: ``(near R)`` may repeat
    bases = [reference_base_yaw(ctx, name, designator) for name in references]
    if not bases:
        bases = edge_yaws_rad(surface)
    return [b + d for b in bases for d in offsets]
