"""Robot location designators and the ``(reachable-by ROBOT)`` check (cram-reference 7.1, 9.4).

Designators (keys ``to``, ``obj``, ``pose``, ``arm``):

* ``((to reach) (obj NAME))``, ``((to reach) (pose P))``: base poses ``(x, y, 0, yaw)`` from
  which the robot reaches the target: the object's grasp (:mod:`.grasps`; top grasp for plates
  and cutlery, side grasp for cups), or ``P``: 6D when ``P`` is ``((x y z) (qx qy qz qw))``,
  the position only when it is ``(x y z)``. ``(arm NAME)`` restricts the arm (the PR2's
  ``left`` / ``right``, TIAGo's ``arm``);
* ``((to see) (obj NAME))``, ``((to see) (pose P))``: base poses from which the head camera
  sees the target (:mod:`.visibility`, at least half of the rays unoccluded);
* ``((to see) (to reach) (obj NAME))``: several goals, one base pose that serves them all.
  Its ring is the intersection of the goals' rings (the reach ring, 0.2-1.0 m, inside the see
  ring, 0.2-3.0 m; the larger padding) and the validators of every goal run on each
  candidate. An unknown goal is an :class:`~spatial_designators.errors.UnknownNameError`
  listing the known ones; a target off the costmap is an
  :class:`~spatial_designators.costmaps.OutsideCostmapError`.

Their costmap is :func:`.base_costmap.base_costmap` (ring, free floor, gaussian, facing yaws,
z 0), handed to the resolver by one rule, sampled at random (weighted, from the resolver's
seeded generator: one blocked spot does not stall the search). Validators, cheapest first:

* ``robot-location-on-floor`` (1): z < 5 cm (CRAM 9.4);
* ``robot-location-geometry`` (5): distance to the target within the ring and yaw within
  ``step * ceil(samples / 2)`` of facing it (CRAM's reachable / visible location validators);
* ``robot-arm-reach-bound`` (5.5, reach): some arm's shoulder-to-wrist bound admits the grasp
  (microseconds; spares the collision checks of the many far candidates);
* ``robot-base-collision`` (6): the robot there, arms tucked, penetrates nothing;
* ``robot-visibility`` (6.5, see): the target is visible; the solution carries ``base``;
* ``robot-reach`` (7, reach): IK finds a collision-free arm configuration
  (:mod:`.reachability`); the solution carries ``base``, ``arm`` and ``joint_positions``.

``(reachable-by TYPE)`` (the world robot's type) on a put-down designator (any placement with
``for``, e.g. ``((right-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))``) adds the
validator ``reachable-by`` (8, :mod:`.put_down`): some base pose lets an arm put the object
there collision-free (tool target: the object's grasp at the put-down pose, or, for an object
the robot holds, its real offset to the tool frame). A ``(context table-setting)`` designator
is checked the same way whenever the world has a robot (``table_setting_reachability``;
``(reachable-by none)`` opts out).

Reach checks use the torso heights of the robot's spec (the PR2: the world robot's height;
TIAGo: raised, then halfway); ``to see`` uses the world's torso height. Pinocchio is imported,
and the robot model (by the world robot's type, :func:`.specs.robot_spec`) loaded, once per
plug-in on the first robot query. The world is never changed.

:class:`RobotReasoning` is a reasoner plug-in (:mod:`spatial_designators.plugins`): all it uses
comes from its :class:`~spatial_designators.plugins.PluginContext`.
"""

from __future__ import annotations

import math
import weakref
from typing import TYPE_CHECKING, Any

from ..costmaps import LocationCostmap, Workspace, require_inside
from ..designators import Verdict
from ..errors import InvalidInputError
from ..pose import Pose, normalize_angle
from .base_costmap import BaseRing, FloorOccupancy, base_costmap, goals_ring
from .models import IK_MAX_RESTARTS as IK_MAX_RESTARTS
from .models import RobotModels
from .put_down import PutDownCheck
from .targets import NoRobotError as NoRobotError
from .targets import (
    RobotTarget,
    declare_robot_keys,
    designator_arms,
    parse_target,
    reach_target_function,
    reachability_robot,
)

if TYPE_CHECKING:
    from ..costmaps import Grid
    from ..designators import Designator
    from ..plugins import PluginContext
    from ..world import World
    from .ik import ArmIK
    from .kinematics import RobotKinematics
    from .reachability import ArmSolution, ReachChecker, ToolTarget
    from .specs import RobotSpec
    from .visibility import HeadCamera

ROBOT_KEYS = ("to", "obj", "arm", "reachable-by")
ON_FLOOR_MAX_Z_M = 0.05

MODULE = "robot.designators"
RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (to ?_))
    (py-fun robot-base-costmap ?d ?cm))
"""
"""The one rule: a robot designator's costmap is :meth:`RobotReasoning.designator_costmap`."""


class RobotReasoning:
    """The robot reasoning plug-in of a reasoner (see the module docstring).

    Make it with no arguments; :meth:`install` (called by the reasoner) connects it.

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

    name = "robot"

    def __init__(self) -> None:
        from .visibility import VISIBLE_FRACTION_THRESHOLD

        self._parts: tuple[PluginContext, FloorOccupancy, RobotModels] | None = None
        self.visible_fraction_threshold = VISIBLE_FRACTION_THRESHOLD
        self.max_base_candidates = 12
        self.max_base_samples = 200
        self.max_unreachable_in_a_row = 15
        self._put_down = PutDownCheck(self)
        self.validate_reachable_by = self._put_down.validate  # the ``reachable-by`` validator
        self.table_setting_reachability = True
        self._workspace = Workspace()
        self._grid: Grid | None = None
        self._targets: weakref.WeakKeyDictionary[Designator, RobotTarget] = (
            weakref.WeakKeyDictionary()
        )
        self._last_arms: tuple[tuple[Designator, Pose], list[tuple[str, ToolTarget]]] | None = None

    # --- installation ---------------------------------------------------------------------

    def install(self, ctx: PluginContext) -> None:
        """Register the robot keys, the costmap rule, the input check and the validators.

        Cheap: no model is loaded until a robot designator or a reachability check runs.
        """
        if self._parts is not None:
            raise InvalidInputError("the robot plug-in is installed in a reasoner already")
        self._parts = (ctx, FloorOccupancy(ctx.world), RobotModels(ctx.world))
        resolver = ctx.resolver
        rb = resolver.rule_base
        rb.register("robot-base-costmap", self.designator_costmap)
        rb.add(RULES, module=MODULE)
        declare_robot_keys(resolver, ROBOT_KEYS)
        resolver.register_generator("robot-input-check", self.check_inputs, priority=0)
        add = resolver.register_validator
        add("robot-location-on-floor", self.validate_on_floor, priority=1)
        add("robot-location-geometry", self.validate_geometry, priority=5)
        add("robot-arm-reach-bound", self.validate_reach_bound, priority=5.5)
        add("robot-base-collision", self.validate_base, priority=6)
        add("robot-visibility", self.validate_visibility, priority=6.5)
        add("robot-reach", self.validate_reach, priority=7)
        add("reachable-by", self.validate_reachable_by, priority=8)

    def _installed(self) -> tuple[PluginContext, FloorOccupancy, RobotModels]:
        if self._parts is None:
            raise InvalidInputError("the robot plug-in is not installed in a reasoner")
        return self._parts

    @property
    def ctx(self) -> PluginContext:
        """The reasoner parts this plug-in uses (set by :meth:`install`)."""
        return self._installed()[0]

    @property
    def world(self) -> World:
        """The reasoner's world."""
        return self._installed()[0].world

    @property
    def occupancy(self) -> FloorOccupancy:
        """The cached free-floor rasters."""
        return self._installed()[1]

    # --- lazily loaded models (:class:`.models.RobotModels`) ---------------------------------

    @property
    def models(self) -> RobotModels:
        """The world robot's models."""
        return self._installed()[2]

    @property
    def spec(self) -> RobotSpec:
        """The description of the world robot's type."""
        return self.models.spec

    @property
    def kinematics(self) -> RobotKinematics:
        """The world robot's model in Pinocchio (loaded on first use, ~15 ms)."""
        return self.models.kinematics

    @property
    def ik(self) -> ArmIK:
        """The IK solver (restarts bounded by :data:`.models.IK_MAX_RESTARTS`)."""
        return self.models.ik

    @property
    def checker(self) -> ReachChecker:
        """The IK + collision checker of the world's robot."""
        return self.models.checker

    @property
    def camera(self) -> HeadCamera:
        """The head camera model."""
        return self.models.camera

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
            cached = self._targets[first] = parse_target(
                self.world, designator, self.models.arm_names()
            )
        return cached

    def arms(self, designator: Designator) -> tuple[str, ...]:
        """The arms a designator allows: ``(arm NAME)`` or all of the robot's."""
        return designator_arms(designator, self.models.arm_names())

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
        return goals_ring(
            self.ctx.knowledge.settings, target.goals, centre, self.spec.base_padding_m
        )

    def designator_costmap(self, designator: Designator) -> LocationCostmap:
        """A robot designator's base costmap on the reasoner's costmap grid.

        Raises:
            OutsideCostmapError: the target lies off the grid.
            NoCandidatesError: the goals' base rings do not overlap.
        """
        target = self.target(designator)
        x, y, z = target.point_in_world
        label = target.name if target.name is not None else f"({x:g} {y:g} {z:g})"
        require_inside(self.base_grid(), (x, y), "robot target", label)
        return self.base_costmap(self.ring(designator))

    def base_costmap(self, ring: BaseRing) -> LocationCostmap:
        """The base costmap of ``ring`` on the reasoner's grid (the spec's obstacle height)."""
        s = self.ctx.knowledge.settings
        return base_costmap(
            ring,
            self.base_grid(),
            self.occupancy,
            s.robot_orientation_samples,
            s.robot_orientation_step_rad,
            self._workspace,
            obstacle_top_m=self.spec.obstacle_top_m,
        )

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
        s = self.ctx.knowledge.settings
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
        solution = checker.solve(base, candidates, self.ctx.rng(), allowed, check_base=False)
        if solution is None:
            return Verdict.REJECT
        self.annotate(designator, candidate, solution)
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
            self.checker.torso_height_m(),
        )
        if not view.visible(self.visible_fraction_threshold):
            return Verdict.REJECT
        self.ctx.annotate(designator, candidate, base=(candidate.x, candidate.y, candidate.yaw))
        return Verdict.ACCEPT

    def reachability_robot(self, designator: Designator) -> str | None:
        """The robot a placement designator must be reachable by, or None (no check).

        Raises:
            NoRobotError: ``(reachable-by R)`` on a world without a robot.
            UnknownNameError: ``R`` is not the world's robot.
        """
        return reachability_robot(self.world, designator, self.table_setting_reachability)

    def put_down_solution(self, designator: Designator, pose_in_world: Pose) -> ArmSolution | None:
        """Search a base pose and arm that put the designator's object at ``pose_in_world``."""
        return self._put_down.solution(designator, pose_in_world)

    # --- solutions and input checks ----------------------------------------------------------

    def annotate(self, designator: Designator, candidate: Pose, solution: ArmSolution) -> None:
        """Attach a solution's base pose, arm and joint values (by name) to a candidate."""
        joints = solution.joint_map()
        self.ctx.annotate(
            designator, candidate, base=solution.base, arm=solution.arm, joint_positions=joints
        )

    def base_grid(self) -> Grid:
        """The grid of the reasoner's costmaps (from its ``(costmap ?cm)`` facts)."""
        if self._grid is None:
            solution = self.ctx.resolver.rule_base.first("(costmap ?cm)")
            cm = None if solution is None else solution["?cm"]
            if not isinstance(cm, LocationCostmap):
                raise InvalidInputError("the rule base has no (costmap ?cm) definition")
            self._grid = cm.grid
        return self._grid

    def check_inputs(self, designator: Designator) -> tuple[()]:
        """Generator (priority 0) that only validates inputs, so errors surface unwrapped."""
        if self.is_robot_designator(designator):
            self.target(designator)
        else:
            self.reachability_robot(designator)
        return ()
