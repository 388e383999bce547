"""The world's robot body: what it loads (:class:`RobotBodySpec`) and what it does with it.

The world knows robots only through a :class:`RobotBodySpec` (a URDF, its packages and a start
posture); which robots exist, their arms, grasps, cameras and kinematics are the robot
package's (:mod:`spatial_designators.robot`), which builds a :class:`RobotBodySpec` from its
own robot descriptions. :class:`RobotBody` loads one into a world and moves it: base pose on
the floor, joint positions by URDF joint name, objects held by its links following them.
World frame; metres, radians.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING

import pybullet

from ..errors import InvalidInputError, WorldError
from ..pose import Pose
from ..pose import finite_number as finite
from ..typing import BaseXYYaw as BaseXYYaw
from .bodies import load_urdf_file, set_base_pose
from .collisions import BodyEntry
from .interrupts import atomic, synchronized
from .robot import RobotModel
from .urdf import read_urdf

if TYPE_CHECKING:
    from .client import WorldClient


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


def resolve_body(body: RobotBodySpec | str | None) -> RobotBodySpec:
    """The body to load: ``body`` itself, or the robot package's body of that type name.

    A name is looked up in :func:`spatial_designators.robot.specs.robot_body` (imported on
    first use: the robot package knows the robot types, the world does not); ``None`` stands
    for the first built-in type of :data:`spatial_designators.robot.specs.ROBOT_TYPES`.

    Raises:
        UnknownNameError: an unknown type name. InvalidInputError: neither a spec nor a name.
    """
    if isinstance(body, RobotBodySpec):
        return body
    if body is not None and not isinstance(body, str):
        raise InvalidInputError(f"a robot is a RobotBodySpec or a type name, got {body!r}")
    from ..robot.specs import robot_body

    return robot_body(default_robot_type() if body is None else body)


def default_robot_type() -> str:
    """The first built-in robot type of :mod:`spatial_designators.robot.specs`."""
    from ..robot.specs import ROBOT_TYPES

    return ROBOT_TYPES[0]


class RobotBody:
    """The robot of one world: loading, base pose, joints, held objects following its links.

    See :class:`~spatial_designators.world.World` for the API. At most one robot per world;
    its base is fixed (moved only by :meth:`set_base`).
    """

    def __init__(self, client: WorldClient) -> None:
        """Work on ``client``'s bookkeeping, under its lock."""
        self._client = client
        self._lock = client.lock

    def require(self) -> RobotModel:
        """The robot's tables.

        Raises:
            WorldError: the world has no robot (WorldClosedError: it is closed).
        """
        robot = self._client.book.robot
        if robot is None:
            self._client.check_open()
            raise WorldError("the world has no robot; add one with add_robot()")
        return robot

    @synchronized
    def model(self) -> RobotModel | None:
        """The robot's tables, or None."""
        self._client.check_open()
        return self._client.book.robot

    @atomic
    def add(
        self,
        body: RobotBodySpec | str | None,
        *,
        base: BaseXYYaw | Pose,
        joint_positions: Mapping[str, float],
    ) -> RobotModel:
        """Load a robot with a fixed base; see :meth:`World.add_robot`."""
        client = self._client
        cid = client.id
        book = client.book
        if book.robot is not None:
            raise WorldError(f"the world already has a robot ('{book.robot.name}')")
        spec = resolve_body(body)
        model = read_urdf(spec.urdf_path, spec.packages)
        loaded = load_urdf_file(
            cid,
            client.urdf_file(model),
            fixed_base=True,
            visual_shapes=client.visual_shapes,
            what=f"robot '{spec.type_name}'",
        )
        robot = RobotModel(spec, model, cid, loaded)
        book.robot = robot
        book.bodies[loaded] = BodyEntry("robot", robot.name, robot.link_names)
        book.joints = robot.read_joint_positions(cid)
        try:
            self.set_base(base)
            self.set_joint_positions({**spec.initial_joint_positions, **joint_positions})
        except BaseException:  # leave no half-configured robot behind
            del book.bodies[loaded]
            book.robot, book.robot_base, book.joints = None, None, {}
            pybullet.removeBody(loaded, physicsClientId=cid)
            raise
        return robot

    def load_copy(self, robot: RobotModel, base: Pose, joints: Mapping[str, float]) -> None:
        """Load the robot of another world as it is there (the caller holds the lock)."""
        client = self._client
        cid = client.id
        body = load_urdf_file(
            cid,
            client.urdf_file(robot.urdf),
            fixed_base=True,
            visual_shapes=client.visual_shapes,
            what=f"robot '{robot.type}'",
        )
        mine = RobotModel(robot.spec, robot.urdf, cid, body)
        client.book.robot = mine
        client.book.bodies[body] = BodyEntry("robot", mine.name, mine.link_names)
        mine.reset_joints(cid, joints)
        client.book.joints = dict(joints)
        set_base_pose(cid, body, mine.base_frame, base.position, base.orientation)
        client.book.robot_base = base

    @atomic
    def set_base(self, base: BaseXYYaw | Pose) -> None:
        """Put the base frame at ``(x, y, yaw)`` (m, m, rad) on the floor, or at a Pose."""
        robot = self.require()
        if isinstance(base, Pose):
            pose = base
        else:
            try:
                x, y, yaw = base
            except (TypeError, ValueError) as e:
                raise InvalidInputError(f"robot base must be (x, y, yaw), got {base!r}") from e
            pose = Pose.from_xyz_yaw(finite(x, "x"), finite(y, "y"), 0.0, finite(yaw, "yaw"))
        cid = self._client.id
        set_base_pose(cid, robot.body, robot.base_frame, pose.position, pose.orientation)
        self._client.book.robot_base = pose
        self.follow_links()

    @synchronized
    def base_pose(self) -> Pose:
        """World pose of the robot's base link frame."""
        self.require()
        pose = self._client.book.robot_base
        if pose is None:  # never: a robot is only kept once its base is set
            raise WorldError("the robot has no base pose")
        return pose

    @atomic
    def set_joint_positions(self, positions: Mapping[str, float]) -> None:
        """Set joints by name (rad or m), batched and all-or-nothing; held objects follow."""
        robot = self.require()
        checked: dict[str, float] = {}
        for name, value in positions.items():
            joint = robot.joint(name)
            if joint.kind not in ("revolute", "prismatic"):
                raise InvalidInputError(f"joint '{name}' is {joint.kind}, not movable")
            checked[name] = joint.check(value)
        if not checked:
            return
        robot.reset_joints(self._client.id, checked)
        self._client.book.joints.update(checked)
        self.follow_links()

    @synchronized
    def joint_positions(self) -> dict[str, float]:
        """Positions of all movable joints by name (rad or m)."""
        self.require()
        return dict(self._client.book.joints)

    @synchronized
    def link_pose(self, link_name: str) -> Pose:
        """World pose of a robot link's frame (the URDF link frame)."""
        robot = self.require()
        return robot.link_pose(self._client.id, robot.link_index(link_name))

    def follow_links(self) -> None:
        """Move every held object with its link (the caller holds the lock)."""
        book = self._client.book
        robot = book.robot
        if robot is None or not book.attachments:
            return
        cid = self._client.id
        for name, a in book.attachments.items():
            pose = robot.link_pose(cid, a.link_index) @ a.object_in_link
            record = book.objects[name]
            set_base_pose(cid, record.body, record.base_frame, pose.position, pose.orientation)
            book.poses[name] = pose
