"""Scene files build worlds; bad files name the offending field."""

from __future__ import annotations

import json
import math

import pytest

from spatial_designators.errors import SceneFileError
from spatial_designators.world import load_scene, scene_summary

SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": [0.5, 1.5, math.pi]},
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.1, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-2.5, -1.2], "yaw": 0.5},
        {"name": "fork-1", "type": "fork", "position": [0.3, 0.0, 1.0]},
        {"name": "knife-1", "type": "knife", "position": [0.3, 0.0]},
    ],
}

#: The per-surface keys of the summary (issue 13 added the region's: shape to holes).
SURFACE_KEYS = {
    "name",
    "center",
    "yaw",
    "size",
    "top_z",
    "shape",
    "vertex_count",
    "area",
    "height",
    "level",
    "outline",
    "holes",
}


def test_load_scene_from_a_dict_places_objects():
    with load_scene(SCENE, visual_shapes=False) as world:
        assert world.object_names == ("plate-1", "cup-1", "fork-1", "knife-1")
        assert world.object("plate-1").aabb_in_world.min_m[2] == pytest.approx(0.861)
        assert world.object("cup-1").aabb_in_world.min_m[2] == pytest.approx(0.75)
        assert world.object_pose("cup-1").yaw == pytest.approx(0.5)
        assert world.object_pose("fork-1").position == pytest.approx((0.3, 0.0, 1.0))
        assert world.object("knife-1").aabb_in_world.min_m[2] == pytest.approx(0.0)  # floor
        assert world.robot_base == pytest.approx((0.5, 1.5, math.pi))


def test_scene_summary_has_exactly_the_documented_shape():
    with load_scene(SCENE, visual_shapes=False) as world:
        summary = scene_summary(world)
    json.dumps(summary)
    assert set(summary) == {"surfaces", "objects", "robot"}
    assert [s["name"] for s in summary["surfaces"]] == [
        "kitchen_island_surface",
        "sink_area_surface",
        "table_surface",
    ]
    for s in summary["surfaces"]:
        assert set(s) == SURFACE_KEYS
        assert len(s["center"]) == 2 and len(s["size"]) == 2
    sink = summary["surfaces"][1]
    assert sink["center"] == pytest.approx([1.535, 0.515]) and sink["yaw"] == pytest.approx(math.pi)
    assert sink["size"] == pytest.approx([0.575, 1.6]) and sink["top_z"] == pytest.approx(0.85)
    for o in summary["objects"]:
        assert set(o) == {"name", "type", "position", "orientation", "yaw", "aabb"}
        assert len(o["position"]) == 3 and len(o["orientation"]) == 4
        assert len(o["aabb"]) == 2 and all(len(c) == 3 for c in o["aabb"])
    plate = summary["objects"][0]
    assert plate["aabb"][0] == pytest.approx([-1.23, 1.37, 0.861])
    assert plate["aabb"][1] == pytest.approx([-0.97, 1.63, 0.881])
    assert summary["robot"] == {"type": "pr2", "base": pytest.approx([0.5, 1.5, math.pi])}
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as world:
        assert scene_summary(world)["robot"] is None
        assert scene_summary(world)["objects"] == []


def test_scene_file_paths_are_relative_to_the_file(tmp_path):
    import trimesh

    (tmp_path / "models").mkdir()
    trimesh.creation.box(extents=(0.1, 0.1, 0.1)).export(tmp_path / "models" / "cube.stl")
    scene = {
        "environment": "kitchen",
        "object_types": {"cube": {"mesh": "models/cube.stl", "mass_kg": 0.3}},
        "objects": [{"name": "c", "type": "cube", "position": [-1.1, 1.5]}],
    }
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(scene))
    with load_scene(path, visual_shapes=False) as world:
        assert world.object("c").aabb_in_world.min_m[2] == pytest.approx(0.861)


def _objects(*entries):
    return {"environment": "kitchen", "objects": list(entries)}


PLATE = {"name": "p", "type": "plate", "position": [-1.1, 1.5]}


@pytest.mark.parametrize(
    ("scene", "field", "needle"),
    [
        (_objects(PLATE, PLATE, {**PLATE, "name": "q", "type": "plat"}), "objects[1].name", "p"),
        (
            _objects(PLATE, {**PLATE, "name": "q"}, {**PLATE, "name": "r", "type": "plat"}),
            "objects[2].type",
            "unknown type 'plat'; did you mean 'plate'? known: bottle, bowl",
        ),
        (_objects({"name": "p", "type": "plate"}), "objects[0].position", "missing"),
        (_objects({**PLATE, "position": [1.0]}), "objects[0].position", "2 or 3"),
        (_objects({**PLATE, "position": [1.0, "a"]}), "objects[0].position[1]", "number"),
        (_objects({**PLATE, "position": [1.0, math.nan]}), "objects[0].position[1]", "finite"),
        (_objects({**PLATE, "yaw": math.inf}), "objects[0].yaw", "finite"),
        (_objects({**PLATE, "yaw": True}), "objects[0].yaw", "number"),
        (_objects({**PLATE, "postion": [0, 0]}), "objects[0].postion", "unknown field"),
        (_objects({**PLATE, "name": 3}), "objects[0].name", "string"),
        (_objects({**PLATE, "surface": "tabel"}), "objects[0].surface", "table_surface"),
        (_objects("plate"), "objects[0]", "JSON object"),
        ({"environment": "kitchen", "objects": {}}, "objects", "list"),
        ({"environment": "kichen"}, "environment", "unknown environment 'kichen'"),
        ({"environment": 5}, "environment", "string"),
        ({"objects": []}, "environment", "missing"),
        ({"environment": "kitchen", "robots": {}}, "robots", "unknown field"),
        (
            {"environment": "kitchen", "robot": {"type": "hsr", "base": [0, 0, 0]}},
            "robot.type",
            "pr2",
        ),
        ({"environment": "kitchen", "robot": {"type": "pr2"}}, "robot.base", "missing"),
        ({"environment": "kitchen", "robot": {"base": [0, 0]}}, "robot.base", "3"),
        (
            {"environment": "kitchen", "robot": {"base": [0, 0, 0], "joint_positions": {"x": 1}}},
            "robot.joint_positions",
            "unknown joint",
        ),
        ({"environment": "kitchen", "packages": []}, "packages", "JSON object"),
        ({"environment": "kitchen", "object_types": {"t": {}}}, "object_types.t", "urdf"),
    ],
)
def test_bad_scenes_name_the_field(scene, field, needle):
    with pytest.raises(SceneFileError) as e:
        load_scene(scene, visual_shapes=False)
    assert e.value.field == field
    assert str(e.value).startswith(f"{field}: ")
    assert needle in str(e.value)


def test_bad_files(tmp_path):
    with pytest.raises(SceneFileError, match="cannot read"):
        load_scene(tmp_path / "none.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"environment": "kitchen",')
    with pytest.raises(SceneFileError) as e:
        load_scene(broken)
    assert e.value.field == "scene" and "line 1" in str(e.value)
    listed = tmp_path / "list.json"
    listed.write_text("[]")
    with pytest.raises(SceneFileError, match="JSON object"):
        load_scene(listed)
    nan = tmp_path / "nan.json"
    nan.write_text('{"environment": "kitchen", "robot": {"base": [NaN, 0, 0]}}')
    with pytest.raises(SceneFileError) as e:
        load_scene(nan)
    assert e.value.field == "robot.base[0]"


def test_environment_urdf_errors_are_scene_errors(tmp_path):
    (tmp_path / "env.urdf").write_text(
        '<robot name="e"><link name="a"><collision><geometry>'
        '<mesh filename="package://nowhere/m.stl"/></geometry></collision></link></robot>'
    )
    with pytest.raises(SceneFileError) as e:
        load_scene({"environment": "env.urdf"}, base_dir=tmp_path)
    assert e.value.field == "environment" and "nowhere" in str(e.value)


# --- overlapping objects ---------------------------------------------------------------------


def _plates(*ys: float, **extra):
    objects = [
        {"name": f"plate-{i + 1}", "type": "plate", "position": [-1.0, y]} for i, y in enumerate(ys)
    ]
    return {"environment": "kitchen", "objects": objects, **extra}


def _depth(message: str) -> float:
    return float(message.split(" by ")[1].split(" m ")[0])


def test_overlapping_objects_are_refused_naming_both_and_the_depth():
    """Two plates 5 cm apart (0.26 m wide) overlap; the depth is pybullet's penetration."""
    with pytest.raises(SceneFileError) as e:
        load_scene(_plates(1.5, 1.55), visual_shapes=False)
    message = str(e.value)
    assert e.value.field == "objects[1]"
    assert "'plate-2' overlaps 'plate-1' (objects[0])" in message
    assert _depth(message) == pytest.approx(0.02, abs=2e-3)  # out through the 2 cm height
    assert '"allow_overlaps": true' in message


def test_allow_overlaps_loads_them_as_given():
    with load_scene(_plates(1.5, 1.55, allow_overlaps=True), visual_shapes=False) as world:
        assert world.object_names == ("plate-1", "plate-2")
        assert world.contacts("plate-2").collides("object")


@pytest.mark.parametrize(
    ("gap_m", "refused"),
    [(0.0, False), (-0.001, False), (0.01, False), (-0.005, True)],
)
def test_touching_is_not_overlapping(gap_m, refused):
    """Side by side within the 2 mm tolerance is touching; 5 mm into each other is not."""
    scene = _plates(1.5, 1.5 + 0.26 + gap_m)
    if refused:
        with pytest.raises(SceneFileError) as e:
            load_scene(scene, visual_shapes=False)
        assert _depth(str(e.value)) == pytest.approx(-gap_m, abs=1.5e-3)
    else:
        load_scene(scene, visual_shapes=False).close()


def test_an_object_resting_on_another_is_not_an_overlap():
    """A cup put on a plate ([x, y, z]: plate top 0.881 m, cup frame at its centre) touches it."""
    scene = _plates(1.5)
    scene["objects"].append({"name": "cup-1", "type": "cup", "position": [-1.0, 1.5, 0.931]})
    with load_scene(scene, visual_shapes=False) as world:
        assert world.object_names == ("plate-1", "cup-1")
    scene["objects"][1]["position"] = [-1.0, 1.5]  # rests on the counter, inside the plate
    with pytest.raises(SceneFileError, match=r"'cup-1' overlaps 'plate-1'") as e:
        load_scene(scene, visual_shapes=False)
    assert e.value.field == "objects[1]"


def test_the_cli_refuses_an_overlapping_scene(tmp_path, capsys):
    from spatial_designators.cli import main

    path = tmp_path / "scene.json"
    path.write_text(json.dumps(_plates(1.5, 1.55)))
    assert main(["inspect", str(path)]) == 2
    assert "objects[1]: 'plate-2' overlaps 'plate-1'" in capsys.readouterr().err


def test_declared_types_are_read_when_declared(tmp_path):
    """A broken model is reported at its declaration, even when no object uses it."""
    (tmp_path / "t.urdf").write_text("<robot name='t'><link name='base'>")
    scene = {"environment": "kitchen", "object_types": {"t": {"urdf": "t.urdf"}}}
    with pytest.raises(SceneFileError, match=r"t\.urdf.*does not parse") as e:
        load_scene(scene, base_dir=tmp_path, visual_shapes=False)
    assert e.value.field == "object_types.t"


def test_scene_torso_height_sets_the_torso_joint_of_the_robot_spec():
    """``torso_height_m`` maps to the spec's torso joint; the world itself names no joint."""
    from spatial_designators.robot.specs import robot_spec

    scene = {"environment": "kitchen", "robot": {"base": [0.5, 1.5, 0.0], "torso_height_m": 0.2}}
    with load_scene(scene, visual_shapes=False) as world:
        assert world.robot.type == "pr2"  # the default: the first built-in type
        assert world.joint_positions()[robot_spec("pr2").torso_joint] == pytest.approx(0.2)
