"""``spatial-designators resolve`` with robot designators on a scene file with a PR2."""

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
