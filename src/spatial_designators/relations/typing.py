"""Type aliases and option sets of the spatial-relation geometry."""

from __future__ import annotations

from typing import Literal, TypeAlias

from ..costmaps.typing import Axis as Axis

Edge: TypeAlias = Literal["front", "back", "left", "right"]
"""An edge of a support rectangle, named in the support frame (x towards its back, y left)."""

EDGES: tuple[Edge, ...] = ("front", "back", "left", "right")
"""The valid edges."""

DirectionalRelation: TypeAlias = Literal["left-of", "right-of", "behind", "in-front-of"]
"""A relation whose costmap is a directional field (reference 5.2, 5.3)."""

DIRECTIONAL_RELATIONS: tuple[DirectionalRelation, ...] = (
    "left-of",
    "right-of",
    "behind",
    "in-front-of",
)
"""The valid directional relations."""

Predicate: TypeAlias = Literal[">", "<"]
"""The half-plane of a directional field: ``coordinate <predicate> 0``."""

PREDICATES: tuple[Predicate, ...] = (">", "<")
"""The valid predicates."""

AXES: tuple[Axis, ...] = ("x", "y")
"""The valid axes."""
