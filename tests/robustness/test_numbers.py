"""Hostile numbers: huge, tiny, non-finite and degenerate inputs to poses and the world.

The rule (``pose.py``): coordinates are finite with ``|v| <= MAX_COORDINATE_M`` (1e6 m), angles
finite, quaternions finite and not all zero; any finite non-zero quaternion is normalised
robustly (scaled by its largest component first). Everything else is ``InvalidInputError``
and leaves the world unchanged.
"""

from __future__ import annotations

import json
import math

import pytest
from designator_gen import world_state

from spatial_designators.cli import main
from spatial_designators.errors import InvalidInputError
from spatial_designators.pose import (
    MAX_COORDINATE_M,
    Pose,
    normalized_quaternion,
    quaternion_from_axis_angle,
    quaternion_from_yaw,
)
from spatial_designators.world import load_scene

NAN, INF = float("nan"), float("inf")
HUGE_INT = 10**400  # float() of it raises OverflowError
H = math.sqrt(0.5)


@pytest.mark.parametrize(
    ("q", "unit"),
    [
        ((1e200, 0, 0, 0), (1.0, 0.0, 0.0, 0.0)),
        ((1e300, 1e300, 0, 0), (H, H, 0.0, 0.0)),
        ((0, 0, 1e-200, 1e-200), (0.0, 0.0, H, H)),
        ((0, 0, 0, 5e-324), (0.0, 0.0, 0.0, 1.0)),  # the smallest subnormal
        ((-1.7e308, 0, 0, 1.7e308), (-H, 0.0, 0.0, H)),
    ],
)
def test_extreme_but_finite_quaternions_normalise_exactly(q, unit):
    """Before: (1e200, 0, 0, 0) squared to inf and 'normalised' to (0, 0, 0, 0)."""
    orientation = Pose((0, 0, 0), q).orientation
    assert orientation == pytest.approx(unit, abs=1e-15)
    assert math.fsum(v * v for v in orientation) == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize(
    ("position", "orientation", "text"),
    [
        ((HUGE_INT, 0, 0), (0, 0, 0, 1), "position must be 3 finite numbers"),
        ((0, 0, 0), (HUGE_INT, 0, 0, 1), "orientation must be 4 finite numbers"),
        ((MAX_COORDINATE_M * 1.01, 0, 0), (0, 0, 0, 1), "within \\+-1e\\+06 m"),
        ((0, -1e300, 0), (0, 0, 0, 1), "within"),
        ((0, 0, NAN), (0, 0, 0, 1), "finite"),
        ((0, 0, 0), (0, 0, 0, 0), "non-zero quaternion"),
        ((0, 0, 0), (0, 0, -0.0, 0), "non-zero quaternion"),
        ((0, 0, 0), (INF, 0, 0, 1), "finite"),
        ((0, 0, 0), (NAN, 0, 0, 1), "finite"),
    ],
)
def test_bad_numbers_in_a_pose_are_invalid_input(position, orientation, text):
    with pytest.raises(InvalidInputError, match=text):
        Pose(position, orientation)


def test_the_coordinate_bound_is_inclusive():
    assert Pose((MAX_COORDINATE_M, -MAX_COORDINATE_M, 0)).x == MAX_COORDINATE_M


def test_a_huge_integer_is_shown_shortened():
    with pytest.raises(InvalidInputError) as info:
        Pose((HUGE_INT, 0, 0))
    assert len(str(info.value)) < 200


@pytest.mark.parametrize("yaw", [NAN, INF, -INF, HUGE_INT, "north"])
def test_yaw_must_be_finite(yaw):
    with pytest.raises(InvalidInputError, match="yaw_rad"):
        quaternion_from_yaw(yaw)
    with pytest.raises(InvalidInputError, match="yaw_rad"):
        Pose.from_xyz_yaw(0.0, 0.0, 0.0, yaw)


def test_axis_angle_is_robust_and_checked():
    assert quaternion_from_axis_angle((0, 0, 1e300), math.pi) == pytest.approx((0, 0, 1, 0))
    assert quaternion_from_axis_angle((0, 0, 1e-300), math.pi) == pytest.approx((0, 0, 1, 0))
    with pytest.raises(InvalidInputError, match="non-zero vector"):
        quaternion_from_axis_angle((0, 0, 0), 1.0)
    with pytest.raises(InvalidInputError, match="angle_rad"):
        quaternion_from_axis_angle((0, 0, 1), NAN)


def test_normalized_quaternion_is_public_and_checked():
    assert normalized_quaternion((0, 0, 0, 2)) == (0.0, 0.0, 0.0, 1.0)
    with pytest.raises(InvalidInputError, match="4 numbers"):
        normalized_quaternion((0, 0, 1))


# --- the world's entry points ----------------------------------------------------------------

SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0]},
    "objects": [{"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]}],
}


@pytest.fixture(scope="module")
def world():
    with load_scene(SCENE, visual_shapes=False) as w:
        yield w


def _robot_state(world):
    return world.robot_base_pose, world.joint_positions()


@pytest.mark.parametrize(
    "call",
    [
        lambda w: w.add_object("x", "plate", (HUGE_INT, 0.0)),
        lambda w: w.add_object("x", "plate", (0.0, 0.0, HUGE_INT)),
        lambda w: w.add_object("x", "plate", (2e6, 0.0)),
        lambda w: w.add_object("x", "plate", (0.0, 0.0, -2e6)),
        lambda w: w.add_object("x", "plate", (0.0, 0.0), yaw_rad=HUGE_INT),
        lambda w: w.add_object("x", "plate", (0.0, 0.0, 0.0), yaw_rad=INF),
        lambda w: w.move_object("plate-1", (HUGE_INT, 0.0)),
        lambda w: w.move_object("plate-1", (0.0, 1e7, 0.8)),
        lambda w: w.move_object("plate-1", (0.0, 1.0), yaw_rad=NAN),
        lambda w: w.resting_pose("plate", HUGE_INT, 0.0),
        lambda w: w.set_robot_base((HUGE_INT, 0.0, 0.0)),
        lambda w: w.set_robot_base((0.0, 3e6, 0.0)),
        lambda w: w.set_robot_base((0.0, 0.0, NAN)),
        lambda w: w.set_robot_base((0.0, 0.0, HUGE_INT)),
        lambda w: w.set_joint_positions({"torso_lift_joint": NAN}),
        lambda w: w.set_joint_positions({"torso_lift_joint": HUGE_INT}),
        lambda w: w.set_joint_positions({"r_shoulder_pan_joint": 0.1, "torso_lift_joint": "x"}),
        lambda w: w.set_joint_positions({"r_forearm_roll_joint": INF}),  # continuous joint
        lambda w: w.robot_collisions(base=(0.0, 0.0, NAN)),
        lambda w: w.robot_collisions(joint_positions={"torso_lift_joint": NAN}),
        lambda w: w.settle(["plate-1"], duration_s=NAN),
    ],
)
def test_world_entry_points_refuse_bad_numbers_and_change_nothing(world, call):
    """Before: 10**400 raised OverflowError and a string joint value ValueError."""
    before, robot_before = world_state(world), _robot_state(world)
    try:
        with pytest.raises(InvalidInputError):
            call(world)
        assert "x" not in world.object_names
        assert world_state(world) == before
        assert _robot_state(world) == robot_before
    finally:  # a failure here must not spoil the next case
        if "x" in world.object_names:
            world.remove_object("x")


def test_an_object_placed_with_a_huge_quaternion_keeps_its_collisions(world):
    """Before: (0, 0, 1e200, 1e200) reached pybullet as (0, 0, 0, 0) and the plate vanished."""
    rest = world.resting_pose("plate", -0.5, 1.4)
    world.add_object("plate-9", "plate", Pose(rest.position, (0, 0, 1e200, 1e200)))
    try:
        assert world.object_pose("plate-9").orientation == pytest.approx((0, 0, H, H))
        assert world.object_pose("plate-9").yaw == pytest.approx(math.pi / 2)
        inside = world.resting_pose("cup", -0.5, 1.4)
        assert "plate-9" in world.probe_contacts("cup", inside).names("object")
    finally:
        world.remove_object("plate-9")


# --- the command line ------------------------------------------------------------------------


def test_cli_resolves_a_pose_with_a_huge_quaternion(capsys):
    """Before: exit 3 (the (0, 0, 0, 0) grounding rejected itself); now a valid 90-degree pose."""
    code = main(["resolve", "kitchen", "((pose ((0 0 0) (1e300 1e300 0 0))))", "--json"])
    out = capsys.readouterr().out
    assert code == 0
    (solution,) = json.loads(out)["solutions"]
    assert solution["orientation"] == pytest.approx([H, H, 0.0, 0.0])


@pytest.mark.parametrize(
    ("designator", "text"),
    [
        ("((pose ((0 0 0) (0 0 0 0))))", "non-zero quaternion"),
        ("((pose (1e7 0 0)))", "within"),
        (f"((pose ({HUGE_INT} 0 0)))", ""),
    ],
)
def test_cli_refuses_degenerate_poses_with_exit_2(capsys, designator, text):
    assert main(["resolve", "kitchen", designator]) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err
