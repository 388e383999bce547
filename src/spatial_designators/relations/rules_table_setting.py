"""``(context table-setting) (object-count N) (on SURFACE) (for OBJ)``: place slots.

The slot points of cram-reference 5.5 (the HEAD algorithm, our kitchen's knowledge values)
spread N places along the two long edges of the surface (any other region than a rectangle:
N seats evenly spaced along its outline, inset: :func:`outline_slots`); the cost function is
non-zero within
the position-deviation radius of each slot point. Departure, documented: inside each disc the
value falls linearly from 1 at the slot point to 0.85 at the rim (CRAM: a flat 1), so that the
priority sampler proposes the slot centres first while random sampling still covers the disc.
"""

from __future__ import annotations

import numbers
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import FunctionCost
from ..errors import InvalidInputError, NoCandidatesError, UnknownNameError
from .context import RelationContext
from .properties import single
from .slots import slot_points, support_points_to_world

if TYPE_CHECKING:
    from ..designators import Designator, Resolver
    from ..knowledge.model import TableSettingInfo
    from ..world import Surface

MODULE = "relations.table-setting"
CONTEXTS = ("table-setting",)
#: CRAM 2012 "slot-generator" score.
SLOT_SCORE = 5.0
#: How much the slot value drops from the slot point to the rim of its disc: little enough that
#: the whole disc passes the plate's relation threshold (0.8 of the maximum).
RIM_DROP = 0.15
#: Hard cap on object-count before the slot rule caps it to what fits.
MAX_OBJECT_COUNT = 10_000

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (context ?_))
    (costmap ?cm)
    (costmap-add-function ?_ (table-setting-slots ?d) ?cm))
"""


def object_count(designator: Designator) -> int:
    """The designator's ``(object-count N)``, validated (1 <= N <= 10,000)."""
    n = single(designator, "object-count")
    if n is None:
        raise InvalidInputError("(context table-setting) needs (object-count N)")
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise InvalidInputError(f"(object-count {n!r}): must be a whole number >= 1")
    if not 1 <= int(n) <= MAX_OBJECT_COUNT:
        raise InvalidInputError(f"(object-count {n}): must be between 1 and {MAX_OBJECT_COUNT}")
    return int(n)


def slots_in_world(ctx: RelationContext, designator: Designator) -> tuple[np.ndarray, float]:
    """The slot points ``(N, 2)`` in the world (m) and the disc radius (m)."""
    surface_name = single(designator, "on")
    if surface_name is None:
        raise InvalidInputError("(context table-setting) needs (on SURFACE)")
    surface = ctx.surface(surface_name)
    placed = ctx.placed(designator)
    info = ctx.knowledge.table_setting(surface.name, placed.type or "default")
    count = object_count(designator)
    if surface.shape != "box":
        seats = outline_slots(surface, count, placed.radius_m, info)
        return seats, info.position_deviation_threshold_m
    try:
        points = slot_points(
            surface.size_xy_m,
            info.paddings,
            count,
            info.min_slot_size_m,
            info.max_slot_size_m,
            info.preferred_side,
        )
    except InvalidInputError as e:
        sx, sy = surface.size_xy_m
        raise NoCandidatesError(
            f"table setting for {count} on '{surface.name}' ({sx:.3f} x {sy:.3f} m): {e}"
        ) from e
    world = support_points_to_world(points, surface.center_xy_in_world, surface.yaw_rad)
    return world, info.position_deviation_threshold_m


def outline_slots(
    surface: Surface, count: int, placed_radius_m: float, info: TableSettingInfo
) -> np.ndarray:
    """Seats along the outline of a surface that is not a rectangle, ``(N, 2)``, world, m.

    HEAD's two rows along the long edges assume a rectangle; on a round table or an L-shaped
    counter the seats follow the region's own edges instead: ``count`` points evenly spaced
    along the outline of the region shrunk by the largest of the support's paddings and the
    placed object's radius (a circle inside a round top's rim; a path round an L's arms), of
    its largest part. At most one seat per ``min_slot_size_m`` of that path.
    """
    inset = max(max(info.paddings), placed_radius_m)
    inner = _largest(surface.region.geometry.buffer(-inset))
    if inner is None:
        raise NoCandidatesError(
            f"table setting on '{surface.name}': its {surface.shape} region leaves no room"
            f" {inset:.3f} m inside its edges"
        )
    path = inner.exterior
    seats = max(1, min(count, int(path.length / info.min_slot_size_m)))
    step = path.length / seats
    return np.array([path.interpolate(k * step).coords[0] for k in range(seats)], dtype=float)


def _largest(geometry: Any) -> Any:
    """The polygon of largest area in a shapely geometry, or None when it is empty."""
    parts = [g for g in getattr(geometry, "geoms", [geometry]) if g.geom_type == "Polygon"]
    parts = [g for g in parts if not g.is_empty]
    return max(parts, key=lambda g: g.area) if parts else None


def slots(ctx: RelationContext, designator: Designator) -> FunctionCost:
    """The slot cost function of a table-setting designator."""
    context = single(designator, "context")
    if context not in CONTEXTS:
        raise UnknownNameError("context", context, CONTEXTS)
    points, radius = slots_in_world(ctx, designator)
    px, py = points[:, 0], points[:, 1]

    def values(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        if x_m.ndim == 2 and y_m.ndim == 2 and x_m.shape[0] == 1 and y_m.shape[1] == 1:
            return _slot_block(x_m[0], y_m[:, 0], px, py, radius)
        best = None
        for sx, sy in zip(px, py, strict=True):
            d = np.sqrt((x_m - sx) ** 2 + (y_m - sy) ** 2)
            v = np.where(d <= radius, 1.0 - RIM_DROP * d / radius, 0.0)
            best = v if best is None else np.maximum(best, v)
        if best is None:  # no slot point
            return np.zeros(np.broadcast(x_m, y_m).shape)
        return best

    bounds = (px.min() - radius, py.min() - radius, px.max() + radius, py.max() + radius)
    return FunctionCost(
        f"table-setting-{designator.get('on')}", SLOT_SCORE, values, bounds_xy_m=bounds
    )


def _slot_block(
    xs: np.ndarray, ys: np.ndarray, px: np.ndarray, py: np.ndarray, radius: float
) -> np.ndarray:
    """The slot field on the grid ``ys x xs`` (cell centres, m), each disc on its own block.

    Seats spread round a table make the function's window the whole table; evaluating each
    disc only on the cells of its bounding square costs a fraction (4 seats on a 2 m L: 0.7 ms
    on the whole window).
    """
    out = np.zeros((len(ys), len(xs)), dtype=np.result_type(xs, ys, np.float32))
    for sx, sy in zip(px, py, strict=True):
        c0 = int(np.searchsorted(xs, sx - radius, side="left"))
        c1 = int(np.searchsorted(xs, sx + radius, side="right"))
        r0 = int(np.searchsorted(ys, sy - radius, side="left"))
        r1 = int(np.searchsorted(ys, sy + radius, side="right"))
        if c1 <= c0 or r1 <= r0:
            continue
        d = np.sqrt((xs[None, c0:c1] - sx) ** 2 + (ys[r0:r1, None] - sy) ** 2)
        v = np.where(d <= radius, 1.0 - RIM_DROP * d / radius, 0.0)
        np.maximum(out[r0:r1, c0:c1], v, out=out[r0:r1, c0:c1])
    return out


def install(resolver: Resolver, ctx: RelationContext) -> None:
    """Register the factories and clauses of this module."""
    rb = resolver.rule_base
    rb.register("table-setting-slots", lambda d: slots(ctx, d))
    rb.add(RULES, module=MODULE)
    resolver.register_keys("location", ("context", "object-count"))
