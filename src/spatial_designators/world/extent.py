"""The floor-plan extent of a world: the rectangle its environments occupy, and room around it.

:func:`environment_extent_xy` is the rectangle of every environment collision box.
:func:`floor_extent_xy` grows it so a robot can stand beside the outermost furniture: on every
side not closed by a wall, the extent reaches ``floor_margin_m`` beyond the furniture. A side is
closed by a wall when boxes at least ``wall_top_m`` high (taller than the robot: it can neither
reach nor see over them) stand on that side's edge of the environment extent and cover its whole
length; nothing beyond such a side can be reached, so it keeps the small margin.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .world import World

FURNITURE_BOTTOM_TOP_M = 0.02
"""Boxes whose top is at most this high (the floor, rugs) are not furniture, m."""
WALL_TOP_M = 1.7
"""Boxes whose top is at least this high close a side of the map (a wall), m."""
EDGE_TOLERANCE_M = 0.01
"""A wall stands on a side when its outer face is within this of the side's edge, m; gaps of at
most this between the walls of one side still close it."""


def _box_bounds(world: World) -> list[tuple[np.ndarray, np.ndarray]]:
    """``(lo, hi)`` corners ``(3,)`` in the world of every environment collision box, m."""
    out = []
    for env_name in world.environments:
        env = world.environment(env_name)
        for link_name in env.links:
            for box in env.link_boxes(link_name):
                corners = box.corners()
                out.append((corners.min(axis=0), corners.max(axis=0)))
    return out


def environment_extent_xy(world: World, margin_m: float = 0.0) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` (m) of every environment collision box, grown by a margin.

    Objects and the robot are not counted (they move). A world without environments gives
    a 1 m square around the origin.
    """
    bounds = _box_bounds(world)
    if bounds:
        lo = np.min([b[0][:2] for b in bounds], axis=0)
        hi = np.max([b[1][:2] for b in bounds], axis=0)
    else:
        lo, hi = np.array([-0.5, -0.5]), np.array([0.5, 0.5])
    return (
        float(lo[0] - margin_m),
        float(lo[1] - margin_m),
        float(hi[0] + margin_m),
        float(hi[1] + margin_m),
    )


def _covered(intervals: list[tuple[float, float]], start: float, stop: float) -> bool:
    """Whether the union of ``intervals`` covers ``[start, stop]`` up to small gaps (m)."""
    reach = start
    for a, b in sorted(intervals):
        if a > reach + EDGE_TOLERANCE_M:
            return False
        reach = max(reach, b)
    return bool(reach >= stop - EDGE_TOLERANCE_M)


def walled_sides(world: World, wall_top_m: float = WALL_TOP_M) -> tuple[bool, bool, bool, bool]:
    """Whether the sides ``(xmin, ymin, xmax, ymax)`` of the environment extent are walls.

    A side is a wall when boxes whose top is at least ``wall_top_m`` (m) and whose outer face
    lies on that edge cover the side's whole length.
    """
    xmin, ymin, xmax, ymax = environment_extent_xy(world)
    tall = [(lo, hi) for lo, hi in _box_bounds(world) if hi[2] >= wall_top_m]
    tol = EDGE_TOLERANCE_M
    sides = (
        ([(lo[1], hi[1]) for lo, hi in tall if lo[0] <= xmin + tol], ymin, ymax),
        ([(lo[0], hi[0]) for lo, hi in tall if lo[1] <= ymin + tol], xmin, xmax),
        ([(lo[1], hi[1]) for lo, hi in tall if hi[0] >= xmax - tol], ymin, ymax),
        ([(lo[0], hi[0]) for lo, hi in tall if hi[1] >= ymax - tol], xmin, xmax),
    )
    a, b, c, d = (bool(i) and _covered(i, start, stop) for i, start, stop in sides)
    return a, b, c, d


def floor_extent_xy(
    world: World,
    floor_margin_m: float,
    margin_m: float = 0.1,
    wall_top_m: float = WALL_TOP_M,
) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` (m): the environments plus the floor a robot needs.

    The environment extent grown by ``margin_m``, and on every side that is not a wall
    (:func:`walled_sides`) at least ``floor_margin_m`` beyond the furniture (boxes whose top is
    above ``FURNITURE_BOTTOM_TOP_M``: not the floor). A map of walls around its furniture keeps
    its extent; a lone desk gets ``floor_margin_m`` of floor all around.
    """
    xmin, ymin, xmax, ymax = environment_extent_xy(world, margin_m)
    furniture = [(lo, hi) for lo, hi in _box_bounds(world) if hi[2] > FURNITURE_BOTTOM_TOP_M]
    if not furniture or not math.isfinite(floor_margin_m) or floor_margin_m <= margin_m:
        return xmin, ymin, xmax, ymax
    flo = np.min([b[0][:2] for b in furniture], axis=0)
    fhi = np.max([b[1][:2] for b in furniture], axis=0)
    wall_xmin, wall_ymin, wall_xmax, wall_ymax = walled_sides(world, wall_top_m)
    if not wall_xmin:
        xmin = min(xmin, float(flo[0]) - floor_margin_m)
    if not wall_ymin:
        ymin = min(ymin, float(flo[1]) - floor_margin_m)
    if not wall_xmax:
        xmax = max(xmax, float(fhi[0]) + floor_margin_m)
    if not wall_ymax:
        ymax = max(ymax, float(fhi[1]) + floor_margin_m)
    return xmin, ymin, xmax, ymax


def floor_margin_m(world: World, reach_m: float, padding_m: float) -> float:
    """How far the costmap reaches beyond the furniture on open sides, m.

    ``reach_m`` (the reach ring's outer radius, 1.0 m) plus the base's clearance: the larger
    of ``padding_m`` (the knowledge base's paddings) and the circumradius of the world robot's
    base footprint (0.472 m for the PR2: 1.47 m in all). A base standing beside furniture to
    reach anything on it then lies, body included, inside the costmap. A world without a robot
    gets ``padding_m`` only (a robot may be added after the reasoner fixed the extent).
    """
    clearance_m = padding_m
    model = world.robot
    if model is not None:
        xmin, ymin, xmax, ymax = model.footprint_xy_in_base
        radius_m = max(math.hypot(x, y) for x in (xmin, xmax) for y in (ymin, ymax))
        clearance_m = max(clearance_m, radius_m)
    return float(reach_m + clearance_m)


def costmap_frame_m(
    world: World, resolution_m: float, reach_m: float, padding_m: float
) -> tuple[tuple[float, float], tuple[float, float]]:
    """The costmap ``(width, height)`` and ``origin`` (m) on the grid of ``resolution_m``.

    :func:`floor_extent_xy` with :func:`floor_margin_m`, the origin floored and the size
    ceiled to whole cells.
    """
    xmin, ymin, xmax, ymax = floor_extent_xy(
        world, floor_margin_m=floor_margin_m(world, reach_m, padding_m), margin_m=0.1
    )
    ox = math.floor(xmin / resolution_m) * resolution_m
    oy = math.floor(ymin / resolution_m) * resolution_m
    width = math.ceil((xmax - ox) / resolution_m) * resolution_m
    height = math.ceil((ymax - oy) / resolution_m) * resolution_m
    return (width, height), (ox, oy)
