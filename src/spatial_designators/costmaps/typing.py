"""Type aliases, option sets and callable protocols of the costmap layer."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Literal, TypeAlias

from ..pose import Quaternion

Bounds: TypeAlias = tuple[float, float, float, float]
"""A world rectangle ``(xmin, ymin, xmax, ymax)`` in metres; entries may be infinite."""

Axis: TypeAlias = Literal["x", "y"]
"""A world axis."""

Comparison: TypeAlias = Literal["<", ">", "<=", ">="]
"""A comparison of a coordinate against a bound: ``coordinate <op> bound``."""

HeightGenerator: TypeAlias = Callable[[float, float], Sequence[float]]
"""``h(x_m, y_m) -> candidate heights z (m)`` of a costmap cell centre."""

OrientationGenerator: TypeAlias = Callable[[float, float, list[Quaternion]], list[Quaternion]]
"""``o(x_m, y_m, previous) -> orientations``: quaternions ``(x, y, z, w)``; ``previous`` is the
result of the generators that ran before (empty for the first)."""

DirectionFunction: TypeAlias = Callable[[float, float], float]
"""``d(x_m, y_m) -> yaw`` (radians) a pose at that point should face."""
