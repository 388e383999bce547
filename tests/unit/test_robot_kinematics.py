"""PR2 kinematics on Pinocchio: forward kinematics, limits, frames and the reach bound."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spatial_designators.errors import (
    InvalidInputError,
    ModelLoadError,
    SpatialDesignatorError,
    UnknownNameError,
)
from spatial_designators.pose import Pose
from spatial_designators.robot.kinematics import ARMS, PR2Kinematics


@pytest.fixture(scope="module")
def kin() -> PR2Kinematics:
    return PR2Kinematics.load()


def test_torso_head_and_arm_names_come_from_the_urdf(kin):
    """Torso limits, tool frames and the 7 joint names per arm are the URDF's."""
    assert kin.torso_limits_m == pytest.approx((0.0, 0.31))
    assert kin.tool_frame_name("left") == "l_gripper_tool_frame"
    assert kin.tool_frame_name("right") == "r_gripper_tool_frame"
    assert kin.arm_joint_names("right") == (
        "r_shoulder_pan_joint",
        "r_shoulder_lift_joint",
        "r_upper_arm_roll_joint",
        "r_elbow_flex_joint",
        "r_forearm_roll_joint",
        "r_wrist_flex_joint",
        "r_wrist_roll_joint",
    )
    assert all(n.startswith("l_") for n in kin.arm_joint_names("left"))
    assert kin.head_limits_rad[0] == pytest.approx((-3.007, 3.007))


def test_continuous_joints_are_unbounded_and_sampled_in_minus_pi_pi(kin):
    """Forearm and wrist roll have no limits (inf) and are sampled in [-pi, pi]."""
    for arm in ARMS:
        lower, upper = kin.arm_joint_limits(arm)
        spec = kin.arm(arm)
        assert spec.continuous.tolist() == [False, False, False, False, True, False, True]
        assert np.all(np.isinf(lower[spec.continuous])) and np.all(np.isinf(upper[spec.continuous]))
        assert np.all(np.isfinite(lower[~spec.continuous]))
        lo, hi = spec.sampling_bounds()
        assert lo[4] == -math.pi and hi[6] == math.pi
        with pytest.raises(ValueError):
            lower[0] = 0.0  # read-only


def test_random_configurations_are_within_limits_and_reproducible(kin):
    """Samples lie within the sampling bounds; the same seed gives the same samples."""
    lo, hi = kin.arm("left").sampling_bounds()
    a = [kin.random_arm_configuration("left", np.random.default_rng(3)) for _ in range(2)]
    assert np.array_equal(a[0], a[1])
    rng = np.random.default_rng(4)
    samples = np.array([kin.random_arm_configuration("left", rng) for _ in range(200)])
    assert np.all(samples >= lo) and np.all(samples <= hi)


def test_right_tool_at_zero_configuration_is_in_front_right_at_shoulder_height(kin):
    """The stretched right arm points forward: tool 0.95 m ahead, 0.19 m right, ~0.79 m up."""
    pose = kin.forward("right", np.zeros(7), 0.0)
    assert pose.x == pytest.approx(0.951, abs=1e-3)
    assert pose.y == pytest.approx(-0.188, abs=1e-3)
    assert 0.6 < pose.z < 1.0
    assert pose.angle_to(Pose()) < 1e-9
    assert kin.forward("left", np.zeros(7), 0.0).y == pytest.approx(0.188, abs=1e-3)


def test_torso_raises_the_tool_by_the_torso_delta(kin):
    """Raising the torso by dt moves the tool (and shoulder) straight up by dt."""
    joints = kin.random_arm_configuration("right", np.random.default_rng(0))
    low, high = kin.forward("right", joints, 0.05), kin.forward("right", joints, 0.30)
    dz = np.subtract(high.position, low.position)
    assert dz == pytest.approx([0.0, 0.0, 0.25], abs=1e-9)
    s0, s1 = (kin.shoulder_position_in_base("right", t) for t in (0.0, 0.31))
    assert s1 - s0 == pytest.approx([0.0, 0.0, 0.31])


def test_arm_chain_matches_the_full_model(kin):
    """forward() on the reduced arm model equals frame_pose() on the full model."""
    rng = np.random.default_rng(1)
    for arm in ARMS:
        for _ in range(20):
            joints = kin.random_arm_configuration(arm, rng)
            torso = float(rng.uniform(*kin.torso_limits_m))
            q_full = kin.full_configuration({arm: joints}, torso)
            expected = kin.frame_pose(kin.tool_frame_name(arm), q_full)
            assert kin.forward(arm, joints, torso).is_close(expected, 1e-9, 1e-7)


def test_continuous_joint_angles_wrap(kin):
    """Adding 2 pi to a continuous joint changes nothing (cos/sin representation)."""
    joints = kin.random_arm_configuration("right", np.random.default_rng(2))
    shifted = np.array(joints)
    shifted[[4, 6]] += 2 * math.pi
    assert kin.forward("right", joints, 0.1).is_close(kin.forward("right", shifted, 0.1))


def test_world_pose_is_base_pose_times_pose_in_base(kin):
    """With a base pose, forward() returns base_pose_in_world @ pose_in_base."""
    base = Pose.from_xyz_yaw(1.0, 2.0, 0.0, math.pi / 2)
    in_base = kin.forward("right", np.zeros(7), 0.0)
    in_world = kin.forward("right", np.zeros(7), 0.0, base_pose_in_world=base)
    assert in_world.is_close(base @ in_base)
    assert in_world.position == pytest.approx((1.188, 2.951, in_base.z))
    head = kin.frame_pose("head_tilt_link", kin.neutral_configuration(), base)
    assert head.z > 1.0


def test_reach_bound_is_measured_from_the_model_and_never_exceeded(kin):
    """Shoulder-to-wrist <= 0.821 m (0.1 + 0.4 + 0.321) and shoulder-to-tool <= 1.001 m."""
    rng = np.random.default_rng(5)
    for arm in ARMS:
        reach = kin.reach(arm)
        assert reach.shoulder_to_wrist_m == pytest.approx(0.821)
        assert reach.lift_to_wrist_m == pytest.approx(0.721)
        assert reach.tool_offset_m == pytest.approx(0.18)
        chain = kin.chain(arm)
        for _ in range(1000):
            torso = float(rng.uniform(*kin.torso_limits_m))
            tool = chain.tool_placement(
                chain.configuration(kin.random_arm_configuration(arm, rng), torso)
            )
            wrist = tool.act(np.asarray(reach.wrist_in_tool))
            shoulder = np.asarray(reach.shoulder_position(torso))
            assert np.linalg.norm(wrist - shoulder) <= reach.shoulder_to_wrist_m + 1e-9
            assert reach.rejection(tuple(wrist), torso, is_wrist=True) is None
            assert reach.rejection(tuple(tool.translation), torso, is_wrist=False) is None


def test_unknown_arm_lists_the_valid_names(kin):
    """An unknown arm raises UnknownNameError naming 'left' and 'right'."""
    with pytest.raises(UnknownNameError) as info:
        kin.forward("middle", np.zeros(7))
    assert "left" in str(info.value) and "right" in str(info.value)
    assert isinstance(info.value, SpatialDesignatorError)


@pytest.mark.parametrize(
    "joints",
    [np.zeros(6), np.full(7, np.nan), [0, 0, 0, 0, 0, 0, math.inf], "abc"],
)
def test_malformed_joint_vectors_raise(kin, joints):
    with pytest.raises(InvalidInputError):
        kin.forward("right", joints)


@pytest.mark.parametrize("torso", [-0.1, 0.5, math.nan])
def test_torso_outside_the_urdf_limits_raises(kin, torso):
    with pytest.raises(InvalidInputError, match="torso_height_m"):
        kin.forward("right", np.zeros(7), torso)


def test_frame_pose_validates_frame_and_configuration(kin):
    with pytest.raises(UnknownNameError, match="r_gripper_tool_frame"):
        kin.frame_pose("r_gripper_tool_fram", kin.neutral_configuration())
    with pytest.raises(InvalidInputError):
        kin.frame_pose("base_link", np.zeros(7))


def test_missing_urdf_raises_model_load_error(tmp_path):
    with pytest.raises(ModelLoadError):
        PR2Kinematics.load(tmp_path / "nope.urdf")
