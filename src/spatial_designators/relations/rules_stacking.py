"""``(on OBJ)`` with OBJ an object, not a surface: stacked on its top (a cup on a plate).

``(on SURFACE)`` is :mod:`.rules_on`'s; its clause succeeds only for surfaces, and this
relation applies only when the value names a world object (a cup on a plate or a saucer, a
plate on a charger plate, a box on a box). Units: metres, radians.

**Top face.** OBJ's collision geometry in the world: its type's convex-hull points
(``points_in_object``) moved by its pose. Its **top height** is the highest point's z, and its
**face** the convex hull in (x, y) of the points within :data:`TOP_FACE_DEPTH_M` (1 cm) of
it. That is the top pybullet collides with (a mesh is collided with as its convex hull), so
a plate or saucer whose top is a shallow dish counts as flat at its rim: the face is the disc
of its rim and the placed object rests on the rim's height (in a real dish it would sit up
to 1 cm lower). A cylinder's face is its top disc, a box's its top rectangle; a mug's handle,
lower than its rim by more than 1 cm, is not part of its face.

**Where the frame may go** (the cost function, 1 inside, else 0): the positions at which the
placed object's footprint (:func:`.footprint.placed_footprint`: a disc for round objects, its
hull for others) lies inside the face, at the yaws it is given (an exact erosion), united
with the **centred** positions: its bounding-box centre within :func:`centred_tolerance_m` of
the face's centroid (25 % of the face's equivalent radius ``sqrt(area / pi)``, at least one
costmap cell). The centred positions let an object as big as its support or bigger stand on
it (a plate on a saucer, a box on a box of the same size). They are offered only when the
face's equivalent radius is at least :data:`MIN_FACE_RATIO` (half) of the footprint's: a
plate (radius 0.13 m) stands centred on a bowl (0.08 m) but not on a cup (0.04 m), which is
:class:`~spatial_designators.errors.NoCandidatesError`.

**Yaw.** A round object keeps yaw 0 (none is given). Any other is aligned with OBJ (a box on a
box has OBJ's yaw); one whose orientation matters (cutlery) with the support edge closest to
OBJ, as cutlery beside a plate. With ``facing`` or ``aligned-with`` in the designator the yaw
is theirs, and the footprint must fit at every yaw (:data:`.footprint.ANY_YAW_SAMPLES`).

**Height.** OBJ's top height plus the placed object's frame above its lowest point.

**Score** (:meth:`OnObject.score`): ``soft_at_most(|bottom - top|, 5 mm)`` times the better of
``soft_at_most(overhang, 5 mm)`` (how far the placed footprint reaches outside the face) and,
where centring is offered, ``soft_at_most(centre offset, tolerance)``; it holds at 0.5 (the
knowledge base's ``relation_holds_threshold``), like every relation.

The placement's ``support`` is OBJ. The ``support`` validator has no surface to check (unknown);
the collision validator is meant to count resting on OBJ as a touch (a contact within its
1 mm penetration tolerance), not a collision.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import PolygonCost
from ..errors import InvalidInputError, NoCandidatesError
from ..world.geometry import transform_points
from .context import UnknownObjectError
from .contract import (
    Relation,
    Subject,
    fixed_yaws,
    refuse_itself,
    resting_at,
    resting_footprint,
    soft_at_most,
)
from .footprint import (
    ANY_YAW_SAMPLES,
    TURNING_KEYS,
    Footprint,
    allowed_in,
    placed_footprint,
    turned_xy,
)
from .rules_placed import reference_base_yaw

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator
    from ..typing import HeightGenerator, OrientationGenerator
    from ..world.regions import SurfaceRegion
    from .context import PlacedInfo, RelationContext

#: Points of OBJ's hull this close below its highest point form its top face, m.
TOP_FACE_DEPTH_M = 0.01
#: The centred tolerance as a fraction of the face's equivalent radius.
CENTRED_TOLERANCE_FRACTION = 0.25
#: Centring is offered when the face's equivalent radius is at least this times the
#: footprint's (smaller faces carry nothing).
MIN_FACE_RATIO = 0.5
#: The score's slack for the bottom's height above the face and for the overhang, m.
HEIGHT_SLACK_M = 0.005
OVERHANG_SLACK_M = 0.005
#: Score (evaluation order) of the cost function: the "supporting-object" one of CRAM 2012.
FOOTPRINT_SCORE = 3.0
#: Shrinks the centred disc of the cost function below the tolerance, m (round-off).
_INSIDE_M = 1e-6


@dataclass(frozen=True)
class TopFace:
    """An object's top face (see the module docstring), in the world.

    Attributes:
        name: The object's name.
        top_z_m: The height of its highest point, m.
        polygon: The face in the world's (x, y) plane: a convex shapely polygon (empty for a
            face without area), m.
        centre_xy_in_world: The face's centroid, m.
        radius_m: Its equivalent radius ``sqrt(area / pi)``, m (0 for a face without area).
        yaw_rad: The object's yaw, radians.
    """

    name: str
    top_z_m: float
    polygon: Any
    centre_xy_in_world: tuple[float, float]
    radius_m: float
    yaw_rad: float

    def region(self) -> SurfaceRegion:
        """The face as a support region at its height."""
        from ..world.regions import SurfaceRegion

        return SurfaceRegion(self.polygon, "union", self.top_z_m)


def top_face(ctx: RelationContext, name: str) -> TopFace:
    """The top face of world object ``name`` (UnknownObjectError lists the objects)."""
    import shapely

    if name not in ctx.world.object_names:
        raise UnknownObjectError("reference object", name, ctx.world.object_names)
    obj = ctx.world.object(name)
    points = transform_points(
        obj.pose_in_world, ctx.world.object_types.shape(obj.type).points_in_object
    )
    top = float(points[:, 2].max())
    hull = shapely.convex_hull(
        shapely.multipoints(points[points[:, 2] >= top - TOP_FACE_DEPTH_M, :2])
    )
    area = float(hull.area)
    c = hull.centroid
    polygon = hull if area > 0.0 else shapely.Polygon()
    return TopFace(
        name,
        top,
        polygon,
        (float(c.x), float(c.y)),
        math.sqrt(area / math.pi),
        obj.pose_in_world.yaw,
    )


def centred_tolerance_m(ctx: RelationContext, face: TopFace) -> float:
    """How far (m) a centred object's centre may be from the face's centroid.

    25 % of the face's equivalent radius, and at least one costmap cell (1 cm in the default
    knowledge base), so that a cell centre always lies within it.
    """
    cell = ctx.knowledge.settings.costmap_resolution_m
    return max(CENTRED_TOLERANCE_FRACTION * face.radius_m, cell)


def footprint_radius_m(shape: Footprint) -> float:
    """The equivalent radius ``sqrt(area / pi)`` of a footprint (a disc's own radius), m."""
    import shapely

    if shape.is_round:
        return shape.radius_m
    hull = shapely.convex_hull(shapely.multipoints(shape.points_xy_m))
    return math.sqrt(float(hull.area) / math.pi)


def carries(face: TopFace, shape: Footprint) -> bool:
    """Whether the face is big enough to carry the footprint centred (:data:`MIN_FACE_RATIO`)."""
    return face.radius_m >= MIN_FACE_RATIO * footprint_radius_m(shape)


def allowed_frames(
    ctx: RelationContext,
    face: TopFace,
    placed: PlacedInfo,
    shape: Footprint,
    yaws_in_world_rad: Sequence[float],
) -> Any:
    """Where the placed object's frame may go on the face at every yaw (a shapely region, m).

    The erosion of the face by the footprint turned by each yaw, united with the centred
    positions (when :func:`carries`).
    """
    import shapely

    allowed = allowed_in(face.region(), shape, yaws_in_world_rad)
    if carries(face, shape):
        tolerance = centred_tolerance_m(ctx, face) - _INSIDE_M
        cx, cy = face.centre_xy_in_world
        offset = np.array([ctx.centre_offset_xy(placed)])
        centred = None
        for yaw in yaws_in_world_rad:
            ox, oy = turned_xy(offset, yaw)[0]
            disc = shapely.Point(cx - ox, cy - oy).buffer(tolerance, quad_segs=16)
            centred = disc if centred is None else centred.intersection(disc)
        if centred is not None:
            allowed = allowed.union(centred)
    return allowed


def stacking_yaws(ctx: RelationContext, obj: str, designator: Designator) -> list[float]:
    """The world yaws (rad) the placed object may have on ``obj`` (see the module docstring)."""
    if any(key in TURNING_KEYS for key in designator.property_keys()):
        return [k * 2.0 * math.pi / ANY_YAW_SAMPLES for k in range(ANY_YAW_SAMPLES)]
    yaw = _own_yaw(ctx, obj, designator)
    return [0.0] if yaw is None else [yaw]


def _own_yaw(ctx: RelationContext, obj: str, designator: Designator) -> float | None:
    """The yaw this relation gives the placed object, or None (round: yaw 0 by default)."""
    placed = ctx.placed(designator)
    if placed_footprint(ctx, placed).is_round or placed.rotationally_symmetric:
        return None
    if placed.orientation_matters:
        return reference_base_yaw(ctx, obj, designator)
    return ctx.world.object(obj).pose_in_world.yaw


class OnObject(Relation):
    """``(on OBJ)``, OBJ a world object: stacked on its top face (see the module docstring).

    Not locating: OBJ's own support is not the placement's; this relation gives the
    footprint and the height itself.
    """

    key = "on"
    locating = False

    def applies(self, ctx: RelationContext, value: Any) -> bool:
        """Only when the value names a world object (a surface is :mod:`.rules_on`'s)."""
        return isinstance(value, str) and value in ctx.world.object_names

    def _check(self, ctx: RelationContext, obj: str, designator: Designator) -> None:
        refuse_itself(self.key, (obj,), designator)
        from .rules_containment import has_interior

        if has_interior(ctx, obj):  # its top is a rim: things go inside it
            raise InvalidInputError(
                f"(on {obj}): '{obj}' is a container (its top is its rim walls); "
                f"use (in {obj}) to put something into it"
            )

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """1 where the frame keeps the footprint on the face (or centred), else 0.

        Raises:
            InvalidInputError: the placed object is OBJ itself.
            NoCandidatesError: the face carries the placed object nowhere (it is too small).
        """
        from ..world.regions import SurfaceRegion

        obj = refs[0]
        self._check(ctx, obj, designator)
        placed = ctx.placed(designator)
        yaws = stacking_yaws(ctx, obj, designator)
        # the same for every designator placing this type on OBJ where it stands now: kept on
        # the context (a dict; a race at worst computes one twice)
        below = ctx.world.object(obj)
        key: tuple[object, ...] = ("on-object", obj, below.type, below.pose_in_world)
        key += (placed.type, placed.extents_xy_m, *(round(y, 9) for y in yaws))
        cost = ctx.region_costs.get(key)
        if cost is None:
            face = top_face(ctx, obj)
            shape = placed_footprint(ctx, placed)
            if face.radius_m <= 0.0:
                raise _too_small(face, placed, shape)
            allowed = SurfaceRegion(
                allowed_frames(ctx, face, placed, shape, yaws), "union", face.top_z_m
            )
            if allowed.area_m2 <= 0.0:
                raise _too_small(face, placed, shape)
            cost = PolygonCost.from_rings(
                allowed.rings_xy(), name=f"on-{obj}", score=FOOTPRINT_SCORE
            )
            ctx.keep_region_cost(key, cost)
        return (cost,)

    def orientation(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> OrientationGenerator | None:
        """OBJ's yaw (or its support edge's for cutlery) for a non-round object, else None."""
        if any(key in TURNING_KEYS for key in designator.property_keys()):
            return None
        yaw = _own_yaw(ctx, refs[0], designator)
        return None if yaw is None else fixed_yaws([yaw])

    def height(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> HeightGenerator | None:
        """OBJ's top height plus the placed object's frame above its lowest point, m."""
        return resting_at(ctx, designator, top_face(ctx, refs[0]).top_z_m)

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``soft(|bottom - top|, 5 mm) * max(soft(overhang, 5 mm), soft(offset, tol))``.

        The overhang: how far the subject's footprint reaches outside the face, m; the
        offset: its centre's distance from the face's centroid, m (only when the face carries
        it centred, :func:`carries`).
        """
        import shapely

        obj = refs[0]
        if subject.name == obj:
            return 0.0
        face = top_face(ctx, obj)
        if face.radius_m <= 0.0:
            return 0.0
        resting = resting_footprint(ctx, subject, face.top_z_m, HEIGHT_SLACK_M)
        if resting is None:
            return 0.0
        on_top, shape, outline = resting
        corners = shapely.points(np.asarray(outline.exterior.coords))
        overhang = float(np.max(shapely.distance(face.polygon, corners)))
        inside = soft_at_most(overhang, OVERHANG_SLACK_M)
        if carries(face, shape):
            offset = math.dist(subject.centre_xy_in_world, face.centre_xy_in_world)
            inside = max(inside, soft_at_most(offset, centred_tolerance_m(ctx, face)))
        return on_top * inside


def _too_small(face: TopFace, placed: PlacedInfo, shape: Footprint) -> NoCandidatesError:
    """The error of a top face that carries the placed object nowhere."""
    what = placed.type or "the placed object"
    return NoCandidatesError(
        f"the top face of '{face.name}' (equivalent radius {face.radius_m:.3f} m) is too small"
        f" for {what} (footprint radius {footprint_radius_m(shape):.3f} m): it must fit on"
        f" the face, or stand centred on a face at least {MIN_FACE_RATIO:.0%} of its radius"
    )
