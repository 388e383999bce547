"""Costmaps of robot base poses: where a robot may stand to reach or see a target.

The cost functions of a ``(to reach)`` / ``(to see)`` designator (cram-reference 7.1, 7.2),
all in the world frame, metres:

* **ring**: a disc of radius ``r_max`` around the target's (x, y) (score 7) times the inverted
  disc of radius ``r_min`` (score 6). Reach: ``r_max`` = ``in_reach_distance_m`` (1.0 m),
  ``r_min`` = ``reach_minimal_distance_m`` (0.2 m); see: ``r_max`` =
  ``visibility_costmap_size_m`` (3.0 m) and the same ``r_min``;
* **free floor** (score 15): 1 where the base centre lies in the robot's room and keeps
  ``padding_m`` from every piece of furniture, else 0. The furniture footprint is the union
  of the (x, y) projections of the environments' collision boxes that overlap the height band
  ``[FLOOR_CLEARANCE_M, obstacle_top_m]`` (the robot spec's; the floor itself does not
  count), rasterised on the costmap grid (:mod:`spatial_designators.world.floor`). The room
  is the 4-connected free area holding the robot's current base (x, y), or, when the robot
  stands on no free cell, the target's (x, y) snapped to the nearest free cell: walls are
  furniture, so no base pose lies behind a wall. Cells outside the room count as furniture,
  and the whole is dilated by ``padding_m``. The padding is the knowledge base's
  ``manipulation_padding_m`` for reach and ``costmap_padding_m`` for see (0.38 m both, CRAM's
  values; a robot spec's ``base_padding_m`` replaces them, TIAGo's 0.34 m): more than the PR2
  base's half width (0.334 m), less than its circumscribed radius (0.47 m), so the
  footprint's corners can still touch furniture at some yaws; the collision
  validator checks the real footprint at the sampled yaw. The padding is the expensive part
  (~30 ms at 1 cm over the built-in kitchen; the raster and its rooms take ~5 ms): a
  :class:`~spatial_designators.world.floor.FloorPlan` computes the raster and its rooms once
  per environment set and grid, :class:`FloorOccupancy` the padded function once per room
  and padding, and a costmap evaluates it only on its window (a slice);
* **preference** (score 5): a gaussian centred on the target with variance
  ``PREFERENCE_VARIANCE_M2`` (0.5 m^2 on both axes: CRAM's ``2d-pose-covariance`` floor for a
  single pose), so closer cells are likelier;
* height 0 (the floor) and yaws facing the target, at the knowledge base's
  ``robot_orientation_samples`` / ``robot_orientation_step_rad`` (5 and 10 deg: yaws 0,
  +-10, +-20 deg off the facing direction).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..costmaps import (
    CostFunction,
    GaussianCost,
    Grid,
    LocationCostmap,
    PaddedOccupancyCost,
    RangeCost,
    Workspace,
    angle_to_point_generator,
    constant_height_generator,
)
from ..errors import NoCandidatesError
from ..world.floor import FLOOR_CLEARANCE_M as FLOOR_CLEARANCE_M
from ..world.floor import OBSTACLE_TOP_M as OBSTACLE_TOP_M
from ..world.floor import FloorPlan, Room
from ..world.floor import footprint_raster as footprint_raster
from ..world.floor import furniture_boxes_xy as furniture_boxes_xy

if TYPE_CHECKING:
    from ..knowledge.model import GlobalSettings
    from ..world import World

PREFERENCE_VARIANCE_M2 = 0.5
"""Variance of the base-pose gaussian on each axis, m^2 (CRAM: 2d-pose-covariance's floor)."""

RANGE_SCORE = 7.0
INVERTED_RANGE_SCORE = 6.0
FREE_FLOOR_SCORE = 15.0
PREFERENCE_SCORE = 5.0


@dataclass(frozen=True)
class BaseRing:
    """The annulus of base positions around a target, m (world frame).

    Attributes:
        centre_xy_m: The target's (x, y).
        max_m: Largest base-to-target distance.
        min_m: Smallest base-to-target distance.
        padding_m: Clearance of the base centre from furniture.
    """

    centre_xy_m: tuple[float, float]
    max_m: float
    min_m: float
    padding_m: float

    def contains(self, x_m: float, y_m: float, slack_m: float = 0.0) -> bool:
        """Whether ``(x_m, y_m)`` lies in the annulus (grown by ``slack_m`` on both sides)."""
        d = math.hypot(x_m - self.centre_xy_m[0], y_m - self.centre_xy_m[1])
        return self.min_m - slack_m <= d <= self.max_m + slack_m

    def facing_yaw(self, x_m: float, y_m: float) -> float:
        """The yaw (rad) of a base at ``(x_m, y_m)`` looking at the centre."""
        return math.atan2(self.centre_xy_m[1] - y_m, self.centre_xy_m[0] - x_m)


def goals_ring(
    settings: GlobalSettings,
    goals: Sequence[str],
    centre_xy_m: tuple[float, float],
    padding_m: float | None = None,
) -> BaseRing:
    """The base ring of a robot designator's goals around ``centre_xy_m`` (m).

    One goal: its ring (reach: ``reach_minimal_distance_m`` to ``in_reach_distance_m``,
    padding ``manipulation_padding_m``; see: up to ``visibility_costmap_size_m``, padding
    ``costmap_padding_m``). Several goals: the intersection of their rings (concentric, so an
    annulus) and the largest padding. ``padding_m`` (the robot spec's ``base_padding_m``)
    replaces the knowledge base's paddings.

    Raises:
        NoCandidatesError: the goals' rings do not overlap (a knowledge base that puts the
            reach ring beyond the see ring).
    """
    s = settings
    rings = {
        "reach": (s.in_reach_distance_m, s.reach_minimal_distance_m, s.manipulation_padding_m),
        "see": (s.visibility_costmap_size_m, s.reach_minimal_distance_m, s.costmap_padding_m),
    }
    chosen = [rings[goal] for goal in goals]
    max_m = min(r[0] for r in chosen)
    min_m = max(r[1] for r in chosen)
    if min_m > max_m:
        raise NoCandidatesError(
            f"the base rings of the goals {', '.join(goals)} do not overlap "
            f"(from {min_m:g} m to {max_m:g} m)"
        )
    padding = max(r[2] for r in chosen) if padding_m is None else float(padding_m)
    return BaseRing(centre_xy_m, max_m, min_m, padding)


class FloorOccupancy:
    """The cached free-floor cost functions of one world (one per grid, padding and room).

    The rasters and rooms come from a :class:`~spatial_designators.world.floor.FloorPlan`
    (keyed by the environments, the grid and the height band: objects are not furniture, so
    moving them keeps the cache valid; adding an environment makes a new entry); the padded
    cost functions are cached here per room and padding.

    Not locked: the robot plug-in calls it under the reasoner's world lock; direct callers
    in several threads may both build a missing entry (the same value; the floor plan itself
    is locked).

    Attributes:
        plan: The world's furniture rasters and rooms.
    """

    def __init__(self, world: World, plan: FloorPlan | None = None) -> None:
        self._world = world
        self.plan = FloorPlan(world) if plan is None else plan
        self._cache: dict[tuple[object, ...], PaddedOccupancyCost] = {}

    def room(
        self,
        grid: Grid,
        target_xy_m: tuple[float, float] | None = None,
        obstacle_top_m: float = OBSTACLE_TOP_M,
    ) -> Room:
        """The room a base pose must lie in, on ``grid``.

        Seeded at the robot's base (x, y) (m) when the world has a robot standing on a free
        cell; otherwise at ``target_xy_m`` (m), snapped to the nearest free cell (within
        :data:`~spatial_designators.world.floor.MAX_SNAP_M`); with neither, every free cell.
        """
        seeds: list[tuple[float, float]] = []
        if self._world.robot is not None:
            x, y, _yaw = self._world.robot_base
            if self.plan.is_free(grid, x, y, obstacle_top_m):
                seeds.append((x, y))
        if not seeds and target_xy_m is not None:
            seeds.append((float(target_xy_m[0]), float(target_xy_m[1])))
        return self.plan.room(grid, seeds, obstacle_top_m)

    def free_floor(
        self,
        grid: Grid,
        padding_m: float,
        obstacle_top_m: float = OBSTACLE_TOP_M,
        target_xy_m: tuple[float, float] | None = None,
    ) -> PaddedOccupancyCost:
        """1 on the room's cells that keep ``padding_m`` (m) from furniture, else 0.

        The room is :meth:`room` (seeded at the robot, else at ``target_xy_m``, m). Furniture
        is what overlaps the height band up to ``obstacle_top_m`` (m). The cells outside the
        room count as furniture, so no base pose lies behind a wall (those cells lie behind
        walls, whose own padding reaches farther into the room).
        """
        room = self.room(grid, target_xy_m, obstacle_top_m)
        key = (room, float(padding_m))
        fn = self._cache.get(key)
        if fn is None:
            occupied = self.plan.occupied(grid, obstacle_top_m) | ~room.mask
            fn = PaddedOccupancyCost(
                occupied,
                grid,
                float(padding_m),
                invert=True,
                name=f"robot-free-floor({padding_m:.6g})",
                score=FREE_FLOOR_SCORE,
            )
            self._cache[key] = fn
        return fn


def ring_functions(ring: BaseRing) -> tuple[RangeCost, RangeCost]:
    """The outer disc and the inverted inner disc of ``ring``."""
    cx, cy = ring.centre_xy_m
    outer = RangeCost(
        ring.centre_xy_m,
        ring.max_m,
        name=f"robot-range({cx:.6g},{cy:.6g},{ring.max_m:.6g})",
        score=RANGE_SCORE,
    )
    inner = RangeCost(
        ring.centre_xy_m,
        ring.min_m,
        invert=True,
        name=f"robot-range-invert({cx:.6g},{cy:.6g},{ring.min_m:.6g})",
        score=INVERTED_RANGE_SCORE,
    )
    return outer, inner


def preference_function(centre_xy_m: Sequence[float]) -> GaussianCost:
    """The gaussian preference for base positions near the target."""
    v = PREFERENCE_VARIANCE_M2
    cx, cy = float(centre_xy_m[0]), float(centre_xy_m[1])
    return GaussianCost(
        (cx, cy),
        ((v, 0.0), (0.0, v)),
        name=f"robot-gaussian({cx:.6g},{cy:.6g})",
        score=PREFERENCE_SCORE,
    )


def base_functions(
    ring: BaseRing, grid: Grid, occupancy: FloorOccupancy, obstacle_top_m: float = OBSTACLE_TOP_M
) -> tuple[CostFunction, ...]:
    """All cost functions of a base costmap around ``ring``'s centre on ``grid``."""
    outer, inner = ring_functions(ring)
    return (
        outer,
        inner,
        occupancy.free_floor(grid, ring.padding_m, obstacle_top_m, ring.centre_xy_m),
        preference_function(ring.centre_xy_m),
    )


def base_costmap(
    ring: BaseRing,
    grid: Grid,
    occupancy: FloorOccupancy,
    orientation_samples: int,
    orientation_step_rad: float,
    workspace: Workspace | None = None,
    *,
    obstacle_top_m: float = OBSTACLE_TOP_M,
) -> LocationCostmap:
    """A complete base costmap: the functions, height 0, yaws facing the ring's centre.

    The one way base costmaps are built (robot designators get it through one rule, the
    put-down check directly). ``obstacle_top_m``: see :func:`furniture_boxes_xy`.
    """
    cm = LocationCostmap(grid, name="robot-base", workspace=workspace)
    for fn in base_functions(ring, grid, occupancy, obstacle_top_m):
        cm.add_function(fn)
    cm.add_height_generator(constant_height_generator(0.0))
    cm.add_orientation_generator(
        angle_to_point_generator(ring.centre_xy_m, orientation_samples, orientation_step_rad)
    )
    return cm
