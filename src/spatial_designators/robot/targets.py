"""What a robot designator or a put-down asks the robot to reach or see, from its properties.

* :func:`parse_target`: every ``(to GOAL)`` (reach, see, or both: one base pose for all) with
  ``(obj NAME)`` (or an object designator whose grounding is a name) or ``(pose P)`` as a
  :class:`RobotTarget` (world frame, metres). ``obj``, ``pose``, ``arm`` and ``reachable-by``
  take one value each: different values of one key are refused
  (:class:`~spatial_designators.relations.properties.ConflictingValuesError`), and so is a
  designator with both ``obj`` and ``pose``;
* :func:`reach_target_function` / :func:`put_down_target_function`: where each arm's tool
  frame goes (:mod:`.grasps`), as a function of the arm and the base pose;
* :func:`reachability_robot`: whether a placement designator is checked for reachability.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..designators import Designator
from ..errors import InvalidInputError, UnknownNameError
from ..pose import Pose
from ..relations.context import UnknownObjectError
from ..relations.properties import distinct_values, single
from .grasps import grasp_pose, tool_pose_for_held_object
from .reachability import ToolTarget
from .typing import GOALS, Goal

if TYPE_CHECKING:
    from ..designators import Resolver
    from ..relations.context import PlacedInfo
    from ..world import OrientedBox, World
    from .reachability import ReachChecker, TargetFunction

ARMS = ("left", "right")
"""The PR2's arms (other robots: their spec's arm names)."""
NO_ROBOT = "none"
"""``(reachable-by none)``: no reachability check, even in a table-setting context."""


class NoRobotError(InvalidInputError):
    """A robot designator or a reachability check on a world without a robot.

    Attributes:
        description: The designator's description as text.
    """

    def __init__(self, description: str) -> None:
        self.description = description
        super().__init__(
            f"designator {description} needs a robot in the world, and it has none; add one "
            'with World.add_robot() or the scene file\'s "robot" field'
        )


@dataclass(frozen=True)
class RobotTarget:
    """The target of a robot designator.

    Attributes:
        goals: What the base pose must allow, in description order: ``"reach"``, ``"see"``
            or both.
        name: The object's name for ``(obj NAME)``, else None.
        point_in_world: The object's bounding-box centre or the pose's position, m.
        box_in_world: The object's bounding box, or None for a pose.
        tool_pose_in_world: For ``(pose ((x y z) (qx qy qz qw)))``: the tool pose to reach.
    """

    goals: tuple[Goal, ...]
    name: str | None
    point_in_world: tuple[float, float, float]
    box_in_world: OrientedBox | None = None
    tool_pose_in_world: Pose | None = None


def designator_arms(designator: Designator, arms: tuple[str, ...] = ARMS) -> tuple[str, ...]:
    """The arms a designator allows: ``(arm NAME)`` (one of ``arms``), else all of ``arms``."""
    arm = single(designator, "arm")
    if arm is None:
        return arms
    if arm not in arms:
        raise UnknownNameError("arm", arm, arms)
    return (str(arm),)


def designator_goals(designator: Designator) -> tuple[Goal, ...]:
    """Every ``(to GOAL)`` of a designator, in description order (repeats dropped).

    Raises:
        UnknownNameError: a goal is neither ``reach`` nor ``see`` (the message lists them).
    """
    goals = distinct_values(designator, "to")
    for goal in goals:
        if goal not in GOALS:
            raise UnknownNameError("robot location goal (to ...)", goal, GOALS)
    return goals


def parse_target(world: World, designator: Designator, arms: tuple[str, ...] = ARMS) -> RobotTarget:
    """The validated target of a robot designator.

    Raises:
        UnknownNameError: an unknown goal (known: reach, see), object, or arm.
        NoRobotError: the world has no robot.
        ConflictingValuesError: ``obj``, ``pose``, ``arm`` or ``reachable-by`` given twice
            with different values.
        InvalidInputError: neither or both of ``(obj NAME)`` and ``(pose P)``, or a malformed
            pose.
    """
    goals = designator_goals(designator)
    if world.robot is None:
        raise NoRobotError(designator.description_text())
    designator_arms(designator, arms)
    single(designator, "reachable-by")
    name, pose = single(designator, "obj"), single(designator, "pose")
    if name is not None and pose is not None:
        raise InvalidInputError(
            f"designator {designator.description_text()} has both (obj NAME) and (pose P); "
            "give one target"
        )
    if isinstance(name, Designator):  # an object designator: its grounding names the object
        name = name.reference()
    if name is not None:
        name = str(name)
        if name not in world.object_names:
            raise UnknownObjectError("object", name, world.object_names)
        box = world.object(name).box_in_world
        x, y, z = (float(v) for v in box.center.position)
        return RobotTarget(goals, name, (x, y, z), box)
    if pose is not None:
        from ..designators.rules import pose_from_term

        p = pose_from_term(pose)
        explicit = isinstance(pose, tuple) and len(pose) == 2  # ((x y z) (qx qy qz qw))
        return RobotTarget(goals, None, p.position, None, p if explicit else None)
    raise InvalidInputError(
        f"designator {designator.description_text()} needs (obj NAME) or (pose P)"
    )


def _grasp_function(checker: ReachChecker, box: OrientedBox) -> TargetFunction:
    hand = checker.kinematics.spec.grasp

    def grasp(arm: str, base_in_world: Pose) -> ToolTarget:
        torso = checker.torso_heights_m()[0]
        shoulder = checker.shoulder_xy_in_world(arm, base_in_world, torso)
        pose = grasp_pose(box, shoulder, hand).tool_pose_in_world
        return ToolTarget(pose_in_world=pose, rolls_rad=hand.rolls_rad)

    return grasp


def reach_target_function(target: RobotTarget, checker: ReachChecker) -> TargetFunction:
    """Tool targets of ``(to reach)``: the object's grasp, the 6D pose, or the position."""
    if target.box_in_world is not None:
        return _grasp_function(checker, target.box_in_world)
    fixed = (
        ToolTarget(pose_in_world=target.tool_pose_in_world)
        if target.tool_pose_in_world is not None
        else ToolTarget(position_in_world=target.point_in_world)
    )
    return lambda arm, base_in_world: fixed


def put_down_target_function(
    checker: ReachChecker,
    placed: PlacedInfo,
    pose_in_world: Pose,
    arms: tuple[str, ...],
) -> tuple[TargetFunction, tuple[str, ...], tuple[str, ...]]:
    """Tool targets for putting ``placed`` at ``pose_in_world``.

    * held by a link an arm moves (the PR2: ``l_...`` / ``r_...``): that arm only, the tool
      frame where the object's current offset to it puts the object at the pose (a symmetric
      one, plate or cup, may be turned about its vertical axis to face the arm: the
      reached pose then differs from the solution's in yaw only);
    * a type with geometry: its grasp (:mod:`.grasps`) with the box at the pose;
    * otherwise (no ``for``, no geometry): the tool frame origin at the pose's position.

    Returns:
        ``(target function, allowed arms, objects whose contacts with the robot are allowed)``.
    """
    world = checker.world
    name = placed.name
    allowed = () if name is None else (name,)
    holder = world.attachments.get(name) if name is not None else None
    holding_arm = None if holder is None else checker.kinematics.arm_of_link(holder)
    if name is not None and holding_arm is not None:
        arm = holding_arm
        tool = world.robot_link_pose(checker.kinematics.tool_frame_name(arm))
        object_in_tool = tool.inverse() @ world.object_pose(name)
        symmetric = placed.rotationally_symmetric

        def held(a: str, base_in_world: Pose) -> ToolTarget | None:
            if a != arm:
                return None
            shoulder = (
                checker.shoulder_xy_in_world(arm, base_in_world, checker.torso_height_m())
                if symmetric
                else None
            )
            tool = tool_pose_for_held_object(object_in_tool, pose_in_world, shoulder)
            return ToolTarget(pose_in_world=tool)

        return held, (arm,), allowed
    if placed.type is not None and placed.type in world.object_types.names:
        box = world.object_types.shape(placed.type).box_in_object.transformed(pose_in_world)
        return _grasp_function(checker, box), arms, allowed
    point = ToolTarget(position_in_world=pose_in_world.position)
    return (lambda a, b: point), arms, allowed


def reachability_robot(
    world: World, designator: Designator, table_setting_default: bool
) -> str | None:
    """The robot a placement designator must be reachable by, or None (no check).

    ``(reachable-by R)`` names it; without it, a ``(context table-setting)`` designator is
    checked when ``table_setting_default`` and the world has a robot. ``(reachable-by none)``
    and robot designators (``to``) are never checked.

    Raises:
        NoRobotError: ``(reachable-by R)`` on a world without a robot.
        UnknownNameError: ``R`` is not the world's robot.
    """
    if designator.get("to") is not None:
        return None
    value = single(designator, "reachable-by")
    robot = world.robot
    if value is None:
        if table_setting_default and robot is not None:
            return robot.name if designator.get("context") == "table-setting" else None
        return None
    if value == NO_ROBOT:
        return None
    if robot is None:
        raise NoRobotError(designator.description_text())
    if value != robot.name:
        raise UnknownNameError("robot (reachable-by ...)", value, (robot.name, NO_ROBOT))
    return robot.name


def declare_robot_keys(resolver: Resolver, keys: tuple[str, ...]) -> None:
    """Declare the robot keys, and refuse ``(to GOAL)`` combined with a placement relation.

    A base pose is sampled around its target (reach / see rings); a relation or an ``(on S)``
    could only be dropped or make the product vanish, so the combination is a typed error
    (:class:`~spatial_designators.designators.keys.ConflictingKeysError`) naming both keys.
    """
    from ..relations.rules import PLACEMENT_KEYS

    resolver.register_keys("location", keys)
    resolver.register_exclusive_keys(
        "location",
        ("to",),
        PLACEMENT_KEYS,
        "a robot base pose is sampled around its target (reach / see rings), not from "
        "relations or a surface; resolve the placement and the base pose separately",
    )
