"""Robots: specs (data), Pinocchio kinematics and IK, grasps, reach and visibility checks.

A robot type is a :class:`~.specs.RobotSpec` (the PR2 in :mod:`.pr2`, TIAGo in :mod:`.tiago`),
known by :func:`~.specs.robot_spec` and added with :func:`~.specs.register_robot`; the robot
reasoning plug-in of the reasoner is :class:`~.designators.RobotReasoning`.

Pinocchio is imported on first use of a kinematics name (``RobotKinematics``, ``ArmIK``, ...),
so importing :mod:`spatial_designators.robot.specs` or :mod:`.model_files` alone stays cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .model_files import pr2_package_dirs as pr2_package_dirs
from .model_files import pr2_urdf_path as pr2_urdf_path

if TYPE_CHECKING:
    from .arm_chain import ArmSpec as ArmSpec
    from .arm_reach import ArmReach as ArmReach
    from .ik import PR2IK as PR2IK
    from .ik import ArmIK as ArmIK
    from .ik import IKOptions as IKOptions
    from .ik import IKResult as IKResult
    from .kinematics import ARMS as ARMS
    from .kinematics import Arm as Arm
    from .kinematics import PR2Kinematics as PR2Kinematics
    from .kinematics import RobotKinematics as RobotKinematics
    from .specs import ROBOT_TYPES as ROBOT_TYPES
    from .specs import ArmDescription as ArmDescription
    from .specs import GraspDescription as GraspDescription
    from .specs import HeadDescription as HeadDescription
    from .specs import ModelFiles as ModelFiles
    from .specs import RobotSpec as RobotSpec
    from .specs import register_robot as register_robot
    from .specs import robot_body as robot_body
    from .specs import robot_spec as robot_spec

_LAZY = {
    "ArmSpec": "arm_chain",
    "ArmReach": "arm_reach",
    "ArmIK": "ik",
    "PR2IK": "ik",
    "IKOptions": "ik",
    "IKResult": "ik",
    "ARMS": "kinematics",
    "Arm": "kinematics",
    "PR2Kinematics": "kinematics",
    "RobotKinematics": "kinematics",
    "ROBOT_TYPES": "specs",
    "ArmDescription": "specs",
    "GraspDescription": "specs",
    "HeadDescription": "specs",
    "ModelFiles": "specs",
    "RobotSpec": "specs",
    "register_robot": "specs",
    "robot_body": "specs",
    "robot_spec": "specs",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{module}"), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
