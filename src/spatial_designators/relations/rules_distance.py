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

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ..costmaps import GaussianCost, RangeCost
from .context import PlacedInfo, RelationContext
from .contract import Relation, Subject, refuse_itself, soft_at_least, soft_at_most
from .sizes import RadiusRange, far_radii, near_radii

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator

#: CRAM 2012 scores: "range-generator" 2, "gaussian-generator" 6.
RANGE_SCORE = 2.0
GAUSSIAN_SCORE = 6.0


def radii(
    ctx: RelationContext, relation: str, ref_name: str, designator: Designator
) -> RadiusRange:
    """The annulus radii (m) of ``(relation ref_name)`` for the designator's placed object."""
    refuse_itself(relation, (ref_name,), designator)
    return radii_for(ctx, relation, ref_name, ctx.placed(designator))


def radii_for(
    ctx: RelationContext, relation: str, ref_name: str, placed: PlacedInfo
) -> RadiusRange:
    """The annulus radii (m) of ``(relation ref_name)`` for a placed object."""
    ref = ctx.reference(ref_name)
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


class Near(Relation):
    """``(near REF)``: the annulus and its gaussian; holds within the outer radius.

    Closer is near too: only the annulus is sampled because closer would collide.
    """

    key = "near"

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The outer disc, the inner hole and the preference gaussian."""
        ref = refs[0]
        return (
            ring(ctx, "near", "outer", ref, designator, costmap),
            ring(ctx, "near", "inner", ref, designator, costmap),
            preference(ctx, ref, designator, costmap),
        )

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``soft_at_most(distance, r_max)``."""
        r = radii_for(ctx, "near", refs[0], subject.placed)
        return soft_at_most(_distance(ctx, refs[0], subject), r.max_m)


class FarFrom(Relation):
    """``(far-from REF)``: the far annulus; holds from its inner radius on."""

    key = "far-from"

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The outer disc and the inner hole."""
        ref = refs[0]
        return (
            ring(ctx, "far-from", "outer", ref, designator, costmap),
            ring(ctx, "far-from", "inner", ref, designator, costmap),
        )

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``min(soft_at_least(distance, r_min), 1 - next-to's score)``.

        Far is not next to: cutlery's sizes (a rectangle's smaller side) make its far radius
        small, so a knife touching a fork end to end would otherwise be far from it.
        """
        from .rules_proximity import NextTo

        r = radii_for(ctx, "far-from", refs[0], subject.placed)
        far = soft_at_least(_distance(ctx, refs[0], subject), r.min_m)
        return min(far, 1.0 - NextTo().score(ctx, refs, subject))


def _distance(ctx: RelationContext, ref_name: str, subject: Subject) -> float:
    """Centre-to-centre distance (m) of the subject and the reference."""
    return math.dist(subject.centre_xy_in_world, ctx.reference(ref_name).center_xy_in_world)
