"""Can a robot reach a tool target from a base pose? IK plus collision checks in the world.

A :class:`ReachChecker` answers, for a base pose ``(x, y, yaw)`` (m, m, rad, world frame) and
the torso heights of the robot's spec (``torso_heights_m``; none: the world's current torso
height, as for the PR2):

1. **base**: the robot at the base pose, every arm in its spec's park posture (the PR2:
   :data:`PR2_PARK`, the ``pr2_tuck_arms`` tucked configuration: the robot drives with tucked
   arms), penetrates neither the environment nor an object (touching is allowed, e.g. the
   floor); what it holds is left to the arm check;
2. **arm**: for each allowed arm, nearest shoulder first, and each torso height: the
   shoulder-to-wrist distance bound rejects far targets in microseconds, then damped
   least-squares IK (Pinocchio) puts the tool frame on the target (6D, or the position only;
   for a grasp, each of the hand's ``rolls_rad`` about the approach axis), then the robot with
   that arm configuration and the other arms parked must not penetrate the environment or an
   object, except the objects the gripper holds or grasps (their contacts are expected).

Every check puts the robot back (base and joints): the world is left exactly as it was.
:func:`.put_down.search_base` samples base poses from a base costmap until one passes, with
bounded work.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..errors import InvalidInputError
from ..pose import Pose, quaternion_from_axis_angle
from .pr2 import PR2_LEFT_PARK, PR2_RIGHT_PARK

if TYPE_CHECKING:
    from ..world import World
    from .ik import ArmIK, IKOptions
    from .kinematics import RobotKinematics
    from .typing import BaseXYYaw

ARM_ATTEMPTS = 2
"""IK solutions tried per arm, torso height, roll and base pose when the first one collides."""

PR2_PARK: Mapping[str, tuple[float, ...]] = {"right": PR2_RIGHT_PARK, "left": PR2_LEFT_PARK}
"""The PR2 arms' park (tucked) joint angles, shoulder outwards, rad (``pr2_tuck_arms``)."""


@dataclass(frozen=True)
class ToolTarget:
    """Where one arm's tool frame must go: a full pose, or a position (orientation free).

    Attributes:
        pose_in_world: The tool frame pose (6D target), or None.
        position_in_world: The tool frame origin (position-only target), m, or None.
        rolls_rad: Turns of ``pose_in_world`` about the tool x axis that serve equally (a
            grasp by a hand symmetric under them), tried in order, rad.
    """

    pose_in_world: Pose | None = None
    position_in_world: tuple[float, float, float] | None = None
    rolls_rad: tuple[float, ...] = (0.0,)

    def rolled(self) -> list[ToolTarget]:
        """The target once per roll (the target itself for a roll of 0)."""
        if self.pose_in_world is None:
            return [self]
        out = []
        for roll in self.rolls_rad:
            if roll == 0.0:
                out.append(ToolTarget(self.pose_in_world, None))
            else:
                turn = Pose(orientation=quaternion_from_axis_angle((1.0, 0.0, 0.0), roll))
                out.append(ToolTarget(self.pose_in_world @ turn, None))
        return out

    @property
    def point_in_world(self) -> tuple[float, float, float]:
        """The target's tool position, m."""
        if self.pose_in_world is not None:
            return self.pose_in_world.position
        assert self.position_in_world is not None  # one of the two is always set
        return self.position_in_world


TargetFunction = Callable[[str, Pose], ToolTarget | None]
"""``f(arm, base_pose_in_world) -> ToolTarget`` (None: that arm cannot be used)."""


@dataclass(frozen=True)
class ArmSolution:
    """A verified way to reach a target.

    Attributes:
        base: The base pose ``(x, y, yaw)``, m, m, rad.
        arm: The arm's name (the PR2: ``"left"`` or ``"right"``).
        joint_positions: The arm's 7 joint angles, shoulder outwards, rad.
        torso_height_m: The torso height it was solved at, m.
        target: The tool target it reaches (the roll used, for a grasp).
        joint_names: The arm's 7 URDF joint names.
        torso_joint: The torso joint's URDF name.
    """

    base: BaseXYYaw
    arm: str
    joint_positions: tuple[float, ...]
    torso_height_m: float
    target: ToolTarget
    joint_names: tuple[str, ...] = ()
    torso_joint: str = ""

    def joint_map(self) -> dict[str, float]:
        """The torso and arm joint values by URDF name, m and rad."""
        out = {self.torso_joint: self.torso_height_m} if self.torso_joint else {}
        out.update(zip(self.joint_names, self.joint_positions, strict=True))
        return out


def base_pose(base: BaseXYYaw) -> Pose:
    """The base frame pose of ``(x, y, yaw)`` on the floor."""
    return Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])


class ReachChecker:
    """IK and collision checks of the world's robot (see the module docstring).

    Thread safety: each world query holds the world's lock, but a check made of several (a
    base check, then an arm check) is not atomic; share a checker only with a world that no
    other thread changes meanwhile (the reasoner's calls hold the world's lock throughout).

    Args:
        world: The world with the robot (never changed).
        kinematics: The robot's model (its spec gives arms, park postures, torso heights).
        ik: Its IK solver.
        options: IK options of every query (e.g. fewer restarts than the default).
        park: Park joint angles per arm (rad); ``"spec"`` (default): the spec's park
            postures; None: the arms keep their current angles.
    """

    def __init__(
        self,
        world: World,
        kinematics: RobotKinematics,
        ik: ArmIK,
        options: IKOptions | None = None,
        park: Mapping[str, Sequence[float]] | Literal["spec"] | None = "spec",
    ) -> None:
        self.world = world
        self.kinematics = kinematics
        self.ik = ik
        self.options = options
        spec = kinematics.spec
        self.torso_joint = spec.torso_joint
        self._torso_heights = tuple(float(t) for t in spec.torso_heights_m)
        self._ignored = frozenset(spec.ignored_links)
        if park == "spec":
            park = {a.name: a.park for a in spec.arms}
        self._park: dict[str, float] = {}
        for arm, values in (park or {}).items():
            names = kinematics.arm_joint_names(arm)
            self._park.update(zip(names, (float(v) for v in values), strict=True))

    @property
    def park_positions(self) -> dict[str, float]:
        """The joint positions (rad) the base check uses, by joint name."""
        return dict(self._park)

    def torso_height_m(self) -> float:
        """The world robot's current torso height, m."""
        return self.world.joint_positions()[self.torso_joint]

    def torso_heights_m(self) -> tuple[float, ...]:
        """The torso heights a reach check tries, m: the spec's, else the current one."""
        return self._torso_heights or (self.torso_height_m(),)

    # --- geometry ----------------------------------------------------------------------------

    def shoulder_xy_in_world(
        self, arm: str, base_in_world: Pose, torso_height_m: float
    ) -> tuple[float, float]:
        """The (x, y) of ``arm``'s shoulder-pan joint for a base pose and torso height, m."""
        s = self.kinematics.reach(arm).shoulder_position(torso_height_m)
        p = base_in_world.transform_point(s)
        return (float(p[0]), float(p[1]))

    def arms_by_distance(
        self,
        arms: Iterable[str],
        base_in_world: Pose,
        point_in_world: Sequence[float],
        torso: float,
    ) -> list[str]:
        """``arms`` sorted by the distance of their shoulder to a point, nearest first."""

        def distance(arm: str) -> float:
            sx, sy = self.shoulder_xy_in_world(arm, base_in_world, torso)
            return math.hypot(point_in_world[0] - sx, point_in_world[1] - sy)

        return sorted(arms, key=distance)

    def within_bound(
        self, arm: str, target: ToolTarget, base_in_world: Pose, torso_height_m: float
    ) -> bool:
        """Whether the reach bound admits ``target`` (microseconds; necessary, not sufficient)."""
        reach = self.kinematics.reach(arm)
        inverse = base_in_world.inverse()
        if target.pose_in_world is not None:
            tool_in_base = inverse @ target.pose_in_world
            wrist = tool_in_base.transform_point(reach.wrist_in_tool)
            margin = 1e-3 + reach.tool_offset_m * 1e-2
            why = reach.rejection(tuple(wrist), torso_height_m, is_wrist=True, margin_m=margin)
        else:
            point = inverse.transform_point(target.point_in_world)
            why = reach.rejection(tuple(point), torso_height_m, is_wrist=False, margin_m=1e-3)
        return why is None

    def height_possible(
        self, target_fn: TargetFunction, arms: Iterable[str], base_in_world: Pose
    ) -> bool:
        """Whether some arm's reachability map admits the target's wrist height.

        The wrist height of a target does not depend on the base pose (the base moves in the
        floor plane and turns about the vertical; grasps only turn about it too), so False
        means no base pose can reach the target: the put-down search can stop before drawing
        any base. ``base_in_world`` is any base pose, to evaluate ``target_fn``. Every torso
        height tried (:meth:`torso_heights_m`) counts. Reads the world (through
        ``target_fn``) under its lock; the maps are immutable.

        Raises:
            UnknownNameError: an unknown arm.
        """
        heights = self.torso_heights_m()
        for arm in arms:
            target = target_fn(arm, base_in_world)
            if target is None:
                continue
            reach_map = self.kinematics.reach_map(arm)
            reach = self.kinematics.reach(arm)
            for rolled in target.rolled():  # each roll of a grasp puts the wrist elsewhere
                if rolled.pose_in_world is not None:
                    z = float(rolled.pose_in_world.transform_point(reach.wrist_in_tool)[2])
                    low = high = z
                else:
                    z = float(rolled.point_in_world[2])
                    low, high = z - reach.tool_offset_m, z + reach.tool_offset_m
                if any(reach_map.admits_heights(low, high, torso) for torso in heights):
                    return True
        return False

    # --- collision checks --------------------------------------------------------------------

    def base_is_free(self, base: BaseXYYaw) -> bool:
        """Whether the robot at ``base`` with parked arms penetrates nothing.

        Objects the robot holds are not checked here (tucked, they may stick out of the
        footprint); the arm check puts them where they go.
        """
        report = self.world.robot_collisions(base=base, joint_positions=self._park or None)
        held = set(self.world.attachments)
        ignored = self._ignored
        return not any(
            c.part not in held and c.part not in ignored
            for c in report.penetrating("environment", "object")
        )

    def arm_is_free(
        self,
        base: BaseXYYaw,
        arm: str,
        joint_positions: Sequence[float],
        allowed_objects: Iterable[str] = (),
        torso_height_m: float | None = None,
    ) -> bool:
        """Whether the robot at ``base`` with ``arm`` so (other arm parked) penetrates nothing.

        Penetrations of the objects in ``allowed_objects`` (the one being grasped) are allowed.
        ``torso_height_m`` (m) replaces the world's torso height for the check.
        """
        names = self.kinematics.arm_joint_names(arm)
        joints = dict(self._park)
        if torso_height_m is not None:
            joints[self.torso_joint] = torso_height_m
        joints.update(zip(names, (float(v) for v in joint_positions), strict=True))
        report = self.world.robot_collisions(base=base, joint_positions=joints)
        allowed = set(allowed_objects)
        ignored = self._ignored
        return not any(
            (c.category == "environment" or c.body not in allowed) and c.part not in ignored
            for c in report.penetrating("environment", "object")
        )

    def still_free(
        self,
        base: BaseXYYaw,
        arm: str,
        joint_positions: Mapping[str, float],
        allowed_objects: Iterable[str] = (),
    ) -> bool:
        """Whether a solution found earlier is still collision-free in the world as it is now.

        ``base`` (m, m, rad), ``arm`` and ``joint_positions`` (torso m and arm rad by URDF
        name, :meth:`ArmSolution.joint_map`, a placement's ``joint_positions``): the base check
        with parked arms and the arm check at those joints, as when it was found; its IK stays
        valid (the robot's kinematics do not change). One ms instead of a new base search's
        tens: a scene that gains objects away from the robot keeps its solutions.

        Thread safety: each of its two world queries holds the world's lock; together they
        are not atomic (another thread may change the world between them).

        Raises:
            InvalidInputError: ``joint_positions`` lacks one of the arm's joints (or the
                torso's, for a robot whose spec lists torso heights).
            UnknownNameError: an unknown arm.
        """
        names = self.kinematics.arm_joint_names(arm)
        missing = [n for n in names if n not in joint_positions]
        if missing:
            raise InvalidInputError(f"joint_positions lacks the {arm} arm's joints {missing}")
        joints = tuple(float(joint_positions[n]) for n in names)
        torso = None
        if self._torso_heights:  # solved at one of the spec's torso heights: that one
            if self.torso_joint not in joint_positions:
                raise InvalidInputError(
                    f"joint_positions lacks the torso joint {self.torso_joint!r}"
                )
            torso = float(joint_positions[self.torso_joint])
        return self.base_is_free(base) and self.arm_is_free(
            base, arm, joints, allowed_objects, torso
        )

    def solution_boxes(self, base: BaseXYYaw, joint_positions: Mapping[str, float]) -> np.ndarray:
        """The robot's link boxes ``(n, 2, 3)`` (m) in both checks of :meth:`still_free`.

        At ``base`` with parked arms, and with the other arms parked and ``joint_positions``
        (torso m, arm rad, by URDF name) set: an object whose bounding box meets none of them
        cannot change :meth:`still_free`'s answer.

        Raises:
            WorldError: the world has no robot. UnknownNameError: an unknown joint.
        """
        joints = dict(self._park)
        joints.update({k: float(v) for k, v in joint_positions.items()})
        if not self._torso_heights:
            joints.pop(self.torso_joint, None)
        parked = self.world.robot_boxes(base=base, joint_positions=self._park or None)
        reaching = self.world.robot_boxes(base=base, joint_positions=joints)
        return np.concatenate([parked, reaching])

    # --- solving -----------------------------------------------------------------------------

    def solve_arm(
        self,
        base: BaseXYYaw,
        arm: str,
        target: ToolTarget,
        rng: np.random.Generator,
        allowed_objects: Iterable[str] = (),
    ) -> ArmSolution | None:
        """IK for ``arm`` from ``base`` and the arm collision check; None when either fails.

        Torso heights (:meth:`torso_heights_m`) whose reach bound admits the target are tried
        in order, and each roll of the target. A configuration that collides is retried once
        from a random start (``ARM_ATTEMPTS``): IK may find the other elbow posture, which
        often clears the support's edge.
        """
        pose = base_pose(base)
        heights = self.torso_heights_m()
        for torso in heights:
            if len(heights) > 1 and not self.within_bound(arm, target, pose, torso):
                continue
            for rolled in target.rolled():
                solution = self._solve_at(base, pose, arm, rolled, torso, rng, allowed_objects)
                if solution is not None:
                    return solution
        return None

    def _solve_at(
        self,
        base: BaseXYYaw,
        pose: Pose,
        arm: str,
        target: ToolTarget,
        torso: float,
        rng: np.random.Generator,
        allowed_objects: Iterable[str],
    ) -> ArmSolution | None:
        initial = None
        torso_override = torso if self._torso_heights else None
        for _ in range(ARM_ATTEMPTS):
            if target.pose_in_world is not None:
                result = self.ik.solve(
                    arm,
                    target.pose_in_world,
                    torso,
                    initial=initial,
                    rng=rng,
                    base_pose_in_world=pose,
                    options=self.options,
                )
            else:
                result = self.ik.solve_position(
                    arm,
                    target.point_in_world,
                    torso,
                    initial=initial,
                    rng=rng,
                    base_pose_in_world=pose,
                    options=self.options,
                )
            if not result.success or result.joint_positions is None:
                return None
            joints = tuple(float(v) for v in result.joint_positions)
            if self.arm_is_free(base, arm, joints, allowed_objects, torso_override):
                return ArmSolution(
                    base,
                    arm,
                    joints,
                    torso,
                    target,
                    self.kinematics.arm_joint_names(arm),
                    self.torso_joint,
                )
            initial = self.kinematics.random_arm_configuration(arm, rng)
        return None

    def candidates(
        self, base: BaseXYYaw, target_fn: TargetFunction, arms: Iterable[str]
    ) -> list[tuple[str, ToolTarget]]:
        """The arms whose target passes the reach bound from ``base``, nearest shoulder first.

        The bound is checked at every torso height tried (:meth:`torso_heights_m`).
        """
        heights = self.torso_heights_m()
        torso = heights[0]
        pose = base_pose(base)
        found: list[tuple[str, ToolTarget]] = []
        for arm in arms:
            target = target_fn(arm, pose)
            if target is not None and any(self.within_bound(arm, target, pose, t) for t in heights):
                found.append((arm, target))
        if len(found) > 1:
            order = self.arms_by_distance(
                [a for a, _ in found], pose, found[0][1].point_in_world, torso
            )
            found.sort(key=lambda c: order.index(c[0]))
        return found

    def solve(
        self,
        base: BaseXYYaw,
        candidates: Sequence[tuple[str, ToolTarget]],
        rng: np.random.Generator,
        allowed_objects: Iterable[str] = (),
        *,
        check_base: bool = True,
    ) -> ArmSolution | None:
        """The first of ``candidates`` (from :meth:`candidates`) whose arm reaches its target.

        With ``check_base`` (default) the parked-arms base check runs first.
        """
        if not candidates or (check_base and not self.base_is_free(base)):
            return None
        allowed = tuple(allowed_objects)
        for arm, target in candidates:
            solution = self.solve_arm(base, arm, target, rng, allowed)
            if solution is not None:
                return solution
        return None


def search_base(*args: Any, **kwargs: Any) -> ArmSolution | None:
    """:func:`.put_down.search_base` (kept here for old imports)."""
    from .put_down import search_base as search

    return search(*args, **kwargs)
