"""The built-in relations, in the order :func:`~.describe.describe` lists them."""

from __future__ import annotations

from .contract import Relation
from .rules_alignment import AlignedWith, Facing
from .rules_between import Between
from .rules_containment import In
from .rules_directional import Behind, InFrontOf, LeftOf, RightOf
from .rules_distance import FarFrom, Near
from .rules_proximity import AwayFrom, NextTo
from .rules_stacking import OnObject

BUILTIN_KEYS = (
    "left-of",
    "right-of",
    "in-front-of",
    "behind",
    "near",
    "far-from",
    "next-to",
    "away-from",
    "between",
    "aligned-with",
    "facing",
    "on",
    "in",
)
"""The keys of :func:`default_relations`."""


def default_relations() -> list[Relation]:
    """New instances of the built-in relations."""
    return [
        LeftOf(),
        RightOf(),
        InFrontOf(),
        Behind(),
        Near(),
        FarFrom(),
        NextTo(),
        AwayFrom(),
        Between(),
        AlignedWith(),
        Facing(),
        OnObject(),
        In(),
    ]
