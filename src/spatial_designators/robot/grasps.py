"""Grasps: where a robot's tool frame goes to hold an object (world frame, metres, radians).

The poses are written for a tool frame between the fingertips with x pointing out of the
gripper and the fingers closing along y (the PR2's ``l_gripper_tool_frame`` /
``r_gripper_tool_frame``); a robot's :class:`~.specs.GraspDescription` appends its own rotation
(TIAGo's Hey5 closes along tool z: Rx(-pi/2)) and sets the opening and the top-grasp height. The
PR2's wrist roll is continuous, so a rotation of a grasp about the tool's x axis costs its arm
nothing; a limited wrist roll (TIAGo) is offered the grasp turned a half turn too (``rolls_rad``,
applied by the reach checker).

Two grasps, chosen from the object's bounding box (``box_in_world``):

* **side** (cup, mug: upright objects at least ``SIDE_GRASP_MIN_HEIGHT_M`` tall whose narrower
  horizontal extent fits between the open fingers, ``GRIPPER_OPENING_M``): the tool frame on the
  box's vertical axis at ``SIDE_GRASP_HEIGHT_FRACTION`` of its height, x along the approach (from
  the arm's shoulder to the object) pitched ``SIDE_GRASP_PITCH_RAD`` down, so that the forearm
  clears the support's edge (a level forearm just above a counter top hits it), fingers closing
  horizontally;
* **top** (everything else: plate, bowl, fork, knife, spoon): the tool frame at the top of the
  object (at least ``TOP_GRASP_MIN_HEIGHT_M`` above its bottom), x pointing down. An object too
  wide for the open gripper on both axes (plate, bowl) is held at its **rim**: the grasp point
  is the rim point nearest the shoulder, ``RIM_INSET_M`` inside the box, fingers closing
  radially; a narrow one (cutlery) is held at its centre with the fingers closing across its
  narrow axis.

A put-down of an object grasped this way needs the tool at ``grasp_pose(box at the put-down
pose)``; an object already held by the robot keeps its real offset to the tool frame instead
(:func:`tool_pose_for_held_object`; a rotationally symmetric one may turn about its axis).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..pose import Pose, Quaternion, quaternion_from_axis_angle, quaternion_multiply
from ..pose import quaternion_from_yaw as _yaw_q
from .typing import GRASP_KINDS as GRASP_KINDS
from .typing import GraspKind

if TYPE_CHECKING:
    from ..world.geometry import OrientedBox
    from .specs import GraspDescription

GRIPPER_OPENING_M = 0.085
"""Largest object width between the PR2's open fingers, m."""
SIDE_GRASP_MIN_HEIGHT_M = 0.05
"""Objects lower than this are grasped from the top, m."""
RIM_INSET_M = 0.02
"""How far inside the rim a rim grasp holds a wide flat object, m."""
SIDE_GRASP_HEIGHT_FRACTION = 0.6
"""Height of a side grasp above the object's bottom, as a fraction of its height."""
SIDE_GRASP_PITCH_RAD = 0.3
"""Downward pitch of a side grasp's approach, rad (~17 deg)."""
HELD_OFF_AXIS_M = 0.01
"""A held object's grip counts as off its vertical axis (a rim grip) beyond this, m."""
TOP_GRASP_MIN_HEIGHT_M = 0.03
"""A top grasp keeps the tool frame at least this high above the object's bottom, m: the
fingertips reach ~2 cm past the tool frame, so they stay clear of the support."""

# Tool x down, tool y along world x: the top grasp with closing direction yaw 0.
_TOP_DOWN: Quaternion = quaternion_multiply(
    quaternion_from_axis_angle((0.0, 1.0, 0.0), math.pi / 2),
    quaternion_from_axis_angle((1.0, 0.0, 0.0), math.pi / 2),
)


@dataclass(frozen=True)
class Grasp:
    """A grasp of one object.

    Attributes:
        kind: ``"top"`` or ``"side"``.
        tool_pose_in_world: Where the tool frame goes, world frame.
    """

    kind: GraspKind
    tool_pose_in_world: Pose


def _horizontal_axes(box: OrientedBox) -> tuple[np.ndarray, np.ndarray, float, float, float]:
    """The box's two most horizontal axes (unit 2-D), their full extents and its height, m."""
    from ..pose import rotation_matrix

    r = rotation_matrix(box.center.orientation)
    half = np.asarray(box.half_extents_m)
    up = int(np.argmax(np.abs(r[2])))
    i, j = (up + 1) % 3, (up + 2) % 3
    ai, aj = r[:2, i], r[:2, j]
    ni, nj = float(np.linalg.norm(ai)), float(np.linalg.norm(aj))
    ai = ai / ni if ni > 1e-9 else np.array([1.0, 0.0])
    aj = aj / nj if nj > 1e-9 else np.array([-ai[1], ai[0]])
    height = float(2.0 * np.abs(r[2]) @ half)
    return ai, aj, float(2 * half[i]), float(2 * half[j]), height


def grasp_kind(box: OrientedBox, hand: GraspDescription | None = None) -> GraspKind:
    """The grasp suited to an object with bounding box ``box`` (see the module docstring).

    ``hand`` gives the gripper opening (default: the PR2's ``GRIPPER_OPENING_M``).
    """
    opening = GRIPPER_OPENING_M if hand is None else hand.opening_m
    _, _, ei, ej, height = _horizontal_axes(box)
    return "side" if height >= SIDE_GRASP_MIN_HEIGHT_M and min(ei, ej) <= opening else "top"


def top_grasp_orientation(closing_yaw_rad: float) -> Quaternion:
    """Tool x pointing down, the fingers closing along the horizontal direction ``closing_yaw``."""
    return quaternion_multiply(_yaw_q(closing_yaw_rad), _TOP_DOWN)


def grasp_pose(
    box: OrientedBox,
    approach_from_xy: tuple[float, float],
    hand: GraspDescription | None = None,
) -> Grasp:
    """The grasp of an object with world bounding box ``box`` by an arm at ``approach_from_xy``.

    Args:
        box: The object's bounding box in the world (e.g. ``WorldObject.box_in_world``).
        approach_from_xy: Where the arm comes from (its shoulder's x, y), m.
        hand: The robot's hand (opening, top-grasp height, tool rotation); default the PR2's.
    """
    grasp = _grasp_pose(box, approach_from_xy, hand)
    if hand is None or hand.tool_rotation_xyzw == (0.0, 0.0, 0.0, 1.0):
        return grasp
    turned = grasp.tool_pose_in_world @ Pose(orientation=hand.tool_rotation_xyzw)
    return Grasp(grasp.kind, turned)


def _grasp_pose(
    box: OrientedBox, approach_from_xy: tuple[float, float], hand: GraspDescription | None
) -> Grasp:
    opening = GRIPPER_OPENING_M if hand is None else hand.opening_m
    top_min = TOP_GRASP_MIN_HEIGHT_M if hand is None else hand.top_grasp_min_height_m
    centre = np.asarray(box.center.position, dtype=float)
    ai, aj, ei, ej, height = _horizontal_axes(box)
    ax, ay = float(approach_from_xy[0]), float(approach_from_xy[1])
    to_object = centre[:2] - (ax, ay)
    approach_yaw = math.atan2(to_object[1], to_object[0])
    if grasp_kind(box, hand) == "side":
        z = centre[2] + (SIDE_GRASP_HEIGHT_FRACTION - 0.5) * height
        pitched = quaternion_multiply(
            _yaw_q(approach_yaw), quaternion_from_axis_angle((0.0, 1.0, 0.0), SIDE_GRASP_PITCH_RAD)
        )
        return Grasp("side", Pose((centre[0], centre[1], z), pitched))
    top = float(centre[2] + max(0.5 * height, top_min - 0.5 * height))
    if min(ei, ej) > opening:  # a rim grasp at the rim point nearest the arm
        radius = 0.5 * min(ei, ej) - RIM_INSET_M
        d = float(np.linalg.norm(to_object))
        toward_arm = -to_object / d if d > 1e-9 else np.array([-1.0, 0.0])
        point = centre[:2] + radius * toward_arm
        closing = math.atan2(-toward_arm[1], -toward_arm[0])
        return Grasp("top", Pose((point[0], point[1], top), top_grasp_orientation(closing)))
    narrow = ai if ei <= ej else aj  # close across the narrow axis
    closing = math.atan2(narrow[1], narrow[0])
    return Grasp("top", Pose((centre[0], centre[1], top), top_grasp_orientation(closing)))


def tool_pose_for_held_object(
    object_in_tool: Pose,
    object_pose_in_world: Pose,
    approach_from_xy: tuple[float, float] | None = None,
) -> Pose:
    """Where the tool frame goes to put a held object at ``object_pose_in_world``.

    Args:
        object_in_tool: The held object's frame in the tool frame (fixed while held).
        object_pose_in_world: The object's desired pose in the world.
        approach_from_xy: For a rotationally symmetric object, whose yaw does not matter: the
            arm's shoulder (x, y), m. The put-down pose is then turned about the vertical
            through its origin so that the grip faces the arm: a grip off the object's axis
            (a rim) comes nearest the shoulder, a grip on it points away from the shoulder (a
            vertical tool needs no turn: the wrist roll does it).
    """
    tool = object_pose_in_world @ object_in_tool.inverse()
    if approach_from_xy is None:
        return tool
    ox, oy = object_pose_in_world.x, object_pose_in_world.y
    ax, ay = float(approach_from_xy[0]), float(approach_from_xy[1])
    dx, dy = tool.x - ox, tool.y - oy
    if math.hypot(dx, dy) > HELD_OFF_AXIS_M:
        current, wanted = math.atan2(dy, dx), math.atan2(ay - oy, ax - ox)
    else:
        from ..pose import rotation_matrix

        x_axis = rotation_matrix(tool.orientation)[:, 0]
        if math.hypot(x_axis[0], x_axis[1]) < 0.1:
            return tool
        current, wanted = math.atan2(x_axis[1], x_axis[0]), math.atan2(oy - ay, ox - ax)
    turn = Pose((ox, oy, 0.0)) @ Pose(orientation=_yaw_q(wanted - current)) @ Pose((-ox, -oy, 0.0))
    return turn @ tool
