"""What the relation rules need to know about objects: references, placed objects, supports.

A :class:`RelationContext` answers from a projection world and a knowledge base:

* a **reference** (``plate-1`` in ``(left-of plate-1)``) must exist in the world; relations
  are measured from the centre of its bounding box (not its frame origin: scanned meshes
  have origins centimetres off their centre), and its support is the highest surface under
  that centre at or below its bottom (a cup on a shelf's lowest board stands on that board,
  not on the boards above it);
* the **placed object** (``(for fork-1)``) need not exist: its type is the world object's
  type, else a ``(type T)`` property, else read from its name (``fork-1`` -> ``fork``); its
  size and padding come from the knowledge base (shape class) and the type's geometry. A
  relation without ``for`` assumes the knowledge base's default placed size and padding.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError, UnknownNameError
from ..knowledge import Knowledge, ObjectTypeInfo
from ..world.geometry import lowest_z
from .contract import RelationRegistry
from .properties import single
from .sizes import object_size

if TYPE_CHECKING:
    from ..costmaps import PolygonCost
    from ..designators import Designator
    from ..pose import Pose
    from ..world import Surface, World
    from ..world.geometry import OrientedBox

REGION_COSTS_KEPT = 256
"""Eroded regions (and their rasters) a context keeps, one per surface, type and yaws."""
REFERENCES_KEPT = 512
"""Reference infos a context keeps (per object, type, pose and environments)."""
SUPPORT_SLACK_M = 0.02
"""A surface whose top is at most this far above an object's lowest point supports it, m:
resting objects sink into a mesh-hull surface by a few millimetres, and a scanned object's
hull may stick out below its true base."""

_TYPE_SUFFIX = re.compile(r"^(?P<type>.+?)(?:[-_]\d+)$")


class UnknownObjectError(UnknownNameError):
    """A designator names an object the world does not have.

    The message lists the world's objects, or says that it has none.
    """

    def __init__(self, kind: str, name: object, known: Iterable[str]) -> None:
        super().__init__(kind, name, known)
        if not self.known:
            self.args = (f"{self.args[0]}; the world has no objects",)


@dataclass(frozen=True)
class ReferenceInfo:
    """A reference object as the relation rules see it.

    Attributes:
        name: The object's name.
        type: Its type.
        center_xy_in_world: The centre of its bounding box, m.
        yaw_rad: Its yaw in the world, radians.
        extents_xy_m: Its bounding box along its own x and y, m.
        size_m: Its size for near / far radii (shape class rule, reference 5.4), m.
        padding_m: Its padding, m.
        support: The surface it stands on, or None.
    """

    name: str
    type: str
    center_xy_in_world: tuple[float, float]
    yaw_rad: float
    extents_xy_m: tuple[float, float]
    size_m: float
    padding_m: float
    support: Surface | None


@dataclass(frozen=True)
class PlacedInfo:
    """The object a location is for (``(for OBJ)``), or the default when there is none.

    Attributes:
        name: The object's name, or None without ``for``.
        type: Its type, or None when unknown (no ``for``).
        type_info: Its knowledge-base entry, or None.
        size_m: Its size for near / far radii, m.
        padding_m: Its padding, m.
        radius_m: Half the diagonal of its bounding box: how far it reaches from its centre
            in any orientation, m (the support footprint uses the true outline instead:
            :mod:`.footprint`).
        in_world: Whether it exists in the world (then it is moved, never duplicated).
        extents_xy_m: Its bounding box along its own x and y, m.
    """

    name: str | None
    type: str | None
    type_info: ObjectTypeInfo | None
    size_m: float
    padding_m: float
    radius_m: float
    in_world: bool
    extents_xy_m: tuple[float, float] = (0.0, 0.0)

    @property
    def orientation_matters(self) -> bool:
        """Whether the placed object is aligned with the support edge (fork, knife)."""
        return self.type_info is not None and self.type_info.orientation_matters

    @property
    def rotationally_symmetric(self) -> bool:
        """Whether the placed object's yaw is irrelevant (plate, bowl, cup)."""
        return self.type_info is not None and self.type_info.rotationally_symmetric


def type_from_name(name: str) -> str:
    """Read a type from an object name: ``fork-1`` -> ``fork``, ``big_plate_2`` -> ``big_plate``."""
    m = _TYPE_SUFFIX.match(name)
    return m.group("type") if m else name


def footprint_of_box(box: OrientedBox) -> Any:
    """The (x, y) outline of an object's box in the world: the hull of its corners (shapely)."""
    import shapely

    return shapely.MultiPoint(box.corners()[:, :2]).convex_hull


class RelationContext:
    """Object and surface queries for the relation rules over one world and knowledge base.

    Thread safety: shared by the threads of one reasoner, whose calls hold the world's lock;
    its caches are plain dicts (a race at worst computes an entry twice).
    """

    def __init__(self, world: World, knowledge: Knowledge) -> None:
        self.world = world
        self.knowledge = knowledge
        #: :func:`.support_check.needs_rays` per (surface, environments): a plain dict, whose
        #: single-key writes are atomic, so threads sharing the context at worst compute an
        #: entry twice.
        self.ground_cache: dict[tuple[str, tuple[str, ...]], bool] = {}
        #: The ``(on S)`` cost function of a region that is not a rectangle, per surface,
        #: placed type and yaws (:func:`.rules_on.footprint`).
        self.region_costs: dict[tuple[object, ...], PolygonCost] = {}
        #: The relations the rules know (:mod:`.contract`); the reasoner installs them.
        self.relations = RelationRegistry()
        self._references: dict[tuple[object, ...], ReferenceInfo] = {}

    def keep_region_cost(self, key: tuple[object, ...], cost: PolygonCost) -> None:
        """Keep an eroded region's cost function (at most :data:`REGION_COSTS_KEPT`)."""
        if len(self.region_costs) >= REGION_COSTS_KEPT:
            self.region_costs.clear()
        self.region_costs[key] = cost

    # --- surfaces ----------------------------------------------------------------------------

    def surface(self, name: str) -> Surface:
        """The support surface ``name`` (UnknownNameError lists the known ones)."""
        return self.world.surface(str(name))

    def support_of(self, designator: Designator) -> Surface | None:
        """The surface a designator's placed object rests on, or None.

        Its ``(on S)``, else the support of its first relation reference, else None (the
        floor, or no relation).
        """
        on = single(designator, "on")
        if on is not None and str(on) in self.world.surfaces:
            return self.surface(str(on))
        if on is not None or single(designator, "in") is not None:  # stacked, in a container
            return None
        for ref in self.locating_references(designator):
            return self.reference(ref).support
        return None

    def locating_references(self, designator: Designator) -> list[str]:
        """The first reference of each locating relation property, in order, each once.

        The references whose support is the placement's (``(left-of plate-1)``: plate-1;
        ``(between a b)``: a); not ``facing``'s.
        """
        out: dict[str, None] = {}
        for key, value in designator.properties:
            if key not in self.relations:
                continue
            relation = self.relations.for_value(self, key, value)
            if relation is None or not relation.locating:
                continue
            first = value[0] if isinstance(value, tuple) and value else value
            if isinstance(first, str) and first in self.world.object_names:
                out.setdefault(first, None)
        return list(out)

    # --- objects -----------------------------------------------------------------------------

    def _type_info(self, type_name: str) -> ObjectTypeInfo:
        return self.knowledge.object_type(type_name)

    def reference(self, name: object) -> ReferenceInfo:
        """The reference object ``name``; it must exist in the world."""
        name = str(name)
        if name not in self.world.object_names:
            raise UnknownObjectError("reference object", name, self.world.object_names)
        obj = self.world.object(name)
        # the same object at the same pose (and the same environments) has the same info: the
        # validators ask for it once per relation and candidate
        pose = obj.pose_in_world
        key = (name, obj.type, pose.position, pose.orientation, self.world.environments)
        cached = self._references.get(key)
        if cached is not None:
            return cached
        box = obj.box_in_world
        cx, cy = box.center.position[0], box.center.position[1]
        ex, ey = (
            2.0 * obj.box_in_object.half_extents_m[0],
            2.0 * obj.box_in_object.half_extents_m[1],
        )
        info = self._type_info(obj.type)
        # the highest surface at or below its bottom (a shelf's lower board, not the ones above)
        # under its footprint (a plate bridging a counter's gap stands on the counter)
        support = self.world.surface_under(
            footprint_of_box(box), obj.aabb_in_world.min_m[2] + SUPPORT_SLACK_M
        )
        found = ReferenceInfo(
            name=name,
            type=obj.type,
            center_xy_in_world=(float(cx), float(cy)),
            yaw_rad=obj.pose_in_world.yaw,
            extents_xy_m=(ex, ey),
            size_m=object_size(info.shape, (ex, ey), info.handle_size_m),
            padding_m=info.padding_m,
            support=support,
        )
        if len(self._references) >= REFERENCES_KEPT:
            self._references.clear()
        self._references[key] = found
        return found

    def reference_on(self, name: object, costmap: object) -> ReferenceInfo:
        """The reference ``name``, which must also lie on ``costmap``'s grid.

        Raises:
            UnknownNameError: no such object (the message lists the known ones).
            OutsideCostmapError: its centre is outside the costmap's extent.
        """
        from ..costmaps import LocationCostmap, require_inside

        ref = self.reference(name)
        if not isinstance(costmap, LocationCostmap):
            raise InvalidInputError(f"expected a costmap for reference '{ref.name}'")
        require_inside(costmap.grid, ref.center_xy_in_world, "reference", ref.name)
        return ref

    def placed(self, designator: Designator) -> PlacedInfo:
        """The placed object of a designator (its ``for`` and ``type`` properties).

        Raises:
            ConflictingValuesError: two different ``for`` (or ``type``) values.
        """
        settings = self.knowledge.settings
        name = single(designator, "for")
        explicit_type = single(designator, "type")
        if name is None and explicit_type is None:
            s = settings.default_placed_size_m
            return PlacedInfo(
                None, None, None, s, settings.default_placed_padding_m, s / 2, False, (s, s)
            )
        if name is not None and not isinstance(name, str):
            raise InvalidInputError(f"(for {name!r}): expected an object name")
        in_world = name is not None and name in self.world.object_names
        if name is None:  # then (type T) is given (see above)
            type_name = str(explicit_type)
        elif in_world:
            type_name = self.world.object_type(name)
        elif explicit_type is not None:
            type_name = str(explicit_type)
        else:
            type_name = type_from_name(name)
        info = self._type_info(type_name)
        ex, ey = self._extents(type_name, info)
        return PlacedInfo(
            name=name,
            type=type_name,
            type_info=info,
            size_m=object_size(info.shape, (ex, ey), info.handle_size_m),
            padding_m=info.padding_m,
            radius_m=0.5 * math.hypot(ex, ey),
            in_world=in_world,
            extents_xy_m=(ex, ey),
        )

    def _extents(self, type_name: str, info: ObjectTypeInfo) -> tuple[float, float]:
        if type_name in self.world.object_types.names:
            sx, sy, _ = self.world.object_types.size_m(type_name)
            return (float(sx), float(sy))
        if info.nominal_extents_m is not None:
            return (info.nominal_extents_m[0], info.nominal_extents_m[1])
        raise UnknownNameError(
            "object type with geometry", type_name, self.world.object_types.names
        )

    def has_geometry(self, placed: PlacedInfo) -> bool:
        """Whether the placed object's type has collision geometry in the world's registry."""
        return placed.type is not None and placed.type in self.world.object_types.names

    def centre_offset_xy(self, placed: PlacedInfo) -> tuple[float, float]:
        """The placed object's bounding-box centre in its own frame (0, 0 without geometry), m."""
        if placed.type is None or not self.has_geometry(placed):
            return (0.0, 0.0)
        centre = self.world.object_types.shape(placed.type).box_in_object.center.position
        return (float(centre[0]), float(centre[1]))

    def centre_at(self, placed: PlacedInfo, pose: Pose) -> tuple[float, float]:
        """Where its bounding-box centre goes when its frame is at ``pose``, world m."""
        if placed.type is None or not self.has_geometry(placed):
            return (pose.x, pose.y)
        centre = pose @ self.world.object_types.shape(placed.type).box_in_object.center
        return (centre.x, centre.y)

    def floor_z(self, placed: PlacedInfo) -> float:
        """The z (m) of the placed object's frame when it rests on the floor (0 yaw)."""
        from ..world import FLOOR_Z_M

        if placed.type is None or not self.has_geometry(placed):
            return FLOOR_Z_M
        points = self.world.object_types.shape(placed.type).points_in_object
        return FLOOR_Z_M - float(points[:, 2].min())

    def bottom_z(self, placed: PlacedInfo, pose: Pose) -> float:
        """The z (m) of the placed object's lowest point with its frame at ``pose``."""
        if placed.type is None or not self.has_geometry(placed):
            return pose.z
        points = self.world.object_types.shape(placed.type).points_in_object
        return pose.z + lowest_z(points, pose.orientation)

    def resting_z(self, placed: PlacedInfo, surface: Surface) -> float:
        """The z (m) of the placed object's frame when it rests on ``surface`` (0 yaw)."""
        if placed.type is None or not self.has_geometry(placed):
            return surface.top_z_m
        x, y = surface.center_xy_in_world
        return self.world.resting_pose(placed.type, x, y, 0.0, surface).z
