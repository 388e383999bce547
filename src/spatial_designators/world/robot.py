"""A robot body in pybullet: its joint and link tables, limits, link poses and footprint.

Only the pybullet side lives here (names -> indices, limits, batched joint resets, link poses);
which robots exist, their arms and kinematics are the robot package's
(:mod:`spatial_designators.robot`). Any URDF loads: the world knows a robot only through a
:class:`~.robot_body.RobotBodySpec`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np
import pybullet

from ..errors import InvalidInputError, ModelLoadError, UnknownNameError
from ..pose import Pose
from ..typing import JointKind as JointKind
from .bodies import BaseFrame, link_names
from .geometry import transform_points
from .semantic_map import geometry_points
from .urdf import UrdfModel

if TYPE_CHECKING:
    from .robot_body import RobotBodySpec

MAX_PYBULLET_JOINTS = 127  # pybullet 3.2.7's getLinkState fails on bodies with 128 or more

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


class RobotModel:
    """Joint and link tables of a robot body loaded in one pybullet client (read-only).

    Attributes:
        spec: What was loaded (:class:`~.robot_body.RobotBodySpec`).
        type, name: The robot's type name (``spec.type_name``).
        urdf: The parsed URDF.
        body: The pybullet body id.
        base_link: The root link's name (the frame the world's robot base pose places).
        joints: Joint name -> :class:`JointInfo`; ``movable_joints`` names the revolute and
            prismatic ones.
        links: Link name -> pybullet link index (-1 for the base link).
        link_names: Link names by pybullet link index + 1.
        collision_links: Link indices that have collision shapes.
    """

    def __init__(self, spec: RobotBodySpec, model: UrdfModel, client: int, body: int) -> None:
        """Read the tables of ``body`` (``model`` just loaded, at the origin) from pybullet."""
        n = pybullet.getNumJoints(body, physicsClientId=client)
        if n > MAX_PYBULLET_JOINTS:
            raise ModelLoadError(
                f"robot '{spec.type_name}' has {n} joints; pybullet 3.2.7 cannot query link "
                f"states of bodies with more than {MAX_PYBULLET_JOINTS}"
            )
        self.spec = spec
        self.type = spec.type_name
        self.name = spec.type_name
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

    @functools.cached_property
    def footprint_xy_in_base(self) -> tuple[float, float, float, float]:
        """The base's footprint ``(xmin, ymin, xmax, ymax)``, m, in the base link frame.

        The rectangle around the collision shapes of the links fixed to the base link
        (:func:`base_footprint_xy`; computed on first use).
        """
        return base_footprint_xy(self.urdf)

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


def base_footprint_xy(model: UrdfModel) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` (m, root link frame) around the base's collision shapes.

    The links counted are those that fixed joints join to the root link (for a mobile robot:
    its base, not its wheels, torso or arms); a model with no collision shape there counts
    every link at zero joint positions. Read from the URDF's collision geometry (mesh hulls).
    """
    children: dict[str, list[str]] = {}
    for joint in model.joints:
        if joint.type == "fixed":
            children.setdefault(joint.parent, []).append(joint.child)
    fixed, todo = [], [model.root_link]
    while todo:
        name = todo.pop()
        fixed.append(name)
        todo += children.get(name, [])
    links = [model.links[n] for n in fixed if model.links[n].collisions]
    links = links or [link for link in model.links.values() if link.collisions]
    if not links:
        return (0.0, 0.0, 0.0, 0.0)
    xy = np.concatenate(
        [
            transform_points(link.pose_in_root @ g.origin_in_link, geometry_points(g, hull=False))[
                :, :2
            ]
            for link in links
            for g in link.collisions
        ]
    )
    (xmin, ymin), (xmax, ymax) = xy.min(axis=0), xy.max(axis=0)
    return (float(xmin), float(ymin), float(xmax), float(ymax))
