"""The PR2 robot: model files, Pinocchio kinematics and IK.

Importing this subpackage loads Pinocchio; the rest of the library does not need it.
"""

from .arm_chain import ArmSpec as ArmSpec
from .arm_reach import ArmReach as ArmReach
from .ik import PR2IK as PR2IK
from .ik import IKOptions as IKOptions
from .ik import IKResult as IKResult
from .kinematics import ARMS as ARMS
from .kinematics import Arm as Arm
from .kinematics import PR2Kinematics as PR2Kinematics
from .model_files import pr2_package_dirs as pr2_package_dirs
from .model_files import pr2_urdf_path as pr2_urdf_path
