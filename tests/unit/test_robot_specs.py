"""Robot specs: the PR2 and TIAGo as data, the registry, and the world bodies they make."""

from __future__ import annotations

import dataclasses

import pytest

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.robot.kinematics import RobotKinematics
from spatial_designators.robot.specs import (
    ROBOT_TYPES,
    ArmDescription,
    register_robot,
    robot_body,
    robot_spec,
    robot_types,
)
from spatial_designators.world.robot_body import RobotBodySpec


def test_builtin_types_and_unknown_names():
    assert ROBOT_TYPES == ("pr2", "tiago")
    assert robot_types()[:2] == ROBOT_TYPES
    with pytest.raises(UnknownNameError, match="pr2, tiago"):
        robot_spec("tiago_dual")


def test_the_specs_name_what_the_urdfs_have():
    """Every joint and frame a spec names exists in its URDF (the kinematics checks them)."""
    for name in ROBOT_TYPES:
        spec = robot_spec(name)
        kin = RobotKinematics.for_robot(name)
        assert kin.arm_names == spec.arm_names
        for arm in spec.arms:
            assert kin.arm_joint_names(arm.name) == arm.joints
            lower, upper = kin.arm_joint_limits(arm.name)
            assert all(
                lo - 1e-9 <= v <= hi + 1e-9
                for v, lo, hi in zip(arm.park, lower, upper, strict=True)
            )
        for frame in (spec.head.camera_frame, spec.head.pan_link, spec.head.tilt_link):
            assert kin.model.existFrame(frame)


def test_tiago_is_one_limited_arm_with_a_torso_search():
    tiago = robot_spec("tiago")
    assert tiago.arm_names == ("arm",)
    assert tiago.arm("arm").tool_frame == "hand_grasping_frame"
    assert tiago.head.tilt_down_sign == -1.0 and robot_spec("pr2").head.tilt_down_sign == 1.0
    assert len(tiago.grasp.rolls_rad) == 2 and tiago.torso_heights_m
    kin = RobotKinematics.for_robot("tiago")
    assert kin.torso_limits_m == pytest.approx((0.0, 0.35))
    assert kin.arm_of_link("hand_grasping_frame") == "arm"
    assert kin.arm_of_link("head_2_link") is None
    with pytest.raises(UnknownNameError, match="arm"):
        tiago.arm("left")


def test_robot_body_gives_the_world_a_urdf_and_a_start_posture():
    body = robot_body("tiago")
    assert isinstance(body, RobotBodySpec) and body.urdf_path.is_file()
    assert body.type_name == "tiago" and "example-robot-data" in body.packages
    assert body.initial_joint_positions["arm_4_joint"] == pytest.approx(1.94)
    assert dict(robot_body("pr2").initial_joint_positions) == {}


def test_register_robot_refuses_duplicates_and_bad_specs():
    pr2 = robot_spec("pr2")
    with pytest.raises(InvalidInputError, match="already registered"):
        register_robot(pr2)
    with pytest.raises(InvalidInputError, match="RobotSpec"):
        register_robot("pr2")
    copy = dataclasses.replace(pr2, type_name="pr2-copy")
    register_robot(copy)
    assert robot_spec("pr2-copy") is copy and "pr2-copy" in robot_types()


def test_arm_descriptions_need_seven_joints():
    with pytest.raises(InvalidInputError, match="7 joints"):
        ArmDescription("a", ("j1",), "tool", (0.0,))
