"""Collision queries separate objects, environment and robot; touching is not penetrating."""

from __future__ import annotations

import pybullet
import pytest

from spatial_designators.errors import InvalidInputError
from spatial_designators.pose import Pose
from spatial_designators.world import World

ISLAND_TOP = 0.861


@pytest.fixture(scope="module")
def world():
    with World(visual_shapes=False) as w:
        w.add_environment("kitchen")
        w.add_object("plate-1", "plate", (-1.1, 1.5))
        w.add_object("cup-1", "cup", (-0.85, 1.5))
        w.add_object("bowl-1", "bowl", (-1.1, 2.2))
        w.add_robot("pr2", base=(0.5, 1.5, 3.14159265), joint_positions={"torso_lift_joint": 0.1})
        yield w


def _state(world):
    cid = world.client_id
    poses = {
        n: pybullet.getBasePositionAndOrientation(r.body, physicsClientId=cid)
        for n, r in world._client.book.objects.items()
    }
    aabbs = {
        n: pybullet.getAABB(r.body, physicsClientId=cid)
        for n, r in world._client.book.objects.items()
    }
    return poses, aabbs, {n: world.object_pose(n) for n in world.object_names}


def test_resting_object_touches_its_support_without_penetrating(world):
    report = world.contacts("plate-1")
    assert report.is_free
    (support,) = report.environment
    assert support.link == "kitchen_island_surface" and support.body == "kitchen"
    assert support.touching and abs(support.distance_m) < 1e-6
    assert report.objects == () and report.robot == ()


def test_sunk_object_penetrates_its_support(world):
    sunk = Pose.from_xyz_yaw(-1.1, 1.5, ISLAND_TOP + 0.01 - 0.005)
    report = world.contacts("plate-1", sunk)
    assert report.collides("environment")
    assert not report.collides("object", "robot")
    assert report.penetrating()[0].distance_m == pytest.approx(-0.005, abs=1e-4)
    within_tolerance = Pose.from_xyz_yaw(-1.1, 1.5, ISLAND_TOP + 0.01 - 0.0005)
    assert world.contacts("plate-1", within_tolerance).is_free


def test_hovering_object_touches_only_within_the_touch_distance(world):
    near = world.contacts("plate-1", Pose.from_xyz_yaw(-1.1, 1.5, ISLAND_TOP + 0.0105))
    assert [c.link for c in near.touching("environment")] == ["kitchen_island_surface"]
    far = world.contacts("plate-1", Pose.from_xyz_yaw(-1.1, 1.5, ISLAND_TOP + 0.013))
    assert far.contacts == ()


def test_contacts_are_grouped_by_what_is_hit(world):
    onto_cup = world.resting_pose("plate-1", -0.9, 1.5)
    report = world.contacts("plate-1", onto_cup)
    assert report.names("object") == ("cup-1",)
    assert report.collides("object")
    assert report.environment and not report.collides("environment")
    into_robot = Pose.from_xyz_yaw(0.5, 1.5, 0.3)
    robot = world.contacts("plate-1", into_robot)
    assert robot.names("robot") == ("pr2",) and robot.collides("robot")
    assert {c.link for c in robot.robot} <= set(world.robot.links)


def test_query_at_a_pose_leaves_the_world_exactly_as_before(world):
    before = _state(world)
    reports = [
        world.contacts("plate-1", world.resting_pose("plate-1", -0.9, 1.5)),
        world.contacts("cup-1", Pose.from_xyz_yaw(-1.1, 1.5, 0.9)),
    ]
    assert all(r.collides() for r in reports)
    assert _state(world) == before
    assert world.contacts("plate-1").is_free  # the broadphase is back as well
    with pytest.raises(InvalidInputError):
        world.contacts("plate-1", (0.0, 0.0, 0.0))


def test_robot_collisions_report_environment_and_objects(world):
    assert world.robot_collisions().is_free
    base_before = world.robot_base
    joints_before = world.joint_positions()
    into_island = world.robot_collisions(base=(-1.0, 1.0, 0.0))
    assert into_island.collides("environment")
    assert "kitchen_island" in {c.link for c in into_island.environment}
    assert all(c.part in world.robot.links for c in into_island.contacts)
    assert world.robot_base == base_before and world.joint_positions() == joints_before
    assert world.robot_collisions().is_free


def test_robot_collisions_include_what_it_holds(world):
    snap = world.snapshot()
    try:
        palm = world.robot_link_pose("r_gripper_palm_link")
        world.add_object("held", "cup", Pose((palm.x - 0.12, palm.y, palm.z)))
        world.attach("held", "r_gripper_palm_link")
        report = world.robot_collisions()
        assert "held" not in report.names("object")  # its own load is not an obstacle
        world.move_object("held", Pose((-0.8, palm.y, ISLAND_TOP + 0.04)))
        report = world.robot_collisions()
        assert any(c.part == "held" and c.penetrating for c in report.environment)
    finally:
        world.restore(snap)
    assert "held" not in world.object_names


def test_object_queries_see_links_moved_by_joints(world):
    """The broadphase follows joint changes: an object put where the gripper went hits it."""
    snap = world.snapshot()
    try:
        for pan in (-1.2, 0.6, -0.3):
            world.set_joint_positions({"r_shoulder_pan_joint": pan, "r_elbow_flex_joint": -0.4})
            palm = world.robot_link_pose("r_gripper_palm_link")
            report = world.contacts("cup-1", Pose(palm.position))
            assert "r_gripper_palm_link" in {c.link for c in report.penetrating("robot")}
    finally:
        world.restore(snap)
