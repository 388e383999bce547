"""Hostile and broken model and scene files end in a typed error naming the culprit.

URDF kinematic trees (two parents, cycles, duplicate names), hostile numbers in URDFs and
meshes, and scene files in the wrong encoding, nested absurdly deep, with huge numbers or
duplicate keys: each is a :class:`ModelLoadError` or :class:`SceneFileError` (exit 2 on the
command line), never a segfault, a hang or a traceback, and nothing reaches pybullet first.
"""

from __future__ import annotations

import json
import math

import pybullet
import pytest

from spatial_designators.cli import main
from spatial_designators.errors import (
    InvalidInputError,
    ModelLoadError,
    SceneFileError,
    SpatialDesignatorError,
)
from spatial_designators.world import World, load_scene, read_urdf
from spatial_designators.world.object_types import ObjectType

BOX = '<collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>'
PLATE = {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}


def _urdf(tmp_path, body: str, name: str = "env.urdf"):
    path = tmp_path / name
    path.write_text(f'<?xml version="1.0"?>\n<robot name="env">\n{body}\n</robot>\n')
    return path


def _link(name: str, inner: str = BOX) -> str:
    return f'<link name="{name}">{inner}</link>'


def _joint(name: str, parent: str, child: str, extra: str = "") -> str:
    return (
        f'<joint name="{name}" type="fixed"><parent link="{parent}"/>'
        f'<child link="{child}"/>{extra}</joint>'
    )


@pytest.fixture
def no_pybullet_load(monkeypatch):
    """Fail the test if any URDF reaches pybullet.loadURDF."""

    def refuse(*args, **kwargs):
        raise AssertionError(f"pybullet.loadURDF was called with {args[:1]}")

    monkeypatch.setattr(pybullet, "loadURDF", refuse)


# --- kinematic trees -------------------------------------------------------------------------

TREES = {
    "two parents": (
        _link("root")
        + _link("a")
        + _link("b")
        + _link("c")
        + _joint("j1", "root", "a")
        + _joint("j2", "root", "b")
        + _joint("j3", "a", "c")
        + _joint("j4", "b", "c"),
        "link 'c' has two parent joints, 'j3' and 'j4'",
    ),
    "a cycle beside the root": (
        _link("root") + _link("a") + _link("b") + _joint("j1", "a", "b") + _joint("j2", "b", "a"),
        "the joints form a cycle: link 'a' -> 'b' -> 'a' (joints 'j1', 'j2')",
    ),
    "a cycle under the root": (
        _link("root")
        + _link("a")
        + _link("b")
        + _joint("j0", "root", "a")
        + _joint("j1", "a", "b")
        + _joint("j2", "b", "a"),
        "link 'a' has two parent joints, 'j0' and 'j2'",
    ),
    "a cycle and no root": (
        _link("a") + _link("b") + _joint("j1", "a", "b") + _joint("j2", "b", "a"),
        "cycle: link 'a' -> 'b' -> 'a' (joints 'j1', 'j2'); there is no root link",
    ),
    "a link its own child": (
        _link("root") + _link("a") + _joint("j0", "root", "a") + _joint("j1", "a", "a"),
        "joint 'j1' makes link 'a' its own child",
    ),
    "a duplicate link name": (
        _link("root") + _link("a") + _link("a") + _joint("j0", "root", "a"),
        "link name 'a' is used twice",
    ),
    "a duplicate joint name": (
        _link("root")
        + _link("a")
        + _link("b")
        + _joint("j", "root", "a")
        + _joint("j", "root", "b"),
        "joint name 'j' is used twice",
    ),
    "an unknown link": (_link("root") + _joint("j", "root", "ghost"), "unknown link 'ghost'"),
    "a nameless link": (_link("root") + "<link/>", "a <link> has no name"),
    "two roots": (_link("a") + _link("b"), "expected one root link, found ['a', 'b']"),
}


@pytest.mark.parametrize("case", TREES, ids=list(TREES))
def test_broken_kinematic_trees_are_refused_naming_the_link(tmp_path, case, no_pybullet_load):
    """read_urdf refuses every non-tree (it used to loop forever on cycles)."""
    body, needle = TREES[case]
    path = _urdf(tmp_path, body)
    with pytest.raises(ModelLoadError) as e:
        read_urdf(path)
    assert needle in str(e.value) and "env.urdf" in str(e.value)
    with World(visual_shapes=False) as world, pytest.raises(ModelLoadError):
        world.add_environment(path)  # refused before pybullet sees it (it segfaults)
    with World(visual_shapes=False) as world, pytest.raises(ModelLoadError):
        world.object_types.register_urdf("thing", path)
        world.add_object("thing-1", "thing", (0.0, 0.0))


def test_cli_exits_2_on_a_link_with_two_parents(tmp_path, capsys, no_pybullet_load):
    """The URDF that made pybullet segfault (exit 139) is exit 2 with the link named."""
    _urdf(tmp_path, TREES["two parents"][0])
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"environment": "env.urdf"}))
    assert main(["inspect", str(scene)]) == 2
    err = capsys.readouterr().err
    assert "environment:" in err and "link 'c' has two parent joints" in err


def test_object_type_urdf_with_a_cycle_is_refused_at_its_declaration(tmp_path):
    _urdf(tmp_path, TREES["a cycle beside the root"][0], "thing.urdf")
    scene = {"environment": "kitchen", "object_types": {"thing": {"urdf": "thing.urdf"}}}
    with pytest.raises(SceneFileError) as e:
        load_scene(scene, base_dir=tmp_path, visual_shapes=False)
    assert e.value.field == "object_types.thing" and "cycle" in str(e.value)


# --- hostile numbers in URDFs ----------------------------------------------------------------

INERTIA = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
REVOLUTE = (
    '<joint name="hinge" type="revolute"><parent link="root"/><child link="door"/>{}'
    '<limit lower="0" upper="1" effort="1" velocity="1"/></joint>'
)
NUMBERS = {
    "nan box": (_link("root", BOX.replace("0.2 0.2 0.2", "nan 1 1")), "box size"),
    "inf box": (_link("root", BOX.replace("0.2 0.2 0.2", "1 inf 1")), "box size"),
    "huge box": (_link("root", BOX.replace("0.2 0.2 0.2", "1e300 1 1")), "box size"),
    "huge cylinder": (
        _link(
            "root",
            '<collision><geometry><cylinder radius="1e300" length="1"/></geometry></collision>',
        ),
        "cylinder radius",
    ),
    "huge origin": (
        _link("root", BOX.replace("<geometry>", '<origin xyz="1e300 0 0"/><geometry>')),
        "origin xyz",
    ),
    "nan rpy": (
        _link("root", BOX.replace("<geometry>", '<origin rpy="0 nan 0"/><geometry>')),
        "origin rpy",
    ),
    "nan visual": (
        _link("root", BOX + '<visual><geometry><box size="nan 1 1"/></geometry></visual>'),
        "box size",
    ),
    "huge mesh scale": (
        _link(
            "root",
            '<visual><geometry><mesh filename="m.stl" scale="1e300 1 1"/></geometry></visual>',
        ),
        "mesh scale",
    ),
    "nan mass": (
        _link("root", BOX + f'<inertial><mass value="nan"/>{INERTIA}</inertial>'),
        "<mass> value",
    ),
    "negative mass": (
        _link("root", BOX + f'<inertial><mass value="-1"/>{INERTIA}</inertial>'),
        "mass: must be >= 0 kg",
    ),
    "nan inertia": (
        _link(
            "root", BOX + f'<inertial><mass value="1"/>{INERTIA.replace("1", "nan", 1)}</inertial>'
        ),
        "<inertia> ixx",
    ),
    "zero axis": (
        _link("root") + _link("door") + REVOLUTE.format('<axis xyz="0 0 0"/>'),
        "joint 'hinge' axis xyz: must not be zero",
    ),
    "nan axis": (
        _link("root") + _link("door") + REVOLUTE.format('<axis xyz="nan 0 1"/>'),
        "joint 'hinge' axis xyz",
    ),
    "nan joint origin": (
        _link("root") + _link("door") + REVOLUTE.format('<origin xyz="0 nan 0"/>'),
        "joint 'hinge' origin xyz",
    ),
    "nan limit": (
        _link("root") + _link("door") + REVOLUTE.format("").replace('upper="1"', 'upper="nan"'),
        "joint 'hinge' <limit> upper",
    ),
}


@pytest.mark.parametrize("case", NUMBERS, ids=list(NUMBERS))
def test_hostile_numbers_in_a_urdf_are_refused(tmp_path, case, no_pybullet_load):
    """NaN, infinity, kilometre-plus sizes and zero joint axes never reach pybullet."""
    (tmp_path / "m.stl").write_text("solid m\nendsolid m\n")
    body, needle = NUMBERS[case]
    path = _urdf(tmp_path, body)
    with pytest.raises(ModelLoadError) as e:
        read_urdf(path)
    assert needle in str(e.value) and "env.urdf" in str(e.value)


def test_non_utf8_urdf_is_a_model_load_error(tmp_path):
    path = tmp_path / "latin.urdf"
    path.write_bytes(
        '<robot name="caf\u00e9"><link name="a"/></robot>'.encode("latin-1")  # é = 0xe9
    )
    with pytest.raises(ModelLoadError, match=r"not UTF-8 text \(byte 0xe9 on line 1\)"):
        read_urdf(path)


def test_mesh_with_non_finite_or_huge_vertices_is_refused(tmp_path):
    """A mesh type whose vertices are NaN or kilometres away is refused when first read."""
    for name, value in (("nan", "nan"), ("far", "1e9")):
        path = tmp_path / f"{name}.obj"
        path.write_text(
            f"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 {value}\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"
        )
        with World(visual_shapes=False) as world:
            world.object_types.register_mesh(name, path)
            with pytest.raises(ModelLoadError, match=name):
                world.object_types.shape(name)


@pytest.mark.parametrize("scale", [0.0, math.nan, 1e300, 10**400])
def test_mesh_scale_must_be_finite_non_zero_and_bounded(tmp_path, scale):
    with pytest.raises(InvalidInputError, match="scale"):
        ObjectType("t", mesh_path=tmp_path / "m.stl", mesh_scale=(scale, 1.0, 1.0))
    with World(visual_shapes=False) as world, pytest.raises(InvalidInputError):
        world.object_types.register_mesh("t", tmp_path / "m.stl", scale=scale)


# --- scene files: encodings ------------------------------------------------------------------

SCENE = {"environment": "kitchen", "description": "caf\u00e9", "objects": [PLATE]}


def _write(tmp_path, data: bytes | str, name: str = "scene.json"):
    path = tmp_path / name
    if isinstance(data, str):
        path.write_text(data, encoding="utf-8")
    else:
        path.write_bytes(data)
    return path


@pytest.mark.parametrize("encoding", ["utf-8", "utf-8-sig", "utf-16", "utf-32"])
def test_utf8_and_byte_order_marked_unicode_scenes_load(tmp_path, encoding):
    """UTF-8 (BOM optional) and UTF-16 / UTF-32 with a byte-order mark are accepted."""
    path = _write(tmp_path, json.dumps(SCENE, ensure_ascii=False).encode(encoding))
    with load_scene(path, visual_shapes=False) as world:
        assert world.object_names == ("plate-1",)


@pytest.mark.parametrize(
    ("encoding", "needle"),
    [
        ("latin-1", "is not UTF-8 text (byte 0xe9 on line 1); save it as UTF-8"),
        ("cp1252", "is not UTF-8 text (byte 0xe9 on line 1)"),
        ("utf-16-le", "NUL bytes (UTF-16 without a byte-order mark?)"),
        ("utf-16-be", "NUL bytes (UTF-16 without a byte-order mark?)"),
    ],
)
def test_other_encodings_are_refused_with_advice(tmp_path, capsys, encoding, needle):
    path = _write(tmp_path, json.dumps(SCENE, ensure_ascii=False).encode(encoding))
    with pytest.raises(SceneFileError) as e:
        load_scene(path, visual_shapes=False)
    assert e.value.field == "scene" and needle in str(e.value)
    assert main(["inspect", str(path)]) == 2
    assert needle in capsys.readouterr().err


def test_ascii_utf16_without_a_mark_is_refused(tmp_path):
    """Pure-ASCII UTF-16 decodes as (NUL-riddled) UTF-8: the NULs give it away."""
    path = _write(tmp_path, json.dumps({"environment": "kitchen"}).encode("utf-16-le"))
    with pytest.raises(SceneFileError, match="UTF-16 without a byte-order mark"):
        load_scene(path, visual_shapes=False)


# --- scene files: structure and numbers ------------------------------------------------------


def _scene_text(objects: str = "[]", extra: str = "") -> str:
    return '{"environment": "kitchen", "objects": ' + objects + extra + "}"


HOSTILE_SCENES = {
    "nested 100000 deep": (
        '{"environment": "kitchen", "description": ' + "[" * 100_000 + "]" * 100_000 + "}",
        "scene",
        "nested deeper than 20 levels (line 1)",
    ),
    "nested objects 100000 deep": (
        '{"environment": "kitchen", "x": ' + '{"a": ' * 100_000 + "1" + "}" * 100_001,
        "scene",
        "nested deeper than 20 levels",
    ),
    "a 5000-digit integer": (
        '{"environment": "kitchen", "description": ' + "7" * 5000 + "}",
        "description",
        "must be a string, got a number of 5000 characters",
    ),
    "a 5000-digit yaw": (
        _scene_text(
            '[{"name": "p", "type": "plate", "position": [0, 0], "yaw": ' + "9" * 5000 + "}]"
        ),
        "objects[0].yaw",
        "a number of 5000 characters",
    ),
    "a 401-digit position": (
        _scene_text('[{"name": "p", "type": "plate", "position": [' + "1" * 401 + ", 1.5]}]"),
        "objects[0].position[0]",
        "must be within [-1000, 1000], got a number of 401 characters",
    ),
    "a 30-digit position": (
        _scene_text('[{"name": "p", "type": "plate", "position": [' + "1" * 30 + ", 1.5]}]"),
        "objects[0].position[0]",
        "must be within [-1000, 1000], got an integer of about 30 digits",
    ),
    "a huge float position": (
        _scene_text('[{"name": "p", "type": "plate", "position": [-1.0, 1e300]}]'),
        "objects[0].position[1]",
        "must be within [-1000, 1000], got 1e+300",
    ),
    "an overflowing float": (
        _scene_text('[{"name": "p", "type": "plate", "position": [-1.0, 1e999]}]'),
        "objects[0].position[1]",
        "must be finite, got inf",
    ),
    "Infinity yaw": (
        _scene_text('[{"name": "p", "type": "plate", "position": [0, 0], "yaw": -Infinity}]'),
        "objects[0].yaw",
        "must be finite",
    ),
    "a yaw of 1e300": (
        _scene_text('[{"name": "p", "type": "plate", "position": [0, 0], "yaw": 1e300}]'),
        "objects[0].yaw",
        "must be within [-1000, 1000]",
    ),
    "a robot yaw of 1e4": (
        '{"environment": "kitchen", "robot": {"base": [0, 0, 1e4]}}',
        "robot.base[2]",
        "must be within [-1000, 1000]",
    ),
    "a huge robot base": (
        '{"environment": "kitchen", "robot": {"base": [1e308, 0, 0]}}',
        "robot.base[0]",
        "must be within [-1000, 1000], got 1e+308",
    ),
    "a huge robot yaw": (
        '{"environment": "kitchen", "robot": {"base": [0, 0, 1e308]}}',
        "robot.base[2]",
        "must be within [-1000, 1000], got 1e+308",
    ),
    "a huge joint position": (
        '{"environment": "kitchen", "robot": {"base": [0, 0, 0], '
        '"joint_positions": {"r_forearm_roll_joint": 1e300}}}',
        "robot.joint_positions.r_forearm_roll_joint",
        "must be within [-1000, 1000]",
    ),
    "objects given twice": (
        _scene_text('[{"name": "p", "type": "plate", "position": [-1.0, 1.5]}]', ', "objects": []'),
        "objects",
        "given twice",
    ),
    "a duplicate key in an object": (
        _scene_text('[{"name": "p", "type": "plate", "position": [-1.0, 1.5], "name": "q"}]'),
        "objects[0].name",
        "given twice",
    ),
    "a duplicate key deep down": (
        '{"environment": "kitchen", "robot": {"base": [0, 0, 0], '
        '"joint_positions": {"torso_lift_joint": 0.1, "torso_lift_joint": 0.2}}}',
        "robot.joint_positions.torso_lift_joint",
        "given twice",
    ),
    "allow_overlaps not a boolean": (
        _scene_text("[]", ', "allow_overlaps": "yes"'),
        "allow_overlaps",
        "must be true or false",
    ),
    "a type name with a space": (
        '{"environment": "kitchen", "object_types": {"my mug": {"mesh": "m.stl"}}}',
        "object_types.my mug",
        "type names must start with a letter",
    ),
}


@pytest.mark.parametrize("case", HOSTILE_SCENES, ids=list(HOSTILE_SCENES))
def test_hostile_scene_files_are_exit_2_naming_the_field(tmp_path, capsys, case):
    text, field, needle = HOSTILE_SCENES[case]
    path = _write(tmp_path, text)
    with pytest.raises(SceneFileError) as e:
        load_scene(path, visual_shapes=False)
    assert e.value.field == field, str(e.value)
    assert str(e.value).startswith(f"{field}: ") and needle in str(e.value)
    assert main(["inspect", str(path)]) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err and len(err) < 2000


@pytest.mark.parametrize(
    ("position", "field"),
    [
        ([10**400, 1.5], "objects[0].position[0]"),
        ([-1.0, 1.5, -(10**30)], "objects[0].position[2]"),
    ],
)
def test_huge_python_integers_in_a_scene_dict_are_refused(position, field):
    """The dict path has no JSON hooks: a 401-digit int used to raise OverflowError."""
    scene = {"environment": "kitchen", "objects": [{**PLATE, "position": position}]}
    with pytest.raises(SceneFileError) as e:
        load_scene(scene, visual_shapes=False)
    assert e.value.field == field and "must be within [-1000, 1000]" in str(e.value)


def test_every_refusal_is_a_spatial_designator_error(tmp_path):
    """One except clause catches every hostile file (the CLI maps it to exit 2)."""
    for text, _, _ in HOSTILE_SCENES.values():
        with pytest.raises(SpatialDesignatorError):
            load_scene(_write(tmp_path, text), visual_shapes=False)
