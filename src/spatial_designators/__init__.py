"""spatial_designators: qualitative spatial descriptions of locations resolved to robot poses.

Heavy layers (the pybullet world, the PR2 kinematics) are imported lazily by their subpackages;
importing this package has no side effects.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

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

if TYPE_CHECKING:
    from .reasoner import Placement as Placement
    from .reasoner import Resolution as Resolution
    from .reasoner import SpatialReasoner as SpatialReasoner
    from .relations.describe import describe as describe

_LAZY = {
    "SpatialReasoner": "reasoner",
    "Placement": "reasoner",
    "Resolution": "reasoner",
    "describe": "relations.describe",
}


def __getattr__(name: str) -> Any:
    """Import the heavy layers (pybullet) on first use of their names."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{module}"), name)


__version__ = "0.1.0"
