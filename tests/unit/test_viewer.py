"""The 3D viewer (issue 17 section 3): what it sends, the server over HTTP, the command line.

The scene is unlike the built-in kitchen: ``tests/data/issue13/round_table.urdf``, one round
table whose top is a cylinder of radius 0.45 m centred at (0.3, -0.2) m, z [0.69, 0.72] m, on
a leg of radius 0.05 m, z [0, 0.69] m (collision shapes only: the viewer must show those);
a plate (cylinder r 0.13 m, h 0.02 m) resting at (0.3, -0.5) m; TIAGo at (1.5, -0.2) m facing
-x. Every expected number below comes from those figures, not from the code under test.

The viewer tests that need viser skip when it is not installed (it is in the test extra).
"""

from __future__ import annotations

import json
import math
import os
import select
import signal
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from spatial_designators.cli import main
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.viewer import (
    HEIGHT_FIELD_LIFT_M,
    HEIGHT_FIELD_M,
    ViewerUnavailableError,
    viewer_scene,
)
from spatial_designators.world import load_scene
from spatial_designators.world.scene_meshes import scene_meshes

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"
TABLE_XY = np.array([0.3, -0.2])
TABLE_R = 0.45
TABLE_TOP = 0.72
PLATE_XY = np.array([0.3, -0.5])
PLATE_R = 0.13
FORK_HALF_HEIGHT = 0.008  # fork.urdf: a 0.2 x 0.027 x 0.016 m box, its frame at the centre
ROBOT_XY = np.array([1.5, -0.2])
DESIGNATOR = "((right-of plate-1) (near plate-1) (for fork-1) (on round_table_surface))"


def scene_dict() -> dict[str, object]:
    return {
        "environment": str(DATA / "round_table.urdf"),
        "robot": {"type": "tiago", "base": [*ROBOT_XY.tolist(), math.pi]},
        "objects": [{"name": "plate-1", "type": "plate", "position": PLATE_XY.tolist()}],
    }


@pytest.fixture(scope="module")
def world():
    with load_scene(scene_dict()) as w:
        yield w


@pytest.fixture(scope="module")
def scene(world):
    return viewer_scene(world, DESIGNATOR, n=3, seed=1)


def world_state(world) -> tuple[object, ...]:
    poses = tuple((n, world.object_pose(n)) for n in world.object_names)
    return (
        world.revision,
        poses,
        world.robot_base_pose,
        tuple(sorted(world.joint_positions().items())),
    )


def bounds(mesh) -> tuple[np.ndarray, np.ndarray]:
    v = mesh.vertices_in_world()
    return v.min(axis=0), v.max(axis=0)


# --- what is shown (no viser needed) -----------------------------------------------------------


def test_the_bodies_are_the_environment_the_objects_and_the_robot(world, scene):
    assert scene.body_names() == ["round_table", "plate-1", "tiago"]
    names = [m.name for m in scene.meshes]
    assert len(names) == len(set(names))
    assert {m.category for m in scene.meshes} == {"environment", "object", "robot"}


def test_the_round_table_is_drawn_from_its_collision_shapes_where_it_stands(scene):
    top = [m for m in scene.meshes if m.link == "round_table_surface"]
    leg = [m for m in scene.meshes if m.link == "round_table_leg"]
    assert len(top) == 1 and len(leg) == 1
    v = top[0].vertices_in_world()
    r = np.hypot(*(v[:, :2] - TABLE_XY).T)
    assert r.max() == pytest.approx(TABLE_R, abs=1e-5)  # the polygon's corners are on the rim
    assert v[:, 2].min() == pytest.approx(TABLE_TOP - 0.03, abs=1e-5)
    assert v[:, 2].max() == pytest.approx(TABLE_TOP, abs=1e-5)
    lo, hi = bounds(leg[0])
    assert lo[2] == pytest.approx(0.0, abs=1e-5) and hi[2] == pytest.approx(0.69, abs=1e-5)
    assert np.hypot(*(leg[0].vertices_in_world()[:, :2] - TABLE_XY).T).max() <= 0.05 + 1e-5


def test_the_plate_rests_on_the_table_where_the_scene_put_it(scene):
    (plate,) = [m for m in scene.meshes if m.body == "plate-1"]
    lo, hi = bounds(plate)
    assert lo[2] == pytest.approx(TABLE_TOP, abs=1e-3)
    assert hi[2] - lo[2] == pytest.approx(0.02, abs=1e-4)
    assert (lo[:2] + hi[:2]) / 2 == pytest.approx(PLATE_XY, abs=1e-4)
    assert (hi[0] - lo[0]) / 2 == pytest.approx(PLATE_R, abs=1e-3)


def test_the_robot_is_at_its_base_and_in_its_current_joints(world):
    robot = [m for m in scene_meshes(world) if m.category == "robot"]
    assert robot
    points = np.concatenate([m.vertices_in_world() for m in robot])
    centre = (points[:, :2].min(axis=0) + points[:, :2].max(axis=0)) / 2
    assert np.hypot(*(centre - ROBOT_XY)) < 0.35  # TIAGo's base is a 0.27 m-radius disc
    assert points[:, 2].min() > -0.01
    head = [m for m in robot if m.link.startswith("head_")]
    before = np.concatenate([m.vertices_in_world() for m in head])
    torso = world.joint_positions()["torso_lift_joint"]
    try:
        world.set_joint_positions({"torso_lift_joint": torso - 0.1})
        after = np.concatenate(
            [m.vertices_in_world() for m in scene_meshes(world) if m.link.startswith("head_")]
        )
    finally:
        world.set_joint_positions({"torso_lift_joint": torso})
    assert np.allclose(after - before, [0.0, 0.0, -0.1], atol=1e-6)


CRATE_URDF = """<?xml version="1.0"?>
<robot name="crate">
  <link name="crate_body">
    <inertial><origin xyz="0.05 0 0"/><mass value="1"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.1 0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="lid_joint" type="fixed">
    <parent link="crate_body"/><child link="crate_lid"/><origin xyz="0 0 0.1"/>
  </joint>
  <link name="crate_lid">
    <inertial><origin xyz="0 0.03 0"/><mass value="0.2"/>
      <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.005"/><geometry><box size="0.1 0.1 0.01"/></geometry></collision>
  </link>
</robot>
"""
CRATE_AT = (-0.5, 0.8, 0.0)
CRATE_YAW = 0.5


def box_corners(centre_in_crate, size) -> np.ndarray:
    """The corners of a box of the crate, in the world, from the numbers above."""
    half = np.asarray(size) / 2
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    local = np.asarray(centre_in_crate) + signs * half
    c, s = math.cos(CRATE_YAW), math.sin(CRATE_YAW)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return local @ turn.T + np.asarray(CRATE_AT)


@pytest.mark.parametrize("visual", [True, False])
def test_links_with_offset_inertial_frames_are_drawn_at_their_link_frames(tmp_path, visual):
    """A visual box on the base link and a collision-only lid, both with inertial offsets."""
    (tmp_path / "crate.urdf").write_text(CRATE_URDF)
    scene = {
        **scene_dict(),
        "object_types": {"crate": {"urdf": "crate.urdf"}},
        "objects": [
            {"name": "crate-1", "type": "crate", "position": list(CRATE_AT), "yaw": CRATE_YAW}
        ],
    }
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    with load_scene(tmp_path / "scene.json", visual_shapes=visual) as w:
        meshes = {m.link: m for m in scene_meshes(w, names=["crate-1"])}
    assert set(meshes) == {"crate_body", "crate_lid"}
    for link, centre, size in (
        ("crate_body", (0.0, 0.0, 0.05), (0.2, 0.1, 0.1)),
        ("crate_lid", (0.0, 0.0, 0.105), (0.1, 0.1, 0.01)),
    ):
        expected = box_corners(centre, size)
        got = meshes[link].vertices_in_world()
        assert got.min(axis=0) == pytest.approx(expected.min(axis=0), abs=1e-6), link
        assert got.max(axis=0) == pytest.approx(expected.max(axis=0), abs=1e-6), link


def test_a_world_without_visual_shapes_shows_its_collision_shapes():
    with load_scene(scene_dict(), visual_shapes=False) as plain:
        meshes = scene_meshes(plain)
        (plate,) = [m for m in meshes if m.body == "plate-1"]
        lo, _ = bounds(plate)
        assert lo[2] == pytest.approx(TABLE_TOP, abs=1e-3)
        assert plate.rgba == (0.7, 0.7, 0.7, 1.0)
        assert any(m.category == "robot" for m in meshes)


def test_the_costmap_height_field_lies_right_of_the_plate_on_the_table(scene):
    field = scene.costmap
    assert field is not None and field.peak > 0.0
    v = field.vertices_in_world
    raised = v[v[:, 2] > field.base_z_m + HEIGHT_FIELD_LIFT_M + 1e-4]
    assert len(raised) > 50
    # right of the plate, seen from the rim point closest to it (0.3, -0.65), facing +y: +x
    assert raised[:, 0].min() > PLATE_XY[0] - 0.01
    assert np.hypot(*(raised[:, :2] - TABLE_XY).T).max() <= TABLE_R + 0.01
    assert v[:, 2].max() == pytest.approx(
        field.base_z_m + HEIGHT_FIELD_LIFT_M + HEIGHT_FIELD_M, abs=1e-4
    )
    top = field.colors[int(np.argmax(v[:, 2]))]
    assert top[0] > 230 and top[1] > 230  # inferno's brightest: pale yellow
    assert field.faces.max() < len(v)
    assert field.base_z_m == pytest.approx(TABLE_TOP, abs=2e-3)  # on the table, not mid-air


def test_the_solutions_are_frames_right_of_the_plate_on_the_table(scene):
    assert len(scene.solutions) == 3
    assert scene.supports == ("round_table_surface",) * 3
    for pose in scene.solutions:
        x, y, z = pose.position
        assert np.hypot(x - TABLE_XY[0], y - TABLE_XY[1]) < TABLE_R
        assert x > PLATE_XY[0]
        assert z == pytest.approx(TABLE_TOP + FORK_HALF_HEIGHT, abs=2e-3)


def test_the_placed_fork_is_shown_resting_at_each_solution(scene):
    (shape,) = scene.placed
    lo, hi = bounds(shape)  # the fork at the origin, in its own frame
    assert hi - lo == pytest.approx([0.2, 0.027, 0.016], abs=1e-5)
    for pose in scene.solutions:
        at = pose @ shape.pose_in_world  # the fork lies flat: a turn about z only
        c, s = math.cos(at.yaw), math.sin(at.yaw)
        v = shape.vertices_in_shape.astype(float)
        xy = v[:, :2] @ np.array([[c, s], [-s, c]]) + np.asarray(at.position[:2])
        assert (v[:, 2] + at.position[2]).min() == pytest.approx(TABLE_TOP, abs=2e-3)
        assert np.hypot(*(xy - TABLE_XY).T).max() < TABLE_R


def test_the_camera_looks_at_the_table_from_the_side_away_from_the_robot(scene):
    look = np.asarray(scene.camera_look_at)
    eye = np.asarray(scene.camera_position)
    assert look[:2] == pytest.approx(TABLE_XY, abs=0.2)
    assert eye[2] > look[2]
    # the robot stands at +x of the table: the camera at -x, so the robot is behind the table
    assert eye[0] < TABLE_XY[0] - 0.5


def test_gathering_the_scene_changes_nothing(world):
    before = world_state(world)
    viewer_scene(world, DESIGNATOR, n=2)
    viewer_scene(world)
    assert world_state(world) == before


def test_a_contradiction_is_shown_with_a_note_not_an_error(world):
    scene = viewer_scene(world, "((left-of plate-1) (right-of plate-1) (for cup-1))")
    assert scene.costmap is None and scene.solutions == ()
    assert "contradict" in scene.note
    assert scene.body_names() == ["round_table", "plate-1", "tiago"]


def test_a_malformed_designator_is_bad_input(world):
    with pytest.raises(InvalidInputError):
        viewer_scene(world, "((left-of plate-1)")
    with pytest.raises(InvalidInputError):
        viewer_scene(world, "((left-of no-such-object) (for fork-1))")


def test_without_viser_the_viewer_says_how_to_install_it(world, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "viser", None)
    with pytest.raises(ViewerUnavailableError, match=r"spatial_designators\[viewer\]"):
        world.show()
    assert main(["view", "kitchen"]) == 2
    assert "pip install 'spatial_designators[viewer]'" in capsys.readouterr().err


@pytest.mark.parametrize("port", ["70000", "-1", "http"])
def test_a_bad_port_is_refused(port, capsys):
    with pytest.raises(SystemExit) as e:
        main(["view", "kitchen", "--port", port])
    assert e.value.code == 2
    assert "port" in capsys.readouterr().err


WEDGE_OBJ = """# a closed wedge: x [0, 0.2], y [0, 0.1], z [0, 0.05] m, faces turning left outside
v 0 0 0
v 0.2 0 0
v 0 0.1 0
v 0 0 0.05
v 0.2 0 0.05
v 0 0.1 0.05
f 1 3 2
f 4 5 6
f 1 2 5
f 1 5 4
f 1 4 6
f 1 6 3
f 2 3 6
f 2 6 5
"""
WEDGE_VOLUME = 0.2 * 0.1 / 2 * 0.05


def signed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    a, b, c = (vertices[faces[:, k]].astype(float) for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def test_a_mesh_type_is_drawn_in_a_world_without_visual_shapes(tmp_path):
    """Its collision shape is a hull made from vertices: there is no file to read."""
    (tmp_path / "wedge.obj").write_text(WEDGE_OBJ)
    scene = {
        **scene_dict(),
        "object_types": {"wedge": {"mesh": "wedge.obj"}},
        "objects": [{"name": "wedge-1", "type": "wedge", "position": [-0.5, 0.8, 0.0]}],
    }
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    for visual in (False, True):
        with load_scene(tmp_path / "scene.json", visual_shapes=visual) as w:
            (mesh,) = scene_meshes(w, names=["wedge-1"])
        lo, hi = bounds(mesh)  # the wedge's points: x [0, 0.2], y [0, 0.1], z [0, 0.05]
        assert lo == pytest.approx([-0.5, 0.8, 0.0], abs=1e-4), visual
        assert hi == pytest.approx([-0.3, 0.9, 0.05], abs=1e-4), visual


MIRRORED_URDF = """<?xml version="1.0"?>
<robot name="mirrored">
  <link name="mirrored">
    <visual><geometry><mesh filename="wedge.obj" scale="-1 1 1"/></geometry></visual>
    <collision><geometry><mesh filename="wedge.obj" scale="-1 1 1"/></geometry></collision>
  </link>
</robot>
"""


def test_a_mirrored_mesh_keeps_its_triangles_facing_out(tmp_path):
    (tmp_path / "wedge.obj").write_text(WEDGE_OBJ)
    (tmp_path / "mirrored.urdf").write_text(MIRRORED_URDF)
    scene = {
        **scene_dict(),
        "object_types": {"mirrored": {"urdf": "mirrored.urdf"}},
        "objects": [{"name": "m-1", "type": "mirrored", "position": [-0.5, 0.8, 0.0]}],
    }
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    with load_scene(tmp_path / "scene.json") as w:
        (mesh,) = scene_meshes(w, names=["m-1"])
    # outward faces give + volume (inside out: -)
    assert signed_volume(mesh.vertices_in_shape, mesh.faces) == pytest.approx(WEDGE_VOLUME, 1e-3)
    assert mesh.vertices_in_shape[:, 0].min() == pytest.approx(-0.2, abs=1e-6)  # mirrored in x
    assert mesh.faces.dtype == np.uint32 and mesh.vertices_in_shape.dtype == np.float32


def test_unknown_body_names_are_refused(world):
    with pytest.raises(UnknownNameError):
        scene_meshes(world, names=["plate-1", "no-such-body"])


class ThinCostmap:
    """A costmap stand-in of one row of cells (what height_field reads)."""

    def __init__(self, values: np.ndarray) -> None:
        from spatial_designators.costmaps import Grid

        self.window_matrix = values
        self.window = Grid((0.0, 0.0), 0.01, values.shape)


@pytest.mark.parametrize("shape", [(1, 7), (7, 1), (3, 500), (500, 3)])
def test_a_thin_costmap_still_has_faces_and_keeps_its_peak(shape):
    from spatial_designators.viewer import height_field

    values = np.zeros(shape, np.float32)
    values[shape[0] // 2, shape[1] // 2] = 2.0
    values[0, 0] = 1.0
    field = height_field(ThinCostmap(values), base_z_m=0.7)
    assert field is not None and len(field.faces) > 0
    v = field.vertices_in_world
    top = v[np.argmax(v[:, 2])]
    assert top[2] == pytest.approx(0.7 + HEIGHT_FIELD_LIFT_M + HEIGHT_FIELD_M, abs=1e-5)
    # the peak's cell centre: (col + 0.5, row + 0.5) cells of 1 cm, within one pooled block
    row, col = shape[0] // 2, shape[1] // 2
    assert abs(top[0] - (col + 0.5) * 0.01) <= 0.01 * (-(-shape[1] // 240)) / 2 + 1e-6
    assert abs(top[1] - (row + 0.5) * 0.01) <= 0.01 * (-(-shape[0] // 240)) / 2 + 1e-6


def test_a_reasoner_of_another_world_is_refused(world):
    from spatial_designators import SpatialReasoner

    with load_scene(scene_dict()) as other, pytest.raises(InvalidInputError, match="another"):
        viewer_scene(world, DESIGNATOR, reasoner=SpatialReasoner(other))


def test_a_point_just_off_a_round_table_still_counts_as_over_it(world):
    from spatial_designators.scenarios.pictures import _over_table

    table = world.surface("round_table_surface")
    x = TABLE_XY[0] + TABLE_R + 0.01  # 1 cm beyond the rim: tableware may hang over it
    assert _over_table(table, x, TABLE_XY[1])
    assert not _over_table(table, TABLE_XY[0] + TABLE_R + 0.05, TABLE_XY[1])


# --- the server (viser) ---------------------------------------------------------------------------


def fetch(url: str) -> bytes:
    with urllib.request.urlopen(url, timeout=30) as response:
        assert response.status == 200
        return bytes(response.read())


@pytest.fixture(scope="module")
def viewer(scene):
    pytest.importorskip("viser")
    from spatial_designators.viewer import Viewer

    with Viewer(scene, port=0) as v:
        yield v


def test_the_server_serves_the_viewer_page(viewer):
    page = fetch(viewer.url)
    assert b"<html" in page.lower() and b"<script" in page.lower()


def test_the_server_holds_every_body_the_costmap_and_the_solutions(viewer, scene):
    names = viewer.node_names
    for mesh in scene.meshes:
        assert f"/world/{mesh.name}" in names
    assert "/costmap" in names
    assert [n for n in names if n.startswith("/solutions/")] == [
        f"/solutions/{i}" for i in (1, 2, 3)
    ]
    for i, pose in enumerate(scene.solutions, 1):
        assert viewer.node_pose(f"/solutions/{i}").position == pytest.approx(pose.position)
    plate = next(m for m in scene.meshes if m.body == "plate-1")
    assert viewer.node_pose(f"/world/{plate.name}").position == pytest.approx(
        plate.pose_in_world.position, abs=1e-6
    )


def test_selecting_a_solution_moves_the_placed_fork_there(viewer, scene):
    for index in (2, 3, 1):
        viewer.select(index)
        at = viewer.node_pose("/selected/0")
        expected = scene.solutions[index - 1] @ scene.placed[0].pose_in_world
        assert at.position == pytest.approx(expected.position, abs=1e-6)
        assert abs(float(np.dot(at.orientation, expected.orientation))) == pytest.approx(1.0)
    with pytest.raises(InvalidInputError):
        viewer.select(4)
    with pytest.raises(UnknownNameError):
        viewer.node_pose("/no/such/node")


def test_selection_takes_integers_only_and_follows_the_slider(viewer):
    viewer.select(np.int64(2))
    assert viewer._slider.value == 2  # every browser's slider shows the selection
    for bad in (True, 2.0, "2", 0, 99):
        with pytest.raises(InvalidInputError):
            viewer.select(bad)
    viewer.select(1)


@pytest.mark.parametrize("host", ["10.255.255.1", "no-such-host.invalid", ""])
def test_a_host_it_cannot_listen_on_is_bad_input_not_a_hang(scene, host):
    pytest.importorskip("viser")
    from spatial_designators.viewer import Viewer

    with pytest.raises(InvalidInputError, match=r"listen|host"):
        Viewer(scene, host=host, port=0)


def test_the_last_port_taken_is_bad_input_not_a_hang(scene):
    pytest.importorskip("viser")
    import socket

    from spatial_designators.viewer import Viewer

    with socket.socket() as taken:
        try:
            taken.bind(("127.0.0.1", 65535))
        except OSError:
            pytest.skip("port 65535 is in use here")
        taken.listen()
        with pytest.raises(InvalidInputError, match="no free port"):
            Viewer(scene, port=65535)


def test_the_view_command_refuses_a_host_it_cannot_listen_on(capsys):
    pytest.importorskip("viser")
    assert main(["view", "kitchen", "--host", "10.255.255.1", "--port", "0"]) == 2
    assert "cannot listen" in capsys.readouterr().err


def test_starting_a_viewer_does_not_swallow_what_other_threads_print(scene, capsys):
    pytest.importorskip("viser")
    import threading

    from spatial_designators.viewer import Viewer

    done = threading.Event()

    def chatter() -> None:
        for i in range(300):
            print(f"line {i}")
        done.set()

    thread = threading.Thread(target=chatter)
    thread.start()
    with Viewer(scene, port=0):
        pass
    thread.join()
    out = capsys.readouterr().out
    assert all(f"line {i}\n" in out for i in range(300))
    assert "viser" not in out and "Server stopped" not in out  # viser's own prints stay off


def test_a_closed_viewer_refuses_a_selection(scene):
    pytest.importorskip("viser")
    from spatial_designators.viewer import Viewer

    viewer = Viewer(scene, port=0)
    viewer.close()
    with pytest.raises(InvalidInputError, match="closed"):
        viewer.select(2)


def test_world_show_serves_and_close_stops_it(world):
    pytest.importorskip("viser")
    before = world_state(world)
    viewer = world.show("((on round_table_surface) (for cup-1))", n=2, port=0)
    try:
        assert "<Viewer http://localhost:" in repr(viewer)
        fetch(viewer.url)
        assert len([n for n in viewer.node_names if n.startswith("/solutions/")]) == 2
        assert "iframe" in viewer._repr_html_()
    finally:
        viewer.close()
    viewer.close()  # idempotent
    assert viewer.closed and "closed" in repr(viewer)
    with pytest.raises(urllib.error.URLError):
        fetch(viewer.url)
    assert world_state(world) == before


def test_the_view_command_serves_until_ctrl_c(tmp_path):
    pytest.importorskip("viser")
    scene_file = tmp_path / "scene.json"
    scene_file.write_text(json.dumps(scene_dict()))
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    command = [sys.executable, "-m", "spatial_designators", "-q", "view", str(scene_file)]
    with subprocess.Popen(
        [*command, DESIGNATOR, "--port", "0", "--n", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    ) as process:
        try:
            ready, _, _ = select.select([process.stdout], [], [], 180.0)
            assert ready, "the view command printed no address within 180 s"
            line = process.stdout.readline()
            assert line.startswith("viewer at http://localhost:"), line
            url = line.split()[2]
            fetch(url)
            process.send_signal(signal.SIGINT)
            _, err = process.communicate(timeout=60)
        finally:
            if process.poll() is None:
                process.kill()
    assert process.returncode == 0, err
    assert "viewer stopped" in err and "Traceback" not in err
