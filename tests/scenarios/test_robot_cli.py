"""``resolve`` with robot designators (PR2, TIAGo) and ``table-setting --robot``."""

from __future__ import annotations

import json
import math

import pytest

from spatial_designators.cli import EXIT_BAD_INPUT, main

SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0], "torso_height_m": 0.31},
    "objects": [{"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]}],
}


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "robot_scene.json"
    path.write_text(json.dumps(SCENE), encoding="utf-8")
    return str(path)


def _resolve_json(capsys, *args):
    assert main(["resolve", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_reach_prints_base_and_arm(scene_file, capsys):
    out = _resolve_json(capsys, scene_file, "((to reach) (obj plate-1))")
    solution = out["solutions"][0]
    x, y, yaw = solution["base"]
    assert solution["arm"] in ("left", "right")
    assert solution["position"] == [x, y, 0.0] and solution["yaw"] == pytest.approx(yaw)
    assert math.hypot(x + 0.85, y - 1.72) <= 1.0


def test_see_prints_the_base_only(scene_file, capsys):
    solution = _resolve_json(capsys, scene_file, "((to see) (obj plate-1))")["solutions"][0]
    assert len(solution["base"]) == 3 and "arm" not in solution


def test_reachable_by_put_down_prints_base_and_arm(scene_file, capsys):
    d = "((right-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))"
    solution = _resolve_json(capsys, scene_file, d)["solutions"][0]
    assert solution["support"] == "kitchen_island_surface"
    assert "base" in solution and solution["arm"] in ("left", "right")


def test_plain_placements_carry_no_base(scene_file, capsys):
    solution = _resolve_json(capsys, scene_file, "((near plate-1) (for fork-1))")["solutions"][0]
    assert "base" not in solution and "arm" not in solution


def test_robot_designator_without_robot_is_bad_input(tmp_path, capsys):
    path = tmp_path / "no_robot.json"
    scene = {"environment": "kitchen", "objects": SCENE["objects"]}
    path.write_text(json.dumps(scene), encoding="utf-8")
    assert main(["resolve", str(path), "((to reach) (obj plate-1))"]) == EXIT_BAD_INPUT
    assert "needs a robot" in capsys.readouterr().err


def test_unknown_goal_is_bad_input(scene_file, capsys):
    assert main(["resolve", scene_file, "((to fly) (obj plate-1))"]) == EXIT_BAD_INPUT
    assert "reach, see" in capsys.readouterr().err


@pytest.mark.parametrize("robot", ["pr2", "tiago"])
def test_resolve_json_gives_a_joint_name_map_that_recomputes_the_gripper(tmp_path, capsys, robot):
    """``joint_positions`` maps URDF joint names to values: with ``base`` they give the grasp."""
    from spatial_designators.pose import Pose
    from spatial_designators.robot.kinematics import RobotKinematics

    path = tmp_path / f"{robot}.json"
    path.write_text(json.dumps({**SCENE, "robot": {"type": robot, "base": [0.5, 0, 0]}}))
    put = "((right-of plate-1) (near plate-1) (for fork-1) (reachable-by ROBOT))"
    for designator in ("((to reach) (obj plate-1))", put.replace("ROBOT", robot)):
        s = _resolve_json(capsys, str(path), designator)["solutions"][0]
        kin = RobotKinematics.for_robot(robot)
        joints = s["joint_positions"]
        assert set(joints) == {kin.torso_joint, *kin.arm_joint_names(s["arm"])}
        x, y, yaw = s["base"]
        angles = [joints[n] for n in kin.arm_joint_names(s["arm"])]
        hand = kin.forward(
            s["arm"], angles, joints[kin.torso_joint], Pose.from_xyz_yaw(x, y, 0.0, yaw)
        )
        assert math.hypot(hand.x + 0.85, hand.y - 1.72) <= 0.3  # at the plate (or beside it)


def test_table_setting_with_tiago_from_the_command_line(capsys):
    assert main(["table-setting", "--robot", "tiago", "--sets", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["success"] and {p["arm"] for p in report["placements"]} == {"arm"}


def test_robot_and_scene_together_are_bad_input(scene_file, capsys):
    assert main(["table-setting", "--scene", scene_file, "--robot", "tiago"]) == EXIT_BAD_INPUT
    assert "--robot" in capsys.readouterr().err
