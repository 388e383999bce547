"""The PR2 in the world: base, torso, joints (names, limits), link poses, attachments."""

from __future__ import annotations

import math

import pytest

from spatial_designators.errors import InvalidInputError, UnknownNameError, WorldError
from spatial_designators.pose import Pose
from spatial_designators.world import World

TORSO = "torso_lift_joint"  # the PR2's (robot_spec("pr2").torso_joint)


@pytest.fixture
def world():
    with World(visual_shapes=False) as w:
        w.add_environment("kitchen")
        w.add_robot("pr2", base=(0.5, 1.0, math.pi), joint_positions={TORSO: 0.2})
        yield w


def test_tables_name_joints_links_and_limits(world):
    robot = world.robot
    assert robot.type == "pr2" and robot.base_link == "base_footprint"
    assert robot.links["base_footprint"] == -1
    assert "r_gripper_palm_link" in robot.links and "l_shoulder_pan_joint" in robot.joints
    torso = robot.joint("torso_lift_joint")
    assert torso.kind == "prismatic" and torso.lower == 0.0 and torso.upper == pytest.approx(0.31)
    roll = robot.joint("r_forearm_roll_joint")
    assert roll.lower == -math.inf and roll.upper == math.inf  # continuous
    assert len(robot.movable_joints) >= 28
    assert all(robot.joints[n].kind in ("revolute", "prismatic") for n in robot.movable_joints)
    with pytest.raises(UnknownNameError):
        robot.joint("r_elbow_joint")


def test_base_and_torso(world):
    assert world.robot_base == pytest.approx((0.5, 1.0, math.pi))
    assert world.joint_positions()[TORSO] == pytest.approx(0.2)
    world.set_robot_base((0.1, -0.2, 0.5))
    assert world.robot_link_pose("base_footprint").position == pytest.approx((0.1, -0.2, 0.0))
    assert world.robot_link_pose("base_footprint").yaw == pytest.approx(0.5)
    low = world.robot_link_pose("torso_lift_link").z
    world.set_joint_positions({TORSO: 0.3})
    assert world.robot_link_pose("torso_lift_link").z == pytest.approx(low + 0.1, abs=1e-6)
    with pytest.raises(InvalidInputError):
        world.set_joint_positions({TORSO: 0.5})
    with pytest.raises(InvalidInputError):
        world.set_robot_base((math.nan, 0.0, 0.0))
    assert world.joint_positions()[TORSO] == pytest.approx(0.3)


def test_joint_setter_is_batched_checked_and_atomic(world):
    world.set_joint_positions({"r_shoulder_pan_joint": -0.5, "r_elbow_flex_joint": -1.0})
    q = world.joint_positions()
    assert q["r_shoulder_pan_joint"] == -0.5 and q["r_elbow_flex_joint"] == -1.0
    assert world.robot.read_joint_positions(world.client_id)["r_elbow_flex_joint"] == -1.0
    with pytest.raises(InvalidInputError):  # out of limits: nothing changes
        world.set_joint_positions({"r_shoulder_pan_joint": 0.0, "r_elbow_flex_joint": 1.0})
    with pytest.raises(UnknownNameError):
        world.set_joint_positions({"r_shoulder_pan_joint": 0.0, "no_such_joint": 0.0})
    with pytest.raises(InvalidInputError):
        world.set_joint_positions({"r_shoulder_pan_joint": math.nan})
    assert world.joint_positions() == q


def test_link_pose_follows_joints(world):
    before = world.robot_link_pose("r_gripper_palm_link")
    world.set_joint_positions({"r_shoulder_pan_joint": -1.0})
    after = world.robot_link_pose("r_gripper_palm_link")
    assert before.distance_to(after) > 0.3
    with pytest.raises(UnknownNameError):
        world.robot_link_pose("r_hand")


def test_attached_object_follows_the_link(world):
    palm = world.robot_link_pose("r_gripper_palm_link")
    world.add_object("cup-1", "cup", Pose((palm.x - 0.12, palm.y, palm.z)))
    world.attach("cup-1", "r_gripper_palm_link")
    assert world.attachments == {"cup-1": "r_gripper_palm_link"}
    offset = palm.inverse() @ world.object_pose("cup-1")
    world.set_joint_positions({"r_shoulder_pan_joint": -0.8, "r_wrist_flex_joint": -0.5})
    world.set_robot_base((0.0, 0.5, 2.0))
    world.set_joint_positions({TORSO: 0.25})
    palm = world.robot_link_pose("r_gripper_palm_link")
    assert (palm @ offset).is_close(world.object_pose("cup-1"), 1e-6, 1e-6)
    world.detach("cup-1")
    held = world.object_pose("cup-1")
    world.set_joint_positions({"r_shoulder_pan_joint": 0.0})
    assert world.object_pose("cup-1") == held
    with pytest.raises(WorldError):
        world.detach("cup-1")


def test_one_robot_per_world_and_robot_calls_need_one():
    with World(visual_shapes=False) as w:
        with pytest.raises(WorldError):
            w.set_robot_base((0.0, 0.0, 0.0))
        with pytest.raises(UnknownNameError):
            w.add_robot("hsr")
        w.add_robot()
        with pytest.raises(WorldError):
            w.add_robot()


def test_rejected_robot_configurations_leave_nothing_behind():
    with World(visual_shapes=False) as w:
        with pytest.raises(InvalidInputError):
            w.add_robot("pr2", joint_positions={TORSO: 2.0})
        assert w.robot is None
        w.add_robot(base=(0.5, 1.0, 0.0))
        with pytest.raises(UnknownNameError):
            w.robot_collisions(base=(-1.0, 1.0, 0.0), joint_positions={"nope": 0.0})
        assert w.robot_base == pytest.approx((0.5, 1.0, 0.0))


ARM_URDF = """<robot name="stick">
  <link name="base"><collision><geometry><box size="0.4 0.2 0.1"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0 0 0.25"/>
    <geometry><cylinder radius="0.02" length="0.5"/></geometry></collision></link>
  <joint name="lift" type="prismatic"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="10" velocity="1"/></joint>
</robot>"""


def test_any_urdf_loads_from_a_robot_body_spec(tmp_path):
    """The world names no robot: a body spec (URDF, start posture) is all it needs."""
    from spatial_designators.world import RobotBodySpec

    (tmp_path / "stick.urdf").write_text(ARM_URDF)
    spec = RobotBodySpec("stick", tmp_path / "stick.urdf", initial_joint_positions={"lift": 0.1})
    with World(visual_shapes=False) as w:
        robot = w.add_robot(spec, base=(1.0, 2.0, 0.0), joint_positions={})
        assert robot.type == "stick" and robot.spec is spec and robot.movable_joints == ("lift",)
        assert w.joint_positions() == {"lift": pytest.approx(0.1)}
        assert w.robot_link_pose("arm").position == pytest.approx((1.0, 2.0, 0.1))
        assert robot.footprint_xy_in_base == pytest.approx((-0.2, -0.1, 0.2, 0.1))
        with w.copy() as other:
            assert other.robot.spec is spec and other.joint_positions() == w.joint_positions()


def test_robot_types_come_from_the_robot_package(world):
    from spatial_designators.robot.specs import robot_body

    assert world.robot.spec == robot_body("pr2")
    xmin, ymin, xmax, ymax = world.robot.footprint_xy_in_base  # the base's collision mesh
    assert (xmin, ymin, xmax, ymax) == pytest.approx((-0.334, -0.334, 0.334, 0.334), abs=2e-3)
    with World(visual_shapes=False) as w, pytest.raises(UnknownNameError, match="pr2"):
        w.add_robot("pr3")


def test_top_view_draws_the_robot_footprint(world):
    """The base outline is the footprint rectangle at the base pose: pixels 0.33 m out, not 0.4."""
    from spatial_designators.costmaps import Grid
    from spatial_designators.world.topview import top_view

    world.set_robot_base((0.0, 0.0, 0.0))
    image = top_view(world, Grid((-1.0, -1.0), 0.01, (200, 200)))
    green = (image == (60, 160, 60)).all(axis=2)
    rows = green.any(axis=1).nonzero()[0]
    assert 0.6 <= (rows.max() - rows.min()) * 0.01 <= 0.72


def test_robot_boxes_cover_the_links_and_put_the_robot_back(world):
    before = (world.robot_base, world.joint_positions())
    boxes = world.robot_boxes()
    assert boxes.shape[1:] == (2, 3) and len(boxes) >= 20
    assert (boxes[:, 0] <= boxes[:, 1]).all()
    palm = world.robot_link_pose("r_gripper_palm_link").position
    assert any(((b[0] <= palm) & (palm <= b[1])).all() for b in boxes)
    moved = world.robot_boxes(base=(3.0, -2.0, 0.0), joint_positions={TORSO: 0.3})
    # the whole robot moved by (2.5, -3.0) in x-y and turned: every box is near (3, -2)
    centres = moved.mean(axis=1)
    assert (abs(centres[:, 0] - 3.0) < 1.2).all() and (abs(centres[:, 1] + 2.0) < 1.2).all()
    assert moved[:, 1, 2].max() > boxes[:, 1, 2].max() + 0.05  # the torso went up 0.1 m
    assert (world.robot_base, world.joint_positions()) == before


def test_a_kept_arm_solution_stays_free_until_an_object_is_in_its_way():
    from spatial_designators import SpatialReasoner
    from spatial_designators.designators import LocationDesignator

    with World(visual_shapes=False) as w:
        w.add_environment("kitchen")
        w.add_robot("pr2", base=(0.45, 0.6, 0.0))
        w.add_object("cup-1", "cup", (1.5, 0.8))
        reasoner = SpatialReasoner(w, seed=2)
        robot = reasoner.robot
        d = LocationDesignator([("for", "cup-1")], resolver=reasoner.resolver)
        solution = robot.put_down_solution(d, w.object_pose("cup-1"))
        assert solution is not None
        joints = solution.joint_map()
        checker = robot.checker
        assert checker.still_free(solution.base, solution.arm, joints, ("cup-1",))
        # the cup itself touches the gripper: not allowed, it is not free
        assert not checker.still_free(solution.base, solution.arm, joints)
        w.add_object("plate-1", "plate", (-1.0, 1.5))  # on the island, behind the robot
        assert checker.still_free(solution.base, solution.arm, joints, ("cup-1",))
        boxes = checker.solution_boxes(solution.base, joints)
        far = w.object("plate-1").aabb_in_world
        assert all((b[0] > far.max_m).any() or (b[1] < far.min_m).any() for b in boxes)
        # a cereal box standing where the robot's base is
        w.add_object("cereal-1", "cereal", (solution.base[0], solution.base[1], 0.0))
        assert not checker.still_free(solution.base, solution.arm, joints, ("cup-1",))
        with pytest.raises(InvalidInputError, match="lacks"):
            checker.still_free(solution.base, solution.arm, {}, ("cup-1",))
