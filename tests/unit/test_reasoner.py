"""SpatialReasoner: input checks, distinct solutions, supports, floor references."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner, describe
from spatial_designators.errors import InvalidInputError
from spatial_designators.reasoner import MAX_SOLUTIONS
from spatial_designators.world import load_scene


@pytest.fixture(scope="module")
def world():
    w = load_scene(
        {
            "environment": "kitchen",
            "objects": [
                {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
                {"name": "bottle-1", "type": "bottle", "position": [0.3, 0.5]},
            ],
        }
    )
    yield w
    w.close()


def test_bad_constructor_arguments(world):
    with pytest.raises(InvalidInputError, match="World"):
        SpatialReasoner(None)
    with pytest.raises(InvalidInputError, match="Knowledge"):
        SpatialReasoner(world, knowledge=3)
    with pytest.raises(InvalidInputError, match="costmap_extent"):
        SpatialReasoner(world, costmap_extent="room")


def test_n_is_bounded_and_solutions_are_distinct(world):
    r = SpatialReasoner(world)
    with pytest.raises(InvalidInputError, match=str(MAX_SOLUTIONS)):
        r.resolve("((on kitchen_island_surface) (for cup-1))", n=MAX_SOLUTIONS + 1)
    with pytest.raises(InvalidInputError):
        r.resolve("((on kitchen_island_surface) (for cup-1))", n=0)
    poses = [p.pose_in_world for p in r.resolve("((near plate-1) (for cup-1))", n=50).solutions]
    assert len(poses) == 50 and len(set(poses)) == 50


def test_a_chain_that_only_repeats_ends(world):
    """A designator whose only candidate is one pose gives that pose once, then ends."""
    r = SpatialReasoner(world)
    one = r.resolve("((pose (0.3 0.3 0.0)))", n=3)
    assert [p.pose_in_world.position for p in one.solutions] == [(0.3, 0.3, 0.0)]


def test_floor_references_rest_objects_on_the_floor(world):
    r = SpatialReasoner(world)
    for p in r.resolve("((near bottle-1) (for cup-1))", n=10).solutions:
        assert p.pose_in_world.z == pytest.approx(0.05)  # half the cup's height
        assert p.support is None
        world.add_object("cup-1", "cup", p.pose_in_world)
        try:
            assert "near" in describe(world, "cup-1", "bottle-1")
            assert not world.contacts("cup-1").collides("object")
            assert all(c.distance_m > -0.01 for c in world.contacts("cup-1").environment)
        finally:
            world.remove_object("cup-1")


def test_poses_inside_furniture_are_rejected(world):
    """A bottle at the foot of the island: nothing near it may end up inside the island."""
    world.add_object("bottle-2", "bottle", (-0.62, 1.5))
    try:
        r = SpatialReasoner(world)
        result = r.resolve("((near bottle-2) (for cup-1))", n=20)
        # the floor's room excludes the island up front: (-0.85, 1.5) is inside the island
        # (x [-1.4675, -0.6675] m) and 0.23 m from the bottle, inside the near annulus
        cm = r.costmap("((near bottle-2) (for cup-1))")
        near = [f for f in cm.functions if f.name.startswith("near-")]
        assert all(f.values(np.array([-0.85]), np.array([1.5]))[0] > 0.0 for f in near)
        assert cm.value(-0.85, 1.5) == 0.0
        for p in result.solutions:
            world.add_object("cup-1", "cup", p.pose_in_world)
            try:  # at most 1 cm into any furniture
                assert all(c.distance_m > -0.01 for c in world.contacts("cup-1").environment)
            finally:
                world.remove_object("cup-1")
    finally:
        world.remove_object("bottle-2")


SMALL = """<?xml version="1.0"?>
<robot name="small">
  <link name="world"/>
  <link name="stool_surface">
    <collision><origin xyz="0 0 0.5"/><geometry><box size="0.2 0.2 0.02"/></geometry></collision>
  </link>
  <joint name="j" type="fixed"><parent link="world"/><child link="stool_surface"/></joint>
</robot>
"""


def test_a_surface_too_small_is_a_resolution_error(tmp_path):
    (tmp_path / "small.urdf").write_text(SMALL)
    with load_scene({"environment": str(tmp_path / "small.urdf")}) as w:
        r = SpatialReasoner(w)
        with pytest.raises(DesignatorResolutionError, match=r"stool_surface.*too small for plate"):
            r.costmap("((on stool_surface) (for plate-1))")
        with pytest.raises(DesignatorResolutionError, match="too small"):
            r.resolve("((on stool_surface) (for plate-1))")
        # without a placed object the default 0.1 m object fits: the stool is its support
        assert r.resolve("((on stool_surface))").solutions[0].support == "stool_surface"


def test_a_per_call_seed_fixes_the_result_and_spares_the_shared_generator(world):
    """``resolve(..., seed=s)`` depends only on s; the reasoner's own draws are not advanced."""
    d = "((on kitchen_island_surface) (for cup-1))"
    a, b = SpatialReasoner(world, seed=1), SpatialReasoner(world, seed=2)
    a.resolve(d, n=3)  # a's shared generator has moved on, b's has not
    assert a.resolve(d, n=3, seed=11).solutions == b.resolve(d, n=3, seed=11).solutions
    assert a.resolve(d, n=3, seed=11).solutions != a.resolve(d, n=3, seed=12).solutions
    fresh = SpatialReasoner(world, seed=2)
    assert b.resolve(d, n=3).solutions == fresh.resolve(d, n=3).solutions


def _free_for_another_thread(lock) -> bool:
    """Whether another thread could take ``lock`` right now (it takes and releases it)."""
    free = []

    def attempt():
        got = lock.acquire(blocking=False)
        if got:
            lock.release()
        free.append(got)

    thread = threading.Thread(target=attempt)
    thread.start()
    thread.join()
    return free[0]


def test_resolve_holds_the_world_lock(world):
    """A validator runs inside the world's lock: other threads cannot change the world then."""
    r = SpatialReasoner(world)
    free = []
    r.resolver.register_validator(
        "probe-lock", lambda d, c: free.append(_free_for_another_thread(world.lock)) or True, 0
    )
    r.resolve("((on kitchen_island_surface) (for cup-1))")
    assert free and not any(free)
    assert _free_for_another_thread(world.lock)
