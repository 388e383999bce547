"""The ``(reachable-by ROBOT)`` check of put-down designators (a part of the robot plug-in).

A put-down pose is valid only if a base pose exists from which an arm puts the object there:
the reach ring of the pose is sampled (:func:`search_base`, at most
``max_base_candidates`` base poses that pass the reach bound, ``max_base_samples`` draws in
all) and the solution annotated with the base pose, arm and joint values.
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import LocationCostmap, RandomSampler
from ..designators import Verdict
from ..errors import InvalidDistributionError, NoCandidatesError
from ..pose import Pose
from .base_costmap import goals_ring
from .targets import put_down_target_function

if TYPE_CHECKING:
    from ..designators import Designator
    from .designators import RobotReasoning
    from .reachability import ArmSolution, ReachChecker, TargetFunction


class PutDownCheck:
    """The put-down search and validator of one :class:`~.designators.RobotReasoning`.

    Its limits are the plug-in's attributes (``max_base_candidates``, ``max_base_samples``,
    ``max_unreachable_in_a_row``), so callers tune them in one place.
    """

    def __init__(self, robot: RobotReasoning) -> None:
        self.robot = robot
        self._unreachable: weakref.WeakKeyDictionary[Designator, int] = weakref.WeakKeyDictionary()

    def solution(self, designator: Designator, pose_in_world: Pose) -> ArmSolution | None:
        """Search a base pose and arm that put the designator's object at ``pose_in_world``."""
        robot = self.robot
        ctx = robot.ctx
        centre = (pose_in_world.x, pose_in_world.y)
        ring = goals_ring(ctx.knowledge.settings, ("reach",), centre, robot.spec.base_padding_m)
        target_fn, arms, allowed = put_down_target_function(
            robot.checker,
            ctx.relations.placed(designator),
            pose_in_world,
            robot.arms(designator),
        )
        # the reachability map first: a wrist height no arm reaches fails before any base
        # pose is drawn (the base moves in the floor plane: any one evaluates the target)
        some_base = Pose.from_xyz_yaw(pose_in_world.x - 1.0, pose_in_world.y, 0.0, 0.0)
        if not robot.checker.height_possible(target_fn, arms, some_base):
            return None
        return search_base(
            robot.checker,
            robot.base_costmap(ring),
            target_fn,
            arms,
            ctx.rng(),
            allowed,
            max_candidates=robot.max_base_candidates,
            max_samples=robot.max_base_samples,
        )

    def validate(self, designator: Designator, candidate: Any) -> Verdict:
        """Put-down designators: some base pose lets an arm put the object at the pose.

        Each check searches base poses with IK (tens of ms when it fails), so after
        ``max_unreachable_in_a_row`` failures in a row for one designator chain the search
        ends (:class:`NoCandidatesError`): an impossible put-down fails in well under a second
        instead of running to the resolver's 200 consecutive rejections.
        """
        robot = self.robot
        if not isinstance(candidate, Pose) or robot.reachability_robot(designator) is None:
            return Verdict.UNKNOWN
        solution = self.solution(designator, candidate)
        first = designator.first()
        if solution is None:
            failures = self._unreachable.get(first, 0) + 1
            self._unreachable[first] = failures
            limit = robot.max_unreachable_in_a_row
            if failures >= limit:
                raise NoCandidatesError(
                    f"{failures} candidates in a row cannot be put down by the robot "
                    f"(limit {limit})"
                )
            return Verdict.REJECT
        self._unreachable[first] = 0
        robot.annotate(designator, candidate, solution)
        return Verdict.ACCEPT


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
        costmap.window_matrix  # noqa: B018 - a vanished product means no base pose at all
    except InvalidDistributionError:
        return None
    poses = costmap.poses(RandomSampler(), rng)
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
