"""Validators of placement designators (cram-reference 9.2, 9.3).

* ``relation-threshold`` (priority 5): with ``(for OBJ)`` whose type has a relation threshold
  in the knowledge base (plate, fork, knife, mug 0.8; bowl 0.9), the merged costmap's value at
  the pose divided by its maximum must exceed it (the thesis rule: the merged map, not the
  directional field alone). Without ``for``, a threshold or a costmap: unknown.
* ``collision`` (priority 6): with ``(for OBJ)`` of a known type, the object placed at the pose
  must not penetrate any other household object (contacts with the environment and the robot
  are ignored: the support is the environment). The world is left exactly as it was.

The costmap validator (priority 20) is the resolver's own.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..designators import Verdict
from ..errors import InvalidDistributionError
from ..pose import Pose
from .context import RelationContext

if TYPE_CHECKING:
    from ..designators import Designator, Resolver

RELATION_THRESHOLD_PRIORITY = 5
COLLISION_PRIORITY = 6


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the relation-threshold and collision validators."""

    def relation_threshold(designator: Designator, candidate: Any) -> Verdict:
        if not isinstance(candidate, Pose) or designator.get("for") is None:
            return Verdict.UNKNOWN
        placed = ctx.placed(designator)
        threshold = placed.type_info.relation_threshold if placed.type_info else None
        cm = resolver.costmaps.costmap(designator)
        if threshold is None or cm is None:
            return Verdict.UNKNOWN
        try:
            ratio = cm.value(candidate.x, candidate.y) / cm.max_value
        except InvalidDistributionError:
            return Verdict.UNKNOWN
        return Verdict.ACCEPT if ratio > threshold else Verdict.REJECT

    def collision(designator: Designator, candidate: Any) -> Verdict:
        if not isinstance(candidate, Pose) or designator.get("for") is None:
            return Verdict.UNKNOWN
        placed = ctx.placed(designator)
        if placed.type is None or placed.type not in ctx.world.object_types.names:
            return Verdict.UNKNOWN
        if placed.in_world:
            report = ctx.world.contacts(placed.name, candidate)
        else:
            report = ctx.world.probe_contacts(placed.type, candidate)
        return Verdict.REJECT if report.collides("object") else Verdict.ACCEPT

    resolver.register_validator(
        "relation-threshold", relation_threshold, priority=RELATION_THRESHOLD_PRIORITY
    )
    resolver.register_validator("collision", collision, priority=COLLISION_PRIORITY)
