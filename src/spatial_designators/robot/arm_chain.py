"""One arm as a small Pinocchio model: the torso lift joint plus the seven arm joints.

Every other joint of the robot is locked at its neutral value by ``pinocchio.buildReducedModel``,
which leaves a chain ``torso_lift_joint, <arm> x 7`` with ``nv = 8``; continuous joints (the
PR2's forearm and wrist rolls: ``nq = 10``; TIAGo has none: ``nq = 8``) are stored as
``(cos, sin)`` pairs in ``q`` but have one velocity each. :class:`ArmChain` converts between the
caller's seven joint angles (radians) and that representation, so the rest of the library never
sees it. The frame of every pose is the robot base frame (``base_footprint``, the model's root).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..errors import KinematicsError

TORSO_JOINT = "torso_lift_joint"


def read_only_array(values: npt.ArrayLike) -> np.ndarray:
    """Return a read-only float copy of ``values``."""
    a = np.array(values, dtype=float)
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class ArmSpec:
    """Names and joint limits of one arm.

    Attributes:
        arm: The arm's name (the PR2: ``"left"`` or ``"right"``).
        joint_names: The seven URDF joint names, shoulder outwards.
        tool_frame: The URDF frame of the tool point between the fingertips.
        lower_rad: Lower joint limits, shape (7,), radians; ``-inf`` for continuous joints.
        upper_rad: Upper joint limits, shape (7,), radians; ``+inf`` for continuous joints.
        continuous: Which joints are continuous (no limits), shape (7,), bool.
    """

    arm: str
    joint_names: tuple[str, ...]
    tool_frame: str
    lower_rad: np.ndarray
    upper_rad: np.ndarray
    continuous: np.ndarray

    def sampling_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds to sample joints in, radians, shape (7,) each: continuous joints in [-pi, pi]."""
        lower = np.where(self.continuous, -np.pi, self.lower_rad)
        upper = np.where(self.continuous, np.pi, self.upper_rad)
        return read_only_array(lower), read_only_array(upper)


class ArmChain:
    """The reduced model ``torso_lift_joint + 7 arm joints`` of one arm, with its own data.

    Attributes:
        spec: Names and limits of the arm.
        model: The reduced Pinocchio model (``nq = 10``, ``nv = 8``; v index 0 is the torso).
        tool_frame_id: Index of the tool frame in ``model``.
        sample_lower, sample_upper: ``spec.sampling_bounds()``, radians, shape (7,).
        q_lower, q_upper: Limits of ``model``'s configuration vector, shape (nq,); the torso and
            the (cos, sin) entries keep Pinocchio's values, so clipping ``q`` to them is safe.
        wrist_in_tool: The wrist centre (origin of the wrist-roll joint) in the tool frame, m.
        segment_lengths_m: Distances between the origins of consecutive arm joints from the
            shoulder pan joint to the wrist roll joint, shape (6,), m (fixed by the URDF).
    """

    def __init__(
        self,
        full_model: pin.Model,
        arm: str,
        joints: str | tuple[str, ...],
        tool_frame: str,
        torso_joint: str = TORSO_JOINT,
    ) -> None:
        """Build the chain of ``arm`` from the full model.

        Args:
            full_model: The robot's full fixed-base model.
            arm: The arm's name.
            joints: The seven arm joint names, shoulder outwards; a string is a PR2 prefix
                (``"l_"`` / ``"r_"``) put before :data:`.pr2.PR2_ARM_JOINT_SUFFIXES`.
            tool_frame: The frame IK targets, rigidly attached to the last arm joint.
            torso_joint: The prismatic torso lift joint kept in the chain.
        """
        names = _pr2_arm(joints) if isinstance(joints, str) else joints
        if len(names) != 7:
            raise KinematicsError(f"arm '{arm}' needs 7 joints, got {len(names)}: {names}")
        for name in (torso_joint, *names):
            if not full_model.existJointName(name):
                raise KinematicsError(f"the robot model has no joint '{name}'")
        if not full_model.existFrame(tool_frame):
            raise KinematicsError(f"the robot model has no frame '{tool_frame}'")
        keep = {full_model.getJointId(n) for n in (torso_joint, *names)}
        locked = [j for j in range(1, full_model.njoints) if j not in keep]
        self.model: pin.Model = pin.buildReducedModel(full_model, locked, pin.neutral(full_model))
        self.data: pin.Data = self.model.createData()
        self.tool_frame_id: int = self.model.getFrameId(tool_frame)

        joint_ids = [self.model.getJointId(n) for n in names]
        torso_id = self.model.getJointId(torso_joint)
        if self.model.joints[torso_id].idx_v != 0 or [
            self.model.joints[j].idx_v for j in joint_ids
        ] != list(range(1, 8)):
            raise KinematicsError(f"unexpected joint order in the reduced {arm} arm model")
        continuous = np.array(
            [self.model.joints[j].nq == 2 and self.model.joints[j].nv == 1 for j in joint_ids]
        )
        idx_q = np.array([self.model.joints[j].idx_q for j in joint_ids])
        self._rev_a = np.flatnonzero(~continuous)
        self._rev_q = idx_q[~continuous]
        self._cont_a = np.flatnonzero(continuous)
        self._cont_q = idx_q[continuous]

        lower = np.where(continuous, -np.inf, 0.0)
        upper = np.where(continuous, np.inf, 0.0)
        lower[self._rev_a] = self.model.lowerPositionLimit[self._rev_q]
        upper[self._rev_a] = self.model.upperPositionLimit[self._rev_q]
        mask = continuous.copy()
        mask.flags.writeable = False
        self.spec = ArmSpec(
            arm, names, tool_frame, read_only_array(lower), read_only_array(upper), mask
        )
        self.sample_lower, self.sample_upper = self.spec.sampling_bounds()
        self.q_lower: np.ndarray = self.model.lowerPositionLimit.copy()
        self.q_upper: np.ndarray = self.model.upperPositionLimit.copy()
        self.torso_limits_m = (float(self.q_lower[0]), float(self.q_upper[0]))

        tool = self.model.frames[self.tool_frame_id]
        if tool.parentJoint != joint_ids[-1]:
            raise KinematicsError(f"'{tool_frame}' is not attached to '{names[-1]}'")
        self.wrist_in_tool: np.ndarray = read_only_array(tool.placement.inverse().translation)
        self.segment_lengths_m: np.ndarray = read_only_array(
            [np.linalg.norm(self.model.jointPlacements[j].translation) for j in joint_ids[1:]]
        )
        self.shoulder_joint_id: int = joint_ids[0]
        self.lift_joint_id: int = joint_ids[1]

    def configuration(self, joint_positions_rad: np.ndarray, torso_height_m: float) -> np.ndarray:
        """Return the reduced model's ``q`` (shape (nq,)) for 7 joint angles and a torso height.

        No validation: callers check shapes and finiteness.
        """
        q = np.empty(self.model.nq)
        q[0] = torso_height_m
        q[self._rev_q] = joint_positions_rad[self._rev_a]
        angles = joint_positions_rad[self._cont_a]
        q[self._cont_q] = np.cos(angles)
        q[self._cont_q + 1] = np.sin(angles)
        return q

    def joint_positions(self, q: np.ndarray) -> np.ndarray:
        """Return the 7 joint angles (radians; continuous ones in (-pi, pi]) of a reduced ``q``."""
        a = np.empty(7)
        a[self._rev_a] = q[self._rev_q]
        a[self._cont_a] = np.arctan2(q[self._cont_q + 1], q[self._cont_q])
        return a

    def tool_placement(self, q: np.ndarray) -> pin.SE3:
        """Return a copy of the tool frame's placement in the base frame for a reduced ``q``."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, self.tool_frame_id).copy()


def _pr2_arm(prefix: str) -> tuple[str, ...]:
    """The PR2 arm joints with ``prefix`` (``"l_"`` / ``"r_"``): the old string form."""
    from .pr2 import PR2_ARM_JOINT_SUFFIXES

    return tuple(prefix + s for s in PR2_ARM_JOINT_SUFFIXES)
