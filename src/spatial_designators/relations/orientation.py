"""Orientations of placed objects (reference 8.2): support-aligned yaws and their samples.

The thesis rule: an object whose orientation matters (fork, knife) placed by a relation gets
the yaw of the support edge closest to the **reference object** (all samples share it), so its
x axis points from that edge into the support, plus the offsets ``0, +step, -step, ...``.
Other objects keep yaw 0, and so do rotationally symmetric ones.
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..costmaps.generators import yaw_offsets as yaw_offsets
from ..pose import normalize_angle
from ..typing import EDGES, Edge
from ..world.regions import inward_yaw_rad
from ._checks import choice, finite
from .geometry import closest_edge

if TYPE_CHECKING:
    from ..world import Surface

EDGE_YAWS_RAD: MappingProxyType[str, float] = MappingProxyType(
    {"front": 0.0, "back": math.pi, "left": 1.5 * math.pi, "right": 0.5 * math.pi}
)
"""Yaw (radians, in the support frame) of an object facing from each edge into the support."""


def edge_yaw(edge: Edge | str) -> float:
    """Return the support-frame yaw (rad) facing from ``edge`` into the support.

    front 0, back pi, left 1.5 pi, right pi/2 (reference 8.2; not wrapped).

    Raises:
        UnknownNameError: For an unknown edge.
    """
    return EDGE_YAWS_RAD[choice(edge, EDGES, "support edge")]


def support_aligned_yaw(
    ref_xy: ArrayLike,
    support_center_xy: ArrayLike,
    support_yaw_rad: float,
    support_size_xy: ArrayLike,
) -> float:
    """Return the world yaw (rad, in (-pi, pi]) aligned with the edge closest to ``ref_xy``.

    ``support_yaw_rad + edge_yaw(closest_edge(ref_xy, ...))``, wrapped.

    Args:
        ref_xy: The reference object's position (e.g. the plate), metres.
        support_center_xy: The support's centre, metres.
        support_yaw_rad: The support's yaw about world z, radians.
        support_size_xy: The support's extents along its own x and y, metres.
    """
    edge = closest_edge(ref_xy, support_center_xy, support_yaw_rad, support_size_xy)
    return normalize_angle(finite(support_yaw_rad, "support_yaw_rad") + edge_yaw(edge))


def placed_object_yaws(
    base_yaw_rad: float,
    samples: int,
    step_rad: float | None,
    *,
    orientation_matters: bool,
    rotationally_symmetric: bool = False,
) -> list[float]:
    """Return the yaws (rad, wrapped to (-pi, pi]) to try for a placed object.

    Args:
        base_yaw_rad: The support-aligned yaw (see :func:`support_aligned_yaw`), radians.
        samples: Orientation samples (knowledge ``relation_orientation_samples``, 4).
        step_rad: Step between samples (``relation_orientation_step_rad``, pi/18).
        orientation_matters: The type's knowledge flag; False gives ``[0.0]``.
        rotationally_symmetric: True gives ``[0.0]`` whatever the other arguments.

    Returns:
        ``[0.0]`` for objects whose orientation does not matter or that are symmetric, else
        ``base + offset`` for each offset of :func:`yaw_offsets`.
    """
    offsets = yaw_offsets(samples, step_rad)  # validates samples and step_rad
    if rotationally_symmetric or not orientation_matters:
        return [0.0]
    base = finite(base_yaw_rad, "base_yaw_rad")
    return [normalize_angle(base + d) for d in offsets]


DISC_VIEWER_YAWS = 16
"""Yaws standing for every direction a viewer may face a round (or many-sided) region from."""


def viewer_yaw_rad(surface: Surface, x: float, y: float) -> float:
    """World yaw (rad) of a viewer at the surface's edge closest to (x, y), facing into it.

    A rectangle: cram-reference 5.1 (longer edges preferred); any other region: its closest
    outline segment, the long axis from its bounding rectangle
    (:func:`~spatial_designators.world.regions.inward_yaw_rad`); a disc: towards its centre.
    """
    if surface.region.kind == "box":
        return support_aligned_yaw(
            (x, y), surface.center_xy_in_world, surface.yaw_rad, surface.size_xy_m
        )
    sx, sy = surface.size_xy_m
    long_yaw = surface.yaw_rad if sx >= sy else surface.yaw_rad + 0.5 * math.pi
    aspect = max(sx, sy) / max(min(sx, sy), 1e-9)
    return inward_yaw_rad(surface.region, (x, y), long_yaw, aspect)


def edge_yaws_rad(surface: Surface) -> list[float]:
    """The yaws (rad) :func:`viewer_yaw_rad` can give anywhere on the surface.

    A rectangle's four edges; a disc's viewer can face any way (:data:`DISC_VIEWER_YAWS`
    evenly spaced yaws stand for them); any other region the inward normals of its outline
    segments (evenly spaced yaws again when there are more than that).
    """
    if surface.region.kind == "box":
        return [surface.yaw_rad + edge_yaw(e) for e in EDGE_YAWS_RAD]
    evenly = [k * 2.0 * math.pi / DISC_VIEWER_YAWS for k in range(DISC_VIEWER_YAWS)]
    if surface.region.kind == "disc":
        return evenly
    yaws: dict[float, float] = {}
    for ring in surface.region.exteriors_xy():
        d = np.roll(ring, -1, axis=0) - ring
        for dx, dy in d[np.hypot(d[:, 0], d[:, 1]) > 1e-9]:
            yaw = math.atan2(dx, -dy)
            yaws.setdefault(round(yaw, 6), yaw)
    return list(yaws.values()) if len(yaws) <= DISC_VIEWER_YAWS else evenly
