"""Robot location designators and the ``(reachable-by ROBOT)`` check (cram-reference 7.1, 9.4).

Designators (keys ``to``, ``obj``, ``pose``, ``arm``):

* ``((to reach) (obj NAME))``, ``((to reach) (pose P))``: base poses ``(x, y, 0, yaw)`` from
  which the robot reaches the target: the object's grasp (:mod:`.grasps`; top grasp for plates
  and cutlery, side grasp for cups), or ``P``: 6D when ``P`` is ``((x y z) (qx qy qz qw))``,
  the position only when it is ``(x y z)``. ``(arm left|right)`` restricts the arm;
* ``((to see) (obj NAME))``, ``((to see) (pose P))``: base poses from which the head camera
  sees the target (:mod:`.visibility`, at least half of the rays unoccluded);
* ``((to see) (to reach) (obj NAME))``: several goals, one base pose that serves them all.
  Its ring is the intersection of the goals' rings (the reach ring, 0.2-1.0 m, inside the see
  ring, 0.2-3.0 m; the larger padding) and the validators of every goal run on each
  candidate. An unknown goal is an :class:`~spatial_designators.errors.UnknownNameError`
  listing the known ones; a target off the costmap is an
  :class:`~spatial_designators.costmaps.OutsideCostmapError`.

Their costmap is :mod:`.base_costmap` (ring, free floor, gaussian, facing yaws, z 0), sampled
at random (weighted, from the resolver's seeded generator: varied candidates, so one blocked
spot does not stall the search). Validators, cheapest first:

* ``robot-location-on-floor`` (1): z < 5 cm (CRAM 9.4);
* ``robot-location-geometry`` (5): distance to the target within the ring and yaw within
  ``step * ceil(samples / 2)`` of facing it (CRAM's reachable / visible location validators);
* ``robot-arm-reach-bound`` (5.5, reach): some arm's shoulder-to-wrist bound admits the grasp
  (microseconds; spares the collision checks of the many far candidates);
* ``robot-base-collision`` (6): the robot there, arms tucked, penetrates nothing;
* ``robot-visibility`` (6.5, see): the target is visible; the solution carries ``base``;
* ``robot-reach`` (7, reach): IK finds a collision-free arm configuration
  (:mod:`.reachability`); the solution carries ``base``, ``arm`` and ``joint_positions``.

``(reachable-by pr2)`` on a put-down designator (any placement with ``for``, e.g.
``((right-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))``) adds the validator
``reachable-by`` (8): the put-down pose is valid only if a base pose exists from which an arm
puts the object there (tool target: the object's grasp at the put-down pose, or, for an object
the robot holds, its real offset to the tool frame) with a collision-free configuration. It
samples the reach ring of the put-down pose (at most ``max_base_candidates`` base poses that
pass the reach bound, ``max_base_samples`` draws in all) and annotates the solution with the
base pose, arm and joint values. A ``(context table-setting)`` designator is checked the same
way whenever the world has a robot (``table_setting_reachability``; ``(reachable-by none)``
opts out).

The torso stays at the world robot's height. Pinocchio is imported, and the PR2 model loaded,
once per reasoner on the first robot query. The world is never changed.
"""

from __future__ import annotations

import math
import weakref
from typing import TYPE_CHECKING, Any

from ..costmaps import CostFunction, LocationCostmap, Workspace, require_inside
from ..costmaps import angle_to_point_generator as _facing
from ..costmaps import constant_height_generator as _height
from ..designators import Verdict
from ..errors import InvalidInputError, NoCandidatesError
from ..pose import Pose, normalize_angle
from .base_costmap import BaseRing, FloorOccupancy, base_costmap, base_functions, goals_ring
from .targets import NoRobotError as NoRobotError
from .targets import (
    RobotTarget,
    designator_arms,
    parse_target,
    put_down_target_function,
    reach_target_function,
    reachability_robot,
)

if TYPE_CHECKING:
    from ..costmaps import Grid
    from ..costmaps.typing import HeightGenerator, OrientationGenerator
    from ..designators import Designator
    from ..reasoner import SpatialReasoner
    from .ik import PR2IK
    from .kinematics import PR2Kinematics
    from .reachability import ArmSolution, ReachChecker, ToolTarget
    from .visibility import HeadCamera

ROBOT_KEYS = ("to", "obj", "arm", "reachable-by")
ON_FLOOR_MAX_Z_M = 0.05
IK_MAX_RESTARTS = 3
"""Random IK restarts per query in the validators (the solver's default is 10)."""

MODULE = "robot.designators"
RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (to ?_))
    (costmap ?cm)
    (costmap-add-function ?_ (robot-base-function outer ?d ?cm) ?cm)
    (costmap-add-function ?_ (robot-base-function inner ?d ?cm) ?cm)
    (costmap-add-function ?_ (robot-base-function floor ?d ?cm) ?cm)
    (costmap-add-function ?_ (robot-base-function preference ?d ?cm) ?cm)
    (costmap-add-height-generator (robot-base-height ?d) ?cm)
    (costmap-add-orientation-generator (robot-base-orientation ?d) ?cm))
"""
_FUNCTION_INDEX = {"outer": 0, "inner": 1, "floor": 2, "preference": 3}


class RobotReasoning:
    """Robot designators and reachability for one :class:`SpatialReasoner` (see module doc).

    Attributes:
        visible_fraction_threshold: Least unoccluded ray fraction of ``to see`` (0.5).
        max_base_candidates: Base poses fully checked per ``reachable-by`` candidate (12).
        max_base_samples: Base poses drawn per ``reachable-by`` candidate at most (200).
        max_unreachable_in_a_row: ``reachable-by`` failures in a row after which a
            designator's search ends (15).
        table_setting_reachability: Check ``(context table-setting)`` designators for
            reachability when the world has a robot (True).
        occupancy: The cached free-floor rasters.
    """

    def __init__(self, reasoner: SpatialReasoner) -> None:
        from .visibility import VISIBLE_FRACTION_THRESHOLD

        self.reasoner = reasoner
        self.world = reasoner.world
        self.visible_fraction_threshold = VISIBLE_FRACTION_THRESHOLD
        self.max_base_candidates = 12
        self.max_base_samples = 200
        self.max_unreachable_in_a_row = 15
        self._unreachable: weakref.WeakKeyDictionary[Designator, int] = weakref.WeakKeyDictionary()
        self.table_setting_reachability = True
        self.occupancy = FloorOccupancy(reasoner.world)
        self._workspace = Workspace()
        self._grid: Grid | None = None
        self._kinematics: PR2Kinematics | None = None
        self._ik: PR2IK | None = None
        self._checker: ReachChecker | None = None
        self._camera: HeadCamera | None = None
        self._targets: weakref.WeakKeyDictionary[Designator, RobotTarget] = (
            weakref.WeakKeyDictionary()
        )
        self._last_arms: tuple[tuple[Designator, Pose], list[tuple[str, ToolTarget]]] | None = None

    # --- lazily loaded models ----------------------------------------------------------------

    @property
    def kinematics(self) -> PR2Kinematics:
        """The PR2 model in Pinocchio (loaded on first use, ~15 ms)."""
        if self._kinematics is None:
            from .kinematics import PR2Kinematics

            self._kinematics = PR2Kinematics.load()
        return self._kinematics

    @property
    def ik(self) -> PR2IK:
        """The IK solver (restarts bounded by :data:`IK_MAX_RESTARTS`)."""
        if self._ik is None:
            from .ik import PR2IK, IKOptions

            self._ik = PR2IK(self.kinematics, IKOptions(max_restarts=IK_MAX_RESTARTS))
        return self._ik

    @property
    def checker(self) -> ReachChecker:
        """The IK + collision checker of the world's robot."""
        if self._checker is None:
            from .reachability import ReachChecker

            self._checker = ReachChecker(self.world, self.kinematics, self.ik)
        return self._checker

    @property
    def camera(self) -> HeadCamera:
        """The head camera model."""
        if self._camera is None:
            from .visibility import HeadCamera

            self._camera = HeadCamera(self.kinematics)
        return self._camera

    # --- targets -----------------------------------------------------------------------------

    @staticmethod
    def is_robot_designator(designator: Designator) -> bool:
        """Whether ``designator`` has a ``(to GOAL)`` property."""
        return designator.get("to") is not None

    def target(self, designator: Designator) -> RobotTarget:
        """The validated target of a robot designator (cached per designator chain).

        Raises:
            UnknownNameError: an unknown goal (known: reach, see), object, or arm.
            NoRobotError: the world has no robot.
            InvalidInputError: neither ``(obj NAME)`` nor ``(pose P)``, or a malformed pose.
        """
        first = designator.first()
        cached = self._targets.get(first)
        if cached is None:
            cached = self._targets[first] = parse_target(self.world, designator)
        return cached

    @staticmethod
    def arms(designator: Designator) -> tuple[str, ...]:
        """The arms a designator allows: ``(arm left|right)`` or both."""
        return designator_arms(designator)

    def wants(self, designator: Designator, goal: str) -> bool:
        """Whether ``designator`` is a robot designator with the goal ``(to GOAL)``."""
        return self.is_robot_designator(designator) and goal in self.target(designator).goals

    def ring(self, designator: Designator) -> BaseRing:
        """The base-position annulus of a robot designator (see :mod:`.base_costmap`).

        With several goals: the intersection of their rings (concentric, so an annulus) and
        the largest padding.

        Raises:
            NoCandidatesError: the goals' rings do not overlap (a knowledge base that makes
                the reach ring lie beyond the see ring).
        """
        target = self.target(designator)
        centre = (target.point_in_world[0], target.point_in_world[1])
        return goals_ring(self.reasoner.knowledge.settings, target.goals, centre)

    # --- costmap factories -------------------------------------------------------------------

    def base_function(self, which: str, designator: Designator, cm: Any) -> CostFunction:
        """One of the base costmap's functions (``outer``, ``inner``, ``floor``, ``preference``)."""
        if not isinstance(cm, LocationCostmap) or which not in _FUNCTION_INDEX:
            raise InvalidInputError(f"robot-base-function: bad arguments {which!r}, {cm!r}")
        target = self.target(designator)
        x, y, z = target.point_in_world
        label = target.name if target.name is not None else f"({x:g} {y:g} {z:g})"
        require_inside(cm.grid, (x, y), "robot target", label)
        return base_functions(self.ring(designator), cm.grid, self.occupancy)[
            _FUNCTION_INDEX[which]
        ]

    def base_height(self, designator: Designator) -> HeightGenerator:
        """The floor: z = 0."""
        return _height(0.0)

    def base_orientation(self, designator: Designator) -> OrientationGenerator:
        """Yaws facing the target at the knowledge base's robot orientation samples."""
        s = self.reasoner.knowledge.settings
        ring = self.ring(designator)
        return _facing(ring.centre_xy_m, s.robot_orientation_samples, s.robot_orientation_step_rad)

    # --- validators --------------------------------------------------------------------------

    def validate_on_floor(self, designator: Designator, candidate: Any) -> Verdict:
        """Robot designators: accept poses on the floor (z < 5 cm), reject others."""
        if not self.is_robot_designator(designator) or not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        return Verdict.ACCEPT if candidate.z < ON_FLOOR_MAX_Z_M else Verdict.REJECT

    def validate_geometry(self, designator: Designator, candidate: Any) -> Verdict:
        """Robot designators: within the ring and facing the target (within the yaw samples)."""
        if not self.is_robot_designator(designator) or not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        ring = self.ring(designator)
        if not ring.contains(candidate.x, candidate.y, slack_m=1e-6):
            return Verdict.REJECT
        s = self.reasoner.knowledge.settings
        bound = s.robot_orientation_step_rad * math.ceil(s.robot_orientation_samples / 2)
        off = abs(normalize_angle(candidate.yaw - ring.facing_yaw(candidate.x, candidate.y)))
        return Verdict.ACCEPT if off <= bound + 1e-9 else Verdict.REJECT

    def validate_base(self, designator: Designator, candidate: Any) -> Verdict:
        """Robot designators: the robot at the pose (arms tucked) penetrates nothing."""
        if not self.is_robot_designator(designator) or not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        free = self.checker.base_is_free((candidate.x, candidate.y, candidate.yaw))
        return Verdict.ACCEPT if free else Verdict.REJECT

    def _arm_candidates(
        self, designator: Designator, candidate: Pose
    ) -> list[tuple[str, ToolTarget]]:
        """The arms whose grasp of the target passes the reach bound (memo of the last pose)."""
        key = (designator.first(), candidate)
        if self._last_arms is not None and self._last_arms[0] == key:
            return self._last_arms[1]
        target_fn = reach_target_function(self.target(designator), self.checker)
        base = (candidate.x, candidate.y, candidate.yaw)
        found = self.checker.candidates(base, target_fn, self.arms(designator))
        self._last_arms = (key, found)
        return found

    def validate_reach_bound(self, designator: Designator, candidate: Any) -> Verdict:
        """``to reach``: some arm's reach bound admits the target (microseconds)."""
        if not isinstance(candidate, Pose) or not self.wants(designator, "reach"):
            return Verdict.UNKNOWN
        return Verdict.ACCEPT if self._arm_candidates(designator, candidate) else Verdict.REJECT

    def validate_reach(self, designator: Designator, candidate: Any) -> Verdict:
        """``to reach``: an arm reaches the target collision-free; annotates base/arm/joints."""
        if not isinstance(candidate, Pose) or not self.wants(designator, "reach"):
            return Verdict.UNKNOWN
        target = self.target(designator)
        base = (candidate.x, candidate.y, candidate.yaw)
        checker = self.checker
        candidates = self._arm_candidates(designator, candidate)
        allowed = () if target.name is None else (target.name,)
        solution = checker.solve(
            base, candidates, self.reasoner.resolver.rng, allowed, check_base=False
        )
        if solution is None:
            return Verdict.REJECT
        self._annotate(designator, candidate, solution)
        return Verdict.ACCEPT

    def validate_visibility(self, designator: Designator, candidate: Any) -> Verdict:
        """``to see``: the head camera sees the target; annotates the base pose."""
        if not isinstance(candidate, Pose) or not self.wants(designator, "see"):
            return Verdict.UNKNOWN
        from .visibility import ViewTarget

        target = self.target(designator)
        view = self.camera.view(
            self.world,
            Pose.from_xyz_yaw(candidate.x, candidate.y, 0.0, candidate.yaw),
            ViewTarget(target.point_in_world, target.box_in_world),
            self.world.torso_height_m,
        )
        if not view.visible(self.visible_fraction_threshold):
            return Verdict.REJECT
        self.reasoner.annotate(
            designator, candidate, base=(candidate.x, candidate.y, candidate.yaw)
        )
        return Verdict.ACCEPT

    def reachability_robot(self, designator: Designator) -> str | None:
        """The robot a placement designator must be reachable by, or None (no check).

        Raises:
            NoRobotError: ``(reachable-by R)`` on a world without a robot.
            UnknownNameError: ``R`` is not the world's robot.
        """
        return reachability_robot(self.world, designator, self.table_setting_reachability)

    def validate_reachable_by(self, designator: Designator, candidate: Any) -> Verdict:
        """Put-down designators: some base pose lets an arm put the object at the pose.

        Each check searches base poses with IK (tens of ms when it fails), so after
        :attr:`max_unreachable_in_a_row` failures in a row for one designator chain the
        search ends (:class:`NoCandidatesError`): an impossible put-down fails in well under a
        second instead of running to the resolver's 200 consecutive rejections.
        """
        if not isinstance(candidate, Pose) or self.reachability_robot(designator) is None:
            return Verdict.UNKNOWN
        solution = self.put_down_solution(designator, candidate)
        first = designator.first()
        if solution is None:
            failures = self._unreachable.get(first, 0) + 1
            self._unreachable[first] = failures
            if failures >= self.max_unreachable_in_a_row:
                raise NoCandidatesError(
                    f"{failures} candidates in a row cannot be put down by the robot "
                    f"(limit {self.max_unreachable_in_a_row})"
                )
            return Verdict.REJECT
        self._unreachable[first] = 0
        self._annotate(designator, candidate, solution)
        return Verdict.ACCEPT

    # --- solving -----------------------------------------------------------------------------

    def _annotate(self, designator: Designator, candidate: Pose, solution: ArmSolution) -> None:
        self.reasoner.annotate(
            designator,
            candidate,
            base=solution.base,
            arm=solution.arm,
            joint_positions=solution.joint_positions,
        )

    def base_grid(self) -> Grid:
        """The grid of the reasoner's costmaps (from its ``(costmap ?cm)`` facts)."""
        if self._grid is None:
            solution = self.reasoner.resolver.rule_base.first("(costmap ?cm)")
            if solution is None:
                raise InvalidInputError("the rule base has no (costmap ?cm) definition")
            self._grid = solution["?cm"].grid
        return self._grid

    def put_down_solution(self, designator: Designator, pose_in_world: Pose) -> ArmSolution | None:
        """Search a base pose and arm that put the designator's object at ``pose_in_world``."""
        from .reachability import search_base

        s = self.reasoner.knowledge.settings
        ring = BaseRing(
            (pose_in_world.x, pose_in_world.y),
            s.in_reach_distance_m,
            s.reach_minimal_distance_m,
            s.manipulation_padding_m,
        )
        cm = base_costmap(
            ring,
            self.base_grid(),
            self.occupancy,
            s.robot_orientation_samples,
            s.robot_orientation_step_rad,
            self._workspace,
        )
        target_fn, arms, allowed = put_down_target_function(
            self.checker,
            self.reasoner.context.placed(designator),
            pose_in_world,
            self.arms(designator),
        )
        return search_base(
            self.checker,
            cm,
            target_fn,
            arms,
            self.reasoner.resolver.rng,
            allowed,
            max_candidates=self.max_base_candidates,
            max_samples=self.max_base_samples,
        )

    # --- input checks ------------------------------------------------------------------------

    def check_inputs(self, designator: Designator) -> tuple[()]:
        """Generator (priority 0) that only validates inputs, so errors surface unwrapped."""
        if self.is_robot_designator(designator):
            self.target(designator)
        else:
            self.reachability_robot(designator)
        return ()


def install_robot_reasoning(reasoner: SpatialReasoner) -> RobotReasoning:
    """Register the robot keys, rules, generator check and validators; return the owner.

    Cheap: no model is loaded until a robot designator or a reachability check runs.
    """
    robot = RobotReasoning(reasoner)
    resolver = reasoner.resolver
    rb = resolver.rule_base
    rb.register("robot-base-function", robot.base_function)
    rb.register("robot-base-height", robot.base_height)
    rb.register("robot-base-orientation", robot.base_orientation)
    rb.add(RULES, module=MODULE)
    resolver.register_keys("location", ROBOT_KEYS)
    resolver.register_generator("robot-input-check", robot.check_inputs, priority=0)
    resolver.register_validator("robot-location-on-floor", robot.validate_on_floor, priority=1)
    resolver.register_validator("robot-location-geometry", robot.validate_geometry, priority=5)
    resolver.register_validator("robot-arm-reach-bound", robot.validate_reach_bound, priority=5.5)
    resolver.register_validator("robot-base-collision", robot.validate_base, priority=6)
    resolver.register_validator("robot-visibility", robot.validate_visibility, priority=6.5)
    resolver.register_validator("robot-reach", robot.validate_reach, priority=7)
    resolver.register_validator("reachable-by", robot.validate_reachable_by, priority=8)
    return robot
