"""spatial_designators: qualitative spatial descriptions of locations resolved to robot poses.

Heavy layers (the pybullet world, the PR2 kinematics) are imported lazily by their subpackages;
importing this package has no side effects.
"""

from __future__ import annotations

from .errors import (
    DesignatorError as DesignatorError,
)
from .errors import (
    DesignatorResolutionError as DesignatorResolutionError,
)
from .errors import (
    SpatialDesignatorError as SpatialDesignatorError,
)
from .pose import Pose as Pose

__version__ = "0.1.0"
