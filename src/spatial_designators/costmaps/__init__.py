"""Location costmaps: grids, cost functions, the lazy normalised product, samplers, rendering.

This layer depends on numpy only (opencv is imported lazily by :func:`render_png`).

Example::

    grid = Grid.from_size(7.0, 7.0, 0.01, origin_xy_m=(-3.5, -3.5))
    cm = LocationCostmap(grid)
    cm.add_function(GaussianCost.isotropic((0.0, 0.0), 0.5))
    cm.add_function(OrientedBoxCost((0.0, 0.0), 0.0, (1.2, 0.4)))
    pose = next(cm.poses(RandomSampler(), np.random.default_rng(0)))
"""

from __future__ import annotations

from .costmap import LocationCostmap as LocationCostmap
from .costmap import merge as merge
from .functions import MATRIX_DTYPE as MATRIX_DTYPE
from .functions import AxisBoundaryCost as AxisBoundaryCost
from .functions import CoordinateFunction as CoordinateFunction
from .functions import CostFunction as CostFunction
from .functions import FunctionCost as FunctionCost
from .functions import GaussianCost as GaussianCost
from .functions import MatrixCost as MatrixCost
from .functions import OrientedBoxCost as OrientedBoxCost
from .functions import PaddedOccupancyCost as PaddedOccupancyCost
from .functions import PolygonCost as PolygonCost
from .functions import RangeCost as RangeCost
from .generators import angle_to_point as angle_to_point
from .generators import angle_to_point_generator as angle_to_point_generator
from .generators import constant_height_generator as constant_height_generator
from .generators import make_orientation_generator as make_orientation_generator
from .generators import yaw_offsets as yaw_offsets
from .grid import Grid as Grid
from .morphology import dilate_disc as dilate_disc
from .outside import OutsideCostmapError as OutsideCostmapError
from .outside import require_inside as require_inside
from .render import render_png as render_png
from .samplers import PrioritySampler as PrioritySampler
from .samplers import RandomSampler as RandomSampler
from .samplers import Sampler as Sampler
from .workspace import Workspace as Workspace
