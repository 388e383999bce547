"""``(on SURFACE)``: the surface's rectangle, shrunk so the placed object fits, and its height.

``(side front|back|left|right)`` with ``(on SURFACE)`` (CRAM HEAD's side rule) keeps the half of
the surface on that side of its centre line, in the surface's own frame (x towards its back, y
towards its left).

Also the support of every relation: without an ``(on SURFACE)``, ``(left-of plate-1)`` and
friends add the footprint and the height of the surface ``plate-1`` stands on, and a reference
on the floor gives the floor's height. An explicit ``(on SURFACE)`` is the support of every
relation of the designator: the reference's own surface is then not required (left of a plate
on table A, on a touching table B, lies on B; the directional relations still take the viewer
from the edge of the reference's own surface). The rectangle keeps the placed
object's true footprint on the surface (:mod:`.footprint`: the disc of a round object, the
oriented outline of any other at the yaws the designator tries); the height puts the object's
lowest point on the surface top (its frame z from its geometry).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import FunctionCost, OrientedBoxCost, PolygonCost, constant_height_generator
from ..errors import InvalidInputError, NoCandidatesError, UnknownNameError
from ..logic import RuleBase, Substitution, Symbol, to_python, unify, walk
from ..typing import HeightGenerator
from .context import PlacedInfo, RelationContext
from .footprint import (
    Footprint,
    allowed_frame_box,
    allowed_frame_region,
    placed_footprint,
    placed_yaws,
)
from .properties import single
from .support_check import ground_under, probe_points

if TYPE_CHECKING:
    from ..designators import Designator, Resolver
    from ..world import Surface

MODULE = "relations.on"

#: Scores (evaluation order) of the functions added here: CRAM 2012 "supporting-object", and
#: HEAD's "side-generator".
FOOTPRINT_SCORE = 3.0
SIDE_SCORE = 5.0

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (on ?surface))
    (is-surface ?surface)
    (costmap ?cm)
    (costmap-add-function ?_ (surface-footprint ?surface ?d) ?cm)
    (costmap-add-height-generator (surface-height ?surface ?d) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (side ?side))
    (costmap ?cm)
    (costmap-add-function ?_ (surface-side ?side ?d) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (?relation ?ref))
    (support-relation ?relation)
    (not (desig-prop ?d (on ?_)))
    (not (desig-prop ?d (in ?_)))
    (reference-support ?ref ?surface)
    (costmap ?cm)
    (costmap-add-function ?_ (surface-footprint ?surface ?d) ?cm)
    (costmap-add-height-generator (surface-height ?surface ?d) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (?relation ?ref))
    (support-relation ?relation)
    (not (reference-support ?ref ?_))
    (not (desig-prop ?d (on ?_)))
    (not (desig-prop ?d (in ?_)))
    (costmap ?cm)
    (costmap-add-height-generator (floor-height ?d) ?cm))
"""


def footprint(
    ctx: RelationContext, surface_name: str, designator: Designator
) -> OrientedBoxCost | PolygonCost:
    """Where the placed object's frame keeps its whole footprint on the surface (1, else 0).

    The true footprint (:mod:`.footprint`): a disc for round objects, the oriented outline at
    every yaw the designator tries for the others. A rectangle gives a rectangle of allowed
    frame positions; any other region (a disc, an L, a mesh top, one with holes) is eroded by
    the footprint (:func:`.footprint.allowed_frame_region`) and rasterised by its rings.
    """
    surface = ctx.surface(surface_name)
    placed = ctx.placed(designator)
    shape = placed_footprint(ctx, placed)
    yaws = placed_yaws(ctx, designator, surface)
    if surface.shape != "box":
        # the erosion and its raster are the same for every designator placing this type at
        # these yaws: kept on the context (a dict; a race at worst computes one twice)
        key: tuple[object, ...] = (ctx.world.environments, surface.name, placed.type)
        key += (placed.extents_xy_m, *(round(y, 9) for y in yaws))
        cost = ctx.region_costs.get(key)
        if cost is None:
            allowed = allowed_frame_region(surface, shape, yaws)
            if allowed.area_m2 <= 0.0:
                raise _too_small(surface, placed, shape)
            cost = PolygonCost.from_rings(
                allowed.rings_xy(), name=f"on-{surface.name}", score=FOOTPRINT_SCORE
            )
            ctx.keep_region_cost(key, cost)
        return cost
    box = allowed_frame_box(surface, shape, yaws)
    if box.empty:
        raise _too_small(surface, placed, shape)
    return OrientedBoxCost(
        box.centre_xy_in_world,
        box.yaw_rad,
        box.half_size_xy_m,
        name=f"on-{surface.name}",
        score=FOOTPRINT_SCORE,
    )


def _too_small(surface: Surface, placed: PlacedInfo, shape: Footprint) -> NoCandidatesError:
    """The error of a surface on which the placed object's footprint fits nowhere."""
    what = placed.type or "the placed object"
    outline = (
        f"radius {shape.radius_m:.3f} m"
        if shape.is_round
        else f"{placed.extents_xy_m[0]:.3f} x {placed.extents_xy_m[1]:.3f} m"
    )
    return NoCandidatesError(
        f"surface '{surface.name}' ({surface.shape}, {surface.region.area_m2:.3f} m^2 in a"
        f" {surface.size_xy_m[0]:.3f} x {surface.size_xy_m[1]:.3f} m rectangle)"
        f" is too small for {what} (footprint {outline})"
    )


SIDES = {"back": (0, 1.0), "front": (0, -1.0), "left": (1, 1.0), "right": (1, -1.0)}


def side(ctx: RelationContext, side_name: str, designator: Designator) -> FunctionCost:
    """1 on the ``side_name`` half of the ``(on SURFACE)`` surface (its own frame), else 0."""
    if side_name not in SIDES:
        raise UnknownNameError("side", side_name, SIDES)
    surface_name = single(designator, "on")
    if surface_name is None:
        raise InvalidInputError(f"(side {side_name}) needs (on SURFACE)")
    surface = ctx.surface(surface_name)
    axis, sign = SIDES[side_name]
    cx, cy = surface.center_xy_in_world
    c, s = math.cos(surface.yaw_rad), math.sin(surface.yaw_rad)
    # the surface's axis in the world: x -> (c, s), y -> (-s, c)
    ux, uy = (c, s) if axis == 0 else (-s, c)

    def values(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        return (sign * ((x_m - cx) * ux + (y_m - cy) * uy) > 0.0).astype(np.float32)

    return FunctionCost(f"side-{side_name}-{surface.name}", SIDE_SCORE, values)


def height(ctx: RelationContext, surface_name: str, designator: Designator) -> HeightGenerator:
    """The placed object's frame z when it rests on the surface at (x, y), m.

    The surface top, or the real geometry under the footprint where it stands higher (a
    counter's cabinet mesh a few millimetres above its surface box: :mod:`.support_check`).
    Without a known type the constant surface top.
    """
    surface = ctx.surface(surface_name)
    placed = ctx.placed(designator)
    resting = ctx.resting_z(placed, surface)
    if placed.type is None or not ctx.has_geometry(placed):
        return constant_height_generator(resting)
    shape = placed_footprint(ctx, placed)

    def generate(x_m: float, y_m: float) -> list[float]:
        ground = ground_under(ctx, surface, probe_points(shape, x_m, y_m, 0.0))
        return [resting + (ground.top_z_m - surface.top_z_m)]

    return generate


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the factories and clauses of this module."""
    rb = resolver.rule_base
    rb.register("surface-footprint", lambda s, d: footprint(ctx, s, d))
    rb.register("surface-height", lambda s, d: height(ctx, s, d))
    rb.register("surface-side", lambda s, d: side(ctx, s, d))
    rb.register("floor-height", lambda d: constant_height_generator(ctx.floor_z(ctx.placed(d))))

    def reference_support(
        rb: RuleBase, args: tuple[Any, ...], s: Substitution
    ) -> Substitution | None:
        ref = walk(args[0], s)
        if isinstance(ref, tuple) and ref:  # (between a b): a's support
            ref = walk(ref[0], s)
        if isinstance(ref, Symbol):
            support = ctx.reference(ref.name).support
            if support is not None:
                return unify(args[1], Symbol(support.name), s)
        return None

    def is_surface(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Substitution | None:
        value = to_python(walk(args[0], s))
        if isinstance(value, str) and value in ctx.world.surfaces:
            return s
        if isinstance(value, str) and value in ctx.world.object_names:
            return None  # (on OBJECT): stacked (the relation of that name)
        known = [*ctx.world.surfaces, *ctx.world.object_names]
        raise UnknownNameError("surface", value, known)  # the known list names objects too

    rb.define("reference-support", reference_support, arity=2, deterministic=True)
    rb.define("is-surface", is_surface, arity=1, deterministic=True)
    rb.add(RULES, module=MODULE)
    resolver.register_keys("location", ("on", "for", "type", "side"))
