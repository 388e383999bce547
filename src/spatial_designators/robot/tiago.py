"""TIAGo (example-robot-data's ``tiago.urdf``, Hey5 hand) as a :class:`~.specs.RobotSpec`.

One 7-joint arm ``arm_1_joint .. arm_7_joint`` (all limited; the wrist roll ``arm_7_joint``
only +-2.094 rad, so grasps offer both closing directions), ``torso_lift_joint`` (0 .. 0.35 m;
reach checks try the torso up first, then halfway: table-top grasps need it raised), the head
``head_1_joint`` (pan) / ``head_2_joint`` (tilt, positive looks **up**) with the
``xtion_rgb_optical_frame`` camera.

Tool frame ``hand_grasping_frame``: the Hey5's grasp point on the palm at the finger roots, x out
of the hand along the wrist-roll axis (as the PR2's tool frame), the thumb closing along -z
against the fingers. The grasp poses of :mod:`.grasps` (written for fingers closing along tool
y) are turned by Rx(-pi/2) so that the thumb-finger axis lies along the closing direction. The
open fingertips reach about 0.1 m past the frame along x, so a top grasp keeps the frame 0.12 m
above the object's bottom (0.08 m put them 16 mm into the table); ``hand_safety_box``, PAL's
virtual envelope, is no collision link for the reach checks. Park: PAL's ``play_motion``
"home" posture.
"""

from __future__ import annotations

import math

from .specs import ArmDescription, GraspDescription, HeadDescription, ModelFiles, RobotSpec

TIAGO_PARK = (0.20, -1.34, -0.20, 1.94, -1.57, 1.37, 0.0)
"""The arm's park joint angles (PAL ``home``), shoulder outwards, rad."""
TIAGO_START_TORSO_M = 0.15
"""The torso height set when TIAGo is loaded, m."""

_S = math.sqrt(0.5)

TIAGO = RobotSpec(
    type_name="tiago",
    model=ModelFiles(urdf_suffix="tiago_description/robots/tiago.urdf"),
    arms=(
        ArmDescription(
            "arm",
            tuple(f"arm_{i}_joint" for i in range(1, 8)),
            "hand_grasping_frame",
            TIAGO_PARK,
        ),
    ),
    torso_joint="torso_lift_joint",
    head=HeadDescription(
        pan_joint="head_1_joint",
        tilt_joint="head_2_joint",
        pan_link="head_1_link",
        tilt_link="head_2_link",
        camera_frame="xtion_rgb_optical_frame",
        tilt_down_sign=-1.0,
    ),
    grasp=GraspDescription(
        opening_m=0.085,
        top_grasp_min_height_m=0.12,
        tool_rotation_xyzw=(-_S, 0.0, 0.0, _S),  # Rx(-pi/2)
        rolls_rad=(0.0, math.pi),
    ),
    torso_heights_m=(0.35, 0.15),
    base_radius_m=0.32,  # the parked arm's hand box; the base disc is 0.2505 m
    obstacle_top_m=1.5,  # 1.46 m with the torso up
    ik_max_restarts=20,  # all 7 joints limited: 10 restarts solve 0.98 of reachable targets
    base_padding_m=0.34,  # the parked footprint's 0.32 m radius and 2 cm
    ignored_links=("hand_safety_box",),  # PAL's virtual safety envelope past the fingers
    initial_joint_positions={
        "torso_lift_joint": TIAGO_START_TORSO_M,
        **dict(zip((f"arm_{i}_joint" for i in range(1, 8)), TIAGO_PARK, strict=True)),
    },
)
"""TIAGo with the Hey5 hand."""
