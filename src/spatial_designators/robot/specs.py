"""What the library knows of a robot type: data only (:class:`RobotSpec`), and the registry.

A robot is data plus the robot reasoning plug-in: the kinematics (:mod:`.kinematics`), IK
(:mod:`.ik`), grasps, visibility and reachability read everything robot-specific from a
:class:`RobotSpec`, so a new robot is a new spec (one data module, e.g. :mod:`.pr2`,
:mod:`.tiago`) passed to :func:`register_robot`. The world only sees the
:class:`~spatial_designators.world.robot_body.RobotBodySpec` that :func:`robot_body` makes.

Frames: ``base_footprint``-like root frames, x forward, y left, z up. Metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from ..errors import InvalidInputError, UnknownNameError
from ..world.robot_body import RobotBodySpec

ARM_JOINT_COUNT = 7
"""Every arm the solver handles has seven joints, shoulder outwards."""


@dataclass(frozen=True)
class ModelFiles:
    """Where a robot's URDF is, inside an installed distribution (never a hard-coded path).

    Attributes:
        distribution: The Python distribution shipping the model, e.g. ``example-robot-data``.
        urdf_suffix: The URDF's path inside the distribution's ``robots`` folder, e.g.
            ``pr2_description/urdf/pr2.urdf``.
        package: The ROS package name its ``package://NAME/...`` mesh paths use.
    """

    distribution: str = "example-robot-data"
    urdf_suffix: str = ""
    package: str = "example-robot-data"

    def urdf_path(self) -> Path:
        """The URDF of the installed distribution.

        Raises:
            ModelLoadError: the distribution is not installed or lacks the file.
        """
        from .model_files import distribution_robots_dir

        path = distribution_robots_dir(self.distribution, self.urdf_suffix) / self.urdf_suffix
        return path

    def package_dirs(self) -> list[Path]:
        """Folders holding a ``package`` folder, as Pinocchio's ``package_dirs`` expects."""
        from .model_files import distribution_robots_dir

        return [distribution_robots_dir(self.distribution, self.urdf_suffix).parents[1]]

    def packages(self) -> dict[str, Path]:
        """``package://NAME`` -> the folder NAME stands for (the world's URDF reader)."""
        return {self.package: self.package_dirs()[0] / self.package}


@dataclass(frozen=True)
class ArmDescription:
    """One arm: its joints, tool frame and park posture.

    Attributes:
        name: The arm's name in designators (``(arm NAME)``) and solutions, e.g. ``"left"``.
        joints: The seven URDF joint names, shoulder outwards.
        tool_frame: The URDF frame grasps put on the target (between the fingers).
        park: The park (tucked) joint angles, rad, shoulder outwards: the base collision
            check and driving use them.
    """

    name: str
    joints: tuple[str, ...]
    tool_frame: str
    park: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.joints) != ARM_JOINT_COUNT or len(self.park) != ARM_JOINT_COUNT:
            raise InvalidInputError(
                f"arm '{self.name}': {ARM_JOINT_COUNT} joints and {ARM_JOINT_COUNT} park "
                f"angles needed, got {len(self.joints)} and {len(self.park)}"
            )
        if not all(math.isfinite(v) for v in self.park):
            raise InvalidInputError(f"arm '{self.name}': park angles must be finite")

    def park_positions(self) -> dict[str, float]:
        """The park posture by joint name, rad."""
        return dict(zip(self.joints, self.park, strict=True))


@dataclass(frozen=True)
class HeadDescription:
    """The pan-tilt head and its camera.

    Attributes:
        pan_joint, tilt_joint: URDF joint names.
        pan_link, tilt_link: The links the pan and tilt joints move (their frames' origins are
            the aiming centres).
        camera_frame: The optical frame rays start from (z = viewing direction).
        tilt_down_sign: +1 when a positive tilt looks down (PR2), -1 when it looks up (TIAGo).
    """

    pan_joint: str
    tilt_joint: str
    pan_link: str
    tilt_link: str
    camera_frame: str
    tilt_down_sign: float = 1.0

    def __post_init__(self) -> None:
        if self.tilt_down_sign not in (1.0, -1.0):
            raise InvalidInputError(f"tilt_down_sign must be +1 or -1, got {self.tilt_down_sign}")


@dataclass(frozen=True)
class GraspDescription:
    """How the hand holds objects (see :mod:`.grasps` for the grasp geometry).

    The grasp poses of :mod:`.grasps` are written for a tool frame with x out of the fingers and
    the fingers closing along tool y (the PR2's); ``tool_rotation_xyzw`` turns them into this
    robot's tool frame (identity for the PR2).

    Attributes:
        opening_m: Widest object between the open fingers, m.
        top_grasp_min_height_m: A top grasp keeps the tool frame at least this high above the
            object's bottom (how far the fingertips reach past the tool frame), m.
        tool_rotation_xyzw: Rotation appended to every grasp pose (quaternion x, y, z, w).
        rolls_rad: Turns about the approach axis (tool x) that serve a grasp equally, rad:
            ``(0.0,)`` for a wrist roll without limits (the IK finds the roll), ``(0.0, pi)``
            (both closing directions) for a limited wrist roll.
    """

    opening_m: float = 0.085
    top_grasp_min_height_m: float = 0.03
    tool_rotation_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    rolls_rad: tuple[float, ...] = (0.0,)


@dataclass(frozen=True)
class RobotSpec:
    """Everything robot-specific the library uses (data only).

    Attributes:
        type_name: The robot type of scene files and ``(reachable-by TYPE)``.
        model: Its URDF and mesh packages.
        arms: Its arms, in the order they are tried when equally near.
        torso_joint: The prismatic torso lift joint.
        torso_heights_m: Torso heights a reach check tries, m, first first; empty: the
            world's current torso height only (the PR2).
        head: The head and camera.
        grasp: Hand geometry.
        base_radius_m: Radius of the circle around the base frame origin that holds the base
            (the robot's footprint with parked arms), m.
        obstacle_top_m: Environment boxes whose bottom is above this do not block the base
            (a little above the robot's height with the torso up), m.
        ignored_links: Robot links whose contacts the reach and base checks ignore (virtual
            envelopes such as TIAGo's ``hand_safety_box``, not the robot's shape).
        ik_max_restarts: Random restarts of the IK solver's default options (a chain with
            every joint limited needs more: TIAGo's).
        base_padding_m: Clearance of the base centre from furniture in base costmaps, m;
            None: the knowledge base's ``manipulation_padding_m`` / ``costmap_padding_m``.
        initial_joint_positions: Joint values set when the robot is loaded, rad or m.
    """

    type_name: str
    model: ModelFiles
    arms: tuple[ArmDescription, ...]
    torso_joint: str
    head: HeadDescription
    grasp: GraspDescription = field(default_factory=GraspDescription)
    torso_heights_m: tuple[float, ...] = ()
    base_radius_m: float = 0.5
    obstacle_top_m: float = 1.7
    base_padding_m: float | None = None
    ik_max_restarts: int = 10
    ignored_links: tuple[str, ...] = ()
    initial_joint_positions: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.arms:
            raise InvalidInputError(f"robot '{self.type_name}' needs at least one arm")
        names = [a.name for a in self.arms]
        if len(set(names)) != len(names):
            raise InvalidInputError(f"robot '{self.type_name}': arm names repeat: {names}")
        object.__setattr__(
            self, "initial_joint_positions", MappingProxyType(dict(self.initial_joint_positions))
        )

    @property
    def arm_names(self) -> tuple[str, ...]:
        """The arms' names, in spec order."""
        return tuple(a.name for a in self.arms)

    def arm(self, name: str) -> ArmDescription:
        """The arm called ``name``.

        Raises:
            UnknownNameError: no such arm (the message lists the arms).
        """
        for a in self.arms:
            if a.name == name:
                return a
        raise UnknownNameError("arm", name, self.arm_names)

    def park_positions(self) -> dict[str, float]:
        """Every arm's park posture by joint name, rad."""
        out: dict[str, float] = {}
        for a in self.arms:
            out.update(a.park_positions())
        return out

    def body(self) -> RobotBodySpec:
        """What the world needs to load this robot."""
        return RobotBodySpec(
            self.type_name,
            self.model.urdf_path(),
            self.model.packages(),
            self.initial_joint_positions,
        )


ROBOT_TYPES: tuple[str, ...] = ("pr2", "tiago")
"""The built-in robot types (:func:`register_robot` adds more; :func:`robot_types` lists all)."""

_REGISTERED: dict[str, RobotSpec] = {}


def _registry() -> dict[str, RobotSpec]:
    """The known specs; the built-in ones are imported on first use (they import this module)."""
    if not _REGISTERED:
        from .pr2 import PR2
        from .tiago import TIAGO

        builtin = {PR2.type_name: PR2, TIAGO.type_name: TIAGO}
        _REGISTERED.update({**builtin, **_REGISTERED})
    return _REGISTERED


def robot_types() -> tuple[str, ...]:
    """Every known robot type, built-in first."""
    return tuple(_registry())


def register_robot(spec: RobotSpec, *, replace: bool = False) -> None:
    """Make ``spec`` known by its type name (scene files, ``World.add_robot("NAME")``).

    Raises:
        InvalidInputError: not a RobotSpec, or the type is known and ``replace`` is False.
    """
    if not isinstance(spec, RobotSpec):
        raise InvalidInputError(f"register_robot needs a RobotSpec, got {type(spec).__name__}")
    registry = _registry()
    if spec.type_name in registry and not replace:
        raise InvalidInputError(
            f"robot type '{spec.type_name}' is already registered; pass replace=True"
        )
    registry[spec.type_name] = spec


def robot_spec(name: str) -> RobotSpec:
    """The spec of robot type ``name``.

    Raises:
        UnknownNameError: an unknown type (the message lists the known ones).
    """
    registry = _registry()
    spec = registry.get(name) if isinstance(name, str) else None
    if spec is None:
        raise UnknownNameError("robot type", name, tuple(registry))
    return spec


def robot_body(name: str) -> RobotBodySpec:
    """The world-side body of robot type ``name`` (URDF, packages, start posture).

    Raises:
        UnknownNameError: an unknown type. ModelLoadError: its model files are missing.
    """
    return robot_spec(name).body()
