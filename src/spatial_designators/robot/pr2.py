"""The PR2 (example-robot-data's ``pr2.urdf``) as a :class:`~.specs.RobotSpec`: data only.

Two 7-joint arms with continuous forearm and wrist rolls (a grasp's roll about the approach
axis costs the arm nothing: one roll is enough), the ``torso_lift_joint`` (0 .. 0.31 m, kept
at the world's height by reach checks), the pan-tilt head with the ``wide_stereo_optical_frame``
camera (positive tilt looks down). Arms park in the ``pr2_tuck_arms`` tucked posture.
"""

from __future__ import annotations

from .specs import ArmDescription, GraspDescription, HeadDescription, ModelFiles, RobotSpec

PR2_ARM_JOINT_SUFFIXES: tuple[str, ...] = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "upper_arm_roll_joint",
    "elbow_flex_joint",
    "forearm_roll_joint",
    "wrist_flex_joint",
    "wrist_roll_joint",
)
"""The PR2's seven arm joints from the shoulder outwards, without the ``l_`` / ``r_`` prefix."""

PR2_LEFT_PARK = (0.06024, 1.248526, 1.789070, -1.683386, -1.7343417, -0.0962141, -0.0864407)
"""The left arm's tucked joint angles, shoulder outwards, rad (``pr2_tuck_arms``)."""
PR2_RIGHT_PARK = (-0.023593, 1.1072800, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436)
"""The right arm's tucked joint angles, shoulder outwards, rad (``pr2_tuck_arms``)."""

PR2 = RobotSpec(
    type_name="pr2",
    model=ModelFiles(urdf_suffix="pr2_description/urdf/pr2.urdf"),
    arms=(
        ArmDescription(
            "left",
            tuple("l_" + s for s in PR2_ARM_JOINT_SUFFIXES),
            "l_gripper_tool_frame",
            PR2_LEFT_PARK,
        ),
        ArmDescription(
            "right",
            tuple("r_" + s for s in PR2_ARM_JOINT_SUFFIXES),
            "r_gripper_tool_frame",
            PR2_RIGHT_PARK,
        ),
    ),
    torso_joint="torso_lift_joint",
    head=HeadDescription(
        pan_joint="head_pan_joint",
        tilt_joint="head_tilt_joint",
        pan_link="head_pan_link",
        tilt_link="head_tilt_link",
        camera_frame="wide_stereo_optical_frame",
        tilt_down_sign=1.0,
    ),
    grasp=GraspDescription(opening_m=0.085, top_grasp_min_height_m=0.03, rolls_rad=(0.0,)),
    torso_heights_m=(),
    base_radius_m=0.47,  # the 0.668 m square base's circumscribed radius
    obstacle_top_m=1.7,  # the PR2 with its torso up is ~1.65 m tall
)
"""The PR2."""
