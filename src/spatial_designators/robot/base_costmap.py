"""Costmaps of robot base poses: where a robot may stand to reach or see a target.

The cost functions of a ``(to reach)`` / ``(to see)`` designator (cram-reference 7.1, 7.2),
all in the world frame, metres:

* **ring**: a disc of radius ``r_max`` around the target's (x, y) (score 7) times the inverted
  disc of radius ``r_min`` (score 6). Reach: ``r_max`` = ``in_reach_distance_m`` (1.0 m),
  ``r_min`` = ``reach_minimal_distance_m`` (0.2 m); see: ``r_max`` =
  ``visibility_costmap_size_m`` (3.0 m) and the same ``r_min``;
* **free floor** (score 15): 1 where the base centre keeps ``padding_m`` from every piece of
  furniture, else 0. The furniture footprint is the union of the (x, y) projections of the
  environments' collision boxes that overlap the height band
  ``[FLOOR_CLEARANCE_M, obstacle_top_m]`` (the robot spec's; the floor itself does not
  count), rasterised on the
  costmap grid and dilated by ``padding_m``. The padding is the knowledge base's
  ``manipulation_padding_m`` for reach and ``costmap_padding_m`` for see (0.38 m both, CRAM's
  values; a robot spec's ``base_padding_m`` replaces them, TIAGo's 0.34 m): more than the PR2
  base's half width (0.334 m), less than its circumscribed radius (0.47 m), so the
  footprint's corners can still touch furniture at some yaws; the collision
  validator checks the real footprint at the sampled yaw. The raster is the expensive part
  (tens of ms at 1 cm): :class:`FloorOccupancy` computes it once per environment set, grid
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

import numpy as np

from ..costmaps import (
    CostFunction,
    GaussianCost,
    Grid,
    LocationCostmap,
    PaddedOccupancyCost,
    PolygonCost,
    RangeCost,
    Workspace,
    angle_to_point_generator,
    constant_height_generator,
)
from ..errors import NoCandidatesError

if TYPE_CHECKING:
    from ..knowledge.model import GlobalSettings
    from ..world import World

FLOOR_CLEARANCE_M = 0.02
"""Collision boxes whose top is at most this high (the floor, rugs) are not furniture, m."""
OBSTACLE_TOP_M = 1.7
"""Collision boxes whose bottom is above this (the PR2 with its torso up is ~1.65 m tall) are
not in the robot's way, m."""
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


def furniture_boxes_xy(world: World, obstacle_top_m: float = OBSTACLE_TOP_M) -> list[np.ndarray]:
    """The (x, y) corners ``(8, 2)`` of every environment collision box in the robot's way.

    A box counts when its vertical extent overlaps ``[FLOOR_CLEARANCE_M, obstacle_top_m]``
    (m; the robot spec's ``obstacle_top_m``, the PR2's 1.7 m by default).
    """
    out: list[np.ndarray] = []
    for env_name in world.environments:
        env = world.environment(env_name)
        for link_name, link in env.links.items():
            if not link.collisions:
                continue
            for box in env.link_boxes(link_name):
                corners = box.corners()
                if corners[:, 2].max() <= FLOOR_CLEARANCE_M:
                    continue
                if corners[:, 2].min() >= obstacle_top_m:
                    continue
                out.append(corners[:, :2])
    return out


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """The convex hull (counter-clockwise, Andrew's monotone chain) of ``(N, 2)`` points."""
    pts = sorted({(round(float(x), 9), round(float(y), 9)) for x, y in points})
    if len(pts) < 3:
        return np.asarray(pts, dtype=float)

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.asarray(lower[:-1] + upper[:-1], dtype=float)


def footprint_raster(
    world: World, grid: Grid, obstacle_top_m: float = OBSTACLE_TOP_M
) -> np.ndarray:
    """The furniture footprint on ``grid``: bool ``grid.shape``, True where a cell is covered.

    Each box's footprint is the convex hull of its corners' (x, y), rasterised on the cells of
    its bounding window only (cell centres inside the hull count).
    """
    occupied = np.zeros(grid.shape, dtype=bool)
    for corners in furniture_boxes_xy(world, obstacle_top_m):
        hull = _convex_hull(corners)
        if len(hull) < 3:
            continue
        fn = PolygonCost.from_sequence(hull, name="furniture")
        bounds = fn.bounds()
        if bounds is None:  # a polygon is always bounded; kept for the type checker
            continue
        window = grid.window(*bounds)
        if window.size == 0:
            continue
        occupied[grid.slices_of(window)] |= fn.evaluate(window) > 0.0
    return occupied


class FloorOccupancy:
    """The cached free-floor cost functions of one world (one raster per grid and padding).

    The key is the world's environment names, the grid (origin, resolution, shape) and the
    padding: objects are not furniture, so moving them keeps the cache valid; adding an
    environment makes a new entry.
    """

    def __init__(self, world: World) -> None:
        self._world = world
        self._cache: dict[tuple[object, ...], PaddedOccupancyCost] = {}

    def free_floor(
        self, grid: Grid, padding_m: float, obstacle_top_m: float = OBSTACLE_TOP_M
    ) -> PaddedOccupancyCost:
        """1 on the floor cells whose centre keeps ``padding_m`` (m) from furniture, else 0.

        Furniture is what overlaps the height band up to ``obstacle_top_m`` (m).
        """
        key = (
            self._world.environments,
            grid.origin_xy_m,
            grid.resolution_m,
            grid.shape,
            float(padding_m),
            float(obstacle_top_m),
        )
        fn = self._cache.get(key)
        if fn is None:
            raster = footprint_raster(self._world, grid, obstacle_top_m)
            fn = PaddedOccupancyCost(
                raster,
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
        occupancy.free_floor(grid, ring.padding_m, obstacle_top_m),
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
