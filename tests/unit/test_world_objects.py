"""Household objects: adding, moving, removing, names, poses, resting heights, types."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spatial_designators.errors import InvalidInputError, ModelLoadError, UnknownNameError
from spatial_designators.pose import Pose
from spatial_designators.world import (
    BUILTIN_TYPES,
    DuplicateNameError,
    ObjectTypeRegistry,
    World,
)

ISLAND_TOP = 0.861
NOMINAL = {
    "plate": (0.26, 0.26, 0.02),
    "cup": (0.08, 0.08, 0.1),
    "bowl": (0.16, 0.16, 0.06),
    "fork": (0.2, 0.027, 0.016),
    "knife": (0.215, 0.021, 0.02),
    "spoon": (0.186, 0.04, 0.02),
}


@pytest.fixture
def kitchen():
    with World(visual_shapes=False) as world:
        world.add_environment("kitchen")
        yield world


def test_builtin_types_have_their_nominal_sizes():
    registry = ObjectTypeRegistry.with_builtin_types()
    assert set(BUILTIN_TYPES) == set(registry.names)
    for name, size in NOMINAL.items():
        assert registry.size_m(name) == pytest.approx(size, abs=1e-9)
    mug = registry.shape("mug")
    assert mug.size_m[0] > 0.1  # the handle sticks out along +x
    assert mug.box_in_object.center.x > 0.01  # so the box centre is offset from the frame


def test_unknown_type_lists_known_types(kitchen):
    with pytest.raises(UnknownNameError) as e:
        kitchen.add_object("p", "plat", (-1.0, 1.5))
    assert "plate" in str(e.value) and e.value.kind == "object type"
    assert "plate" in e.value.known


@pytest.mark.parametrize("kind", BUILTIN_TYPES)
def test_objects_added_by_xy_rest_on_the_surface_below(kitchen, kind):
    obj = kitchen.add_object("o", kind, (-1.0, 1.5), yaw_rad=0.7)
    assert obj.aabb_in_world.min_m[2] == pytest.approx(ISLAND_TOP, abs=1e-9)
    assert obj.pose_in_world.yaw == pytest.approx(0.7)
    report = kitchen.contacts("o")
    assert report.is_free
    assert [c.link for c in report.environment] == ["kitchen_island_surface"]


def test_resting_pose_uses_the_geometry_not_the_frame(kitchen):
    pose = kitchen.resting_pose("mug", -1.0, 1.5)
    assert pose.z == pytest.approx(ISLAND_TOP + 0.0475)
    table = kitchen.resting_pose("plate", -2.5, -1.2)
    assert table.z == pytest.approx(0.75 + 0.01)
    floor = kitchen.resting_pose("plate", 0.3, 0.0)  # between the furniture
    assert floor.z == pytest.approx(0.01)
    explicit = kitchen.resting_pose("plate", 0.3, 0.0, surface="table_surface")
    assert explicit.z == pytest.approx(0.76)
    upside_down = Pose((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
    mesh_like = kitchen.add_object("m", "mug", upside_down)
    assert mesh_like.aabb_in_world.min_m[2] == pytest.approx(-0.0475)


def test_xyz_position_places_the_frame_there(kitchen):
    obj = kitchen.add_object("cup-1", "cup", (0.3, 0.2, 1.0), yaw_rad=math.pi / 2)
    assert obj.pose_in_world.position == pytest.approx((0.3, 0.2, 1.0))
    assert obj.pose_in_world.yaw == pytest.approx(math.pi / 2)


def test_duplicate_and_unknown_names(kitchen):
    kitchen.add_object("plate-1", "plate", (-1.0, 1.5))
    with pytest.raises(DuplicateNameError):
        kitchen.add_object("plate-1", "plate", (-1.0, 2.0))
    with pytest.raises(UnknownNameError) as e:
        kitchen.move_object("plate-2", (-1.0, 2.0))
    assert e.value.known == ("plate-1",)
    for op in (kitchen.remove_object, kitchen.contacts, kitchen.object, kitchen.object_pose):
        with pytest.raises(UnknownNameError):
            op("nope")
    with pytest.raises(InvalidInputError):
        kitchen.add_object("", "plate", (-1.0, 1.5))


@pytest.mark.parametrize(
    "where", [(math.nan, 1.0), (0.0, math.inf), (0.0, 1.0, math.nan), (1.0,), "xy", None]
)
def test_nan_and_malformed_poses_are_rejected(kitchen, where):
    with pytest.raises(InvalidInputError):
        kitchen.add_object("p", "plate", where)
    assert kitchen.object_names == ()


def test_nan_yaw_and_pose_are_rejected(kitchen):
    with pytest.raises(InvalidInputError):
        kitchen.add_object("p", "plate", (-1.0, 1.5), yaw_rad=math.nan)
    with pytest.raises(InvalidInputError):
        Pose((math.nan, 0.0, 0.0))
    kitchen.add_object("p", "plate", (-1.0, 1.5))
    with pytest.raises(InvalidInputError):
        kitchen.move_object("p", (math.nan, 1.0, 1.0))
    assert kitchen.object_pose("p").x == -1.0


def test_move_and_remove(kitchen):
    kitchen.add_object("plate-1", "plate", (-1.0, 1.5))
    new = kitchen.move_object("plate-1", (-2.5, -1.2), yaw_rad=0.5)
    assert new.z == pytest.approx(0.76)
    assert kitchen.object("plate-1").aabb_in_world.min_m[2] == pytest.approx(0.75)
    assert kitchen.contacts("plate-1").environment[0].link == "table_surface"
    kitchen.remove_object("plate-1")
    assert kitchen.object_names == ()
    kitchen.add_object("plate-1", "plate", (-1.0, 1.5))  # the name is free again
    assert kitchen.object_names == ("plate-1",)


def test_pybullet_pose_matches_the_object_frame_even_with_an_offset_inertial(kitchen):
    """The mug's centre of mass is off its frame: pybullet's base pose is the inertial frame."""
    import pybullet

    kitchen.add_object("mug-1", "mug", Pose.from_xyz_yaw(0.5, 0.5, 1.0, math.pi / 2))
    body = kitchen._client.book.objects["mug-1"].body
    com, _ = pybullet.getBasePositionAndOrientation(body, physicsClientId=kitchen.client_id)
    assert com == pytest.approx((0.5, 0.5 + 0.0054, 1.0), abs=1e-6)  # handle along +y now
    lo, hi = pybullet.getAABB(body, physicsClientId=kitchen.client_id)
    box = kitchen.object("mug-1").aabb_in_world
    assert np.allclose(lo, box.min_m, atol=2e-3) and np.allclose(hi, box.max_m, atol=2e-3)


def test_mesh_type_rests_by_its_geometry(tmp_path, kitchen):
    import trimesh

    mesh = trimesh.creation.box(extents=(0.1, 0.06, 0.04))
    mesh.apply_translation((0.03, -0.02, 0.05))  # frame far from the geometry, like YCB scans
    path = tmp_path / "block.stl"
    mesh.export(path)
    kitchen.object_types.register_mesh("block", path, mass_kg=0.2)
    box = kitchen.object_types.shape("block").box_in_object
    assert box.center.position == pytest.approx((0.03, -0.02, 0.05))
    obj = kitchen.add_object("b", "block", (-1.0, 1.5))
    assert obj.pose_in_world.z == pytest.approx(ISLAND_TOP - 0.03)
    assert obj.aabb_in_world.min_m[2] == pytest.approx(ISLAND_TOP)
    report = kitchen.contacts("b")
    assert report.is_free and report.environment
    with pytest.raises(ModelLoadError):
        kitchen.object_types.register_mesh("ghost", tmp_path / "missing.stl")


def test_custom_urdf_type(tmp_path, kitchen):
    urdf = tmp_path / "crate.urdf"
    urdf.write_text(
        '<robot name="crate"><link name="crate"><inertial><mass value="0.5"/>'
        '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
        '<collision><origin xyz="0 0 0.01"/><geometry><box size="0.4 0.3 0.02"/></geometry>'
        "</collision></link></robot>"
    )
    kitchen.object_types.register_urdf("crate", urdf)
    obj = kitchen.add_object("t", "crate", (-2.5, -1.2))
    assert obj.pose_in_world.z == pytest.approx(0.75)
    assert obj.aabb_in_world.max_m[2] == pytest.approx(0.77)
    with pytest.raises(InvalidInputError):
        kitchen.object_types.register_urdf("crate", urdf)
