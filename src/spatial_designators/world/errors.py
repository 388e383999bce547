"""Errors of the projection world (each a :class:`spatial_designators.errors.WorldError`)."""

from __future__ import annotations

from ..errors import WorldError


class DuplicateNameError(WorldError):
    """A name is already taken in the world.

    Attributes:
        kind: What sort of name, e.g. ``"object"`` or ``"environment"``.
        name: The name that is taken.
    """

    def __init__(self, kind: str, name: str) -> None:
        self.kind = kind
        self.name = name
        super().__init__(f"{kind} '{name}' already exists in the world")


class WorldClosedError(WorldError):
    """An operation was attempted on a world after :meth:`World.close`."""


class StaleSnapshotError(WorldError):
    """A snapshot cannot be restored: it belongs to another world or its bodies are gone."""
