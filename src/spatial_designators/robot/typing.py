"""Type aliases and option sets of the robot designators (re-exported from the one typing module).

They live in :mod:`spatial_designators.typing`; this module keeps the old import path working.
"""

from __future__ import annotations

from ..typing import GOALS as GOALS
from ..typing import GRASP_KINDS as GRASP_KINDS
from ..typing import BaseXYYaw as BaseXYYaw
from ..typing import Goal as Goal
from ..typing import GraspKind as GraspKind
