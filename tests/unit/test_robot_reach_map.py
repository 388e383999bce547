"""The reachability map: a necessary condition checked against IK, cached on disk, used early."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.designators import LocationDesignator
from spatial_designators.pose import Pose
from spatial_designators.robot.ik import ArmIK
from spatial_designators.robot.kinematics import RobotKinematics
from spatial_designators.robot.reach_map import CACHE_ENV, cache_folder, load_or_build
from spatial_designators.world import load_scene


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    """Each test builds its maps in its own cache folder."""
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache"


@pytest.mark.parametrize(("robot", "arm"), [("pr2", "right"), ("tiago", "arm")])
def test_every_wrist_position_ik_reaches_is_in_the_map(robot, arm):
    """Targets near the edge of the workspace (0.5 to 0.95 m from the shoulder, any height):
    wherever position IK succeeds, the map admits the wrist it reached."""
    kin = RobotKinematics.for_robot(robot)
    ik = ArmIK(kin)
    reach_map = kin.reach_map(arm)
    reach = kin.reach(arm)
    chain = kin.chain(arm)
    wrist_joint = chain.model.frames[chain.tool_frame_id].parentJoint
    rng = np.random.default_rng(7)
    solved = 0
    for _ in range(150):
        torso = float(rng.uniform(*kin.torso_limits_m))
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        point = np.asarray(reach.shoulder_position(torso)) + direction * rng.uniform(0.5, 0.95)
        result = ik.solve_position(arm, point, torso, rng=rng)
        if not result.success:
            continue
        solved += 1
        q = chain.configuration(np.asarray(result.joint_positions), torso)
        chain.tool_placement(q)  # forward kinematics into the chain's data
        wrist = chain.data.oMi[wrist_joint].translation.copy()
        assert reach_map.admits(wrist, torso), (point, wrist)
        assert reach_map.admits_height(float(wrist[2]), torso)
    assert solved >= 30  # the test saw enough boundary solutions to mean something


def test_the_map_rejects_what_no_arm_configuration_reaches():
    kin = RobotKinematics.for_robot("pr2")
    reach_map = kin.reach_map("right")
    low, high = reach_map.height_range_m
    assert 0.0 < low < 0.3 and 1.2 < high < 1.5  # the PR2's wrist at torso 0
    assert not reach_map.admits_height(high + 0.05, 0.0)
    assert reach_map.admits_height(high + 0.05, 0.31)  # the torso lifts it
    assert not reach_map.admits(np.array([3.0, 0.0, 1.0]), 0.0)
    assert not reach_map.admits(np.array([0.0, 0.0, -1.0]), 0.0)


def test_an_impossible_height_fails_before_any_base_is_drawn():
    scene = {"environment": "kitchen", "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0]}}
    with load_scene(scene) as world:
        reasoner = SpatialReasoner(world, seed=0)
        robot = reasoner.robot
        d = LocationDesignator([("for", "fork-1")], resolver=reasoner.resolver)
        table = world.surface("kitchen_island_surface")
        resting = world.resting_pose("fork", -0.8, 1.2, 0.0, table)
        assert robot.put_down_solution(d, resting) is not None  # reachable where it rests
        high = Pose((-0.8, 1.2, 1.9), resting.orientation)  # the wrist would be at ~2.1 m
        before = reasoner.resolver.rng.bit_generator.state
        assert robot.put_down_solution(d, high) is None
        assert reasoner.resolver.rng.bit_generator.state == before  # no base, no IK restart


def test_maps_are_cached_on_disk_and_rebuilt_when_the_cache_is_bad(private_cache):
    kin = RobotKinematics.for_robot("pr2")
    first = kin.reach_map("left")
    assert kin.reach_map("left") is first  # in memory
    (path,) = private_cache.glob("reach-map-left-*.npz")
    again = load_or_build(kin.chain("left"), kin.reach("left"))
    assert np.array_equal(again.occupied, first.occupied)
    assert again.height_range_m == first.height_range_m
    whole = path.read_bytes()
    damaged = {
        "not an archive": b"not a numpy archive",
        "truncated": whole[: len(whole) // 2],
        "a flipped byte": whole[:200] + bytes([whole[200] ^ 0xFF]) + whole[201:],
    }
    for what, data in damaged.items():  # rebuilt, no error, and written again whole
        path.write_bytes(data)
        rebuilt = load_or_build(kin.chain("left"), kin.reach("left"))
        assert np.array_equal(rebuilt.occupied, first.occupied), what
        assert path.read_bytes() == whole, what
    # a whole archive of another model's key, or with values no map has: rebuilt
    for fields in ({"key": np.asarray("0" * 24)}, {"height_range_m": np.array([np.nan, 1.0])}):
        stored = dict(np.load(path, allow_pickle=False))
        stored.update(fields)
        with path.open("wb") as f:
            np.savez(f, **stored)
        rebuilt = load_or_build(kin.chain("left"), kin.reach("left"))
        assert rebuilt.height_range_m == first.height_range_m
    blocked = private_cache / "a-file"
    blocked.write_text("not a folder")
    in_memory = load_or_build(kin.chain("left"), kin.reach("left"), folder=blocked / "sub")
    assert np.array_equal(in_memory.occupied, first.occupied)  # nothing written, no error
    assert cache_folder() == private_cache


def test_without_a_home_folder_the_map_stays_in_memory(monkeypatch):
    def no_home() -> None:
        raise RuntimeError("could not determine home directory")

    for name in (CACHE_ENV, "XDG_CACHE_HOME", "HOME"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(Path, "home", staticmethod(no_home))
    kin = RobotKinematics.for_robot("pr2")
    assert kin.reach_map("right").height_range_m[1] > 1.0


def test_cache_file_names_keep_to_the_cache_folder():
    from spatial_designators.robot.reach_map import _safe

    assert _safe("../../etc/x") == "______etc_x"
    assert _safe("left") == "left"


@pytest.mark.parametrize(("robot", "arm"), [("pr2", "left"), ("pr2", "right"), ("tiago", "arm")])
def test_the_height_check_admits_every_reachable_tool_pose(robot, arm):
    """Tool poses of random configurations (any torso height), each grasp roll: admitted."""
    from spatial_designators.robot.reachability import ReachChecker, ToolTarget

    kin = RobotKinematics.for_robot(robot)
    scene = {"environment": "kitchen", "robot": {"type": robot, "base": [0.5, 0.0, 0.0]}}
    with load_scene(scene, visual_shapes=False) as world:
        checker = ReachChecker(world, kin, ArmIK(kin))
        rng = np.random.default_rng(3)
        rolls = kin.spec.grasp.rolls_rad
        base = Pose.from_xyz_yaw(0.4, -0.3, 0.0, 1.2)
        for _ in range(300):
            joints = kin.random_arm_configuration(arm, rng)
            torso = float(rng.choice(checker.torso_heights_m()))
            tool = kin.forward(arm, joints, torso, base_pose_in_world=base)
            target = ToolTarget(pose_in_world=tool, rolls_rad=rolls)
            assert checker.height_possible(lambda a, b, t=target: t, [arm], base)
            point = ToolTarget(position_in_world=tool.position)
            assert checker.height_possible(lambda a, b, t=point: t, [arm], base)
