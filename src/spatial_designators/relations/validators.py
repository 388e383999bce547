"""Validators of placement designators (cram-reference 9.2, 9.3).

* ``relation-threshold`` (priority 5): with ``(for OBJ)`` whose type has a relation threshold
  in the knowledge base (plate, fork, knife, mug 0.8; bowl 0.9), the merged costmap's value at
  the pose divided by its maximum must exceed it (the thesis rule: the merged map, not the
  directional field alone). The value is read where the placed object's bounding-box centre
  goes, since relations measure objects from there: for an object whose frame is off its
  centre (a mug, a scanned mesh) the functions are evaluated exactly at that point, as no cell
  centre lies there. Without ``for``, a threshold or a costmap: unknown.
* ``relations-hold`` (priority 6.2, after ``collision``): every relation of the designator
  holds for the placed object at the pose (:meth:`~.contract.Relation.holds`, the definition
  ``describe`` uses): a pose the merged costmap accepts but that lies outside a directional
  relation's cone, or beyond ``near``'s outer radius, is rejected with the relation named.
* ``support`` (priority 6.5, after ``collision``, which rejects most candidates for less):
  a pose on a surface (its ``(on S)``, else the first relation reference's support) keeps the
  placed object's footprint, at the pose's yaw, inside the surface's region, and rests flat on
  that surface (:mod:`.support_check`: not on a sink insert, not over a hole); rejections say
  why in the diagnostics. Unknown on the floor.
* ``collision`` (priority 6): with ``(for OBJ)`` of a known type, the object placed at the pose
  must not penetrate any other household object, nor the environment by more than 1 cm
  (resting on the support touches it; the robot is ignored). The world is left exactly as it
  was.

The costmap validator (priority 20) is the resolver's own.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps.product import evaluation_order
from ..designators import Rejected, Verdict
from ..errors import InvalidDistributionError, NoCandidatesError
from ..pose import Pose
from .context import RelationContext
from .contract import Subject, subject_at
from .footprint import placed_footprint
from .support_check import FLAT_TOLERANCE_M, footprint_inside, ground_under, probe_points

if TYPE_CHECKING:
    from ..costmaps import CostFunction, LocationCostmap
    from ..designators import Designator, Resolver

#: Overlap with the environment (m) beyond which a placement is inside furniture. Real maps'
#: mesh hulls stand a few millimetres above their surface boxes, so resting objects overlap
#: them slightly.
ENVIRONMENT_DEPTH_M = 0.01
#: Overlap with another object (m) beyond which a probe collides: pybullet's 1 mm collision
#: margin on the probe's hull, plus 0.5 mm of round-off.
PROBE_OBJECT_DEPTH_M = 0.0015
RELATION_THRESHOLD_PRIORITY = 5
#: After the collision check, which rejects most candidates for less.
RELATIONS_HOLD_PRIORITY = 6.2
COLLISION_PRIORITY = 6
#: After the collision check: that one rejects most candidates and costs half as much.
SUPPORT_PRIORITY = 6.5


def _ordered(cm: LocationCostmap) -> tuple[CostFunction, ...]:
    return tuple(evaluation_order(cm.functions))


def _product_at(cm: LocationCostmap, x_m: float, y_m: float) -> float:
    """The (unnormalised) product of the costmap's functions at one point."""
    value = 1.0
    xs, ys = np.array([x_m]), np.array([y_m])
    # the order is fixed with the costmap: sorted once, not for every candidate
    for fn in cm.derived("relations/evaluation-order", _ordered):
        v = fn.values(xs, ys)
        value *= float(np.broadcast_to(v, (1,))[0])
        if value == 0.0:
            break
    return value


def exact_ratio(cm: LocationCostmap, x_m: float, y_m: float) -> float:
    """Value / max of the merged costmap at a point off the cell centres (0 when it vanishes)."""

    def peak(c: LocationCostmap) -> float:
        row, col = np.unravel_index(int(np.argmax(c.window_matrix)), c.window.shape)
        return _product_at(c, float(c.window.xs[col]), float(c.window.ys[row]))

    top = cm.derived("relations/peak-product", peak)
    return _product_at(cm, x_m, y_m) / top if top > 0.0 else 0.0


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the relation-threshold and collision validators."""

    def relation_threshold(designator: Designator, candidate: Any) -> Verdict | Rejected:
        if not isinstance(candidate, Pose) or designator.get("for") is None:
            return Verdict.UNKNOWN
        placed = ctx.placed(designator)
        threshold = placed.type_info.relation_threshold if placed.type_info else None
        try:
            cm = resolver.costmaps.costmap(designator)
        except NoCandidatesError:  # no pose satisfies the relations (a surface too small)
            return Verdict.REJECT
        if threshold is None or cm is None:
            return Verdict.UNKNOWN
        try:
            x, y = ctx.centre_at(placed, candidate)
            if (x, y) == (candidate.x, candidate.y):
                ratio = cm.value(x, y) / cm.max_value
            else:
                ratio = exact_ratio(cm, x, y)
        except InvalidDistributionError:
            return Verdict.UNKNOWN
        if ratio > threshold:
            return Verdict.ACCEPT
        return Rejected(f"merged costmap value / max at or below {threshold:g}")

    def collision(designator: Designator, candidate: Any) -> Verdict | Rejected:
        if not isinstance(candidate, Pose) or designator.get("for") is None:
            return Verdict.UNKNOWN
        placed = ctx.placed(designator)
        if placed.type is None or not ctx.has_geometry(placed):
            return Verdict.UNKNOWN
        if placed.in_world and placed.name is not None:
            report = ctx.world.contacts(placed.name, candidate)
            hits = report.collides("object")
        else:
            # a probe is the type's convex hull, which pybullet inflates by its 1 mm margin: an
            # object resting exactly on another (a mug on a plate) reads 1 mm deep
            report = ctx.world.probe_contacts(placed.type, candidate)
            hits = any(c.distance_m < -PROBE_OBJECT_DEPTH_M for c in report.objects)
        if hits:
            return Rejected("collides with an object")
        # inside furniture (deeper than semantic-map hulls stick out over their surfaces)
        deep = [c for c in report.environment if c.distance_m < -ENVIRONMENT_DEPTH_M]
        if deep:
            return Rejected(f"more than {1000 * ENVIRONMENT_DEPTH_M:.0f} mm into {deep[0].link}")
        return Verdict.ACCEPT

    def support(designator: Designator, candidate: Any) -> Verdict | Rejected:
        if not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        surface = ctx.support_of(designator)
        if surface is None:
            return Verdict.UNKNOWN
        placed = ctx.placed(designator)
        shape = placed_footprint(ctx, placed)
        yaw = candidate.yaw
        if not footprint_inside(surface, shape, candidate.x, candidate.y, yaw):
            return Rejected(f"footprint leaves {surface.name}")
        if placed.type is None or not ctx.has_geometry(placed):
            return Verdict.UNKNOWN
        ground = ground_under(ctx, surface, probe_points(shape, candidate.x, candidate.y, yaw))
        if ground.reason is not None:
            return Rejected(ground.reason)
        gap = ctx.bottom_z(placed, candidate) - ground.top_z_m
        if abs(gap) > FLAT_TOLERANCE_M:  # e.g. heights from another yaw's footprint
            return Rejected(f"rests more than {1000 * FLAT_TOLERANCE_M:.0f} mm off the ground")
        return Verdict.UNKNOWN

    def relations_hold(designator: Designator, candidate: Any) -> Verdict | Rejected:
        if not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        subject: Subject | None = None
        for key, value in designator.properties:
            relation = ctx.relations.for_value(ctx, key, value)
            if relation is None:
                continue
            if subject is None:
                subject = subject_at(ctx, designator, candidate)
            refs = relation.references(value)
            score = relation.score(ctx, refs, subject)
            if score < relation.threshold(ctx) - 1e-12:
                return Rejected(f"({key} {' '.join(map(str, refs))}) does not hold")
        return Verdict.UNKNOWN

    resolver.register_validator(
        "relation-threshold", relation_threshold, priority=RELATION_THRESHOLD_PRIORITY
    )
    resolver.register_validator("relations-hold", relations_hold, priority=RELATIONS_HOLD_PRIORITY)
    resolver.register_validator("support", support, priority=SUPPORT_PRIORITY)
    resolver.register_validator("collision", collision, priority=COLLISION_PRIORITY)
