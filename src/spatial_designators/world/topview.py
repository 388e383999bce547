"""A schematic top view of a world, drawn with opencv over a costmap grid's extent.

Furniture (environment collision boxes above the floor) is grey, support surfaces are light
wood with an outline, household objects dark blue (their oriented footprints; discs for round
ones), the robot's base footprint a green outline with a line for its heading (the rectangle
around the base's collision shapes, :attr:`~.robot.RobotModel.footprint_xy_in_base`). +x points
right and +y up, matching :func:`spatial_designators.costmaps.render_png`'s backgrounds.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..costmaps import Grid
    from .world import World

_FLOOR = (235, 235, 235)
_FURNITURE = (150, 150, 150)
_SURFACE = (170, 205, 230)
_SURFACE_EDGE = (60, 90, 120)
_OBJECT = (140, 60, 20)
_ROBOT = (60, 160, 60)


def top_view(world: World, grid: Grid, pixels_per_cell: float = 1.0) -> np.ndarray:
    """Draw ``world`` over ``grid``'s extent; return an ``(H, W, 3)`` uint8 BGR image.

    Args:
        world: The world to draw (not changed).
        grid: The extent: H = rows * pixels_per_cell, W = cols * pixels_per_cell.
        pixels_per_cell: Image pixels per grid cell (> 0).
    """
    import cv2

    rows, cols = grid.shape
    height, width = max(1, round(rows * pixels_per_cell)), max(1, round(cols * pixels_per_cell))
    image = np.empty((height, width, 3), dtype=np.uint8)
    image[:] = _FLOOR
    ox, oy = grid.origin_xy_m
    px_per_m = pixels_per_cell / grid.resolution_m

    def to_pixels(points_xy: np.ndarray) -> np.ndarray:
        u = (points_xy[:, 0] - ox) * px_per_m
        v = height - (points_xy[:, 1] - oy) * px_per_m
        return np.round(np.stack([u, v], axis=1)).astype(np.int32)

    for env_name in world.environments:
        env = world.environment(env_name)
        for link_name in env.links:
            for box in env.link_boxes(link_name):
                corners = box.corners()
                if corners[:, 2].max() < 0.05:  # the floor
                    continue
                hull = cv2.convexHull(to_pixels(corners[:, :2]))
                cv2.fillConvexPoly(image, hull, _FURNITURE)
    for surface in world.surfaces.values():  # the real region: a disc, an L, holes
        outlines = [to_pixels(np.asarray(r, dtype=float)) for r in surface.region.exteriors_xy()]
        holes = [to_pixels(np.asarray(r, dtype=float)) for r in surface.region.holes_xy()]
        cv2.fillPoly(image, outlines, _SURFACE)
        if holes:
            cv2.fillPoly(image, holes, _FURNITURE)
        cv2.polylines(image, outlines + holes, True, _SURFACE_EDGE, 1)
    for name in world.object_names:
        box = world.object(name).box_in_world
        hx, hy, _ = box.half_extents_m
        if abs(hx - hy) <= 0.05 * max(hx, hy):  # round footprint (plate, cup, bowl): a disc
            centre = to_pixels(np.array([box.center.position[:2]]))[0]
            cv2.circle(
                image, tuple(int(v) for v in centre), max(1, round(hx * px_per_m)), _OBJECT, -1
            )
            continue
        corners = box.corners()
        cv2.fillConvexPoly(image, cv2.convexHull(to_pixels(corners[:, :2])), _OBJECT)
    robot = world.robot
    if robot is not None:
        x, y, yaw = world.robot_base
        c, s = math.cos(yaw), math.sin(yaw)
        xmin, ymin, xmax, ymax = robot.footprint_xy_in_base
        outline = np.array(
            [
                [x + c * a - s * b, y + s * a + c * b]
                for a, b in ((xmax, ymax), (xmin, ymax), (xmin, ymin), (xmax, ymin))
            ]
        )
        cv2.polylines(image, [to_pixels(outline)], True, _ROBOT, 2)
        tip = to_pixels(np.array([[x, y], [x + c * xmax, y + s * xmax]]))
        cv2.line(image, tuple(tip[0]), tuple(tip[1]), _ROBOT, 2)
    return image
