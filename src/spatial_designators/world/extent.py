"""The floor-plan extent of a world: the rectangle its environments occupy."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .world import World


def environment_extent_xy(world: World, margin_m: float = 0.0) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` (m) of every environment collision box, grown by a margin.

    Objects and the robot are not counted (they move). A world without environments gives
    a 1 m square around the origin.
    """
    lo = np.full(2, math.inf)
    hi = np.full(2, -math.inf)
    for env_name in world.environments:
        env = world.environment(env_name)
        for link_name in env.links:
            for box in env.link_boxes(link_name):
                xy = box.corners()[:, :2]
                lo = np.minimum(lo, xy.min(axis=0))
                hi = np.maximum(hi, xy.max(axis=0))
    if not np.all(np.isfinite(lo)):
        lo, hi = np.array([-0.5, -0.5]), np.array([0.5, 0.5])
    return (
        float(lo[0] - margin_m),
        float(lo[1] - margin_m),
        float(hi[0] + margin_m),
        float(hi[1] + margin_m),
    )
