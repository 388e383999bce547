"""What a placed object would really rest on: its footprint on the region, the ground under it.

A placement on a surface is checked against the real collision geometry, not only against the
surface's region (a semantic map's surface box may cover a sink insert or a stove top):

* the footprint (:mod:`.footprint`, at the pose's yaw) must lie inside the surface's region;
* vertical rays at :func:`probe_points` of the footprint, from :data:`RAY_ABOVE_M` above the
  surface down to :data:`RAY_BELOW_M` below it, must all meet the surface link, the link it
  hangs from (the furniture body whose top it annotates: the IAI counter's cabinet mesh stands
  4.7 mm above its surface box), or another named surface; a ray meeting another link (a sink
  insert) or nothing (a sink basin, a hole) rejects the pose;
* the heights met must agree within :data:`FLAT_TOLERANCE_M` (5 mm): the object rests flat.

The resting height is the highest of those heights, so an object stands on the real top: not
inside a hull a few millimetres above the surface box, not in the air over the lower box of a
union whose tops differ by a few millimetres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..world.environments import GROUND_SNAP_M
from .footprint import Footprint, footprint_in_world, turned_xy

if TYPE_CHECKING:
    from ..world import Surface
    from .context import RelationContext

RAY_ABOVE_M = 0.05
"""Rays start this far above the surface top, m (below a shelf's next board)."""
RAY_BELOW_M = 0.05
"""Rays end this far below the surface top, m: deeper is a hole (a sink basin)."""
FLAT_TOLERANCE_M = 0.005
"""Heights under one footprint may differ by this much, m."""
INSET_M = 0.002
"""Probe points lie this far inside the footprint's outline, m (a ray on the very edge of a
footprint may miss the edge of the surface it rests on)."""
OVERLAP_M = 1e-6
"""Bounding boxes that touch (up to this much) do not overlap, m."""
RIM_PROBES = 8
"""Probe points on a footprint's outline."""
SLACK_M = 5e-4
"""A footprint may stick out of its region by this much, m (the costmap's round-off)."""


@dataclass(frozen=True)
class Ground:
    """What the footprint would rest on.

    Attributes:
        reason: Why the placement is invalid, or None when it rests flat on the surface.
        top_z_m: The highest height met under the footprint (the surface top when no ray is
            needed), m.
    """

    reason: str | None
    top_z_m: float


def probe_points(footprint: Footprint, x_m: float, y_m: float, yaw_rad: float) -> np.ndarray:
    """Points ``(N, 2)`` (world, m) to probe under a footprint whose frame is at (x, y), yaw.

    Its centre and up to :data:`RIM_PROBES` points of its outline (a round one's rim, a
    polygon's hull vertices), each :data:`INSET_M` closer to the centre. Plain numpy: this
    runs for every candidate (a shapely buffer per call cost 0.3 ms).
    """
    world = turned_xy(footprint.points_xy_m, yaw_rad) + np.array([x_m, y_m])
    if footprint.is_round:
        r = max(footprint.radius_m - INSET_M, 0.0)
        angles = np.arange(RIM_PROBES) * (2.0 * math.pi / RIM_PROBES)
        rim = world[0] + r * np.column_stack([np.cos(angles), np.sin(angles)])
        return np.vstack([world[:1], rim])
    centre = world.mean(axis=0)
    if len(world) > RIM_PROBES:
        world = world[np.linspace(0, len(world) - 1, RIM_PROBES).round().astype(int)]
    offset = centre - world
    length = np.hypot(offset[:, 0], offset[:, 1])
    step = np.minimum(INSET_M, length) / np.where(length > 0.0, length, 1.0)
    return np.vstack([centre, world + offset * step[:, None]])


def footprint_inside(
    surface: Surface, footprint: Footprint, x_m: float, y_m: float, yaw_rad: float
) -> bool:
    """Whether the footprint at (x, y, yaw) lies inside the surface's region (0.5 mm slack).

    A rectangle is checked in its own frame with numpy; any other region with shapely.
    """
    if surface.shape != "box":
        shape = footprint_in_world(footprint, x_m, y_m, yaw_rad)
        return surface.region.contains_shape(shape)
    u, v = surface.to_surface_xy(x_m, y_m)
    xmin, xmax, ymin, ymax = footprint.extents_at(yaw_rad - surface.yaw_rad)
    hx, hy = 0.5 * surface.size_xy_m[0] + SLACK_M, 0.5 * surface.size_xy_m[1] + SLACK_M
    return -hx <= u + xmin and u + xmax <= hx and -hy <= v + ymin and v + ymax <= hy


def needs_rays(ctx: RelationContext, surface: Surface) -> bool:
    """Whether anything but the surface itself could be met under a footprint on it.

    False for a flat surface (one box or disc, boxes with equal tops: the region's ``flat``)
    when no other environment link's bounding
    box over the region's bounding box reaches above the surface top (and below the rays'
    start): a ray inside the region then meets the surface box's top first, so the ground under
    any footprint inside the region is the surface top, and no ray is cast (the cabinet under
    a counter top ends below it). Cached per surface and environment set on the context.
    """
    key = (surface.name, ctx.world.environments)
    cached = ctx.ground_cache.get(key)
    if cached is not None:
        return cached
    answer = not surface.region.flat or _links_in_band(ctx, surface)
    ctx.ground_cache[key] = answer
    return answer


def _links_in_band(ctx: RelationContext, surface: Surface) -> bool:
    x0, y0, x1, y1 = surface.region.geometry.bounds
    low, high = surface.top_z_m + GROUND_SNAP_M, surface.top_z_m + RAY_ABOVE_M
    for env_name in ctx.world.environments:
        env = ctx.world.environment(env_name)
        for link_name, link in env.links.items():
            if link_name == surface.name or not link.collisions:
                continue
            for box in env.link_boxes(link_name):
                a = box.aabb()
                if (  # overlapping by more than round-off (a panel beside a board)
                    a.min_m[0] < x1 - OVERLAP_M
                    and a.max_m[0] > x0 + OVERLAP_M
                    and a.min_m[1] < y1 - OVERLAP_M
                    and a.max_m[1] > y0 + OVERLAP_M
                    and a.min_m[2] < high
                    and a.max_m[2] > low
                ):
                    return True
    return False


def ground_under(ctx: RelationContext, surface: Surface, points_xy: np.ndarray) -> Ground:
    """Cast the rays at ``points_xy`` and judge what they meet (see the module docstring)."""
    top = surface.top_z_m
    if not needs_rays(ctx, surface):
        return Ground(None, top)
    hits = ctx.world.ground_hits(points_xy, top + RAY_ABOVE_M, top - RAY_BELOW_M)
    allowed = {surface.name, surface.parent_link}
    surfaces = ctx.world.surfaces
    heights = []
    for hit in hits:
        if hit.z_m is None or hit.link is None:
            return Ground(f"nothing under the footprint on {surface.name} (a hole)", top)
        on_surface = hit.link in surfaces and hit.environment == surfaces[hit.link].environment
        if not on_surface and not (hit.environment == surface.environment and hit.link in allowed):
            return Ground(f"rests on {hit.link}, not a surface", top)
        heights.append(hit.z_m)
    spread = max(heights) - min(heights)
    highest = max(heights)  # may be below the top: the lower box of a union
    if spread > FLAT_TOLERANCE_M:
        reason = f"not flat on {surface.name}: heights under it differ by more than 5 mm"
        return Ground(reason, highest)
    return Ground(None, top if abs(highest - top) <= GROUND_SNAP_M else highest)
