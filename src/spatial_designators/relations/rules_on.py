"""``(on SURFACE)``: the surface's rectangle, shrunk so the placed object fits, and its height.

Also the support of every relation: ``(left-of plate-1)`` and friends add the footprint and the
height of the surface ``plate-1`` stands on (the same function by name, so an explicit
``(on ...)`` of that surface is not counted twice). The footprint is shrunk by the placed
object's footprint radius (half its diagonal), so it fits in any orientation; the height puts
the object's lowest point on the surface top (its frame z from its geometry).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..costmaps import OrientedBoxCost, constant_height_generator
from ..errors import NoCandidatesError
from ..logic import RuleBase, Substitution, Symbol, unify, walk
from .context import RelationContext

if TYPE_CHECKING:
    from ..designators import Designator, Resolver

MODULE = "relations.on"

#: Scores (evaluation order) of the functions added here: CRAM 2012 "supporting-object".
FOOTPRINT_SCORE = 3.0

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (on ?surface))
    (costmap ?cm)
    (costmap-add-function ?_ (surface-footprint ?surface ?d) ?cm)
    (costmap-add-height-generator (surface-height ?surface ?d) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (?relation ?ref))
    (relation-key ?relation)
    (reference-support ?ref ?surface)
    (costmap ?cm)
    (costmap-add-function ?_ (surface-footprint ?surface ?d) ?cm)
    (costmap-add-height-generator (surface-height ?surface ?d) ?cm))
"""


def footprint(ctx: RelationContext, surface_name: str, designator: Designator) -> OrientedBoxCost:
    """The surface rectangle shrunk by the placed object's radius (1 inside, 0 outside)."""
    surface = ctx.surface(surface_name)
    placed = ctx.placed(designator)
    hx = surface.size_xy_m[0] / 2.0 - placed.radius_m
    hy = surface.size_xy_m[1] / 2.0 - placed.radius_m
    if hx <= 0.0 or hy <= 0.0:
        what = placed.type or "the placed object"
        raise NoCandidatesError(
            f"surface '{surface.name}' ({surface.size_xy_m[0]:.3f} x {surface.size_xy_m[1]:.3f} m)"
            f" is too small for {what} (footprint radius {placed.radius_m:.3f} m)"
        )
    return OrientedBoxCost(
        surface.center_xy_in_world,
        surface.yaw_rad,
        (hx, hy),
        name=f"on-{surface.name}",
        score=FOOTPRINT_SCORE,
    )


def height(ctx: RelationContext, surface_name: str, designator: Designator):
    """Constant height: the placed object's frame z when it rests on the surface, m."""
    surface = ctx.surface(surface_name)
    return constant_height_generator(ctx.resting_z(ctx.placed(designator), surface))


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the factories and clauses of this module."""
    rb = resolver.rule_base
    rb.register("surface-footprint", lambda s, d: footprint(ctx, s, d))
    rb.register("surface-height", lambda s, d: height(ctx, s, d))

    def reference_support(rb: RuleBase, args: tuple[Any, ...], s: Substitution):
        ref = walk(args[0], s)
        if isinstance(ref, Symbol):
            support = ctx.reference(ref.name).support
            if support is not None:
                return unify(args[1], Symbol(support.name), s)
        return None

    rb.define("reference-support", reference_support, arity=2, deterministic=True)
    rb.add(RULES, module=MODULE)
    resolver.register_keys("location", ("on", "for", "type"))
