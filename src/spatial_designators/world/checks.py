"""Checks of the world's numeric and name inputs: typed errors, never a pybullet crash."""

from __future__ import annotations

from ..errors import InvalidInputError


def check_name(name: object, kind: str) -> str:
    """Return ``name`` if it is a non-empty string.

    Raises:
        InvalidInputError: naming ``kind`` (e.g. ``"object"``).
    """
    if not isinstance(name, str) or not name:
        raise InvalidInputError(f"{kind} name must be a non-empty string, got {name!r}")
    return name
