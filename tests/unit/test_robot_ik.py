"""PR2 arm IK: success on reachable targets verified by FK, reach rejection, warm starts."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.pose import Pose
from spatial_designators.robot.ik import PR2IK, IKOptions, IKResult
from spatial_designators.robot.kinematics import PR2Kinematics

TORSO_UP = 0.31


@pytest.fixture(scope="module")
def kin() -> PR2Kinematics:
    return PR2Kinematics.load()


@pytest.fixture(scope="module")
def ik(kin) -> PR2IK:
    return PR2IK(kin)


def _random_targets(kin, arm, n, seed):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        joints = kin.random_arm_configuration(arm, rng)
        torso = float(rng.uniform(*kin.torso_limits_m))
        out.append((joints, torso, kin.forward(arm, joints, torso)))
    return out


def _within_limits(kin, arm, joints):
    lower, upper = kin.arm_joint_limits(arm)
    return bool(np.all(joints >= lower - 1e-12) and np.all(joints <= upper + 1e-12))


def test_at_least_99_percent_of_500_reachable_6d_targets_verified_by_fk(kin, ik):
    """Targets are FK of random joints within limits; each success is re-checked by FK."""
    rng = np.random.default_rng(11)
    verified = 0
    for _, torso, target in _random_targets(kin, "right", 500, seed=10):
        result = ik.solve("right", target, torso, rng=rng)
        if result.success:
            reached = kin.forward("right", result.joint_positions, torso)
            assert reached.distance_to(target) <= 1e-3
            assert reached.angle_to(target) <= 1e-2
            assert _within_limits(kin, "right", result.joint_positions)
            assert result.position_error_m <= 1e-3 and result.angle_error_rad <= 1e-2
            verified += 1
    assert verified >= 495


def test_left_arm_6d_targets(kin, ik):
    rng = np.random.default_rng(12)
    ok = 0
    for _, torso, target in _random_targets(kin, "left", 100, seed=13):
        result = ik.solve("left", target, torso, rng=rng)
        if result.success:
            reached = kin.forward("left", result.joint_positions, torso)
            assert reached.distance_to(target) <= 1e-3 and reached.angle_to(target) <= 1e-2
            ok += 1
    assert ok >= 97


def test_position_only_targets_verified_by_fk(kin, ik):
    """Position-only IK reaches >= 99 % of 300 random tool positions within 1 mm."""
    rng = np.random.default_rng(14)
    ok = 0
    for _, torso, target in _random_targets(kin, "right", 300, seed=15):
        result = ik.solve_position("right", target.position, torso, rng=rng)
        if result.success:
            reached = kin.forward("right", result.joint_positions, torso)
            assert reached.distance_to(target) <= 1e-3
            assert result.angle_error_rad == 0.0
            ok += 1
    assert ok >= 297


def test_pr2_at_origin_reaches_half_metre_front_right_not_two_metres(ik):
    """Torso up: (0.5, -0.5, 0.5) is reachable with the right arm, (2, 2, 1) is not."""
    near = ik.solve_position("right", (0.5, -0.5, 0.5), TORSO_UP)
    assert near.success, near.reason
    far = ik.solve_position("right", (2.0, 2.0, 1.0), TORSO_UP)
    assert not far.success and far.joint_positions is None


@pytest.mark.parametrize("yaw", np.linspace(0.0, 2 * math.pi, 8, endpoint=False))
def test_targets_two_metres_away_are_rejected_by_the_distance_bound(ik, kin, yaw):
    """No iteration is spent; the reason states the distance and the bound."""
    shoulder = kin.shoulder_position_in_base("right", TORSO_UP)
    target = shoulder + 2.0 * np.array([math.cos(yaw), math.sin(yaw), 0.0])
    point = ik.solve_position("right", target, TORSO_UP)
    pose = ik.solve("right", Pose(tuple(target)), TORSO_UP)
    for result in (point, pose):
        assert not result.success and result.joint_positions is None
        assert result.iterations == 0 and result.restarts == 0
    assert "shoulder to tool distance 2.000 m > 1.002 m" in point.reason
    assert pose.reason.startswith("out of reach (shoulder to wrist distance")


def test_rejection_reason_names_distance_and_bound(ik):
    result = ik.solve_position("right", (2.0, 2.0, 1.0), TORSO_UP)
    assert result.reason == "out of reach (shoulder to tool distance 3.000 m > 1.002 m)"


def test_warm_start_needs_fewer_iterations_than_cold_start(kin, ik):
    """From a neighbouring solution a nearby target converges in fewer iterations."""
    rng = np.random.default_rng(16)
    warm_total = cold_total = 0
    for joints, torso, _ in _random_targets(kin, "right", 30, seed=17):
        nearby = np.clip(joints + rng.normal(0.0, 0.03, 7), *kin.arm("right").sampling_bounds())
        target = kin.forward("right", nearby, torso)
        warm = ik.solve("right", target, torso, initial=joints, rng=rng)
        cold = ik.solve("right", target, torso, rng=rng)
        assert warm.success
        warm_total += warm.iterations
        cold_total += cold.iterations
    assert warm_total < cold_total / 2


def test_world_target_with_base_pose_equals_base_frame_target(kin, ik):
    base = Pose.from_xyz_yaw(2.0, -1.0, 0.0, 2.5)
    _, torso, target_in_base = _random_targets(kin, "right", 1, seed=18)[0]
    in_world = ik.solve("right", base @ target_in_base, torso, base_pose_in_world=base)
    in_base = ik.solve("right", target_in_base, torso)
    assert in_world.success and in_base.success
    reached = kin.forward("right", in_world.joint_positions, torso, base_pose_in_world=base)
    assert reached.distance_to(base @ target_in_base) <= 1e-3
    point = ik.solve_position(
        "right", (base @ target_in_base).position, torso, base_pose_in_world=base
    )
    assert point.success


def test_results_are_frozen_read_only_and_reproducible(kin, ik):
    _, torso, target = _random_targets(kin, "right", 1, seed=19)[0]
    a = ik.solve("right", target, torso, rng=np.random.default_rng(0))
    b = ik.solve("right", target, torso, rng=np.random.default_rng(0))
    assert isinstance(a, IKResult) and a.success
    assert np.array_equal(a.joint_positions, b.joint_positions)
    with pytest.raises(ValueError):
        a.joint_positions[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.success = False


def test_unreachable_within_bound_fails_with_a_reason(ik, kin):
    """Straight above the shoulder is inside the bound but beyond the shoulder-lift limit."""
    shoulder = kin.shoulder_position_in_base("right", 0.0)
    result = ik.solve_position(
        "right", shoulder + np.array([0.0, 0.0, 0.8]), 0.0, options=IKOptions(max_restarts=2)
    )
    assert not result.success and result.iterations > 0 and result.restarts == 2
    assert result.reason.startswith("no convergence in 3 attempt(s)")


def test_unknown_arm_raises_listing_left_and_right(ik):
    with pytest.raises(UnknownNameError, match=r"known: left, right"):
        ik.solve_position("centre", (0.5, 0.0, 0.8))


@pytest.mark.parametrize("point", [(math.nan, 0.0, 0.5), (0.5, 0.0), "xyz", (0, 0, math.inf)])
def test_malformed_target_positions_raise(ik, point):
    with pytest.raises(InvalidInputError):
        ik.solve_position("right", point)


def test_nan_target_pose_and_bad_arguments_raise(ik):
    with pytest.raises(InvalidInputError):
        ik.solve("right", Pose((math.nan, 0.0, 0.5)))
    with pytest.raises(InvalidInputError):
        ik.solve("right", (0.5, 0.0, 0.5))
    with pytest.raises(InvalidInputError):
        ik.solve_position("right", (0.5, 0.0, 0.5), initial=np.zeros(3))
    with pytest.raises(InvalidInputError):
        ik.solve_position("right", (0.5, 0.0, 0.5), torso_height_m=1.0)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"position_tolerance_m": 0.0},
        {"angle_tolerance_rad": math.nan},
        {"max_iterations": 0},
        {"max_restarts": -1},
        {"stall_ratio": 1.5},
        {"damping": -1.0},
    ],
)
def test_invalid_options_raise(kwargs):
    with pytest.raises(InvalidInputError):
        IKOptions(**kwargs)
