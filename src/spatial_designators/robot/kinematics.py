"""A robot's kinematics on Pinocchio: arms, torso, head, forward kinematics and limits.

Everything robot-specific (joint and frame names) comes from a :class:`~.specs.RobotSpec`; the
PR2 (:data:`~.pr2.PR2`) and TIAGo (:data:`~.tiago.TIAGO`) are two of them.

Frames: the *robot base frame* is the URDF root (``base_footprint``: on the floor, x forward,
y left, z up, REP-103). The model is fixed-base: a pose in the world is
``base_pose_in_world @ pose_in_base``, with the base pose a planar ``(x, y, yaw)`` pose such as
``Pose.from_xyz_yaw(x, y, 0.0, yaw_rad)``. Units are metres and radians.

Load the model once with :meth:`RobotKinematics.for_robot` (or :meth:`PR2Kinematics.load`) and
keep the object; it owns Pinocchio ``Data`` work buffers, so one instance must not be used from
several threads at once.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..errors import InvalidInputError, KinematicsError, ModelLoadError, UnknownNameError
from ..pose import Pose
from .arm_chain import ArmChain, ArmSpec, read_only_array
from .arm_reach import ArmReach

if TYPE_CHECKING:
    from .reach_map import ReachMap
    from .specs import RobotSpec

Arm: TypeAlias = str
"""An arm's name in its robot's spec (the PR2: ``"left"`` / ``"right"``; TIAGo: ``"arm"``)."""
ARMS: tuple[str, str] = ("left", "right")
"""The PR2's arms."""
HEAD_JOINTS: tuple[str, str] = ("head_pan_joint", "head_tilt_joint")
"""The PR2's head joints, pan then tilt."""


def _se3_to_pose(m: pin.SE3) -> Pose:
    x, y, z, qx, qy, qz, qw = pin.SE3ToXYZQUAT(m)
    return Pose((x, y, z), (qx, qy, qz, qw))


def check_arm(arm: object, known: Sequence[str] = ARMS) -> str:
    """Return ``arm`` if it is one of ``known``, else raise :class:`UnknownNameError`."""
    if not isinstance(arm, str) or arm not in known:
        raise UnknownNameError("arm", arm, known)
    return arm


def as_joint_vector(values: npt.ArrayLike, what: str = "joint_positions") -> np.ndarray:
    """Return ``values`` as a finite float array of shape (7,), else raise InvalidInputError."""
    try:
        a = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{what} must be 7 numbers, got {values!r}") from e
    if a.shape != (7,):
        raise InvalidInputError(f"{what} must have shape (7,), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{what} must be finite, got {a.tolist()}")
    return a


def load_model(urdf_path: str | Path) -> pin.Model:
    """Build a fixed-base Pinocchio model (no meshes) from a URDF.

    Raises:
        ModelLoadError: the URDF does not exist or does not parse.
    """
    path = Path(urdf_path)
    if not path.is_file():
        raise ModelLoadError(f"no URDF at {path}")
    try:
        return pin.buildModelFromUrdf(str(path))
    except (RuntimeError, ValueError) as e:
        raise ModelLoadError(f"cannot build a Pinocchio model from {path}: {e}") from e


class RobotKinematics:
    """A robot's URDF in Pinocchio (model only, no meshes) with per-arm reduced chains.

    Args:
        spec: The robot's description (arms, torso, head).
        model: Its full fixed-base Pinocchio model.
        urdf_path: The URDF it was built from.

    Attributes:
        spec: The robot's description.
        model: The full fixed-base Pinocchio model (the PR2: ``nq = 34``, ``nv = 30``).
        urdf_path: The URDF it was built from.
        arm_names: The arms, in spec order.
    """

    def __init__(self, spec: RobotSpec, model: pin.Model, urdf_path: Path | None = None) -> None:
        self.spec = spec
        self.model: pin.Model = model
        self.urdf_path = urdf_path
        self._data: pin.Data = model.createData()
        head = spec.head
        head_joints = (head.pan_joint, head.tilt_joint)
        for name in (spec.torso_joint, *head_joints):
            if not model.existJointName(name):
                raise KinematicsError(f"the robot model has no joint '{name}'")
        self.arm_names: tuple[str, ...] = spec.arm_names
        self._chains = {
            a.name: ArmChain(model, a.name, a.joints, a.tool_frame, spec.torso_joint)
            for a in spec.arms
        }
        self._reach = {arm: ArmReach.from_chain(c) for arm, c in self._chains.items()}
        self._reach_maps: dict[str, ReachMap] = {}
        self._torso_q: int = model.joints[model.getJointId(spec.torso_joint)].idx_q
        self._head_q = [model.joints[model.getJointId(n)].idx_q for n in head_joints]
        lower, upper = model.lowerPositionLimit, model.upperPositionLimit
        self.torso_limits_m: tuple[float, float] = (
            float(lower[self._torso_q]),
            float(upper[self._torso_q]),
        )
        """Lower and upper limit of the torso joint from the URDF, m (the PR2: 0.0, 0.31)."""
        pan, tilt = self._head_q
        self.head_limits_rad: tuple[tuple[float, float], tuple[float, float]] = (
            (float(lower[pan]), float(upper[pan])),
            (float(lower[tilt]), float(upper[tilt])),
        )
        """(lower, upper) of the head pan and tilt joints, radians."""
        self.head_joint_names: tuple[str, str] = head_joints
        """The head joints, pan then tilt."""
        self.torso_joint: str = spec.torso_joint
        """The torso lift joint's name."""

    @classmethod
    def for_robot(
        cls, robot: str | RobotSpec, urdf_path: str | Path | None = None
    ) -> RobotKinematics:
        """Build the kinematics of a robot type or spec (default URDF: the spec's), ~15 ms.

        Raises:
            UnknownNameError: an unknown robot type.
            ModelLoadError: the URDF does not exist or does not parse.
            KinematicsError: it lacks a joint or frame the spec names.
        """
        from .specs import robot_spec

        spec = robot_spec(robot) if isinstance(robot, str) else robot
        path = Path(urdf_path) if urdf_path is not None else spec.model.urdf_path()
        return cls(spec, load_model(path), path)

    # --- names and limits --------------------------------------------------------------------

    def check_arm(self, arm: object) -> str:
        """Return ``arm`` if the robot has it, else raise :class:`UnknownNameError`."""
        return check_arm(arm, self.arm_names)

    def arm(self, arm: Arm) -> ArmSpec:
        """Return the names and joint limits (radians) of ``arm``."""
        return self._chains[self.check_arm(arm)].spec

    def arm_joint_names(self, arm: Arm) -> tuple[str, ...]:
        """Return the 7 URDF joint names of ``arm``, shoulder outwards."""
        return self.arm(arm).joint_names

    def arm_joint_limits(self, arm: Arm) -> tuple[np.ndarray, np.ndarray]:
        """Return ``arm``'s lower and upper joint limits, rad, (7,) each; +-inf if continuous."""
        spec = self.arm(arm)
        return spec.lower_rad, spec.upper_rad

    def tool_frame_name(self, arm: Arm) -> str:
        """Return ``arm``'s tool frame (the PR2: ``l_gripper_tool_frame``, ...)."""
        return self.arm(arm).tool_frame

    def reach(self, arm: Arm) -> ArmReach:
        """Return the geometric reach bounds of ``arm``, measured from the model."""
        return self._reach[self.check_arm(arm)]

    def reach_map(self, arm: Arm) -> ReachMap:
        """The arm's reachability map (:mod:`.reach_map`): from memory, the disk cache, or built.

        Thread safety: building twice in two threads gives equal maps; either is kept.

        Raises:
            UnknownNameError: an unknown arm.
        """
        name = self.check_arm(arm)
        cached = self._reach_maps.get(name)
        if cached is None:
            from .reach_map import load_or_build

            cached = self._reach_maps[name] = load_or_build(self._chains[name], self._reach[name])
        return cached

    def chain(self, arm: Arm) -> ArmChain:
        """Return the reduced torso + arm model of ``arm`` (for solvers; owns its data)."""
        return self._chains[self.check_arm(arm)]

    def check_torso_height(self, torso_height_m: float) -> float:
        """Return ``torso_height_m`` as float if finite and within the URDF limits (m)."""
        t = float(torso_height_m)
        lo, hi = self.torso_limits_m
        if not (math.isfinite(t) and lo - 1e-9 <= t <= hi + 1e-9):
            raise InvalidInputError(
                f"torso_height_m must be within [{lo}, {hi}] m, got {torso_height_m!r}"
            )
        return min(max(t, lo), hi)

    # --- configurations ----------------------------------------------------------------------

    def random_arm_configuration(self, arm: Arm, rng: np.random.Generator) -> np.ndarray:
        """Draw joint angles uniformly within ``arm``'s limits, radians, shape (7,), read-only.

        Continuous joints are drawn in [-pi, pi].
        """
        lower, upper = self.arm(arm).sampling_bounds()
        return read_only_array(rng.uniform(lower, upper))

    def neutral_configuration(self) -> np.ndarray:
        """Return the full model's neutral configuration, shape (nq,), read-only."""
        return read_only_array(pin.neutral(self.model))

    def full_configuration(
        self,
        arm_joint_positions: Mapping[Arm, npt.ArrayLike] | None = None,
        torso_height_m: float = 0.0,
        head_rad: Sequence[float] = (0.0, 0.0),
    ) -> np.ndarray:
        """Return a full model configuration (shape (nq,), Pinocchio's layout), read-only.

        Args:
            arm_joint_positions: 7 joint angles (radians) per arm given; others stay neutral.
            torso_height_m: Torso lift joint position, m.
            head_rad: Head pan and tilt, radians.
        """
        q = pin.neutral(self.model)
        q[self._torso_q] = self.check_torso_height(torso_height_m)
        pan, tilt = (float(v) for v in head_rad)
        if not (math.isfinite(pan) and math.isfinite(tilt)):
            raise InvalidInputError(f"head_rad must be finite, got {head_rad!r}")
        q[self._head_q[0]], q[self._head_q[1]] = pan, tilt
        for arm, values in (arm_joint_positions or {}).items():
            chain = self._chains[self.check_arm(arm)]
            angles = as_joint_vector(values, f"{arm} arm joint positions")
            for name, a in zip(chain.spec.joint_names, angles, strict=True):
                joint = self.model.joints[self.model.getJointId(name)]
                if joint.nq == 2:
                    q[joint.idx_q], q[joint.idx_q + 1] = math.cos(a), math.sin(a)
                else:
                    q[joint.idx_q] = a
        return read_only_array(q)

    # --- forward kinematics ------------------------------------------------------------------

    def forward(
        self,
        arm: Arm,
        joint_positions: npt.ArrayLike,
        torso_height_m: float = 0.0,
        base_pose_in_world: Pose | None = None,
    ) -> Pose:
        """Return ``arm``'s tool frame pose for 7 joint angles (radians) and a torso height (m).

        Returns ``pose_in_base`` (robot base frame), or the pose in the world when
        ``base_pose_in_world`` is given.
        """
        chain = self._chains[self.check_arm(arm)]
        q = chain.configuration(
            as_joint_vector(joint_positions), self.check_torso_height(torso_height_m)
        )
        pose_in_base = _se3_to_pose(chain.tool_placement(q))
        return pose_in_base if base_pose_in_world is None else base_pose_in_world @ pose_in_base

    def frame_pose(
        self, frame_name: str, q_full: npt.ArrayLike, base_pose_in_world: Pose | None = None
    ) -> Pose:
        """Return the pose of any URDF frame (link or joint) for a full configuration (nq,).

        Returns the pose in the robot base frame, or in the world if ``base_pose_in_world``.
        """
        if not self.model.existFrame(frame_name):
            raise UnknownNameError("frame", frame_name, (f.name for f in self.model.frames))
        q = np.asarray(q_full, dtype=float)
        if q.shape != (self.model.nq,) or not np.all(np.isfinite(q)):
            raise InvalidInputError(
                f"q_full must be {self.model.nq} finite numbers (Pinocchio layout), "
                f"got shape {q.shape}"
            )
        pin.forwardKinematics(self.model, self._data, q)
        fid = self.model.getFrameId(frame_name)
        pose_in_base = _se3_to_pose(pin.updateFramePlacement(self.model, self._data, fid))
        return pose_in_base if base_pose_in_world is None else base_pose_in_world @ pose_in_base

    def shoulder_position_in_base(self, arm: Arm, torso_height_m: float = 0.0) -> np.ndarray:
        """Return ``arm``'s shoulder-pan joint origin in the base frame, m, (3,), read-only."""
        t = self.check_torso_height(torso_height_m)
        return read_only_array(self.reach(arm).shoulder_position(t))

    def arm_of_link(self, link_name: str) -> str | None:
        """The arm whose joints move ``link_name`` (a link or frame), or None.

        A frame belongs to an arm when one of the arm's joints is among its parent joint's
        ancestors (the gripper's links, fingers and tool frames included).
        """
        if not self.model.existFrame(link_name):
            return None
        joint = self.model.frames[self.model.getFrameId(link_name)].parentJoint
        ancestors = set()
        while joint > 0:
            ancestors.add(self.model.names[joint])
            joint = self.model.parents[joint]
        for arm in self.arm_names:
            if ancestors.intersection(self.arm_joint_names(arm)):
                return arm
        return None


class PR2Kinematics(RobotKinematics):
    """The PR2's kinematics (:class:`RobotKinematics` with the :data:`~.pr2.PR2` spec)."""

    def __init__(self, model: pin.Model, urdf_path: Path | None = None) -> None:
        from .pr2 import PR2

        super().__init__(PR2, model, urdf_path)

    @classmethod
    def load(cls, urdf_path: str | Path | None = None) -> PR2Kinematics:
        """Build the kinematics from a PR2 URDF (default: example-robot-data's), ~15 ms.

        Raises:
            ModelLoadError: the URDF does not exist or does not parse.
            KinematicsError: it lacks a PR2 joint or frame this class needs.
        """
        from .pr2 import PR2

        path = Path(urdf_path) if urdf_path is not None else PR2.model.urdf_path()
        return cls(load_model(path), path)
