"""The world robot's models, loaded on first use: spec, kinematics, IK, reach checker, camera.

Everything is chosen by the world robot's type (:func:`.specs.robot_spec`): Pinocchio is
imported and the model built (~15 ms) only when a robot query first needs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .targets import ARMS, NoRobotError

if TYPE_CHECKING:
    from ..world import World
    from .ik import ArmIK
    from .kinematics import RobotKinematics
    from .reachability import ReachChecker
    from .specs import RobotSpec
    from .visibility import HeadCamera

IK_MAX_RESTARTS = 3
"""Random IK restarts per query of the robot designators (the solver's default is 10)."""


class RobotModels:
    """The lazily loaded models of ``world``'s robot (one set per reasoner plug-in).

    Args:
        world: The world whose robot they model (never changed).
    """

    def __init__(self, world: World) -> None:
        self.world = world
        self._kinematics: RobotKinematics | None = None
        self._ik: ArmIK | None = None
        self._checker: ReachChecker | None = None
        self._camera: HeadCamera | None = None

    @property
    def spec(self) -> RobotSpec:
        """The description of the world robot's type.

        Raises:
            NoRobotError: the world has no robot. UnknownNameError: an unregistered type.
        """
        from .specs import robot_spec

        robot = self.world.robot
        if robot is None:
            raise NoRobotError("(a robot query)")
        if self._kinematics is not None and self._kinematics.spec.type_name == robot.type:
            return self._kinematics.spec
        return robot_spec(robot.type)

    def arm_names(self) -> tuple[str, ...]:
        """The world robot's arms (the PR2's when the world has no robot)."""
        return ARMS if self.world.robot is None else self.spec.arm_names

    @property
    def kinematics(self) -> RobotKinematics:
        """The world robot's model in Pinocchio (loaded on first use, ~15 ms)."""
        if self._kinematics is None:
            from .kinematics import RobotKinematics

            self._kinematics = RobotKinematics.for_robot(self.spec)
        return self._kinematics

    @property
    def ik(self) -> ArmIK:
        """The IK solver (restarts bounded by :data:`IK_MAX_RESTARTS`)."""
        if self._ik is None:
            from .ik import ArmIK, IKOptions

            self._ik = ArmIK(self.kinematics, IKOptions(max_restarts=IK_MAX_RESTARTS))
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
