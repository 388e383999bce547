"""The real IAI kitchen URDF and YCB scans: surfaces and resting objects come out right."""

from __future__ import annotations

import pytest

from spatial_designators.world import SemanticMap, World, scene_summary

pytestmark = pytest.mark.shared

YCB = ("024_bowl", "025_mug", "029_plate", "030_fork", "031_spoon", "032_knife")
ISLAND_TOP = 0.861


@pytest.fixture(scope="module")
def iai(shared_testdata):
    root = shared_testdata / "iai_kitchen"
    return root / "kitchen.urdf", {"iai_kitchen": root / "iai_kitchen"}


@pytest.fixture(scope="module")
def kitchen_world(iai, shared_testdata):
    urdf, packages = iai
    with World(visual_shapes=False) as world:
        world.add_environment(urdf, packages)
        for name in YCB:
            world.object_types.register_mesh(
                name, shared_testdata / "ycb_tableware" / f"{name}.stl"
            )
        yield world


def test_island_and_sink_surfaces(iai):
    semantic_map = SemanticMap.from_urdf(*iai)
    island = semantic_map.surface("kitchen_island_surface")
    assert island.top_z_m == pytest.approx(ISLAND_TOP, abs=0.005)
    assert island.center_xy_in_world == pytest.approx((-1.0675, 1.7192), abs=0.01)
    assert island.size_xy_m == pytest.approx((0.8, 2.45), abs=1e-6)
    sink = semantic_map.surface("sink_area_surface")
    assert sink.center_xy_in_world == pytest.approx((1.535, 0.515), abs=0.01)
    assert sink.top_z_m == pytest.approx(0.85, abs=0.005)
    assert semantic_map.links["sink_area_surface"].pose_in_world.y == pytest.approx(0.29)


def test_surfaces_agree_with_pybullet(kitchen_world):
    """The URDF-side rectangles match pybullet's own AABBs of the same links (+-1 mm margin)."""
    import pybullet

    record = kitchen_world._client.book.environments["kitchen"]
    names = kitchen_world._client.book.bodies[record.body].link_names
    for surface in kitchen_world.surfaces.values():
        index = names.index(surface.name) - 1
        lo, hi = pybullet.getAABB(record.body, index, physicsClientId=kitchen_world.client_id)
        corners = surface.corners_xy_in_world()
        assert corners.min(axis=0) == pytest.approx(lo[:2], abs=2e-3)
        assert corners.max(axis=0) == pytest.approx(hi[:2], abs=2e-3)
        assert surface.top_z_m == pytest.approx(hi[2], abs=2e-3)


@pytest.mark.parametrize("name", YCB)
def test_ycb_objects_rest_on_the_island(kitchen_world, name):
    world = kitchen_world
    obj = world.add_object(name, name, (-1.0, 1.2 + 0.25 * YCB.index(name)), yaw_rad=0.6)
    try:
        assert obj.aabb_in_world.min_m[2] == pytest.approx(ISLAND_TOP, abs=2e-3)
        box = world.object_types.shape(name).box_in_object
        assert abs(box.center.x) + abs(box.center.y) > 0.0  # the scan frames are off centre
        report = world.contacts(name)
        assert not report.collides("environment")
        assert "kitchen_island_surface" in {c.link for c in report.touching("environment")}
        sunk = world.resting_pose(name, obj.pose_in_world.x, obj.pose_in_world.y, 0.6)
        lower = type(sunk)((sunk.x, sunk.y, sunk.z - 0.006), sunk.orientation)
        assert world.contacts(name, lower).collides("environment")
    finally:
        world.remove_object(name)


def test_iai_scene_summary_and_robot(iai, shared_testdata):
    from spatial_designators.world import load_scene

    urdf, _ = iai
    scene = {
        "environment": str(urdf),
        "packages": {"iai_kitchen": str(urdf.parent / "iai_kitchen")},
        "object_types": {"ycb_mug": {"mesh": str(shared_testdata / "ycb_tableware/025_mug.stl")}},
        "robot": {"type": "pr2", "base": [0.3, 1.0, 3.14159]},
        "objects": [{"name": "mug", "type": "ycb_mug", "position": [-1.0, 1.5]}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        summary = scene_summary(world)
        assert {s["name"] for s in summary["surfaces"]} >= {
            "kitchen_island_surface",
            "sink_area_surface",
        }
        assert summary["objects"][0]["aabb"][0][2] == pytest.approx(ISLAND_TOP, abs=2e-3)
        assert not world.robot_collisions().collides("environment")
        assert world.robot_collisions(base=(-1.0, 1.0, 0.0)).collides("environment")


def test_copy_of_the_iai_kitchen_with_ycb_objects(kitchen_world):
    world = kitchen_world
    world.add_object("bowl", "024_bowl", (-1.0, 1.3))
    world.add_object("plate", "029_plate", (-1.0, 2.0), yaw_rad=1.0)
    try:
        with world.copy() as other:
            for name in ("bowl", "plate"):
                assert other.object(name).aabb_in_world == world.object(name).aabb_in_world
                assert other.contacts(name).is_free
            other.move_object("bowl", (-1.0, 2.0))
            assert other.contacts("bowl").collides("object")
            assert world.contacts("bowl").is_free
    finally:
        world.remove_object("bowl")
        world.remove_object("plate")
