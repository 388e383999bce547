"""The PR2 robot: model files, Pinocchio kinematics and IK.

Pinocchio is imported on first use of a kinematics name (``PR2Kinematics``, ``PR2IK``, ...), so
importing :mod:`spatial_designators.robot.model_files` alone stays cheap.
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
    from .ik import IKOptions as IKOptions
    from .ik import IKResult as IKResult
    from .kinematics import ARMS as ARMS
    from .kinematics import Arm as Arm
    from .kinematics import PR2Kinematics as PR2Kinematics

_LAZY = {
    "ArmSpec": "arm_chain",
    "ArmReach": "arm_reach",
    "PR2IK": "ik",
    "IKOptions": "ik",
    "IKResult": "ik",
    "ARMS": "kinematics",
    "Arm": "kinematics",
    "PR2Kinematics": "kinematics",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f"{__name__}.{module}"), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
