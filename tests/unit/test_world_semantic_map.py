"""Semantic maps from URDF: surfaces are the true rectangles of the collision boxes."""

from __future__ import annotations

import math

import pytest

from spatial_designators.errors import ModelLoadError, UnknownNameError
from spatial_designators.world import SemanticMap, World, default_kitchen_path, read_urdf

KITCHEN_SURFACES = {
    # name: (centre x, centre y, size along own x, size along own y, top z)
    "kitchen_island_surface": (-1.0675, 1.7192, 0.8, 2.45, 0.861),
    "sink_area_surface": (1.535, 0.515, 0.575, 1.6, 0.85),
    "table_surface": (-2.5, -1.2, 1.2, 0.8, 0.75),
}


@pytest.fixture(scope="module")
def kitchen_map():
    return SemanticMap.from_urdf(default_kitchen_path())


def test_default_kitchen_surfaces(kitchen_map):
    assert set(kitchen_map.surfaces) == set(KITCHEN_SURFACES)
    for name, (x, y, sx, sy, top) in KITCHEN_SURFACES.items():
        s = kitchen_map.surface(name)
        assert s.center_xy_in_world == pytest.approx((x, y), abs=1e-9)
        assert s.size_xy_m == pytest.approx((sx, sy), abs=1e-9)
        assert s.top_z_m == pytest.approx(top, abs=1e-9)
    assert kitchen_map.surface("sink_area_surface").yaw_rad == pytest.approx(math.pi)
    assert kitchen_map.surface("kitchen_island_surface").yaw_rad == 0.0


def test_the_sink_counter_is_its_box_not_its_link_origin(kitchen_map):
    link = kitchen_map.links["sink_area_surface"]
    assert link.pose_in_world.position[:2] == pytest.approx((1.535, 0.29), abs=1e-9)
    sink = kitchen_map.surface("sink_area_surface")
    assert sink.contains_xy(1.535, 1.3) and not sink.contains_xy(1.535, -0.29)
    (box,) = kitchen_map.link_boxes("sink_area_surface")
    assert box.aabb().min_m == pytest.approx((1.2475, -0.285, 0.83), abs=1e-9)


def test_the_kitchen_leaves_room_for_the_pr2(kitchen_map):
    island = kitchen_map.surface("kitchen_island_surface").corners_xy_in_world()
    sink = kitchen_map.surface("sink_area_surface").corners_xy_in_world()
    assert sink[:, 0].min() - island[:, 0].max() > 1.5
    walls = [kitchen_map.link_boxes(n)[0].aabb() for n in kitchen_map.links if "wall" in n]
    assert len(walls) == 4
    xs = sorted(w.center_m[0] for w in walls)
    ys = sorted(w.center_m[1] for w in walls)
    assert xs[-1] - xs[0] == pytest.approx(6.1) and ys[-1] - ys[0] == pytest.approx(6.1)


def test_surface_below_picks_the_highest_containing_rectangle(kitchen_map):
    assert kitchen_map.surface_below(-1.0, 1.0).name == "kitchen_island_surface"
    assert kitchen_map.surface_below(1.5, 1.0).name == "sink_area_surface"
    assert kitchen_map.surface_below(0.3, 0.0) is None
    assert kitchen_map.surface_below(-1.0, 1.0, below_z_m=0.8) is None


def test_surface_links_can_be_listed(kitchen_map):
    chosen = SemanticMap(kitchen_map.model, surface_links=["kitchen_island"])
    (s,) = chosen.surfaces.values()
    assert s.name == "kitchen_island" and s.top_z_m == pytest.approx(0.821)
    with pytest.raises(UnknownNameError):
        SemanticMap(kitchen_map.model, surface_links=["kitchen_islnd"])
    with pytest.raises(ModelLoadError):
        SemanticMap(kitchen_map.model, surface_links=["world"])  # no collision geometry


def test_unknown_surface_lists_the_known_ones(kitchen_map):
    with pytest.raises(UnknownNameError) as e:
        kitchen_map.surface("table")
    assert "table_surface" in str(e.value)


def _write(tmp_path, body: str, name: str = "env.urdf"):
    path = tmp_path / name
    path.write_text(f'<?xml version="1.0"?>\n<robot name="env">\n{body}\n</robot>\n')
    return path


MESH_LINK = """<link name="base"/>
<link name="shelf_surface"><collision><origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
<geometry><mesh filename="package://my_pkg/meshes/shelf.stl"/></geometry></collision></link>
<joint name="j" type="fixed"><parent link="base"/><child link="shelf_surface"/>
<origin xyz="1 2 0"/></joint>"""


def test_package_paths_are_resolved_through_the_package_map(tmp_path):
    import trimesh

    (tmp_path / "pkg" / "meshes").mkdir(parents=True)
    trimesh.creation.box(extents=(0.4, 0.2, 0.02)).export(tmp_path / "pkg/meshes/shelf.stl")
    path = _write(tmp_path, MESH_LINK)
    model = read_urdf(path, {"my_pkg": tmp_path / "pkg"})
    assert str(tmp_path / "pkg" / "meshes" / "shelf.stl") in model.resolved_text
    shelf = SemanticMap(model).surface("shelf_surface")
    assert shelf.center_xy_in_world == pytest.approx((1.0, 2.0), abs=1e-9)
    assert shelf.top_z_m == pytest.approx(0.51)
    assert sorted(shelf.size_xy_m) == pytest.approx([0.2, 0.4])
    with World(visual_shapes=False) as world:  # pybullet loads the resolved copy
        world.add_environment(path, {"my_pkg": tmp_path / "pkg"})
        world.add_object("plate-1", "plate", (1.0, 2.0))
        assert world.object("plate-1").aabb_in_world.min_m[2] == pytest.approx(0.51)
        assert world.contacts("plate-1").environment[0].link == "shelf_surface"


@pytest.mark.parametrize(
    ("packages", "needle"),
    [({}, "my_pkg"), ({"my_pkg": "/nonexistent"}, "shelf.stl")],
)
def test_unresolvable_packages_and_missing_meshes_name_the_culprit(tmp_path, packages, needle):
    path = _write(tmp_path, MESH_LINK)
    with pytest.raises(ModelLoadError) as e:
        read_urdf(path, packages)
    assert needle in str(e.value) and "env.urdf" in str(e.value)


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ModelLoadError, match=r"nothere\.urdf"):
        read_urdf(tmp_path / "nothere.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(ModelLoadError, match=r"bad\.urdf"):
        read_urdf(bad)
    two_roots = _write(tmp_path, '<link name="a"/><link name="b"/>', "roots.urdf")
    with pytest.raises(ModelLoadError, match="root"):
        read_urdf(two_roots)
    with World(visual_shapes=False) as world, pytest.raises(ModelLoadError):
        world.add_environment(tmp_path / "nothere.urdf")


def test_link_poses_follow_a_branching_tree(tmp_path):
    """Forward kinematics over a checked tree: each link once, offsets composed from the root."""
    body = (
        '<link name="root"/><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="ja" type="fixed"><parent link="root"/><child link="a"/>'
        '<origin xyz="1 0 0"/></joint>'
        '<joint name="jb" type="fixed"><parent link="root"/><child link="b"/>'
        '<origin xyz="0 2 0" rpy="0 0 1.5707963267948966"/></joint>'
        '<joint name="jc" type="fixed"><parent link="b"/><child link="c"/>'
        '<origin xyz="1 0 0"/></joint>'
    )
    path = _write(tmp_path, body)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())  # a UTF-8 byte-order mark is fine
    model = read_urdf(path)
    assert model.root_link == "root"
    assert model.link("a").pose_in_root.position == pytest.approx((1.0, 0.0, 0.0))
    assert model.link("c").pose_in_root.position == pytest.approx((0.0, 3.0, 0.0), abs=1e-12)


def test_lengths_beyond_a_kilometre_are_refused(tmp_path):
    """A 1e300 m box used to load (and blow up costmap extents); 1000 m is the limit."""
    box = '<link name="a"><collision><geometry><box size="{} 1 1"/></geometry></collision></link>'
    read_urdf(_write(tmp_path, box.format("1000"), "ok.urdf"))
    with pytest.raises(ModelLoadError, match=r"link 'a' box size: expected numbers within \+-1000"):
        read_urdf(_write(tmp_path, box.format("1000.5"), "big.urdf"))
