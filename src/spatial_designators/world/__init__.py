"""The pybullet projection world: semantic maps, household objects, a robot, collision queries.

Importing this package imports pybullet (and nothing else heavy); it starts no client.
"""

from __future__ import annotations

from .collisions import CATEGORIES as CATEGORIES
from .collisions import Contact as Contact
from .collisions import ContactCategory as ContactCategory
from .collisions import ContactReport as ContactReport
from .errors import DuplicateNameError as DuplicateNameError
from .errors import StaleSnapshotError as StaleSnapshotError
from .errors import WorldClosedError as WorldClosedError
from .geometry import Aabb as Aabb
from .geometry import OrientedBox as OrientedBox
from .object_types import BUILTIN_TYPES as BUILTIN_TYPES
from .object_types import ObjectShape as ObjectShape
from .object_types import ObjectType as ObjectType
from .object_types import ObjectTypeRegistry as ObjectTypeRegistry
from .object_types import data_urdf_dir as data_urdf_dir
from .object_types import default_kitchen_path as default_kitchen_path
from .objects import FLOOR_Z_M as FLOOR_Z_M
from .objects import WorldObject as WorldObject
from .robot import JointInfo as JointInfo
from .robot import RobotModel as RobotModel
from .robot_body import RobotBodySpec as RobotBodySpec
from .scene import load_scene as load_scene
from .scene import scene_summary as scene_summary
from .semantic_map import EnvironmentLink as EnvironmentLink
from .semantic_map import SemanticMap as SemanticMap
from .semantic_map import Surface as Surface
from .snapshot import WorldSnapshot as WorldSnapshot
from .urdf import UrdfModel as UrdfModel
from .urdf import read_urdf as read_urdf
from .world import World as World

__all__ = [
    "BUILTIN_TYPES",
    "CATEGORIES",
    "FLOOR_Z_M",
    "Aabb",
    "Contact",
    "ContactCategory",
    "ContactReport",
    "DuplicateNameError",
    "EnvironmentLink",
    "JointInfo",
    "ObjectShape",
    "ObjectType",
    "ObjectTypeRegistry",
    "OrientedBox",
    "RobotBodySpec",
    "RobotModel",
    "SemanticMap",
    "StaleSnapshotError",
    "Surface",
    "UrdfModel",
    "World",
    "WorldClosedError",
    "WorldObject",
    "WorldSnapshot",
    "data_urdf_dir",
    "default_kitchen_path",
    "load_scene",
    "read_urdf",
    "scene_summary",
]
