"""A schematic top view of a world, drawn with opencv over a costmap grid's extent.

Furniture (environment collision boxes above the floor) is grey, support surfaces are light
wood with an outline. Household objects are drawn by type, each in its own colour and shape
(:data:`STYLES`, one table): a plate a filled disc, a cup or mug a small ring, a bowl a wide
ring, a fork a thin bar with a forked end (tines), a knife a thin bar with a blade wedge, a
spoon a bar with an oval bowl; any other type ("clutter") is the grey outline of its oriented
footprint. The robot's base footprint is a green outline with a line for its heading (the
rectangle around the base's collision shapes,
:attr:`~.robot.RobotModel.footprint_xy_in_base`). Cutlery is drawn along the longer side of its
footprint, the tines, blade and bowl at the end towards the object's +x (or +y) axis. +x points
right and +y up, matching :func:`spatial_designators.costmaps.render_png`'s backgrounds.
:func:`draw_swatch` draws a style's symbol small, for legends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..costmaps import Grid
    from .world import World

Colour = tuple[int, int, int]

_FLOOR = (235, 235, 235)
_FURNITURE = (150, 150, 150)
_SURFACE = (170, 205, 230)
_SURFACE_EDGE = (60, 90, 120)
_ROBOT = (60, 160, 60)


@dataclass(frozen=True)
class ObjectStyle:
    """How one kind of object is drawn: its legend name, BGR colour and shape.

    ``shape`` is one of ``"disc"``, ``"ring"``, ``"bowl"``, ``"fork"``, ``"knife"``,
    ``"spoon"``, ``"outline"`` (an object's footprint) and ``"robot"`` (a footprint and a
    heading tick).
    """

    label: str
    colour: Colour
    shape: str


#: Object type -> style; a type not listed is drawn as :data:`CLUTTER`.
STYLES: dict[str, ObjectStyle] = {
    "plate": ObjectStyle("plate", (200, 110, 30), "disc"),
    "cup": ObjectStyle("cup", (40, 40, 210), "ring"),
    "mug": ObjectStyle("mug", (40, 40, 210), "ring"),
    "bowl": ObjectStyle("bowl", (150, 150, 0), "bowl"),
    "fork": ObjectStyle("fork", (170, 30, 170), "fork"),
    "knife": ObjectStyle("knife", (0, 120, 230), "knife"),
    "spoon": ObjectStyle("spoon", (90, 50, 120), "spoon"),
}
#: Every other object type: a grey outline of its footprint.
CLUTTER = ObjectStyle("clutter", (90, 90, 90), "outline")
#: The robot's base footprint and heading.
ROBOT = ObjectStyle("robot footprint", _ROBOT, "robot")


def style_of(type_name: str) -> ObjectStyle:
    """The style of an object type (:data:`CLUTTER` for a type without its own)."""
    return STYLES.get(type_name, CLUTTER)


def _draw_symbol(
    image: np.ndarray,
    style: ObjectStyle,
    centre: np.ndarray,
    axis: np.ndarray,
    half_long: float,
    half_short: float,
) -> None:
    """Draw ``style``'s shape centred at ``centre`` (pixels) along the unit ``axis`` (pixels).

    ``half_long`` and ``half_short`` are the half sizes along and across the axis (pixels).
    """
    import cv2

    colour = style.colour
    across = np.array([-axis[1], axis[0]])

    def pts(*st: tuple[float, float]) -> np.ndarray:
        return np.round(
            np.array([centre + s * half_long * axis + t * half_short * across for s, t in st])
        ).astype(np.int32)

    c = (round(float(centre[0])), round(float(centre[1])))
    radius = max(1, round(half_long))
    w = max(half_short, 1.0)
    if style.shape == "disc":
        cv2.circle(image, c, radius, colour, -1, cv2.LINE_AA)
        cv2.circle(image, c, radius, (40, 40, 40), 1, cv2.LINE_AA)
    elif style.shape == "ring":
        cv2.circle(image, c, radius, colour, max(2, round(radius / 3)), cv2.LINE_AA)
    elif style.shape == "bowl":
        cv2.circle(image, c, radius, (225, 225, 180), -1, cv2.LINE_AA)
        cv2.circle(image, c, radius, colour, max(2, round(radius / 5)), cv2.LINE_AA)
    elif style.shape in ("fork", "knife", "spoon"):
        thin = max(0.35, 0.6 / w)  # the handle: at least about a pixel wide
        handle_end = {"fork": 0.25, "knife": -0.1, "spoon": 0.3}[style.shape]
        cv2.fillConvexPoly(
            image, pts((-1.0, -thin), (handle_end, -thin), (handle_end, thin), (-1.0, thin)), colour
        )
        if style.shape == "fork":
            cv2.fillConvexPoly(image, pts((0.2, -1.0), (0.4, -1.0), (0.4, 1.0), (0.2, 1.0)), colour)
            for t in (-0.8, 0.0, 0.8) if half_short >= 3.0 else (-0.8, 0.8):
                a, b = pts((0.4, t), (1.0, t))
                cv2.line(image, (int(a[0]), int(a[1])), (int(b[0]), int(b[1])), colour, 1)
        elif style.shape == "knife":
            cv2.fillConvexPoly(image, pts((-0.1, -1.0), (-0.1, 1.0), (1.0, -1.0)), colour)
        else:
            angle = math.degrees(math.atan2(float(axis[1]), float(axis[0])))
            bowl = centre + 0.65 * half_long * axis
            cv2.ellipse(
                image,
                (round(float(bowl[0])), round(float(bowl[1]))),
                (max(1, round(0.35 * half_long)), max(1, round(w))),
                angle,
                0.0,
                360.0,
                colour,
                -1,
            )
    else:  # an outline: clutter, the robot
        corners = pts((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0))
        cv2.polylines(image, [corners], True, colour, 2)
        if style.shape == "robot":
            a, b = pts((0.0, 0.0), (1.0, 0.0))
            cv2.line(image, (int(a[0]), int(a[1])), (int(b[0]), int(b[1])), colour, 2)


def draw_swatch(image: np.ndarray, style: ObjectStyle, centre: tuple[int, int], size: int) -> None:
    """Draw ``style``'s symbol about ``size`` pixels long centred at ``centre`` (for legends)."""
    half = size / 2.0
    short = half / 2.0 if style.shape in ("outline", "robot") else half / 4.0
    if style.shape in ("disc", "ring", "bowl"):
        half = short = min(half, 7.0)
    _draw_symbol(image, style, np.array(centre, dtype=float), np.array([1.0, 0.0]), half, short)


def top_view(
    world: World, grid: Grid, pixels_per_cell: float = 1.0, *, objects: bool = True
) -> np.ndarray:
    """Draw ``world`` over ``grid``'s extent; return an ``(H, W, 3)`` uint8 BGR image.

    Args:
        world: The world to draw (not changed).
        grid: The extent: H = rows * pixels_per_cell, W = cols * pixels_per_cell.
        pixels_per_cell: Image pixels per grid cell (> 0).
        objects: Draw the household objects and the robot (else only the furniture and the
            surfaces; :func:`draw_objects` adds them later, e.g. over a costmap).
    """
    import cv2

    rows, cols = grid.shape
    height, width = max(1, round(rows * pixels_per_cell)), max(1, round(cols * pixels_per_cell))
    image = np.empty((height, width, 3), dtype=np.uint8)
    image[:] = _FLOOR
    to_pixels = _Mapping(grid, pixels_per_cell, height)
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
    if objects:
        draw_objects(image, world, grid, pixels_per_cell)
    return image


class _Mapping:
    """World x-y (m) to image pixels of a top view of ``grid`` (+y up)."""

    def __init__(self, grid: Grid, pixels_per_cell: float, height: int) -> None:
        self.ox, self.oy = grid.origin_xy_m
        self.px_per_m = pixels_per_cell / grid.resolution_m
        self.height = height

    def exact(self, points_xy: np.ndarray) -> np.ndarray:
        u = (points_xy[:, 0] - self.ox) * self.px_per_m
        v = self.height - (points_xy[:, 1] - self.oy) * self.px_per_m
        return np.stack([u, v], axis=1)

    def __call__(self, points_xy: np.ndarray) -> np.ndarray:
        return np.round(self.exact(points_xy)).astype(np.int32)


def draw_objects(
    image: np.ndarray, world: World, grid: Grid, pixels_per_cell: float = 1.0
) -> list[ObjectStyle]:
    """Draw the objects by type and the robot into ``image`` (a :func:`top_view` of ``grid``).

    Returns:
        The styles of what is shown: objects whose centre is inside the image, the robot if a
        corner of its footprint is (each style once, in :data:`STYLES` order, then clutter and
        the robot).
    """
    import cv2

    to_pixels = _Mapping(grid, pixels_per_cell, image.shape[0])
    px_per_m = to_pixels.px_per_m
    drawn: set[ObjectStyle] = set()
    for name in world.object_names:
        style = style_of(world.object_type(name))
        box = world.object(name).box_in_world
        hx, hy, _ = (float(v) for v in box.half_extents_m)
        rot = box.center.matrix()[:3, :3]
        along_x = hx >= hy or style.shape == "outline"  # an outline is the box as it is
        direction = rot[:2, 0] if along_x else rot[:2, 1]
        norm = float(np.hypot(direction[0], direction[1]))
        # image rows grow downwards: the world direction (dx, dy) is (dx, -dy) in pixels
        axis = (
            np.array([direction[0], -direction[1]]) / norm if norm > 1e-9 else np.array([1.0, 0.0])
        )
        centre = to_pixels.exact(np.array([box.center.position[:2]]))[0]
        long_m, short_m = (hx, hy) if style.shape == "outline" else (max(hx, hy), min(hx, hy))
        _draw_symbol(image, style, centre, axis, long_m * px_per_m, short_m * px_per_m)
        if _inside(image, centre[None, :]):
            drawn.add(style)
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
        if _inside(image, to_pixels.exact(outline)):
            drawn.add(ROBOT)
    order = [*dict.fromkeys(STYLES.values()), CLUTTER, ROBOT]
    return [st for st in order if st in drawn]


def _inside(image: np.ndarray, points_px: np.ndarray) -> bool:
    """Whether any of the pixel positions ``(u, v)`` lies inside ``image``."""
    height, width = image.shape[:2]
    u, v = points_px[:, 0], points_px[:, 1]
    return bool(((u >= 0) & (u < width) & (v >= 0) & (v < height)).any())
