"""Type aliases, option sets and callable protocols of the costmap layer.

Kept so that old imports work; the definitions live in :mod:`spatial_designators.typing`.
"""

from __future__ import annotations

from ..typing import Axis as Axis
from ..typing import Bounds as Bounds
from ..typing import Comparison as Comparison
from ..typing import DirectionFunction as DirectionFunction
from ..typing import HeightGenerator as HeightGenerator
from ..typing import OrientationGenerator as OrientationGenerator
from ..typing import Sampler as Sampler
