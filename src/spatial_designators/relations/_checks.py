"""Input checks shared by the relation geometry modules (typed errors, never ``assert``)."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from ..errors import InvalidInputError, UnknownNameError


def finite(value: Any, what: str) -> float:
    """``value`` (anything ``float()`` takes) as a finite float, else :class:`InvalidInputError`."""
    try:
        f = float(value)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{what} must be a finite number, got {value!r}") from e
    if isinstance(value, bool) or not math.isfinite(f):
        raise InvalidInputError(f"{what} must be a finite number, got {value!r}")
    return f


def non_negative(value: object, what: str) -> float:
    """``value`` as a finite float >= 0."""
    f = finite(value, what)
    if f < 0.0:
        raise InvalidInputError(f"{what} must be >= 0, got {value!r}")
    return f


def positive(value: object, what: str) -> float:
    """``value`` as a finite float > 0."""
    f = finite(value, what)
    if f <= 0.0:
        raise InvalidInputError(f"{what} must be > 0, got {value!r}")
    return f


def xy(point: object, what: str) -> tuple[float, float]:
    """Return the x and y (m) of a 2- or 3-number point (a z is ignored)."""
    try:
        a = np.asarray(point, dtype=float).ravel()
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{what} must be 2 (or 3) finite numbers, got {point!r}") from e
    if a.size not in (2, 3) or not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{what} must be 2 (or 3) finite numbers, got {point!r}")
    return (float(a[0]), float(a[1]))


def size_xy(size: object, what: str) -> tuple[float, float]:
    """Two positive extents ``(x, y)`` (m); a third number (z) is ignored."""
    sx, sy = xy(size, what)
    if sx <= 0.0 or sy <= 0.0:
        raise InvalidInputError(f"{what} must be positive extents, got {size!r}")
    return (sx, sy)


def choice(value: object, valid: Iterable[str], kind: str) -> str:
    """``value`` if it is one of ``valid``, else :class:`UnknownNameError` listing them."""
    valid = tuple(valid)
    if isinstance(value, str) and value in valid:
        return value
    raise UnknownNameError(kind, value, valid)
