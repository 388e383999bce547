"""``(for OBJ)``: the orientation of the placed object (cram-reference 8.2).

If OBJ's orientation matters (fork, knife in the thesis knowledge), its yaw is aligned with the
edge of the support closest to the relation's reference object (the plate): the object's x axis
points from that edge into the surface, tried at the knowledge base's orientation samples
(base, +10, -10 degrees). With ``(on SURFACE)`` and no reference, the edge closest to each
sampled cell is used. Every other object keeps yaw 0 (rotationally symmetric ones, or ones whose
orientation does not matter). ``(viewpoint V)`` aligns the object with the viewer's line of sight
instead.

The size, padding and resting height the placed object contributes are used by the other rule
modules (:class:`~spatial_designators.relations.context.RelationContext`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..costmaps.generators import yaw_offsets
from ..pose import Quaternion, normalize_angle, quaternion_from_yaw
from .context import RelationContext
from .geometry import closest_edge
from .orientation import edge_yaw, viewer_yaw_rad
from .properties import single
from .rules_directional import viewer_xy

if TYPE_CHECKING:
    from ..designators import Designator, Resolver
    from ..typing import OrientationGenerator

MODULE = "relations.placed"

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (?relation ?ref))
    (support-relation ?relation)
    (placed-orientation-matters ?d)
    (costmap ?cm)
    (costmap-add-orientation-generator (reference-aligned-orientation ?ref ?d) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (on ?surface))
    (is-surface ?surface)
    (not (and (desig-prop ?d (?relation ?_)) (support-relation ?relation)))
    (placed-orientation-matters ?d)
    (costmap ?cm)
    (costmap-add-orientation-generator (surface-aligned-orientation ?surface ?d) ?cm))
"""


def _sampled(ctx: RelationContext, base_yaw: float) -> list[Quaternion]:
    s = ctx.knowledge.settings
    offsets = yaw_offsets(s.relation_orientation_samples, s.relation_orientation_step_rad)
    return [quaternion_from_yaw(normalize_angle(base_yaw + d)) for d in offsets]


def reference_base_yaw(
    ctx: RelationContext, ref_name: str | tuple[str, ...], designator: Designator
) -> float:
    """The world yaw (rad) an oriented object placed relative to ``ref_name`` is aligned with.

    The yaw of the support edge closest to the reference, the viewer's line of sight with
    ``(viewpoint V)``, or 0 for a reference on no support. The samples are offsets about it.
    """
    if isinstance(ref_name, tuple):  # (between a b): aligned with a's edge
        ref_name = ref_name[0]
    ref = ctx.reference(ref_name)
    viewpoint = single(designator, "viewpoint")
    if viewpoint is not None:
        vx, vy = viewer_xy(ctx, viewpoint)
        rx, ry = ref.center_xy_in_world
        return math.atan2(ry - vy, rx - vx)  # the viewer's line of sight
    if ref.support is not None:
        s = ref.support
        if s.shape != "box":
            return viewer_yaw_rad(s, *ref.center_xy_in_world)
        edge = closest_edge(ref.center_xy_in_world, s.center_xy_in_world, s.yaw_rad, s.size_xy_m)
        return s.yaw_rad + edge_yaw(edge)
    return 0.0


def reference_aligned(
    ctx: RelationContext, ref_name: str | tuple[str, ...], designator: Designator
) -> OrientationGenerator:
    """Yaws aligned with the support edge closest to the reference (same for every cell)."""
    orientations = _sampled(ctx, reference_base_yaw(ctx, ref_name, designator))

    def generate(x_m: float, y_m: float, previous: list[Quaternion]) -> list[Quaternion]:
        return previous if previous else list(orientations)

    return generate


def surface_aligned(
    ctx: RelationContext, surface_name: str, designator: Designator
) -> OrientationGenerator:
    """Yaws aligned with the surface edge closest to each sampled cell."""
    s = ctx.surface(surface_name)

    def generate(x_m: float, y_m: float, previous: list[Quaternion]) -> list[Quaternion]:
        if previous:
            return previous
        if s.shape != "box":
            return _sampled(ctx, viewer_yaw_rad(s, x_m, y_m))
        edge = closest_edge((x_m, y_m), s.center_xy_in_world, s.yaw_rad, s.size_xy_m)
        return _sampled(ctx, s.yaw_rad + edge_yaw(edge))

    return generate


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the factories and clauses of this module."""
    rb = resolver.rule_base
    rb.register("reference-aligned-orientation", lambda r, d: reference_aligned(ctx, r, d))
    rb.register("surface-aligned-orientation", lambda s, d: surface_aligned(ctx, s, d))

    def orientation_matters(d: Designator) -> bool:
        placed = ctx.placed(d)
        return placed.orientation_matters and not placed.rotationally_symmetric

    rb.register("placed-orientation-matters?", orientation_matters)
    rb.add(
        "(<- (placed-orientation-matters ?d) (py-pred placed-orientation-matters? ?d))",
        module=MODULE,
    )
    rb.add(RULES, module=MODULE)
