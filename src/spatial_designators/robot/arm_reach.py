"""A geometric bound on how far one robot arm reaches, to reject targets in microseconds.

The origin of each revolute joint lies on its axis, so the distance between the origins of two
consecutive joints is fixed by the URDF whatever the joint angles. By the triangle inequality
the wrist centre (origin of the wrist-roll joint) is therefore never farther from the shoulder
(origin of the shoulder-pan joint) than the sum of those distances: 0.1 + 0.4 + 0.321 =
0.821 m on the PR2 (0.7593 m on TIAGo). A sharper necessary condition uses the shoulder-lift
origin, which moves on a circle about the pan axis (radius 0.1 m on the PR2, 0.1261 m on TIAGo):
the wrist is within 0.721 m (TIAGo: 0.6295 m) of that circle.

All positions are in the robot base frame (``base_footprint``), metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .arm_chain import ArmChain


def _xyz(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


@dataclass(frozen=True)
class ArmReach:
    """The reach bounds of one arm, measured from its model.

    Attributes:
        shoulder_at_zero_torso: Shoulder-pan joint origin at torso height 0, base frame, m.
        torso_axis: Unit direction the torso lift moves the shoulder, base frame.
        pan_axis: Unit shoulder-pan axis, base frame.
        lift_radius_m: Distance of the shoulder-lift origin from the pan axis, m.
        lift_axial_m: Offset of the shoulder-lift origin along the pan axis, m.
        shoulder_to_wrist_m: Upper bound of the shoulder-to-wrist-centre distance, m.
        lift_to_wrist_m: Upper bound of the shoulder-lift-to-wrist-centre distance, m.
        tool_offset_m: Distance from the wrist centre to the tool frame origin, m.
        wrist_in_tool: The wrist centre in the tool frame, m (the PR2: ``(-0.18, 0, 0)``).
    """

    shoulder_at_zero_torso: tuple[float, float, float]
    torso_axis: tuple[float, float, float]
    pan_axis: tuple[float, float, float]
    lift_radius_m: float
    lift_axial_m: float
    shoulder_to_wrist_m: float
    lift_to_wrist_m: float
    tool_offset_m: float
    wrist_in_tool: tuple[float, float, float]

    @classmethod
    def from_chain(cls, chain: ArmChain) -> ArmReach:
        """Measure the bounds of ``chain``'s arm from its model."""
        model = chain.model
        data = model.createData()
        q = chain.configuration(np.zeros(7), 0.0)
        pin.computeJointJacobians(model, data, q)
        pan, lift = chain.shoulder_joint_id, chain.lift_joint_id
        shoulder0 = data.oMi[pan].translation.copy()
        j_pan = pin.getJointJacobian(model, data, pan, pin.LOCAL_WORLD_ALIGNED)
        pan_axis = j_pan[3:, model.joints[pan].idx_v]
        pan_axis = pan_axis / np.linalg.norm(pan_axis)
        q[0] = 1.0
        pin.forwardKinematics(model, data, q)
        torso_axis = data.oMi[pan].translation - shoulder0
        torso_axis = torso_axis / np.linalg.norm(torso_axis)
        pin.forwardKinematics(model, data, chain.configuration(np.zeros(7), 0.0))
        d = data.oMi[lift].translation - data.oMi[pan].translation
        axial = float(d @ pan_axis)
        radius = float(np.linalg.norm(d - axial * pan_axis))
        lengths = chain.segment_lengths_m
        wrist_in_tool = _xyz(chain.wrist_in_tool)
        return cls(
            shoulder_at_zero_torso=_xyz(shoulder0),
            torso_axis=_xyz(torso_axis),
            pan_axis=_xyz(pan_axis),
            lift_radius_m=radius,
            lift_axial_m=axial,
            shoulder_to_wrist_m=float(lengths.sum()),
            lift_to_wrist_m=float(lengths[1:].sum()),
            tool_offset_m=math.hypot(*wrist_in_tool),
            wrist_in_tool=wrist_in_tool,
        )

    def shoulder_position(self, torso_height_m: float) -> tuple[float, float, float]:
        """Shoulder-pan joint origin in the base frame at ``torso_height_m``, m."""
        s, a, t = self.shoulder_at_zero_torso, self.torso_axis, torso_height_m
        return (s[0] + a[0] * t, s[1] + a[1] * t, s[2] + a[2] * t)

    def rejection(
        self,
        point: tuple[float, float, float],
        torso_height_m: float,
        *,
        is_wrist: bool,
        margin_m: float = 0.0,
    ) -> str | None:
        """Why ``point`` (base frame, m) is out of reach, or ``None`` if the bounds admit it.

        Args:
            point: The target wrist centre (``is_wrist``) or tool frame origin, base frame, m.
            torso_height_m: Torso lift joint position, m.
            is_wrist: Whether ``point`` is the wrist centre; otherwise the tool origin, and the
                bounds grow by the wrist-to-tool distance.
            margin_m: Slack added to the bounds (e.g. the IK position tolerance), m.
        """
        extra = margin_m if is_wrist else self.tool_offset_m + margin_m
        sx, sy, sz = self.shoulder_position(torso_height_m)
        dx, dy, dz = point[0] - sx, point[1] - sy, point[2] - sz
        distance = math.sqrt(dx * dx + dy * dy + dz * dz)
        bound = self.shoulder_to_wrist_m + extra
        what = "wrist" if is_wrist else "tool"
        if distance > bound:
            return f"out of reach (shoulder to {what} distance {distance:.3f} m > {bound:.3f} m)"
        ax, ay, az = self.pan_axis
        h = dx * ax + dy * ay + dz * az
        r = math.sqrt(max(distance * distance - h * h, 0.0))
        to_circle = math.hypot(r - self.lift_radius_m, h - self.lift_axial_m)
        bound = self.lift_to_wrist_m + extra
        if to_circle > bound:
            return (
                f"out of reach (shoulder-lift circle to {what} distance {to_circle:.3f} m "
                f"> {bound:.3f} m)"
            )
        return None
