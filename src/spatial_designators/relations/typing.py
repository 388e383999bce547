"""Type aliases and option sets of the spatial-relation geometry.

Kept so that old imports work; the definitions live in :mod:`spatial_designators.typing`.
"""

from __future__ import annotations

from ..typing import AXES as AXES
from ..typing import DIRECTIONAL_RELATIONS as DIRECTIONAL_RELATIONS
from ..typing import EDGES as EDGES
from ..typing import PREDICATES as PREDICATES
from ..typing import Axis as Axis
from ..typing import DirectionalRelation as DirectionalRelation
from ..typing import Edge as Edge
from ..typing import Predicate as Predicate
