"""TIAGo in the kitchen: to reach, to see, (reachable-by tiago), and a 1-set table setting."""

from __future__ import annotations

import json

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.errors import InvalidInputError
from spatial_designators.pose import Pose
from spatial_designators.robot.kinematics import RobotKinematics
from spatial_designators.robot.visibility import ViewTarget
from spatial_designators.scenarios.table_setting import (
    TableSetting,
    TableSettingConfig,
    kitchen_scene,
)
from spatial_designators.world import load_scene

SCENE = {
    "environment": "kitchen",
    "robot": {"type": "tiago", "base": [0.5, 0.0, 0.0]},
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]},
        {"name": "cup-1", "type": "cup", "position": [-0.85, 1.4]},
        {"name": "fork-1", "type": "fork", "position": [-0.85, 1.95]},
    ],
}


@pytest.fixture(scope="module")
def world():
    w = load_scene(SCENE, visual_shapes=False)
    yield w
    w.close()


@pytest.fixture(scope="module")
def kin():
    return RobotKinematics.for_robot("tiago")


def _gripper_pose(kin, solution: dict) -> Pose:
    """The tool frame pose recomputed from a JSON solution (base + joint name map)."""
    joints = solution["joint_positions"]
    x, y, yaw = solution["base"]
    arm = solution["arm"]
    angles = [joints[n] for n in kin.arm_joint_names(arm)]
    return kin.forward(arm, angles, joints[kin.torso_joint], Pose.from_xyz_yaw(x, y, 0.0, yaw))


@pytest.mark.parametrize("name", ["plate-1", "cup-1", "fork-1"])
def test_to_reach_gives_a_base_arm_and_joint_map_that_put_the_hand_at_the_grasp(world, kin, name):
    """Top grasps (plate, fork) and the side grasp (cup): the JSON recomputes the hand pose."""
    reasoner = SpatialReasoner(world, seed=0)
    solution = json.loads(json.dumps(reasoner.resolve(f"((to reach) (obj {name}))").to_json()))
    s = solution["solutions"][0]
    assert s["arm"] == "arm" and len(s["joint_positions"]) == 8
    hand = _gripper_pose(kin, s)
    centre = world.object(name).box_in_world.center.position
    assert abs(hand.x - centre[0]) < 0.15 and abs(hand.y - centre[1]) < 0.15
    assert hand.z > centre[2]  # above the object's centre (top) or at 0.6 of its height (side)
    # the hand's approach axis (tool x, out of the hand): straight down for a top grasp,
    # roughly horizontal for the cup's side grasp (own rotation of the quaternion's x column)
    qx, qy, qz, qw = hand.orientation
    approach_z = 2.0 * (qx * qz - qw * qy)
    if name == "cup-1":
        assert abs(approach_z) < 0.35, approach_z
    else:
        assert approach_z < -0.99, approach_z


def test_to_see_aims_the_head_with_tiagos_tilt_sign(world):
    reasoner = SpatialReasoner(world, seed=0)
    placement = reasoner.resolve("((to see) (obj plate-1))").solutions[0]
    assert placement.base is not None and placement.arm is None
    x, y, yaw = placement.base
    box = world.object("plate-1").box_in_world
    base = Pose.from_xyz_yaw(x, y, 0.0, yaw)
    view = reasoner.robot.camera.view(world, base, ViewTarget(box.center.position, box), 0.15)
    assert view.visible() and view.tilt_rad < 0.0  # looking down is a negative head_2_joint


def test_reachable_by_tiago_and_the_wrong_robot(world):
    reasoner = SpatialReasoner(world, seed=0)
    d = "((right-of plate-1) (near plate-1) (for fork-2) (reachable-by tiago))"
    placement = reasoner.resolve(d).solutions[0]
    assert placement.arm == "arm" and placement.joint_positions is not None
    assert set(placement.joint_positions) >= {"torso_lift_joint", "arm_7_joint"}
    with pytest.raises(InvalidInputError, match="tiago"):
        reasoner.resolve("((right-of plate-1) (near plate-1) (for fork-2) (reachable-by pr2))")


def test_one_set_table_setting_with_tiago_succeeds():
    with load_scene(kitchen_scene(robot_type="tiago"), visual_shapes=False) as world:
        report = TableSetting(world, TableSettingConfig(sets=1, seed=0)).run()
    assert report.success, [f.message for f in report.failures]
    assert [p.placement.arm for p in report.placements] == ["arm"] * 4
    assert all(p.stable for p in report.placements)
