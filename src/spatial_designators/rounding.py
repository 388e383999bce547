"""Rounding of the numbers the library writes as JSON (report.json, ``--json`` output).

Poses are computed in float64 and carry round-off (``1.3149999999999995``, ``6.1e-17``) that
means nothing at a robot's scale. Written numbers are rounded to a resolution that keeps every
figure exact for its use and readable:

* lengths (positions, sizes, distances): 0.1 mm (:data:`LENGTH_DECIMALS` = 4 decimals of m);
* angles: 1e-6 rad (:data:`ANGLE_DECIMALS`); quaternion components and joint values (m or
  rad) to the same 6 decimals;
* durations: 1 microsecond (s to 6 decimals, ms to 3).

Negative zeros become 0.0. The in-memory results keep full precision: only their JSON forms
round. So a written yaw near +-pi may read +-3.141593 (1e-7 outside [-pi, pi]) and a written
quaternion's norm may differ from 1 by about 1e-6: normalise before using one as exact.
"""

from __future__ import annotations

from collections.abc import Iterable

#: Decimals of a length in metres: 0.1 mm.
LENGTH_DECIMALS = 4
#: Decimals of an angle in radians, a quaternion component or a joint value.
ANGLE_DECIMALS = 6
#: Decimals of a duration in seconds (1 microsecond); milliseconds keep 3.
SECONDS_DECIMALS = 6
MS_DECIMALS = 3


def _round(value: float, decimals: int) -> float:
    return round(float(value), decimals) + 0.0  # + 0.0 turns -0.0 into 0.0


def metres(value: float) -> float:
    """A length in metres rounded to 0.1 mm."""
    return _round(value, LENGTH_DECIMALS)


def radians(value: float) -> float:
    """An angle in radians (or a unitless component, a joint value) rounded to 1e-6."""
    return _round(value, ANGLE_DECIMALS)


def square_metres(value: float) -> float:
    """An area in m^2 rounded to 1e-8 m^2 (0.1 mm x 0.1 mm)."""
    return _round(value, 2 * LENGTH_DECIMALS)


def seconds(value: float) -> float:
    """A duration in seconds rounded to 1 microsecond."""
    return _round(value, SECONDS_DECIMALS)


def ms(value: float) -> float:
    """A duration in milliseconds rounded to 1 microsecond."""
    return _round(value, MS_DECIMALS)


def lengths(values: Iterable[float]) -> list[float]:
    """Each length rounded to 0.1 mm."""
    return [metres(v) for v in values]


def quaternion(values: Iterable[float]) -> list[float]:
    """Quaternion components ``(x, y, z, w)`` rounded to 1e-6."""
    return [radians(v) for v in values]


def base_pose(base: Iterable[float]) -> list[float]:
    """A base pose ``(x, y, yaw)``: metres to 0.1 mm, the yaw to 1e-6 rad."""
    x, y, yaw = base
    return [metres(x), metres(y), radians(yaw)]
