"""Cost functions: named, scored factors of a costmap's product.

Every function is 1-D-cheap where it can be: separable gaussians, row intervals for discs,
boxes and polygons, slices for half-planes, and a slice or gather for rasters.
"""

from __future__ import annotations

from .base import MATRIX_DTYPE as MATRIX_DTYPE
from .base import CostFunction as CostFunction
from .base import intersect_bounds as intersect_bounds
from .gaussian import GaussianCost as GaussianCost
from .generic import CoordinateFunction as CoordinateFunction
from .generic import FunctionCost as FunctionCost
from .polygon import PolygonCost as PolygonCost
from .raster import MatrixCost as MatrixCost
from .raster import PaddedOccupancyCost as PaddedOccupancyCost
from .shapes import AxisBoundaryCost as AxisBoundaryCost
from .shapes import OrientedBoxCost as OrientedBoxCost
from .shapes import RangeCost as RangeCost
