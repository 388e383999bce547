"""A World owns exactly one pybullet client, for as long as it is open."""

from __future__ import annotations

import pybullet
import pytest

from spatial_designators.errors import WorldError
from spatial_designators.world import World, WorldClosedError


def _connected(client_id: int) -> bool:
    return bool(pybullet.getConnectionInfo(physicsClientId=client_id)["isConnected"])


def test_close_releases_the_client_and_is_idempotent():
    world = World()
    cid = world.client_id
    assert _connected(cid)
    world.close()
    world.close()
    assert world.closed
    assert not _connected(cid)


def test_operations_after_close_raise_world_error():
    world = World()
    world.add_environment("kitchen")
    world.add_object("plate-1", "plate", (-1.0, 1.5))
    world.close()
    for operation in (
        lambda: world.client_id,
        lambda: world.add_object("cup-1", "cup", (0.0, 0.0)),
        lambda: world.add_environment("kitchen", name="other"),
        lambda: world.contacts("plate-1"),
        lambda: world.move_object("plate-1", (0.0, 0.0)),
        lambda: world.snapshot(),
        lambda: world.copy(),
        lambda: world.add_robot(),
    ):
        with pytest.raises(WorldError):
            operation()
    with pytest.raises(WorldClosedError):
        world.contacts("plate-1")


def test_hundred_worlds_created_and_closed_leave_no_client_connected():
    ids = set()
    for _ in range(100):
        with World() as world:
            ids.add(world.client_id)
    assert not any(_connected(i) for i in ids | set(range(max(ids) + 2)))


def test_unclosed_world_is_released_when_garbage_collected():
    import gc

    world = World()
    cid = world.client_id
    del world
    gc.collect()
    assert not _connected(cid)


def test_several_worlds_at_once_are_independent():
    with World() as a, World() as b:
        assert a.client_id != b.client_id
        a.add_environment("kitchen")
        b.add_environment("kitchen")
        a.add_object("plate-1", "plate", (-1.0, 1.5))
        assert a.object_names == ("plate-1",)
        assert b.object_names == ()
        b.add_object("plate-1", "plate", (-2.5, -1.2))
        assert a.object_pose("plate-1").x == pytest.approx(-1.0)
        assert b.object_pose("plate-1").x == pytest.approx(-2.5)


def test_world_never_touches_another_client():
    """Every call passes the world's own physicsClientId: a bystander client stays empty."""
    bystander = pybullet.connect(pybullet.DIRECT)
    try:
        with World() as world:
            world.add_environment("kitchen")
            world.add_object("plate-1", "plate", (-1.0, 1.5))
            world.contacts("plate-1")
            world.restore(world.snapshot())
            world.copy().close()
        assert pybullet.getNumBodies(physicsClientId=bystander) == 0
    finally:
        pybullet.disconnect(physicsClientId=bystander)
