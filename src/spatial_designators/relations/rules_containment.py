"""``(in CONTAINER)``: inside a container's interior, resting on its bottom, clear of its walls.

CONTAINER is a world object whose type has an interior (the built-in ``tray``) or an
environment link the scene declares a container (``"containers": ["sink_area_sink"]``: a
drawer, a sink basin). The interior (:mod:`~spatial_designators.world.containers`) is the
floor of its lowest walled band of collision geometry minus its walls' footprints: the tray's
0.38 x 0.28 m inside its rim, the IAI sink basin's bottom at z = 0.6713 m. An object type
without one (a plate, the built-in bowl: a solid cylinder; any mesh type, collided with as its
convex hull) is refused with :class:`~spatial_designators.world.containers.NoInteriorError`
(an :class:`~spatial_designators.errors.InvalidInputError`) naming it. Units: metres, radians.

**Where the frame may go** (the cost function, 1 inside, else 0): the positions at which the
placed object's footprint (:func:`.footprint.placed_footprint`) lies inside the interior shrunk
by :data:`WALL_CLEARANCE_M` (5 mm), at every yaw it is given (an exact erosion).

**Yaw.** A round or rotationally symmetric object keeps yaw 0 (none is given); one whose
orientation matters (cutlery in a drawer) lies along the interior's axis
(:attr:`~spatial_designators.world.containers.Interior.yaw_rad`: its bounding rectangle's axis
nearest the container's yaw) at the knowledge base's orientation samples; any other is aligned
with that axis. With ``facing`` or ``aligned-with`` in the designator the yaw is theirs and
the footprint must fit at every yaw.

**Height.** The interior's bottom plus the placed object's frame above its lowest point.

**Score** (:meth:`In.score`): ``soft_at_most(|bottom - interior bottom|, 5 mm) *
soft_at_most(outside, 5 mm)``, ``outside`` being how far the placed footprint reaches outside
the interior (not shrunk), m; it holds at 0.5 (``relation_holds_threshold``).

Not locating: the container's own support is not the placement's, so the ``support``
validator and the resting-height rays are not concerned; the collision validator counts the
contact with the container's bottom as touching (a tray: up to 1 mm; a basin mesh of the
environment: up to 1 cm, :data:`~.validators.ENVIRONMENT_DEPTH_M`).

``describe`` takes object names, so it reports ``in`` for object containers; for a container
link ask :func:`is_in` (``is_in(world, "cup-1", "sink_area_sink")``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import PolygonCost
from ..costmaps.generators import yaw_offsets
from ..errors import InvalidInputError, NoCandidatesError, UnknownNameError
from ..world.containers import (
    Interior,
    NoInteriorError,
    container_links,
    no_interior_reason,
    object_interior,
    type_interior,
)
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
)
from .properties import single

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator
    from ..knowledge import Knowledge
    from ..typing import HeightGenerator, OrientationGenerator
    from ..world import World
    from .context import PlacedInfo, RelationContext

#: The placed footprint keeps this far from the interior's walls, m.
WALL_CLEARANCE_M = 0.005
#: The score's slack for the bottom's height above the interior's and for the footprint
#: reaching outside the interior, m.
BOTTOM_SLACK_M = 0.005
OUTSIDE_SLACK_M = 0.005
#: Score (evaluation order) of the cost function: the "supporting-object" one of CRAM 2012.
FOOTPRINT_SCORE = 3.0
#: Type interiors kept per relation (one per type and geometry).
TYPE_INTERIORS_KEPT = 64


def allowed_frames(interior: Interior, shape: Footprint, yaws_in_world_rad: Sequence[float]) -> Any:
    """Where the frame may go so that the footprint lies in the shrunk interior (shapely, m).

    The interior shrunk by :data:`WALL_CLEARANCE_M`, eroded by the footprint at every yaw.
    """
    import shapely

    from ..world.regions import SurfaceRegion

    inner = interior.region.geometry.buffer(-WALL_CLEARANCE_M, join_style="mitre")
    if inner.is_empty:
        return shapely.Polygon()
    region = SurfaceRegion(inner, "union", interior.bottom_z_m)
    return allowed_in(region, shape, yaws_in_world_rad)


class In(Relation):
    """``(in CONTAINER)``: inside an object's or a container link's interior (module docstring).

    Not locating: it gives the footprint and the height itself. Keeps the interiors of the
    object types it met (computed once per type and geometry; a plain dict, whose single-key
    writes are atomic, so threads at worst compute one twice).
    """

    key = "in"
    locating = False

    def __init__(self) -> None:
        self._type_interiors: dict[str, tuple[Any, Interior | None]] = {}

    # --- the container ------------------------------------------------------------------------

    def _of_type(self, ctx: RelationContext, type_name: str) -> Interior | None:
        """The interior of an object type in its own frame (cached per type and geometry)."""
        shape = ctx.world.object_types.shape(type_name)
        cached = self._type_interiors.get(type_name)
        if cached is not None and cached[0] is shape:
            return cached[1]
        found = type_interior(type_name, shape)
        if len(self._type_interiors) >= TYPE_INTERIORS_KEPT:
            self._type_interiors.clear()
        self._type_interiors[type_name] = (shape, found)
        return found

    def containers(self, ctx: RelationContext) -> list[str]:
        """The world's containers: objects whose type has an interior, then container links."""
        objects = [
            n for n in ctx.world.object_names if self._of_type(ctx, ctx.world.object_type(n))
        ]
        return objects + [n for n in container_links(ctx.world) if n not in objects]

    def interior(self, ctx: RelationContext, name: object) -> Interior:
        """The interior of container ``name`` in the world.

        Raises:
            NoInteriorError: an object whose type has no interior (or tilted so that its floor
                does not face up); the message lists the world's containers.
            UnknownNameError: neither an object nor a declared container link (the known
                names are the containers).
        """
        name = str(name)
        if name in ctx.world.object_names:
            obj = ctx.world.object(name)
            shape = ctx.world.object_types.shape(obj.type)
            in_object = self._of_type(ctx, obj.type)
            found = object_interior(name, in_object, shape, obj.pose_in_world)
            if found is not None:
                return found
            what = f"its type '{obj.type}'"
            if in_object is not None:
                reason = f"{what} has one, but the object is tilted so that no floor faces up"
            elif shape.urdf is None:
                reason = f"{what} is a mesh, collided with as its convex hull (a solid)"
            else:
                reason = no_interior_reason(what)
            known = self.containers(ctx)
            listed = ", ".join(known) if known else "none"
            raise NoInteriorError(name, f"{reason}; containers here: {listed}")
        links = container_links(ctx.world)
        if name in links:
            return links[name]
        raise UnknownNameError("container", name, self.containers(ctx))

    def _interior_or_none(self, ctx: RelationContext, name: object) -> Interior | None:
        try:
            return self.interior(ctx, name)
        except InvalidInputError:  # NoInteriorError and UnknownNameError alike
            return None

    # --- generation -----------------------------------------------------------------------------

    def _own_yaws(
        self, ctx: RelationContext, interior: Interior, placed: PlacedInfo
    ) -> list[float] | None:
        """The yaws this relation gives the placed object, or None (yaw 0 by default)."""
        if placed_footprint(ctx, placed).is_round or placed.rotationally_symmetric:
            return None
        if placed.orientation_matters:
            s = ctx.knowledge.settings
            offsets = yaw_offsets(s.relation_orientation_samples, s.relation_orientation_step_rad)
            return [interior.yaw_rad + d for d in offsets]
        return [interior.yaw_rad]

    def _yaws(
        self, ctx: RelationContext, interior: Interior, designator: Designator
    ) -> list[float]:
        if any(key in TURNING_KEYS for key in designator.property_keys()):
            return [k * 2.0 * math.pi / ANY_YAW_SAMPLES for k in range(ANY_YAW_SAMPLES)]
        yaws = self._own_yaws(ctx, interior, ctx.placed(designator))
        return [0.0] if yaws is None else yaws

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """1 where the frame keeps the footprint in the shrunk interior, else 0.

        Raises:
            InvalidInputError: the placed object is the container itself.
            NoInteriorError: the container has no interior. UnknownNameError: no such
                container.
            NoCandidatesError: the placed object fits nowhere inside (it is too big).
        """
        from ..world.regions import SurfaceRegion

        on = single(designator, "on")
        if on is not None:  # two supports: the container's bottom and a surface or object
            raise InvalidInputError(
                f"(in {refs[0]}) and (on {on}) give two supports; (in C) rests the object on"
                " C's bottom: drop the (on ...)"
            )

        name = refs[0]
        refuse_itself(self.key, (name,), designator)
        interior = self.interior(ctx, name)
        placed = ctx.placed(designator)
        shape = placed_footprint(ctx, placed)
        allowed = SurfaceRegion(
            allowed_frames(interior, shape, self._yaws(ctx, interior, designator)),
            "union",
            interior.bottom_z_m,
        )
        if allowed.area_m2 <= 0.0:
            what = placed.type or "the placed object"
            ex, ey = placed.extents_xy_m
            raise NoCandidatesError(
                f"the interior of '{name}' ({interior.size_xy_m[0]:.3f} x"
                f" {interior.size_xy_m[1]:.3f} m, {WALL_CLEARANCE_M * 1000:.0f} mm clear of its"
                f" walls) is too small for {what} ({ex:.3f} x {ey:.3f} m)"
            )
        return (
            PolygonCost.from_rings(allowed.rings_xy(), name=f"in-{name}", score=FOOTPRINT_SCORE),
        )

    def orientation(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> OrientationGenerator | None:
        """The interior's axis (sampled for cutlery) for a non-round object, else None."""
        if any(key in TURNING_KEYS for key in designator.property_keys()):
            return None
        yaws = self._own_yaws(ctx, self.interior(ctx, refs[0]), ctx.placed(designator))
        return None if yaws is None else fixed_yaws(yaws)

    def height(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> HeightGenerator | None:
        """The interior's bottom plus the placed object's frame above its lowest point, m."""
        return resting_at(ctx, designator, self.interior(ctx, refs[0]).bottom_z_m)

    # --- judging ---------------------------------------------------------------------------------

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``soft(|bottom - interior bottom|, 5 mm) * soft(outside, 5 mm)``; 0 for no container.

        ``outside``: how far the subject's footprint (at its pose) reaches outside the
        interior, m (the farthest vertex of the part outside).
        """
        import shapely

        name = refs[0]
        if subject.name == name:
            return 0.0
        interior = self._interior_or_none(ctx, name)
        if interior is None:
            return 0.0
        resting = resting_footprint(ctx, subject, interior.bottom_z_m, BOTTOM_SLACK_M)
        if resting is None:
            return 0.0
        rests, _, outline = resting
        region = interior.region.geometry
        beyond = outline.difference(region)
        if beyond.is_empty or beyond.area <= 0.0:
            return rests
        corners = shapely.points(shapely.get_coordinates(beyond))
        outside = float(np.max(shapely.distance(region, corners)))
        return rests * soft_at_most(outside, OUTSIDE_SLACK_M)


def has_interior(ctx: RelationContext, name: str) -> bool:
    """Whether the world object ``name`` is a container (its type has an interior, upright)."""
    if name not in ctx.world.object_names:
        return False
    registered = ctx.relations.for_value(ctx, "in", name) if "in" in ctx.relations else None
    relation = registered if isinstance(registered, In) else In()  # its per-type cache
    return relation._interior_or_none(ctx, name) is not None


def is_in(
    world: World,
    name: str,
    container: str,
    *,
    knowledge: Knowledge | None = None,
    relation: In | None = None,
) -> bool:
    """Whether object ``name`` is in ``container`` (an object, or a declared container link).

    The question :func:`~.describe.describe` cannot ask of a link (it takes object names):
    ``is_in(world, "cup-1", "sink_area_sink")``. ``knowledge`` defaults to the default
    knowledge base (with the world's declared types); ``relation`` to a new :class:`In`.

    Raises:
        UnknownObjectError: ``name`` is not a world object.
    """
    from ..knowledge import Knowledge, knowledge_for_world
    from .context import RelationContext
    from .contract import subject_of

    base = knowledge if knowledge is not None else Knowledge.default()
    ctx = RelationContext(world, knowledge_for_world(base, world))
    ctx.reference(name)  # exists, or the error lists the objects
    rel = relation if relation is not None else In()
    return rel.holds(ctx, (container,), subject_of(ctx, name))
