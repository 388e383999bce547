"""``near`` and ``far-from`` REF: annuli around the reference (cram-reference 5.4).

``near``: the annulus ``r_min <= d <= r_max`` with ``r_min = s_R/2 + p_R + p_F + s_F/2`` (the
two objects side by side with their paddings) and width ``(s_R + s_F) / 2 * k_near``, times a
gaussian (sigma from the knowledge base, 1 m in the thesis) that prefers the closer cells.
``far-from``: the annulus that leaves room for one more copy of the bigger object between
them, width factor ``k_far`` (0.5 in the thesis), no gaussian. Distances are measured from the
centre of the reference's bounding box, which must lie on the costmap (else
:class:`~spatial_designators.costmaps.OutsideCostmapError`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..costmaps import GaussianCost, RangeCost
from ..errors import InvalidInputError
from .context import RelationContext
from .properties import single
from .sizes import RadiusRange, far_radii, near_radii

if TYPE_CHECKING:
    from ..designators import Designator, Resolver

MODULE = "relations.distance"
#: CRAM 2012 scores: "range-generator" 2, "gaussian-generator" 6.
RANGE_SCORE = 2.0
GAUSSIAN_SCORE = 6.0

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (near ?ref))
    (costmap ?cm)
    (costmap-add-function ?_ (distance-ring near outer ?ref ?d ?cm) ?cm)
    (costmap-add-function ?_ (distance-ring near inner ?ref ?d ?cm) ?cm)
    (costmap-add-function ?_ (near-preference ?ref ?d ?cm) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (far-from ?ref))
    (costmap ?cm)
    (costmap-add-function ?_ (distance-ring far-from outer ?ref ?d ?cm) ?cm)
    (costmap-add-function ?_ (distance-ring far-from inner ?ref ?d ?cm) ?cm))
"""


def radii(
    ctx: RelationContext, relation: str, ref_name: str, designator: Designator
) -> RadiusRange:
    """The annulus radii (m) of ``(relation ref_name)`` for the designator's placed object."""
    if single(designator, "for") == ref_name:
        raise InvalidInputError(f"({relation} {ref_name}) relates '{ref_name}' to itself")
    ref = ctx.reference(ref_name)
    placed = ctx.placed(designator)
    s = ctx.knowledge.settings
    if relation == "near":
        return near_radii(
            ref.size_m, ref.padding_m, placed.size_m, placed.padding_m, s.near_width_factor
        )
    return far_radii(ref.size_m, ref.padding_m, placed.size_m, placed.padding_m, s.far_width_factor)


def ring(
    ctx: RelationContext,
    relation: str,
    side: str,
    ref_name: str,
    designator: Designator,
    costmap: object,
) -> RangeCost:
    """The outer disc (``d <= r_max``) or the inner hole (``d > r_min``) of the annulus.

    Raises:
        OutsideCostmapError: the reference lies off ``costmap``'s grid.
    """
    centre = ctx.reference_on(ref_name, costmap).center_xy_in_world
    r = radii(ctx, relation, ref_name, designator)
    if side == "outer":
        return RangeCost(centre, r.max_m, name=f"{relation}-max-{ref_name}", score=RANGE_SCORE)
    return RangeCost(
        centre, r.min_m, invert=True, name=f"{relation}-min-{ref_name}", score=RANGE_SCORE
    )


def preference(
    ctx: RelationContext, ref_name: str, designator: Designator, costmap: object
) -> GaussianCost:
    """The near gaussian around the reference (which must lie on ``costmap``'s grid)."""
    centre = ctx.reference_on(ref_name, costmap).center_xy_in_world
    sigma = ctx.knowledge.settings.near_gaussian_sigma_m
    return GaussianCost.isotropic(
        centre, sigma, name=f"near-gauss-{ref_name}", score=GAUSSIAN_SCORE
    )


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the factories and clauses of this module."""
    rb = resolver.rule_base
    rb.register("distance-ring", lambda rel, side, ref, d, cm: ring(ctx, rel, side, ref, d, cm))
    rb.register("near-preference", lambda ref, d, cm: preference(ctx, ref, d, cm))
    rb.add(RULES, module=MODULE)
    resolver.register_keys("location", ("near", "far-from"))
