"""A relation to an object on the floor keeps the placement in that object's room.

A reference that stands on no support surface (``reference-support`` of :mod:`.rules_on`
fails) gives, without an ``(on SURFACE)``, only the floor's height there; this module adds
its room: 1 on the free floor cells of the 4-connected area around the reference's centre,
bounded by walls and furniture (:mod:`spatial_designators.world.floor`), 0 elsewhere (behind
the walls, under furniture). A cup near a plate on the floor by a wall then stays on the
plate's side of the wall.

The room is shrunk by the placed object's reach (the radius about its frame that holds its
footprint at any yaw, :attr:`.footprint.Footprint.reach_m`: 0.04 m for a cup), so the object
stays clear of the walls and the furniture legs; exact for round objects, conservative for
long ones (a fork keeps half its length from a wall whatever its yaw). The raster's cells
stand for their centres, so the object may still touch a wall by half a cell (5 mm at 1 cm),
inside the collision validator's 1 cm tolerance.

The room is computed on the grid of the costmap the rule builds (the reasoner's grid: the
whole world extent): a :class:`~spatial_designators.world.floor.FloorPlan` caches the raster
and its labelling per grid (~5 ms at 1 cm over the built-in kitchen), this module the shrunk
room per room and reach (one distance transform, a few ms), and a costmap reads it on its
window (a slice). Furniture is what overlaps the band from the floor up to the placed
object's own height (at least 5 cm): a cup near a plate under a table may stand under the table
top, between its legs.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING

from ..costmaps import LocationCostmap, MatrixCost
from ..errors import InvalidInputError
from ..world import FLOOR_Z_M
from ..world.floor import FloorPlan, Room, clearance_mask
from .context import PlacedInfo, RelationContext
from .footprint import placed_footprint

if TYPE_CHECKING:
    from ..designators import Designator, Resolver

MODULE = "relations.floor"
#: Evaluated with the support footprint (rules_on's 3): the floor is the support here.
ROOM_SCORE = 3.0
#: The lowest band that blocks an object on the floor, m (above rugs and the floor itself).
MIN_BLOCKING_HEIGHT_M = 0.05

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (?relation ?ref))
    (support-relation ?relation)
    (not (reference-support ?ref ?_))
    (not (desig-prop ?d (on ?_)))
    (not (desig-prop ?d (in ?_)))
    (costmap ?cm)
    (costmap-add-function ?_ (floor-room ?ref ?d ?cm) ?cm))
"""


class FloorRooms:
    """The room cost functions of one relation context, one per grid, room and reach.

    Thread-safe: the floor plan locks its cache; one lock guards this one.

    Attributes:
        plan: The world's furniture rasters and rooms.
    """

    def __init__(self, ctx: RelationContext, plan: FloorPlan | None = None) -> None:
        self._ctx = ctx
        self.plan = FloorPlan(ctx.world) if plan is None else plan
        self._lock = threading.Lock()
        self._functions: dict[tuple[Room, float], MatrixCost] = {}

    def room_function(
        self, ref_name: object, designator: Designator, costmap: object
    ) -> MatrixCost:
        """1 where the placed object keeps to the room ``ref_name`` stands in, else 0.

        On ``costmap``'s grid. The room is seeded at the reference's bounding-box centre (m),
        snapped to the nearest free cell when furniture covers it (a plate under a table top);
        its cells closer than the placed object's reach (m) to a wall, to furniture or to the
        floor outside the room are 0.

        Raises:
            UnknownNameError: no such object.
            OutsideCostmapError: its centre lies off the costmap.
        """
        ref = self._ctx.reference_on(ref_name, costmap)
        if not isinstance(costmap, LocationCostmap):  # reference_on checked it; for the types
            raise InvalidInputError(f"expected a costmap for reference '{ref.name}'")
        placed = self._ctx.placed(designator)
        reach_m = placed_footprint(self._ctx, placed).reach_m
        # furniture is what stands in the placed object's way: up to its height (a cup fits
        # under a table top; a table's legs and the walls block it)
        room = self.plan.room(costmap.grid, [ref.center_xy_in_world], self._height_m(placed))
        key = (room, round(float(reach_m), 9))
        with self._lock:
            fn = self._functions.get(key)
            if fn is None:
                clear = clearance_mask(room.mask, room.grid, key[1])
                label = "-".join(str(c) for c in room.components) or "all"
                fn = self._functions[key] = MatrixCost(
                    clear, room.grid, name=f"floor-room-{label}({key[1]:.6g})", score=ROOM_SCORE
                )
        return fn

    def _height_m(self, placed: PlacedInfo) -> float:
        """The top (m) of the height band that blocks the placed object: its own height."""
        types = self._ctx.world.object_types
        if placed.type is not None and self._ctx.has_geometry(placed):
            height = float(types.size_m(placed.type)[2])
        else:
            height = self._ctx.knowledge.settings.default_placed_size_m
        return FLOOR_Z_M + max(height, MIN_BLOCKING_HEIGHT_M)


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the factory and the clause of this module."""
    rooms = FloorRooms(ctx)
    rb = resolver.rule_base
    rb.register("floor-room", rooms.room_function)
    rb.add(RULES, module=MODULE)
