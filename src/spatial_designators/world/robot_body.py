"""What the world needs to load a robot body: a URDF, its packages and a start posture.

The world knows robots only through this description; which robots exist, their arms, grasps,
cameras and kinematics are the robot package's (:mod:`spatial_designators.robot`), which
builds a :class:`RobotBodySpec` from its own robot descriptions.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType


@dataclass(frozen=True)
class RobotBodySpec:
    """A robot body to load with a fixed base on the floor.

    Attributes:
        type_name: The robot's type, e.g. ``"pr2"`` (the world's ``robot.type``).
        urdf_path: Its URDF file.
        packages: ``package://NAME/...`` folders: NAME -> the folder NAME stands for.
        initial_joint_positions: Joint values (rad or m) set when it is loaded, e.g. the arms
            tucked; any joint not named keeps its URDF zero.
    """

    type_name: str
    urdf_path: Path
    packages: Mapping[str, Path] = field(default_factory=dict)
    initial_joint_positions: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "packages", MappingProxyType(dict(self.packages)))
        object.__setattr__(
            self, "initial_joint_positions", MappingProxyType(dict(self.initial_joint_positions))
        )
