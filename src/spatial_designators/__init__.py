"""spatial_designators: qualitative spatial descriptions of locations resolved to robot poses.

Heavy layers (the pybullet world, the robot kinematics) are imported lazily by their
subpackages; importing this package has no side effects (beyond a
:class:`logging.NullHandler` on the ``spatial_designators`` logger: the library logs what it
decides, at DEBUG and INFO, and never configures logging itself). Reasoner plug-ins
(:class:`ReasonerPlugin`, :class:`PluginContext`) are in :mod:`.plugins`; the default ones
(the robot reasoning) are named there, so the reasoner imports no plug-in.
"""

from __future__ import annotations

import importlib
import logging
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
    from .plugins import PluginContext as PluginContext
    from .plugins import ReasonerPlugin as ReasonerPlugin
    from .plugins import default_plugins as default_plugins
    from .reasoner import Placement as Placement
    from .reasoner import Resolution as Resolution
    from .reasoner import SpatialReasoner as SpatialReasoner
    from .relations.describe import describe as describe

logging.getLogger(__name__).addHandler(logging.NullHandler())

_LAZY = {
    "PluginContext": "plugins",
    "ReasonerPlugin": "plugins",
    "default_plugins": "plugins",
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


__version__ = "0.2.0"
