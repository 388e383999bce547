"""The floor of a world on a costmap grid: the furniture footprint and the rooms it leaves.

* **Furniture** (:func:`furniture_boxes_xy`, :func:`footprint_raster`): the (x, y) projection of
  every environment collision box that overlaps the height band
  ``[FLOOR_CLEARANCE_M, obstacle_top_m]`` (the floor itself and rugs do not count; walls and
  table tops do), rasterised on a grid: a cell is occupied when its centre lies in a box's hull.
* **Rooms** (:func:`room_mask`): the free (unoccupied) cells split into 4-connected components
  (``cv2.connectedComponents``); a room is the union of the components that hold given seed
  points (the robot's base, the object a relation refers to). Walls are furniture, so the
  floor behind a wall is another component: nothing placed in a room lands behind its walls.
  4-connected free cells cannot cross a line of occupied cells that touch only at their
  corners (a slanted wall), and a wall at least one cell thick leaves no gap; a thinner one
  may (a 0.1 m wall on a 0.2 m grid).
* **Clearance** (:func:`clearance_mask`): a room shrunk by a disc (where an object of that
  radius fits), by one exact Euclidean distance transform.
* :class:`FloorPlan` caches the raster, the labelling and the rooms per world, grid and
  height band.

Objects and the robot are not furniture (they move), so moving them keeps the cache valid.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..costmaps import Grid, PolygonCost
from ..errors import InvalidInputError

if TYPE_CHECKING:
    from .world import World

FLOOR_CLEARANCE_M = 0.02
"""Collision boxes whose top is at most this high (the floor, rugs) are not furniture, m."""
OBSTACLE_TOP_M = 1.7
"""Collision boxes whose bottom is above this (the PR2 with its torso up is ~1.65 m tall) are
not in the robot's way, m."""
MAX_SNAP_M = 1.0
"""A seed on an occupied cell moves to the nearest free cell within this distance, m (the
centre of a 2 m deep table reaches its edge); farther seeds are ignored."""


def furniture_boxes_xy(world: World, obstacle_top_m: float = OBSTACLE_TOP_M) -> list[np.ndarray]:
    """The (x, y) corners ``(8, 2)`` (m, world frame) of every environment box in the way.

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


def convex_hull_xy(points: np.ndarray) -> np.ndarray:
    """The convex hull ``(K, 2)`` (counter-clockwise, Andrew's monotone chain) of ``(N, 2)`` points.

    Fewer than 3 distinct points (after rounding to 1e-9) come back as they are, sorted.
    """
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
) -> NDArray[np.bool_]:
    """The furniture footprint on ``grid``: bool ``grid.shape``, True where a cell is covered.

    Each box's footprint is the convex hull of its corners' (x, y), rasterised on the cells of
    its bounding window only (cell centres inside the hull count). Furniture: see
    :func:`furniture_boxes_xy` (``obstacle_top_m`` in m).
    """
    occupied = np.zeros(grid.shape, dtype=bool)
    for corners in furniture_boxes_xy(world, obstacle_top_m):
        hull = convex_hull_xy(corners)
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


# --- rooms ------------------------------------------------------------------------------------


def _check_occupied(occupied: np.ndarray, grid: Grid) -> NDArray[np.bool_]:
    occ = np.asarray(occupied)
    if occ.shape != grid.shape:
        raise InvalidInputError(f"occupancy shape {occ.shape} differs from its grid's {grid.shape}")
    return occ.astype(bool, copy=False)


def free_components(occupied: np.ndarray) -> NDArray[np.int32]:
    """Labels ``(rows, cols)`` int32 of the 4-connected components of the free cells.

    0 on occupied cells, 1..K on the K components (``cv2.connectedComponents`` numbering:
    raster order of each component's first cell).
    """
    import cv2

    free = np.ascontiguousarray(~np.asarray(occupied, dtype=bool), dtype=np.uint8)
    if free.size == 0:
        return np.zeros(free.shape, dtype=np.int32)
    _count, labels = cv2.connectedComponents(free, connectivity=4, ltype=cv2.CV_32S)
    return np.asarray(labels, dtype=np.int32)


def seed_cell(
    occupied: np.ndarray, grid: Grid, x_m: float, y_m: float, max_snap_m: float = MAX_SNAP_M
) -> tuple[int, int] | None:
    """The free cell ``(row, col)`` a seed point ``(x_m, y_m)`` (m) stands for, or None.

    The cell containing the point when it is free; on an occupied cell, the free cell whose
    centre is nearest to that cell's centre (Euclidean, at most ``max_snap_m`` (m) away; ties
    to the lowest row, then column), searched in the square window of half side
    ``max_snap_m`` around it: at most
    ``(2 * ceil(max_snap_m / resolution) + 1) ** 2`` cells (40,401 at 1 cm and 1 m). None for a
    point off the grid or without a free cell within ``max_snap_m``.
    """
    occ = _check_occupied(occupied, grid)
    if not (math.isfinite(x_m) and math.isfinite(y_m)):
        return None
    cell = grid.cell_of(x_m, y_m)
    if cell is None:
        return None
    r, c = cell
    if not occ[r, c]:
        return cell
    reach = max(0, math.ceil(float(max_snap_m) / grid.resolution_m - 1e-9))
    r0, r1 = max(r - reach, 0), min(r + reach + 1, grid.rows)
    c0, c1 = max(c - reach, 0), min(c + reach + 1, grid.cols)
    rows, cols = np.nonzero(~occ[r0:r1, c0:c1])
    if rows.size == 0:
        return None
    d2 = (rows + (r0 - r)) ** 2 + (cols + (c0 - c)) ** 2
    ok = d2 <= (float(max_snap_m) / grid.resolution_m) ** 2 + 1e-9
    if not ok.any():
        return None
    best = int(np.flatnonzero(ok)[np.argmin(d2[ok])])  # nonzero is row-major: ties go low
    return (int(rows[best]) + r0, int(cols[best]) + c0)


def room_components(
    labels: np.ndarray,
    occupied: np.ndarray,
    grid: Grid,
    seeds_xy: Sequence[tuple[float, float]],
    max_snap_m: float = MAX_SNAP_M,
) -> tuple[int, ...]:
    """The sorted component labels (of :func:`free_components`) holding the seeds (m).

    Each seed goes through :func:`seed_cell`; unusable seeds are skipped, so the result may be
    empty.
    """
    found: set[int] = set()
    for x, y in seeds_xy:
        cell = seed_cell(occupied, grid, float(x), float(y), max_snap_m)
        if cell is not None:
            found.add(int(labels[cell]))
    return tuple(sorted(found))


def room_mask(
    occupied: np.ndarray,
    grid: Grid,
    seeds_xy: Sequence[tuple[float, float]],
    max_snap_m: float = MAX_SNAP_M,
) -> NDArray[np.bool_]:
    """The room of the seeds: bool ``grid.shape``, True on the free cells connected to them.

    Args:
        occupied: Bool (or truthy) occupancy, shape ``grid.shape`` (True: furniture or wall).
        grid: The cells ``occupied`` stands for.
        seeds_xy: Points ``(x, y)`` in the world frame, m. A seed on a free cell selects that
            cell's 4-connected free component; a seed on an occupied cell snaps to the nearest
            free cell within ``max_snap_m`` (m; a bounded window search, see
            :func:`seed_cell`); a seed off the grid, or with no free cell that close, is
            ignored.
        max_snap_m: How far an occupied seed may move, m.

    Returns:
        The union of the seeds' components. **With no usable seed, every free cell** (the
        caller knows of no room to keep to, so only the furniture is excluded).
    """
    occ = _check_occupied(occupied, grid)
    labels = free_components(occ)
    chosen = room_components(labels, occ, grid, seeds_xy, max_snap_m)
    return _mask_of(labels, occ, chosen)


def clearance_mask(cells: np.ndarray, grid: Grid, clearance_m: float) -> NDArray[np.bool_]:
    """The cells of ``cells`` whose centre lies more than ``clearance_m`` (m) from all others.

    ``cells`` (bool ``grid.shape``, e.g. a room) shrunk by a disc: a cell stays when no cell
    outside ``cells`` has its centre within ``clearance_m`` of its centre (a cell exactly at
    that distance goes, as in :func:`~spatial_designators.costmaps.morphology.dilate_disc`,
    whose complement this is, bit for bit). The grid's border is not an obstacle. One exact
    Euclidean distance transform (``cv2.DIST_MASK_PRECISE``): a few ms at 1 cm over a room,
    several times faster than dilating the outside.
    """
    import cv2

    inside = _check_occupied(cells, grid)
    radius = float(clearance_m) / grid.resolution_m
    if not math.isfinite(radius) or radius < 0.0:
        raise InvalidInputError(f"clearance_m must be finite and >= 0, got {clearance_m!r}")
    if inside.size == 0 or inside.all():
        return inside.copy()
    src = np.ascontiguousarray(inside, dtype=np.uint8)
    distance = cv2.distanceTransform(src, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return np.asarray(distance > radius + 1e-6)


def _mask_of(
    labels: np.ndarray, occupied: np.ndarray, components: tuple[int, ...]
) -> NDArray[np.bool_]:
    if not components:
        return ~occupied
    if len(components) == 1:
        return labels == components[0]
    return np.isin(labels, np.asarray(components, dtype=np.int32))


# --- the cache --------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Room:
    """One room of a floor plan on one grid (compared and hashed by identity).

    Attributes:
        grid: The grid the mask is laid out on.
        components: The labels of its free components, sorted; empty when no seed was usable
            (then the room is every free cell).
        mask: Read-only bool ``grid.shape``: True on the room's cells.
    """

    grid: Grid
    components: tuple[int, ...]
    mask: NDArray[np.bool_]


def _grid_key(grid: Grid) -> tuple[object, ...]:
    return (grid.origin_xy_m, grid.resolution_m, grid.shape)


class FloorPlan:
    """The cached furniture rasters and rooms of one world (see the module docstring).

    One raster and one labelling per environment set, grid (origin, resolution, shape) and
    obstacle height, computed on first use; one :class:`Room` per set of components, so seeds
    anywhere in the same room return the same object. Arrays handed out are read-only.
    Adding an environment makes new entries; nothing is evicted (a few MB per grid at 1 cm).

    Thread-safe: one lock guards the cache, held while a missing entry is computed (a few ms),
    so concurrent callers compute each entry once.

    Attributes:
        max_snap_m: How far a seed on furniture snaps to free floor, m (:data:`MAX_SNAP_M`).
    """

    def __init__(self, world: World, max_snap_m: float = MAX_SNAP_M) -> None:
        snap = float(max_snap_m)
        if not math.isfinite(snap) or snap < 0.0:
            raise InvalidInputError(f"max_snap_m must be finite and >= 0, got {max_snap_m!r}")
        self._world = world
        self.max_snap_m = snap
        self._lock = threading.Lock()
        self._plans: dict[tuple[object, ...], tuple[NDArray[np.bool_], NDArray[np.int32]]] = {}
        self._rooms: dict[tuple[object, ...], Room] = {}

    def _plan(
        self, grid: Grid, obstacle_top_m: float
    ) -> tuple[tuple[object, ...], NDArray[np.bool_], NDArray[np.int32]]:
        """``(key, occupied, labels)``; the caller holds the lock."""
        key = (self._world.environments, *_grid_key(grid), float(obstacle_top_m))
        plan = self._plans.get(key)
        if plan is None:
            occupied = footprint_raster(self._world, grid, obstacle_top_m)
            labels = free_components(occupied)
            occupied.flags.writeable = False
            labels.flags.writeable = False
            plan = self._plans[key] = (occupied, labels)
        return key, plan[0], plan[1]

    def occupied(self, grid: Grid, obstacle_top_m: float = OBSTACLE_TOP_M) -> NDArray[np.bool_]:
        """The furniture raster on ``grid`` (read-only bool ``grid.shape``; height band in m)."""
        with self._lock:
            return self._plan(grid, obstacle_top_m)[1]

    def is_free(
        self, grid: Grid, x_m: float, y_m: float, obstacle_top_m: float = OBSTACLE_TOP_M
    ) -> bool:
        """Whether the point ``(x_m, y_m)`` (m) lies on a free cell of ``grid``."""
        cell = grid.cell_of(x_m, y_m) if math.isfinite(x_m) and math.isfinite(y_m) else None
        return cell is not None and not bool(self.occupied(grid, obstacle_top_m)[cell])

    def room(
        self,
        grid: Grid,
        seeds_xy: Sequence[tuple[float, float]],
        obstacle_top_m: float = OBSTACLE_TOP_M,
    ) -> Room:
        """The room of the seeds (m) on ``grid``: :func:`room_mask`, cached.

        No usable seed gives the room of every free cell (``components == ()``).
        """
        with self._lock:
            key, occupied, labels = self._plan(grid, obstacle_top_m)
            chosen = room_components(labels, occupied, grid, seeds_xy, self.max_snap_m)
            room_key = (*key, chosen)
            room = self._rooms.get(room_key)
            if room is None:
                mask = _mask_of(labels, occupied, chosen)
                mask.flags.writeable = False
                room = self._rooms[room_key] = Room(grid, chosen, mask)
            return room
