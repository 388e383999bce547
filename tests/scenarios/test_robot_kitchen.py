"""Robot designators in the built-in kitchen: reach, see, reachable-by, and an untouched world.

A PR2 (torso up) stands in the kitchen with a plate and a cup on the island. Every solution is
re-checked independently of the validators: collision-free base, position relative to the
island, forward kinematics of the reported arm configuration against the grasp.
"""

from __future__ import annotations

import math

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.pose import Pose
from spatial_designators.robot.grasps import grasp_pose, top_grasp_orientation
from spatial_designators.robot.reachability import PR2_PARK
from spatial_designators.robot.visibility import HeadCamera, ViewTarget
from spatial_designators.world import load_scene

TORSO_UP = 0.31
SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0], "torso_height_m": TORSO_UP},
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.3]},
    ],
}


@pytest.fixture(scope="module")
def world():
    with load_scene(SCENE, visual_shapes=False) as w:
        yield w


@pytest.fixture(scope="module")
def reasoner(world):
    return SpatialReasoner(world, seed=7)


def _state(world):
    poses = {n: world.object_pose(n) for n in world.object_names}
    return poses, world.robot_base_pose, world.joint_positions(), dict(world.attachments)


def _assert_unchanged(world, before):
    """Exactly as before; a held object may differ by float round-off (see the report)."""
    poses, base, joints, attachments = _state(world)
    assert (base, joints, attachments) == before[1:]
    for name, pose in poses.items():
        if name in attachments:
            assert pose.is_close(before[0][name], 1e-9, 1e-9)
        else:
            assert pose == before[0][name]


def _park(kin):
    out = {}
    for arm, values in PR2_PARK.items():
        out.update(zip(kin.arm_joint_names(arm), values, strict=True))
    return out


def _base_pose(base):
    return Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])


def _angles(kin, placement):
    """The solved arm's 7 joint angles from the placement's joint name map."""
    return placement.joint_values(kin.arm_joint_names(placement.arm))


def _assert_base_free(world, kin, base):
    report = world.robot_collisions(base=base, joint_positions=_park(kin))
    assert not report.collides("environment", "object"), report.penetrating()


def _assert_tool_reaches(world, kin, placement, tool_target: Pose, allowed=()):
    """FK of the reported joints within 1 mm (and 0.01 rad) of the target; arm collision-free."""
    arm, base = placement.arm, placement.base
    reached = kin.forward(arm, _angles(kin, placement), TORSO_UP, _base_pose(base))
    assert reached.distance_to(tool_target) <= 1e-3
    assert reached.angle_to(tool_target) <= 1e-2
    joints = _park(kin) | dict(zip(kin.arm_joint_names(arm), _angles(kin, placement), strict=True))
    report = world.robot_collisions(base=base, joint_positions=joints)
    bad = [c for c in report.penetrating("environment", "object") if c.body not in allowed]
    assert not bad, bad


def test_reach_a_plate_on_the_island_from_its_side(world, reasoner):
    before = _state(world)
    result = reasoner.resolve("((to reach) (obj plate-1))", n=4)
    _assert_unchanged(world, before)  # objects, base, joints, attachments
    kin = reasoner.robot.kinematics
    plate = world.object("plate-1").box_in_world
    px, py = plate.center.position[:2]
    island = world.surface("kitchen_island_surface")
    assert len(result.solutions) == 4
    for placement in result.solutions:
        x, y, yaw = placement.base
        assert placement.pose_in_world.z == 0.0 and placement.support is None
        assert (placement.pose_in_world.x, placement.pose_in_world.y) == (x, y)
        assert not island.contains_xy(x, y, margin_m=-0.38)  # outside the padded footprint
        assert 0.2 <= math.hypot(x - px, y - py) <= 1.0
        assert abs(math.remainder(yaw - math.atan2(py - y, px - x), 2 * math.pi)) <= 0.35
        _assert_base_free(world, kin, placement.base)
        shoulder = reasoner.robot.checker.shoulder_xy_in_world(
            placement.arm, _base_pose(placement.base), TORSO_UP
        )
        target = grasp_pose(plate, shoulder).tool_pose_in_world
        _assert_tool_reaches(world, kin, placement, target, allowed=("plate-1",))
        assert placement.to_json()["arm"] in ("left", "right")
        bx, by, byaw = placement.to_json()["base"]  # written rounded: 0.1 mm, 1e-6 rad
        assert abs(bx - x) <= 5e-5 and abs(by - y) <= 5e-5 and abs(byaw - yaw) <= 5e-7


def test_reach_a_cup_with_a_side_grasp_and_a_given_arm(world, reasoner):
    result = reasoner.resolve("((to reach) (obj cup-1) (arm left))")
    placement = result.solutions[0]
    assert placement.arm == "left"
    kin = reasoner.robot.kinematics
    cup = world.object("cup-1").box_in_world
    shoulder = reasoner.robot.checker.shoulder_xy_in_world(
        "left", _base_pose(placement.base), TORSO_UP
    )
    grasp = grasp_pose(cup, shoulder)
    assert grasp.kind == "side"
    _assert_tool_reaches(world, kin, placement, grasp.tool_pose_in_world, allowed=("cup-1",))


def test_reach_a_point_position_only(world, reasoner):
    result = reasoner.resolve("((to reach) (pose (0.5 -0.5 0.9)))")
    placement = result.solutions[0]
    kin = reasoner.robot.kinematics
    reached = kin.forward(
        placement.arm, _angles(kin, placement), TORSO_UP, _base_pose(placement.base)
    )
    assert math.dist(reached.position, (0.5, -0.5, 0.9)) <= 1e-3
    # the target (pose P) is not offered as a base pose (it was, and was rejected, before)
    assert "robot-location-on-floor" not in result.rejections


def test_see_the_cup(world, reasoner):
    before = _state(world)
    result = reasoner.resolve("((to see) (obj cup-1))", n=2)
    _assert_unchanged(world, before)
    kin = reasoner.robot.kinematics
    camera = HeadCamera(kin)
    cup = world.object("cup-1").box_in_world
    for placement in result.solutions:
        assert placement.arm is None and placement.base is not None
        _assert_base_free(world, kin, placement.base)
        view = camera.view(
            world, _base_pose(placement.base), ViewTarget(cup.center.position, cup), TORSO_UP
        )
        assert view.visible(0.5)
        assert math.dist(placement.base[:2], cup.center.position[:2]) <= 3.0


def test_a_hidden_target_is_not_seen():
    scene = {
        "environment": "kitchen",
        "robot": {"type": "pr2", "base": [0.0, 0.0, 0.0], "torso_height_m": TORSO_UP},
        "objects": [{"name": "cup-1", "type": "cup", "position": [-1.2, 2.3]}],
    }
    with load_scene(scene, visual_shapes=False) as w:
        reasoner = SpatialReasoner(w, seed=0)
        d = reasoner.location("((to see) (obj cup-1))")
        inside = Pose.from_xyz_yaw(-0.2, 2.3, 0.0, math.pi)
        assert reasoner.robot.validate_visibility(d, inside).value == "accept"
        w.add_object("cup-2", "cup", (-0.95, 2.3))
        w.add_object("cup-3", "cup", (-0.95, 2.3, 1.012))  # a stack in the line of sight
        w.add_object("cup-4", "cup", (-0.95, 2.3, 1.113))
        assert reasoner.robot.validate_visibility(d, inside).value == "reject"


def test_reachable_by_puts_a_fork_next_to_the_plate(world, reasoner):
    before = _state(world)
    d = "((right-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))"
    result = reasoner.resolve(d, n=2)
    _assert_unchanged(world, before)
    kin = reasoner.robot.kinematics
    box_in_fork = world.object_types.shape("fork").box_in_object
    for placement in result.solutions:
        assert placement.support == "kitchen_island_surface"
        assert placement.base is not None and placement.arm in ("left", "right")
        _assert_base_free(world, kin, placement.base)
        shoulder = reasoner.robot.checker.shoulder_xy_in_world(
            placement.arm, _base_pose(placement.base), TORSO_UP
        )
        box = box_in_fork.transformed(placement.pose_in_world)
        _assert_tool_reaches(world, kin, placement, grasp_pose(box, shoulder).tool_pose_in_world)
        assert math.dist(placement.base[:2], placement.pose_in_world.position[:2]) <= 1.0


def test_reachable_by_a_held_fork_keeps_its_grip():
    with load_scene(SCENE, visual_shapes=False) as w:
        reasoner = SpatialReasoner(w, seed=1)
        kin = reasoner.robot.kinematics
        w.set_joint_positions(_park(kin))
        tool = w.robot_link_pose("r_gripper_tool_frame")
        # held from the top, 3 cm above its frame, fingers across the handle
        object_in_tool = Pose((0.0, 0.0, 0.03), top_grasp_orientation(math.pi / 2)).inverse()
        w.add_object("fork-1", "fork", tool @ object_in_tool)
        w.attach("fork-1", "r_gripper_tool_frame")
        before = _state(w)
        placement = reasoner.resolve(
            "((left-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))"
        ).solutions[0]
        _assert_unchanged(w, before)
        assert placement.arm == "right"  # the arm that holds it
        target = placement.pose_in_world @ object_in_tool.inverse()
        _assert_tool_reaches(w, kin, placement, target, allowed=("fork-1",))


def test_table_setting_checks_reachability_when_a_robot_is_there(world, reasoner):
    d = "((context table-setting) (object-count 4) (on kitchen_island_surface) (for plate-2))"
    result = reasoner.resolve(d, n=2)
    assert all(p.base is not None and p.arm is not None for p in result.solutions)
    off = reasoner.resolve(d.replace("(for plate-2)", "(for plate-2) (reachable-by none)"))
    assert off.solutions[0].base is None


def test_an_unreachable_put_down_is_rejected(world, reasoner):
    robot = reasoner.robot
    d = reasoner.location("((on kitchen_island_surface) (for fork-1) (reachable-by pr2))")
    too_high = Pose((-1.0675, 1.7192, 2.2))  # 2.2 m up: out of reach from every base pose
    assert robot.put_down_solution(d, too_high) is None
    assert robot.validate_reachable_by(d, too_high).value == "reject"


def test_resolution_is_reproducible_with_a_seed(world):
    a = SpatialReasoner(world, seed=11).resolve("((to reach) (obj plate-1))").solutions[0]
    b = SpatialReasoner(world, seed=11).resolve("((to reach) (obj plate-1))").solutions[0]
    assert a.base == b.base and a.arm == b.arm
    assert a.joint_positions == b.joint_positions


def test_pick_a_cup_then_put_it_next_to_the_plate():
    """Reach (obj given as an object designator), grasp, then a reachable-by put-down."""
    scene = dict(
        SCENE, objects=[*SCENE["objects"][:1], SCENE["objects"][1] | {"position": [1.5, 0.3]}]
    )
    with load_scene(scene, visual_shapes=False) as w:
        reasoner = SpatialReasoner(w, seed=2)
        kin = reasoner.robot.kinematics
        cup = reasoner.resolver.object("((name cup-1) (type cup))")
        reach = reasoner.resolve([("to", "reach"), ("obj", cup)]).solutions[0]
        w.set_robot_base(reach.base)
        names = kin.arm_joint_names(reach.arm)
        w.set_joint_positions(dict(zip(names, _angles(kin, reach), strict=True)))
        tool_frame = kin.tool_frame_name(reach.arm)
        w.attach("cup-1", tool_frame)
        object_in_tool = w.robot_link_pose(tool_frame).inverse() @ w.object_pose("cup-1")
        put = reasoner.resolve(
            "((right-of plate-1) (near plate-1) (for cup-1) (reachable-by pr2))"
        ).solutions[0]
        assert put.arm == reach.arm and put.support == "kitchen_island_surface"
        tool = kin.forward(put.arm, _angles(kin, put), TORSO_UP, _base_pose(put.base))
        placed = tool @ object_in_tool  # a cup may turn about its axis: same place, other yaw
        assert math.dist(placed.position, put.pose_in_world.position) <= 1e-3
        up = placed.matrix()[:3, 2]
        assert up @ (0.0, 0.0, 1.0) >= math.cos(0.01)
