"""Costmaps by hand: cost functions, the lazy product, random and priority sampling, a picture.

Run: ``python examples/03_costmaps.py [OUT_DIR]``
"""

import sys
from pathlib import Path

import numpy as np

from spatial_designators.costmaps import (
    GaussianCost,
    Grid,
    LocationCostmap,
    OrientedBoxCost,
    PrioritySampler,
    RandomSampler,
    RangeCost,
    constant_height_generator,
    render_png,
)

out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
out_dir.mkdir(parents=True, exist_ok=True)

grid = Grid.from_size(4.0, 4.0, 0.01, origin_xy_m=(-2.0, -2.0))  # 400 x 400 cells at 1 cm
cm = LocationCostmap(grid, name="near the plate, on the table")
cm.add_function(OrientedBoxCost((0.0, 0.0), 0.3, (1.0, 0.4), name="table"))  # yawed 0.3 rad
cm.add_function(RangeCost((0.2, 0.1), 0.45, name="within 45 cm"))
cm.add_function(RangeCost((0.2, 0.1), 0.2, invert=True, name="beyond 20 cm"))
cm.add_function(GaussianCost.isotropic((0.2, 0.1), 0.3, name="prefer close"))
cm.add_height_generator(constant_height_generator(0.75))

print(cm)
print("evaluated window:", cm.window.shape, "cells; sum of values:", float(cm.window_matrix.sum()))
rng = np.random.default_rng(0)
random_poses = [p for p, _ in zip(cm.poses(RandomSampler(), rng), range(5), strict=False)]
best_poses = [p for p, _ in zip(cm.poses(PrioritySampler(), rng), range(5), strict=False)]
print("random  :", [tuple(round(v, 3) for v in p.position) for p in random_poses])
print("priority:", [tuple(round(v, 3) for v in p.position) for p in best_poses])
render_png(cm, out_dir / "costmap.png")
print(f"wrote {out_dir / 'costmap.png'}")
