"""Copies are independent worlds; snapshots restore the exact state, bookkeeping included."""

from __future__ import annotations

import math

import pybullet
import pytest

from spatial_designators.pose import Pose
from spatial_designators.world import StaleSnapshotError, World


@pytest.fixture
def world():
    with World(visual_shapes=False) as w:
        w.add_environment("kitchen")
        w.add_object("plate-1", "plate", (-1.1, 1.5))
        w.add_object("cup-1", "cup", (-0.85, 1.5), yaw_rad=0.4)
        w.add_robot("pr2", base=(0.5, 1.5, math.pi), joint_positions={"torso_lift_joint": 0.15})
        palm = w.robot_link_pose("r_gripper_palm_link")
        w.add_object("held", "mug", Pose((palm.x - 0.12, palm.y, palm.z)))
        w.attach("held", "r_gripper_palm_link")
        yield w


def _pybullet_state(world):
    cid = world.client_id
    bodies = {}
    for i in range(pybullet.getNumBodies(physicsClientId=cid)):
        b = pybullet.getBodyUniqueId(i, physicsClientId=cid)
        n = pybullet.getNumJoints(b, physicsClientId=cid)
        joints = (
            tuple(s[0] for s in pybullet.getJointStates(b, range(n), physicsClientId=cid))
            if n
            else ()
        )
        bodies[b] = (pybullet.getBasePositionAndOrientation(b, physicsClientId=cid), joints)
    return bodies


def _state(world):
    return (
        {n: world.object_pose(n) for n in world.object_names},
        world.object_names,
        world.attachments,
        world.robot_base,
        world.joint_positions(),
        _pybullet_state(world),
    )


def _mutate(world):
    world.move_object("plate-1", (-2.5, -1.2), yaw_rad=1.0)
    world.remove_object("cup-1")
    world.add_object("bowl-1", "bowl", (-1.1, 2.2))
    world.set_joint_positions({"r_shoulder_pan_joint": -0.7})
    world.set_robot_base((0.2, 0.0, 0.3))
    world.detach("held")


def test_copy_has_the_same_state_and_is_independent(world):
    other = world.copy()
    try:
        assert other.client_id != world.client_id
        for name in world.object_names:
            assert other.object_pose(name) == world.object_pose(name)
            assert other.object_type(name) == world.object_type(name)
        assert other.attachments == world.attachments
        assert other.robot_base == world.robot_base
        assert other.joint_positions() == world.joint_positions()
        assert other.robot_link_pose("r_gripper_palm_link").is_close(
            world.robot_link_pose("r_gripper_palm_link")
        )
        assert other.surfaces == world.surfaces
        before = _state(world)
        _mutate(other)
        other.set_joint_positions({"r_shoulder_pan_joint": -0.2})
        other.object_types.register_urdf("plate2", other.object_types.get("plate").urdf_path)
        assert _state(world) == before
        assert "plate2" not in world.object_types
        assert other.object_names == ("plate-1", "held", "bowl-1")
    finally:
        other.close()
    assert not world.closed and world.contacts("plate-1").is_free


def test_copy_keeps_attachments_working(world):
    with world.copy() as other:
        other.set_joint_positions({"r_shoulder_pan_joint": -0.6})
        palm = other.robot_link_pose("r_gripper_palm_link")
        offset = world.robot_link_pose("r_gripper_palm_link").inverse() @ world.object_pose("held")
        assert (palm @ offset).is_close(other.object_pose("held"), 1e-6, 1e-6)


def test_restore_returns_exactly_to_the_snapshot(world):
    before = _state(world)
    snap = world.snapshot()
    _mutate(world)
    assert _state(world) != before
    world.restore(snap)
    assert _state(world) == before
    _mutate(world)  # a snapshot can be restored again and again
    world.restore(snap)
    assert _state(world) == before


def test_queries_after_restore_see_the_restored_poses(world):
    snap = world.snapshot()
    world.move_object("cup-1", (-1.1, 2.5))
    world.restore(snap)
    near_cup = world.resting_pose("plate-1", -0.9, 1.5)
    assert world.contacts("plate-1", near_cup).names("object") == ("cup-1",)
    world.set_joint_positions({"r_shoulder_pan_joint": -1.0})
    world.restore(snap)
    assert world.robot_collisions().is_free


def test_removed_objects_come_back_and_added_ones_go(world):
    snap = world.snapshot()
    world.remove_object("cup-1")
    world.add_object("cup-1", "bowl", (0.0, 0.0))  # a new object under the old name
    world.restore(snap)
    assert world.object_type("cup-1") == "cup"
    assert world.contacts("cup-1").environment[0].link == "kitchen_island_surface"


def test_stale_and_foreign_snapshots_are_refused(world):
    old = world.snapshot()
    world.add_object("bowl-1", "bowl", (-1.1, 2.2))
    newer = world.snapshot()
    world.restore(old)  # discards bowl-1, which `newer` needs
    with pytest.raises(StaleSnapshotError):
        world.restore(newer)
    with World(visual_shapes=False) as other, pytest.raises(StaleSnapshotError):
        other.restore(old)


def test_parked_bodies_are_freed_with_their_snapshots(world):
    import gc

    cid = world.client_id
    count = pybullet.getNumBodies(physicsClientId=cid)
    snap = world.snapshot()
    world.remove_object("cup-1")
    assert pybullet.getNumBodies(physicsClientId=cid) == count  # parked for the snapshot
    del snap
    gc.collect()
    world.remove_object("plate-1")
    assert pybullet.getNumBodies(physicsClientId=cid) == count - 2
