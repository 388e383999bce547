"""The robot in the projection world: the PR2 URDF in pybullet, joint and link tables.

Only the pybullet side lives here (names -> indices, limits, batched joint resets, link poses);
kinematics and IK are Pinocchio's (``spatial_designators.robot``). The PR2 URDF of the installed
example-robot-data names its meshes ``package://example-robot-data/robots/...``; they are
resolved to absolute paths in a resolved copy of the URDF that pybullet loads.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Literal

import pybullet

from ..errors import InvalidInputError, ModelLoadError, UnknownNameError
from ..pose import Pose
from .bodies import BaseFrame, link_names
from .urdf import UrdfModel, read_urdf

ROBOT_TYPES: tuple[str, ...] = ("pr2",)
PR2_TORSO_JOINT = "torso_lift_joint"
MAX_PYBULLET_JOINTS = 127  # pybullet 3.2.7's getLinkState fails on bodies with 128 or more

JointKind = Literal["revolute", "prismatic", "fixed", "other"]
_KINDS: dict[int, JointKind] = {
    pybullet.JOINT_REVOLUTE: "revolute",
    pybullet.JOINT_PRISMATIC: "prismatic",
    pybullet.JOINT_FIXED: "fixed",
}


@dataclass(frozen=True)
class JointInfo:
    """A robot joint: pybullet index, kind, limits (rad or m; +-inf when unlimited)."""

    name: str
    index: int
    kind: JointKind
    lower: float
    upper: float
    max_velocity: float
    max_effort: float
    child_link: str

    def check(self, value: float) -> float:
        """Return ``value`` as a float if finite and within the limits (1e-9 slack).

        Raises:
            InvalidInputError: not a number, not finite, or outside the limits.
        """
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError) as e:
            raise InvalidInputError(
                f"joint '{self.name}': position must be a finite number, got {value!r:.60}"
            ) from e
        if not math.isfinite(v):
            raise InvalidInputError(f"joint '{self.name}': position must be finite, got {value!r}")
        if not (self.lower - 1e-9 <= v <= self.upper + 1e-9):
            raise InvalidInputError(
                f"joint '{self.name}': position {v} outside its limits [{self.lower}, {self.upper}]"
            )
        return v


def robot_urdf(robot_type: str) -> UrdfModel:
    """Parse the URDF of a known robot type (only ``"pr2"``) with its packages resolved."""
    if robot_type != "pr2":
        raise UnknownNameError("robot type", robot_type, ROBOT_TYPES)
    from ..robot.model_files import pr2_package_dirs, pr2_urdf_path

    packages = {"example-robot-data": Path(pr2_package_dirs()[0]) / "example-robot-data"}
    return read_urdf(pr2_urdf_path(), packages)


class RobotModel:
    """Joint and link tables of a robot body loaded in one pybullet client (read-only)."""

    def __init__(self, robot_type: str, model: UrdfModel, client: int, body: int) -> None:
        """Read the tables of ``body`` (the loaded ``model``) from pybullet."""
        n = pybullet.getNumJoints(body, physicsClientId=client)
        if n > MAX_PYBULLET_JOINTS:
            raise ModelLoadError(
                f"robot '{robot_type}' has {n} joints; pybullet 3.2.7 cannot query link states "
                f"of bodies with more than {MAX_PYBULLET_JOINTS}"
            )
        self.type = robot_type
        self.name = robot_type
        self.urdf = model
        self.body = body
        self.base_frame = BaseFrame.of(client, body)
        names = link_names(client, body)
        self.base_link = names[0]
        joints: dict[str, JointInfo] = {}
        for i in range(n):
            info = pybullet.getJointInfo(body, i, physicsClientId=client)
            kind = _KINDS.get(info[2], "other")
            lower, upper = float(info[8]), float(info[9])
            if kind != "fixed" and lower > upper:  # pybullet's marker of an unlimited joint
                lower, upper = -math.inf, math.inf
            joints[info[1].decode()] = JointInfo(
                info[1].decode(),
                i,
                kind,
                lower,
                upper,
                float(info[11]),
                float(info[10]),
                names[i + 1],
            )
        self.joints: Mapping[str, JointInfo] = MappingProxyType(joints)
        self.links: Mapping[str, int] = MappingProxyType({nm: i - 1 for i, nm in enumerate(names)})
        self.link_names = names
        self.movable_joints: tuple[str, ...] = tuple(
            j.name for j in joints.values() if j.kind in ("revolute", "prismatic")
        )
        self.collision_links: tuple[int, ...] = tuple(
            i - 1
            for i in range(len(names))
            if pybullet.getCollisionShapeData(body, i - 1, physicsClientId=client)
        )

    def joint(self, name: str) -> JointInfo:
        """Return the joint called ``name``; :class:`UnknownNameError` lists the joints."""
        try:
            return self.joints[name]
        except KeyError:
            raise UnknownNameError(f"joint of {self.name}", name, self.movable_joints) from None

    def link_index(self, name: str) -> int:
        """Return the pybullet link index of ``name`` (-1 for the base link)."""
        try:
            return self.links[name]
        except KeyError:
            raise UnknownNameError(f"link of {self.name}", name, self.links) from None

    def read_joint_positions(self, client: int) -> dict[str, float]:
        """Read the positions of the movable joints (rad or m) from pybullet."""
        indices = [self.joints[n].index for n in self.movable_joints]
        states = pybullet.getJointStates(self.body, indices, physicsClientId=client)
        return {n: float(s[0]) for n, s in zip(self.movable_joints, states, strict=True)}

    def reset_joints(self, client: int, positions: Mapping[str, float]) -> None:
        """Set joint positions (already checked) in one batched pybullet call, zero velocity."""
        if not positions:
            return
        indices = [self.joints[n].index for n in positions]
        values = [[v] for v in positions.values()]
        pybullet.resetJointStatesMultiDof(
            self.body,
            jointIndices=indices,
            targetValues=values,
            targetVelocities=[[0.0]] * len(values),
            physicsClientId=client,
        )

    def link_pose(self, client: int, link_index: int) -> Pose:
        """World pose of a link frame (the URDF link frame, not its inertial frame)."""
        if link_index < 0:
            p, q = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=client)
            if not self.base_frame.is_identity:
                inv = pybullet.invertTransform(
                    self.base_frame.position_in_link, self.base_frame.orientation_in_link
                )
                p, q = pybullet.multiplyTransforms(p, q, *inv)
            return Pose(p, q)
        state = pybullet.getLinkState(
            self.body, link_index, computeForwardKinematics=True, physicsClientId=client
        )
        return Pose(state[4], state[5])
