"""Can the PR2 reach a tool target from a base pose? IK plus collision checks in the world.

A :class:`ReachChecker` answers, for a base pose ``(x, y, yaw)`` (m, m, rad, world frame) and
the robot's current torso height:

1. **base**: the robot at the base pose, both arms in the park posture (:data:`PR2_PARK`, the
   ``pr2_tuck_arms`` tucked configuration: the robot drives with tucked arms), penetrates
   neither the environment nor an object (touching is allowed, e.g. the floor); what it holds
   is left to the arm check;
2. **arm**: for each allowed arm, nearest shoulder first: the shoulder-to-wrist distance bound
   rejects far targets in microseconds, then damped least-squares IK (Pinocchio) puts the tool
   frame on the target (6D, or the position only), then the robot with that arm configuration
   and the other arm parked must not penetrate the environment or an object, except the
   objects the gripper holds or grasps (their contacts are expected).

Every check puts the robot back (base and joints): the world is left exactly as it was.
:func:`search_base` samples base poses from a base costmap until one passes, with bounded work.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..costmaps import LocationCostmap, RandomSampler
from ..errors import InvalidDistributionError
from ..pose import Pose

if TYPE_CHECKING:
    from ..world import World
    from .ik import PR2IK, IKOptions
    from .kinematics import Arm, PR2Kinematics
    from .typing import BaseXYYaw

ARM_ATTEMPTS = 2
"""IK solutions tried per arm and base pose when the first one collides."""

PR2_PARK: Mapping[str, tuple[float, ...]] = {
    "right": (-0.023593, 1.1072800, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436),
    "left": (0.06024, 1.248526, 1.789070, -1.683386, -1.7343417, -0.0962141, -0.0864407),
}
"""The arms' park (tucked) joint angles, shoulder outwards, rad (``pr2_tuck_arms``)."""


@dataclass(frozen=True)
class ToolTarget:
    """Where one arm's tool frame must go: a full pose, or a position (orientation free).

    Attributes:
        pose_in_world: The tool frame pose (6D target), or None.
        position_in_world: The tool frame origin (position-only target), m, or None.
    """

    pose_in_world: Pose | None = None
    position_in_world: tuple[float, float, float] | None = None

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
        arm: ``"left"`` or ``"right"``.
        joint_positions: The arm's 7 joint angles, shoulder outwards, rad.
        torso_height_m: The torso height it was solved at, m.
        target: The tool target it reaches.
    """

    base: BaseXYYaw
    arm: str
    joint_positions: tuple[float, ...]
    torso_height_m: float
    target: ToolTarget


def base_pose(base: BaseXYYaw) -> Pose:
    """The base frame pose of ``(x, y, yaw)`` on the floor."""
    return Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])


class ReachChecker:
    """IK and collision checks of the world's PR2 (see the module docstring).

    Args:
        world: The world with the robot (never changed).
        kinematics: The PR2 model.
        ik: Its IK solver.
        options: IK options of every query (e.g. fewer restarts than the default).
        park: Park joint angles per arm (rad); None: the arms keep their current angles.
    """

    def __init__(
        self,
        world: World,
        kinematics: PR2Kinematics,
        ik: PR2IK,
        options: IKOptions | None = None,
        park: Mapping[str, Sequence[float]] | None = PR2_PARK,
    ) -> None:
        self.world = world
        self.kinematics = kinematics
        self.ik = ik
        self.options = options
        self._park: dict[str, float] = {}
        for arm, values in (park or {}).items():
            names = kinematics.arm_joint_names(arm)  # type: ignore[arg-type]
            self._park.update(zip(names, (float(v) for v in values), strict=True))

    @property
    def park_positions(self) -> dict[str, float]:
        """The joint positions (rad) the base check uses, by joint name."""
        return dict(self._park)

    # --- geometry ----------------------------------------------------------------------------

    def shoulder_xy_in_world(
        self, arm: str, base_in_world: Pose, torso_height_m: float
    ) -> tuple[float, float]:
        """The (x, y) of ``arm``'s shoulder-pan joint for a base pose and torso height, m."""
        s = self.kinematics.reach(arm).shoulder_position(torso_height_m)  # type: ignore[arg-type]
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
        reach = self.kinematics.reach(arm)  # type: ignore[arg-type]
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

    # --- collision checks --------------------------------------------------------------------

    def base_is_free(self, base: BaseXYYaw) -> bool:
        """Whether the robot at ``base`` with parked arms penetrates nothing.

        Objects the robot holds are not checked here (tucked, they may stick out of the
        footprint); the arm check puts them where they go.
        """
        report = self.world.robot_collisions(base=base, joint_positions=self._park or None)
        held = set(self.world.attachments)
        return not any(c.part not in held for c in report.penetrating("environment", "object"))

    def arm_is_free(
        self,
        base: BaseXYYaw,
        arm: str,
        joint_positions: Sequence[float],
        allowed_objects: Iterable[str] = (),
    ) -> bool:
        """Whether the robot at ``base`` with ``arm`` so (other arm parked) penetrates nothing.

        Penetrations of the objects in ``allowed_objects`` (the one being grasped) are allowed.
        """
        names = self.kinematics.arm_joint_names(arm)  # type: ignore[arg-type]
        joints = dict(self._park)
        joints.update(zip(names, (float(v) for v in joint_positions), strict=True))
        report = self.world.robot_collisions(base=base, joint_positions=joints)
        allowed = set(allowed_objects)
        return not any(
            c.category == "environment" or c.body not in allowed
            for c in report.penetrating("environment", "object")
        )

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

        A configuration that collides is retried once from a random start (``ARM_ATTEMPTS``):
        IK may find the other elbow posture, which often clears the support's edge.
        """
        torso = self.world.torso_height_m
        pose = base_pose(base)
        arm_name: Arm = arm  # type: ignore[assignment]
        initial = None
        for _ in range(ARM_ATTEMPTS):
            if target.pose_in_world is not None:
                result = self.ik.solve(
                    arm_name,
                    target.pose_in_world,
                    torso,
                    initial=initial,
                    rng=rng,
                    base_pose_in_world=pose,
                    options=self.options,
                )
            else:
                result = self.ik.solve_position(
                    arm_name,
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
            if self.arm_is_free(base, arm, joints, allowed_objects):
                return ArmSolution(base, arm, joints, torso, target)
            initial = self.kinematics.random_arm_configuration(arm_name, rng)
        return None

    def candidates(
        self, base: BaseXYYaw, target_fn: TargetFunction, arms: Iterable[str]
    ) -> list[tuple[str, ToolTarget]]:
        """The arms whose target passes the reach bound from ``base``, nearest shoulder first."""
        torso = self.world.torso_height_m
        pose = base_pose(base)
        found: list[tuple[str, ToolTarget]] = []
        for arm in arms:
            target = target_fn(arm, pose)
            if target is not None and self.within_bound(arm, target, pose, torso):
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


def search_base(
    checker: ReachChecker,
    costmap: LocationCostmap,
    target_fn: TargetFunction,
    arms: Iterable[str],
    rng: np.random.Generator,
    allowed_objects: Iterable[str] = (),
    *,
    max_candidates: int = 20,
    max_samples: int = 200,
) -> ArmSolution | None:
    """Sample base poses from ``costmap`` until one reaches the target; None if none does.

    Poses are drawn at random (weighted by the costmap, from ``rng``). A pose whose targets all
    fail the reach bound costs microseconds and only counts towards ``max_samples``; the others
    (base collision check, IK, arm collision check) count towards ``max_candidates``.
    """
    arms = tuple(arms)
    allowed = tuple(allowed_objects)
    try:
        poses = costmap.poses(RandomSampler(), rng)
        costmap.window_matrix  # noqa: B018 - a vanished product means no base pose at all
    except InvalidDistributionError:
        return None
    checked = 0
    for drawn, pose in enumerate(poses):
        if drawn >= max_samples or checked >= max_candidates:
            return None
        base = (pose.x, pose.y, pose.yaw)
        candidates = checker.candidates(base, target_fn, arms)
        if not candidates:
            continue
        checked += 1
        solution = checker.solve(base, candidates, rng, allowed)
        if solution is not None:
            return solution
    return None
