"""The error of a costmap built around a point that lies off the costmap's grid."""

from __future__ import annotations

from collections.abc import Sequence

from ..errors import InvalidInputError
from .grid import Grid


class OutsideCostmapError(InvalidInputError):
    """A point a designator's costmap is centred on lies outside the costmap's extent.

    The point is a relation's reference or a robot's target; nothing the designator asks for
    can be on the map.

    Bad input relative to the map (exit 2 on the command line): no other candidate, sampler
    or retry can help; the object must be moved onto the map or the map made larger.

    Attributes:
        what: What the point is, e.g. ``"reference"`` or ``"robot target"``.
        name: The object's name, or the point as text for a pose.
        point_xy_m: The point, m (world frame).
        extent_xy_m: The grid's ``(xmin, ymin, xmax, ymax)``, m.
    """

    def __init__(
        self,
        what: str,
        name: str,
        point_xy_m: Sequence[float],
        extent_xy_m: Sequence[float],
    ) -> None:
        self.what = what
        self.name = name
        self.point_xy_m = (float(point_xy_m[0]), float(point_xy_m[1]))
        self.extent_xy_m = tuple(float(v) for v in extent_xy_m)
        x, y = self.point_xy_m
        xmin, ymin, xmax, ymax = self.extent_xy_m
        super().__init__(
            f"{what} '{name}' at ({x:.2f}, {y:.2f}) m lies outside the costmap extent "
            f"x [{xmin:.2f}, {xmax:.2f}] m, y [{ymin:.2f}, {ymax:.2f}] m (the floor plan the "
            "costmaps cover); move it onto the map"
        )


def require_inside(grid: Grid, point_xy_m: Sequence[float], what: str, name: str) -> None:
    """Raise :class:`OutsideCostmapError` unless ``point_xy_m`` (m) lies in ``grid``'s extent.

    The extent's borders count as inside.
    """
    x, y = float(point_xy_m[0]), float(point_xy_m[1])
    xmin, ymin, xmax, ymax = grid.extent
    if not (xmin <= x <= xmax and ymin <= y <= ymax):
        raise OutsideCostmapError(what, name, (x, y), grid.extent)
