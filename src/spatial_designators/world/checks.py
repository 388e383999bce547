"""Checks of the world's numeric and name inputs: typed errors, never a pybullet crash."""

from __future__ import annotations

import math
from typing import Any

from ..errors import InvalidInputError


def finite(value: Any, what: str) -> float:
    """Return ``value`` (anything a caller passed) as a finite float.

    Raises:
        InvalidInputError: not a number (also too large for a float), NaN or infinite; the
            message names ``what``.
    """
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError) as e:
        raise InvalidInputError(f"{what} must be a number, got {value!r}") from e
    if not math.isfinite(v):
        raise InvalidInputError(f"{what} must be finite, got {value!r}")
    return v


def check_name(name: object, kind: str) -> str:
    """Return ``name`` if it is a non-empty string.

    Raises:
        InvalidInputError: naming ``kind`` (e.g. ``"object"``).
    """
    if not isinstance(name, str) or not name:
        raise InvalidInputError(f"{kind} name must be a non-empty string, got {name!r}")
    return name
