"""The PR2 in Pinocchio (kinematics) and in pybullet (collision) agree on link poses.

The same base pose, torso height and joint values give the same tool frame poses (and head,
camera and other link frames) in both models, to pybullet's single precision.
"""

from __future__ import annotations

import numpy as np
import pytest

from spatial_designators.pose import Pose
from spatial_designators.robot.kinematics import ARMS, PR2Kinematics
from spatial_designators.world import World

POSITION_TOL_M = 1e-6
ANGLE_TOL_RAD = 1e-5
FRAMES = (
    "head_pan_link",
    "head_tilt_link",
    "wide_stereo_optical_frame",
    "l_gripper_palm_link",
    "r_forearm_link",
    "torso_lift_link",
)


@pytest.fixture(scope="module")
def kin():
    return PR2Kinematics.load()


@pytest.fixture(scope="module")
def world():
    with World(visual_shapes=False) as w:
        w.add_robot(base=(0.0, 0.0, 0.0))
        yield w


def _random_state(kin, rng):
    joints = {arm: kin.random_arm_configuration(arm, rng) for arm in ARMS}
    torso = float(rng.uniform(*kin.torso_limits_m))
    (pan_lo, pan_hi), (tilt_lo, tilt_hi) = kin.head_limits_rad
    head = (float(rng.uniform(pan_lo, pan_hi)), float(rng.uniform(tilt_lo, tilt_hi)))
    base = (float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)), float(rng.uniform(-3.1, 3.1)))
    return joints, torso, head, base


def _apply(world, kin, joints, torso, head, base):
    positions = {"torso_lift_joint": torso, "head_pan_joint": head[0], "head_tilt_joint": head[1]}
    for arm, values in joints.items():
        positions.update(zip(kin.arm_joint_names(arm), values.tolist(), strict=True))
    world.set_robot_base(base)
    world.set_joint_positions(positions)


def test_tool_frames_agree_for_random_configurations(kin, world):
    rng = np.random.default_rng(5)
    for _ in range(50):
        joints, torso, head, base = _random_state(kin, rng)
        _apply(world, kin, joints, torso, head, base)
        base_pose = Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])
        for arm in ARMS:
            in_pinocchio = kin.forward(arm, joints[arm], torso, base_pose)
            in_pybullet = world.robot_link_pose(kin.tool_frame_name(arm))
            assert in_pinocchio.distance_to(in_pybullet) <= POSITION_TOL_M
            assert in_pinocchio.angle_to(in_pybullet) <= ANGLE_TOL_RAD


def test_other_frames_agree_for_full_configurations(kin, world):
    rng = np.random.default_rng(6)
    for _ in range(20):
        joints, torso, head, base = _random_state(kin, rng)
        _apply(world, kin, joints, torso, head, base)
        q = kin.full_configuration(joints, torso, head)
        base_pose = Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])
        for frame in FRAMES:
            in_pinocchio = kin.frame_pose(frame, q, base_pose)
            in_pybullet = world.robot_link_pose(frame)
            assert in_pinocchio.distance_to(in_pybullet) <= POSITION_TOL_M, frame
            assert in_pinocchio.angle_to(in_pybullet) <= ANGLE_TOL_RAD, frame


def test_joint_limits_agree(kin, world):
    robot = world.robot
    for arm in ARMS:
        lower, upper = kin.arm_joint_limits(arm)
        for name, lo, hi in zip(kin.arm_joint_names(arm), lower, upper, strict=True):
            joint = robot.joint(name)
            assert joint.lower == pytest.approx(lo, abs=1e-6) and joint.upper == pytest.approx(hi)
    torso = robot.joint("torso_lift_joint")
    assert (torso.lower, torso.upper) == pytest.approx(kin.torso_limits_m)


# --- TIAGo ------------------------------------------------------------------------------------

TIAGO_FRAMES = (
    "head_1_link",
    "head_2_link",
    "xtion_rgb_optical_frame",
    "arm_4_link",
    "arm_tool_link",
    "torso_lift_link",
)


@pytest.fixture(scope="module")
def tiago():
    from spatial_designators.robot.kinematics import RobotKinematics

    kin = RobotKinematics.for_robot("tiago")
    with World(visual_shapes=False) as w:
        w.add_robot("tiago", base=(0.0, 0.0, 0.0))
        yield kin, w


def test_tiago_frames_agree_for_random_configurations(tiago):
    """TIAGo's hand, head camera and arm links: Pinocchio and pybullet agree."""
    kin, world = tiago
    rng = np.random.default_rng(7)
    (pan_lo, pan_hi), (tilt_lo, tilt_hi) = kin.head_limits_rad
    for _ in range(30):
        joints = kin.random_arm_configuration("arm", rng)
        torso = float(rng.uniform(*kin.torso_limits_m))
        head = (float(rng.uniform(pan_lo, pan_hi)), float(rng.uniform(tilt_lo, tilt_hi)))
        base = (float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)), float(rng.uniform(-3.1, 3.1)))
        positions = {kin.torso_joint: torso, **dict(zip(kin.head_joint_names, head, strict=True))}
        positions.update(zip(kin.arm_joint_names("arm"), joints.tolist(), strict=True))
        world.set_robot_base(base)
        world.set_joint_positions(positions)
        base_pose = Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])
        hand = kin.forward("arm", joints, torso, base_pose)
        in_pybullet = world.robot_link_pose(kin.tool_frame_name("arm"))
        assert hand.distance_to(in_pybullet) <= POSITION_TOL_M
        assert hand.angle_to(in_pybullet) <= ANGLE_TOL_RAD
        q = kin.full_configuration({"arm": joints}, torso, head)
        for frame in TIAGO_FRAMES:
            in_pinocchio = kin.frame_pose(frame, q, base_pose)
            assert in_pinocchio.distance_to(world.robot_link_pose(frame)) <= POSITION_TOL_M, frame
            assert in_pinocchio.angle_to(world.robot_link_pose(frame)) <= ANGLE_TOL_RAD, frame


def test_tiago_joint_limits_agree(tiago):
    kin, world = tiago
    robot = world.robot
    lower, upper = kin.arm_joint_limits("arm")
    for name, lo, hi in zip(kin.arm_joint_names("arm"), lower, upper, strict=True):
        joint = robot.joint(name)
        assert joint.lower == pytest.approx(lo, abs=1e-6) and joint.upper == pytest.approx(hi)
    torso = robot.joint(kin.torso_joint)
    assert (torso.lower, torso.upper) == pytest.approx(kin.torso_limits_m)
