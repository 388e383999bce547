"""Bad input gets a typed error whose message names the culprit, and leaves the world as it was.

The kitchen world of ``conftest.py`` (``plate-1`` on the island, ``cup-1`` behind it) is shared
by the module; the ``unchanged`` fixture compares every object pose and every pybullet body
before and after each test.
"""

from __future__ import annotations

import json
import math

import pytest
from designator_gen import ISLAND, connected_clients, world_state

from spatial_designators import DesignatorResolutionError, Pose, SpatialReasoner
from spatial_designators.cli import main
from spatial_designators.errors import (
    InvalidInputError,
    ModelLoadError,
    SceneFileError,
    SExpressionSyntaxError,
    SpatialDesignatorError,
    UnknownNameError,
)
from spatial_designators.knowledge import Knowledge
from spatial_designators.knowledge.schema import KnowledgeValueError, UnknownKnowledgeKeyError
from spatial_designators.world import World, load_scene

NAN, INF = math.nan, math.inf
RELATIONS = ("left-of", "right-of", "in-front-of", "behind", "near", "far-from")

# --- designators -----------------------------------------------------------------------------

# (description, error type, texts the message must contain)
BAD_DESCRIPTIONS = [
    # malformed text
    ("((left-of plate-1)", SExpressionSyntaxError, ["column 1", "not closed"]),
    ("((left-of plate-1)))", SExpressionSyntaxError, ["column 20", "')'"]),
    ('((left-of plate-1) (for fork-1) "oops)', SExpressionSyntaxError, ["unterminated string"]),
    ("((left-of plate-1)) ((for fork-1))", SExpressionSyntaxError, ["more than one term"]),
    ("(" * 600 + ")" * 600, SExpressionSyntaxError, ["nested deeper"]),
    ("((left-of plate-1) #)", InvalidInputError, ["property 1", "'#'"]),
    ("((near plate-1) (for fork-1) @@)", InvalidInputError, ["property 2", "'@@'"]),
    ("left-of", InvalidInputError, ["'left-of'"]),
    ("((1 2))", InvalidInputError, ["key must be a symbol", "1"]),
    ("((left-of))", InvalidInputError, ["(key value)", "left-of"]),
    # unknown keys and names, with the closest known one
    ("((lft-of plate-1) (for fork-1))", UnknownNameError, ["'lft-of'", "did you mean 'left-of'"]),
    ("((left-of plate-1) (fro fork-1))", UnknownNameError, ["'fro'", "did you mean 'for'"]),
    ("((near plate-1) (sampler prority))", UnknownNameError, ["did you mean 'priority'"]),
    (
        f"((on {ISLAND}) (context table-seting) (object-count 2) (for plate-2))",
        UnknownNameError,
        ["'table-seting'", "did you mean 'table-setting'"],
    ),
    ("((near plate-1) (for gizmo-1))", UnknownNameError, ["object type 'gizmo'"]),
    ("((near plate-1) (for thing) (type plat))", UnknownNameError, ["did you mean 'plate'"]),
    # references that do not exist
    ("((left-of plate-9) (for fork-1))", UnknownNameError, ["'plate-9'", "did you mean 'plate-1'"]),
    ("((near 42) (for fork-1))", UnknownNameError, ["'42'", "plate-1"]),
    ("((left-of plate-1) (viewpoint cup-9) (for fork-1))", UnknownNameError, ["'cup-9'"]),
    ("((left-of plate-1) (viewpoint robot) (for fork-1))", InvalidInputError, ["no robot"]),
    ("((left-of plate-1) (for (a b)))", InvalidInputError, ["(for ('a', 'b'))"]),
    # a viewer standing on the reference
    ("((left-of plate-1) (viewpoint plate-1) (for fork-1))", InvalidInputError, ["coincides"]),
    ("((left-of plate-1) (viewpoint (-1.0 1.5)) (for fork-1))", InvalidInputError, ["coincides"]),
    # unknown surfaces
    (
        "((on kitchen_isle) (for fork-1))",
        UnknownNameError,
        ["'kitchen_isle'", "did you mean 'kitchen_island_surface'"],
    ),
    ("((on 5) (for fork-1))", UnknownNameError, ["surface '5'", "table_surface"]),
    # object-count
    *[
        (
            f"((on {ISLAND}) (context table-setting) (object-count {n}) (for plate-2))",
            InvalidInputError,
            [f"(object-count {n})"],
        )
        for n in ("0", "-3", "100000000000000000000", "2.5")
    ],
    (
        f"((on {ISLAND}) (context table-setting) (object-count many) (for plate-2))",
        InvalidInputError,
        ["object-count 'many'"],
    ),
    (
        f"((on {ISLAND}) (context table-setting) (for plate-2))",
        InvalidInputError,
        ["needs (object-count N)"],
    ),
    ("((context table-setting) (object-count 2) (for plate-2))", InvalidInputError, ["(on"]),
    # numbers that are not finite (the reader turns 1e400 into inf)
    ("((pose (1e400 0 0)))", InvalidInputError, ["pose", "finite"]),
    ("((left-of plate-1) (viewpoint (-1e400 0)) (for fork-1))", InvalidInputError, ["finite"]),
    ("((pose (nan 0 0)))", InvalidInputError, ["not a pose", "'nan'"]),
    ("((pose ((0 0 0) (0 0 0 0))))", InvalidInputError, ["non-zero quaternion"]),
    ("((pose (1 2)))", InvalidInputError, ["not a pose", "(1, 2)"]),
]


@pytest.mark.parametrize(("description", "error", "texts"), BAD_DESCRIPTIONS)
def test_bad_description_is_named(reasoner, unchanged, description, error, texts):
    with pytest.raises(error) as info:
        reasoner.resolve(description)
    for text in texts:
        assert text in str(info.value)


def test_syntax_errors_carry_the_position(reasoner, unchanged):
    with pytest.raises(SExpressionSyntaxError) as info:
        reasoner.resolve("((left-of plate-1)\n (for fork-1)))")
    assert (info.value.line, info.value.column) == (2, 15)
    assert info.value.expected


def test_unknown_names_carry_the_alternatives(reasoner, unchanged):
    with pytest.raises(UnknownNameError) as info:
        reasoner.resolve("((lft-of plate-1) (for fork-1))")
    assert info.value.name == "lft-of" and "left-of" in info.value.known
    assert isinstance(info.value, KeyError) and isinstance(info.value, ValueError)


@pytest.mark.parametrize("relation", RELATIONS)
def test_relation_to_itself(reasoner, unchanged, relation):
    with pytest.raises(InvalidInputError, match=rf"\({relation} plate-1\).*'plate-1' to itself"):
        reasoner.resolve(f"(({relation} plate-1) (for plate-1))")


@pytest.mark.parametrize(
    ("properties", "texts"),
    [
        ([("pose", (NAN, 0.0, 0.0))], ["(pose", "finite"]),
        ([("pose", (0.0, 0.0, INF))], ["(pose", "finite"]),
        ([("near", "plate-1"), ("viewpoint", (NAN, 1.0)), ("for", "cup-2")], ["viewpoint"]),
        ([("on", ISLAND), ("context", "table-setting"), ("object-count", NAN)], ["object-count"]),
        ([("left-of", "plate-1"), ("for", "fork-1"), ("x", -INF)], ["(x -inf)", "finite"]),
        ([("near", "plate-1"), ("for", True)], ["booleans"]),
    ],
)
def test_non_finite_numbers_in_python_descriptions(reasoner, unchanged, properties, texts):
    with pytest.raises(InvalidInputError) as info:
        reasoner.resolve(properties)
    for text in texts:
        assert text in str(info.value)


@pytest.mark.parametrize("value", [None, 3, 2.5, b"((near plate-1))", {"near": "plate-1"}])
def test_descriptions_of_the_wrong_type(reasoner, unchanged, value):
    with pytest.raises(InvalidInputError, match="description"):
        reasoner.resolve(value)


@pytest.mark.parametrize("n", [0, -1, 1.5, True, "3", NAN])
def test_bad_solution_counts(reasoner, unchanged, n):
    with pytest.raises(InvalidInputError, match="n must be"):
        reasoner.resolve("((near plate-1) (for fork-1))", n=n)


@pytest.mark.parametrize("seed", [NAN, -1, 1.5, "a", True])
def test_bad_seeds(world, seed):
    with pytest.raises(InvalidInputError, match=r"the seed must be .*got"):
        SpatialReasoner(world, seed=seed)


@pytest.mark.parametrize(
    ("description", "functions"),
    [
        (
            f"((left-of plate-1) (right-of plate-1) (for fork-1) (on {ISLAND}))",
            ["left-of-plate-1", "right-of-plate-1", "(left-of plate-1) and (right-of plate-1)"],
        ),
        (
            "((in-front-of plate-1) (behind plate-1) (near plate-1) (for cup-2))",
            ["behind-plate-1", "in-front-of-plate-1", "(in-front-of plate-1) and (behind"],
        ),
        (
            "((near plate-1) (far-from plate-1) (for fork-1))",
            ["near-max-plate-1", "far-from", "(near plate-1) and (far-from plate-1) contradict"],
        ),
        ("((near plate-1) (on table_surface) (for fork-1))", ["on-table_surface"]),
    ],
)
def test_contradictions_are_unresolvable_with_the_functions_named(
    reasoner, unchanged, description, functions
):
    with pytest.raises(DesignatorResolutionError) as info:
        reasoner.resolve(description)
    assert info.value.candidates == 0 and info.value.rejections == {}
    for name in functions:
        assert name in str(info.value)


def test_a_surface_too_small_is_a_note(tmp_path):
    urdf = tmp_path / "stool.urdf"
    urdf.write_text(
        "<robot name='stool'><link name='base'/><link name='stool_surface'><collision>"
        "<origin xyz='0 0 0.5'/><geometry><box size='0.1 0.1 0.02'/></geometry></collision>"
        "</link><joint name='j' type='fixed'><parent link='base'/><child link='stool_surface'/>"
        "</joint></robot>"
    )
    with load_scene(
        {
            "environment": str(urdf),
            "objects": [{"name": "cup-1", "type": "cup", "position": [0, 0]}],
        }
    ) as world:
        before = world_state(world)
        reasoner = SpatialReasoner(world)
        for description in (
            "((on stool_surface) (for plate-9))",
            "((near cup-1) (for plate-9))",
            "((pose (0 0 0.6)) (on stool_surface) (for plate-9))",  # a grounding is rejected
            "((on stool_surface) (context table-setting) (object-count 2) (for plate-9))",
        ):
            with pytest.raises(DesignatorResolutionError) as info:
                reasoner.resolve(description)
            assert any(
                "'stool_surface'" in n and "too small for plate" in n for n in info.value.notes
            )
        assert world_state(world) == before


# --- scene files -----------------------------------------------------------------------------

K = {"environment": "kitchen"}
PLATE = {"name": "p", "type": "plate", "position": [0.0, 0.0]}


@pytest.mark.parametrize(
    ("scene", "field", "text"),
    [
        ({}, "environment", "missing field"),
        ({"environment": 3}, "environment", "got 3"),
        ({"environment": "kitchn"}, "environment", "'kitchn'"),
        ({**K, "extra": 1}, "extra", "unknown field"),
        ({**K, "packages": 3}, "packages", "JSON object"),
        ({**K, "packages": {"pkg": 3}}, "packages.pkg", "got 3"),
        ({**K, "objects": {"p": 1}}, "objects", "must be a list"),
        ({**K, "objects": [3]}, "objects[0]", "JSON object"),
        ({**K, "objects": [{"name": "p", "type": "plate"}]}, "objects[0].position", "missing"),
        ({**K, "objects": [{**PLATE, "name": 1}]}, "objects[0].name", "got 1"),
        ({**K, "objects": [{**PLATE, "type": "plat"}]}, "objects[0].type", "'plate'"),
        ({**K, "objects": [{**PLATE, "position": [0, "a"]}]}, "objects[0].position[1]", "'a'"),
        ({**K, "objects": [{**PLATE, "position": [0, NAN]}]}, "objects[0].position[1]", "nan"),
        ({**K, "objects": [{**PLATE, "position": [INF, 0, 1]}]}, "objects[0].position[0]", "inf"),
        ({**K, "objects": [{**PLATE, "position": [1, 2, 3, 4]}]}, "objects[0].position", "2 or 3"),
        ({**K, "objects": [{**PLATE, "yaw": NAN}]}, "objects[0].yaw", "finite"),
        ({**K, "objects": [{**PLATE, "yaw": True}]}, "objects[0].yaw", "True"),
        ({**K, "objects": [{**PLATE, "surface": "isle"}]}, "objects[0].surface", "'isle'"),
        ({**K, "objects": [{**PLATE, "colour": "red"}]}, "objects[0].colour", "unknown field"),
        ({**K, "objects": [PLATE, PLATE]}, "objects[1].name", "duplicate"),
        ({**K, "robot": 3}, "robot", "JSON object"),
        ({**K, "robot": {"base": [0, 0]}}, "robot.base", "3 numbers"),
        ({**K, "robot": {"base": [0, 0, NAN]}}, "robot.base[2]", "finite"),
        ({**K, "robot": {"type": "pr3", "base": [0, 0, 0]}}, "robot.type", "'pr3'"),
        ({**K, "robot": {"base": [0, 0, 0], "torso_height_m": INF}}, "robot.torso_height_m", "inf"),
        ({**K, "robot": {"base": [0, 0, 0], "torso_height_m": 5}}, "robot", "5.0"),
        ({**K, "object_types": 3}, "object_types", "JSON object"),
        ({**K, "object_types": {"t": {}}}, "object_types.t", "'urdf' or a 'mesh'"),
        ({**K, "object_types": {"t": {"mesh": 3}}}, "object_types.t.mesh", "got 3"),
        ({**K, "object_types": {"t": {"mesh": "none.stl"}}}, "object_types.t", "none.stl"),
        (
            {**K, "object_types": {"t": {"mesh": "m.stl", "scale": NAN}}},
            "object_types.t.scale",
            "finite",
        ),
    ],
)
def test_scene_errors_name_the_field(tmp_path, scene, field, text):
    clients = connected_clients()
    with pytest.raises(SceneFileError) as info:
        load_scene(scene, base_dir=tmp_path)
    assert info.value.field == field
    assert str(info.value).startswith(f"{field}: ") and text in str(info.value)
    assert connected_clients() == clients  # the half-built world was closed


@pytest.mark.parametrize(
    ("text", "field", "message"),
    [
        ("{", "scene", "invalid JSON"),
        ("[]", "scene", "JSON object"),
        ('{"environment": "kitchen", "objects": [{"name": "p", "type": "plate", '
         '"position": [NaN, 0]}]}', "objects[0].position[0]", "finite"),
    ],
)  # fmt: skip
def test_scene_file_errors(tmp_path, text, field, message):
    path = tmp_path / "scene.json"
    path.write_text(text)
    with pytest.raises(SceneFileError, match=message) as info:
        load_scene(path)
    assert info.value.field == field
    with pytest.raises(SceneFileError, match=r"no_such_scene\.json"):
        load_scene(tmp_path / "no_such_scene.json")


# --- URDF files ------------------------------------------------------------------------------

SURFACE_LINK = (
    "<link name='a_surface'><collision>{origin}<geometry>{geometry}</geometry></collision></link>"
)


def _urdf(tmp_path, name: str, geometry: str, origin: str = "") -> str:
    path = tmp_path / name
    body = SURFACE_LINK.format(origin=origin, geometry=geometry)
    path.write_text(f"<robot name='{path.stem}'>{body}</robot>")
    return str(path)


@pytest.mark.parametrize(
    ("name", "content", "texts"),
    [
        ("missing.urdf", None, ["missing.urdf", "No such file"]),
        ("broken.urdf", "<robot name='x'><link name='a'>", ["broken.urdf", "does not parse"]),
        ("html.urdf", "<html/>", ["html.urdf", "<html>"]),
        (
            "pkg.urdf",
            "<robot name='x'><link name='a_surface'><collision><geometry>"
            "<mesh filename='package://nopkg/m.stl'/></geometry></collision></link></robot>",
            ["package://nopkg/m.stl", "'nopkg'", "package map"],
        ),
        (
            "nomesh.urdf",
            "<robot name='x'><link name='a_surface'><collision><geometry>"
            "<mesh filename='gone.stl'/></geometry></collision></link></robot>",
            ["gone.stl", "does not exist"],
        ),
        (
            "nan.urdf",
            "<robot name='x'><link name='a_surface'><collision><origin xyz='nan 0 0'/>"
            "<geometry><box size='1 1 1'/></geometry></collision></link></robot>",
            ["'a_surface'", "origin xyz", "finite", "'nan 0 0'"],
        ),
        (
            "inf.urdf",
            "<robot name='x'><link name='a_surface'><collision>"
            "<geometry><box size='inf 1 1'/></geometry></collision></link></robot>",
            ["box size", "'inf 1 1'"],
        ),
        (
            "negative.urdf",
            "<robot name='x'><link name='a_surface'><collision>"
            "<geometry><box size='-1 1 1'/></geometry></collision></link></robot>",
            ["box size", ">= 0", "'-1 1 1'"],
        ),
        (
            "garbage.urdf",
            "<robot name='x'><link name='a_surface'><collision>"
            "<geometry><mesh filename='garbage.stl'/></geometry></collision></link></robot>",
            ["garbage.stl"],
        ),
    ],
)
def test_bad_urdf_is_a_model_load_error(world, unchanged, tmp_path, name, content, texts):
    (tmp_path / "garbage.stl").write_text("not a mesh")
    if content is not None:
        (tmp_path / name).write_text(content)
    with pytest.raises(ModelLoadError) as info:
        world.add_environment(tmp_path / name)
    for text in texts:
        assert text in str(info.value)
    with pytest.raises(SceneFileError) as scene_info:
        load_scene({"environment": name}, base_dir=tmp_path)
    assert scene_info.value.field == "environment"


def test_unresolvable_package_names_the_folder(tmp_path):
    path = _urdf(tmp_path, "env.urdf", "<mesh filename='package://kit/meshes/top.stl'/>")
    scene = {"environment": path, "packages": {"kit": "kit_folder"}}
    with pytest.raises(SceneFileError, match=r"kit_folder/meshes/top\.stl.*does not exist") as info:
        load_scene(scene, base_dir=tmp_path)
    assert info.value.field == "environment"


def test_object_type_with_a_bad_urdf_names_the_type(tmp_path):
    """A broken model is reported where it is declared, even before an object uses it."""
    (tmp_path / "t.urdf").write_text("<robot name='t'><link name='base'>")
    scene = {
        **K,
        "object_types": {"t": {"urdf": "t.urdf"}},
        "objects": [{"name": "a", "type": "t", "position": [0, 0]}],
    }
    with pytest.raises(SceneFileError, match=r"t\.urdf.*does not parse") as info:
        load_scene(scene, base_dir=tmp_path)
    assert info.value.field == "object_types.t"


def test_an_absurdly_large_surface_is_refused(tmp_path):
    """A 1 km table loads (the model limit) but its costmap would exceed the cell limit."""
    path = _urdf(tmp_path, "huge.urdf", "<box size='1000 1000 0.02'/>", "<origin xyz='0 0 0.5'/>")
    with load_scene({"environment": path}) as world:
        with pytest.raises(InvalidInputError, match=r"exceeds the limit of [\d,]+ cells"):
            SpatialReasoner(world).resolve("((on a_surface) (for fork-1))")
        assert world.object_names == ()


# --- knowledge overrides ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ({"settings": {"far_width_factor": NAN}}, "settings.far_width_factor"),
        ({"settings": {"near_gaussian_sigma_m": INF}}, "settings.near_gaussian_sigma_m"),
        ({"settings": {"costmap_origin_m": [0.0, -INF]}}, "settings.costmap_origin_m[1]"),
        ({"settings": {"costmap_resolution_m": 0.0}}, "settings.costmap_resolution_m"),
        ({"settings": {"max_consecutive_rejections": -1}}, "settings.max_consecutive_rejections"),
        ({"settings": {"relation_orientation_samples": 10**9}}, "relation_orientation_samples"),
        ({"settings": {"robot_orientation_samples": 0}}, "settings.robot_orientation_samples"),
        ({"types": {"plate": {"padding_m": NAN}}}, "types.plate.padding_m"),
        ({"types": {"plate": {"nominal_extents_m": [NAN, 1, 1]}}}, "nominal_extents_m[0]"),
        ({"types": {"plate": {"relation_threshold": INF}}}, "types.plate.relation_threshold"),
    ],
)
def test_bad_knowledge_values_name_the_field(override, field):
    with pytest.raises(KnowledgeValueError) as info:
        Knowledge.default().merged_with(override)
    assert field in info.value.field and field in str(info.value)


def test_misspelt_knowledge_keys_suggest_the_closest():
    with pytest.raises(
        UnknownKnowledgeKeyError, match=r"did you mean 'settings\.far_width_factor'"
    ):
        Knowledge.default().merged_with({"settings": {"far_widht_factor": 1.0}})
    with pytest.raises(KnowledgeValueError, match="padding_m"):
        Knowledge.default().with_type("saucer", shape="circle", padding_m=NAN)


def test_an_absurd_resolution_is_refused_before_allocating(world, unchanged):
    kb = Knowledge.default().merged_with({"settings": {"costmap_resolution_m": 1e-9}})
    reasoner = SpatialReasoner(world, knowledge=kb)
    with pytest.raises(InvalidInputError, match="cells at 1e-09 m exceeds the limit"):
        reasoner.resolve("((left-of plate-1) (near plate-1) (for fork-1))")


# --- the world API ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "error", "text"),
    [
        (lambda w: w.add_object("x", "plate", (NAN, 0.0)), InvalidInputError, "x must be finite"),
        (lambda w: w.add_object("x", "plate", (0, 0, INF)), InvalidInputError, "finite"),
        (lambda w: w.add_object("x", "plate", (0, 0), yaw_rad=NAN), InvalidInputError, "yaw"),
        (lambda w: w.add_object("x", "plat", (0, 0)), UnknownNameError, "did you mean 'plate'"),
        (lambda w: w.add_object("plate-1", "plate", (0, 0)), SpatialDesignatorError, "plate-1"),
        (lambda w: w.add_object("x", "plate", (0, 0), surface="isle"), UnknownNameError, "isle"),
        (lambda w: w.add_object("x", "plate", None), InvalidInputError, "None"),
        (lambda w: w.move_object("plate-1", (0.0, NAN)), InvalidInputError, "y must be finite"),
        (lambda w: w.move_object("plate-9", (0.0, 0.0)), UnknownNameError, "'plate-9'"),
        (lambda w: w.remove_object("plate-9"), UnknownNameError, "'plate-9'"),
        (lambda w: w.contacts("plate-1", (1.0, 2.0, 3.0)), InvalidInputError, "Pose"),
        (lambda w: w.add_robot(base=(0.0, 0.0, NAN)), InvalidInputError, "yaw must be finite"),
        (
            lambda w: w.add_robot("pr2", joint_positions={"torso_lift_joint": 9.0}),
            InvalidInputError,
            "torso_lift_joint",
        ),
        (lambda w: w.add_environment("kitchen"), SpatialDesignatorError, "'kitchen'"),
        (lambda w: w.surface("table_surfce"), UnknownNameError, "did you mean .table_surface"),
    ],
)
def test_world_calls_fail_without_changes(world, unchanged, call, error, text):
    with pytest.raises(error, match=text):
        call(world)
    assert world.robot is None


@pytest.mark.parametrize(
    ("position", "orientation"),
    [((NAN, 0, 0), (0, 0, 0, 1)), ((0, 0, 0), (0, 0, INF, 1)), ((1e308 * 10, 0, 0), None)],
)
def test_poses_are_finite(position, orientation):
    with pytest.raises(InvalidInputError, match="finite"):
        Pose(position) if orientation is None else Pose(position, orientation)


def test_describe_of_itself_and_of_unknown_objects(world, unchanged):
    from spatial_designators import describe

    with pytest.raises(InvalidInputError, match="'plate-1' cannot be related to itself"):
        describe(world, "plate-1", "plate-1")
    with pytest.raises(UnknownNameError, match="'plate-9'"):
        describe(world, "plate-9", "plate-1")


def test_a_closed_world_says_so():
    world = World()
    world.close()
    world.close()  # idempotent
    with pytest.raises(SpatialDesignatorError, match="closed"):
        world.add_object("x", "plate", (0.0, 0.0))


# --- the command line ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "code", "text"),
    [
        (["resolve", "kitchen", "((lft-of plate-1))"], 2, "did you mean 'left-of'"),
        (["resolve", "kitchen", "((near plate-1)"], 2, "not closed"),
        (["resolve", "no_such_scene.json", "((near plate-1))"], 2, "no_such_scene.json"),
        (["resolve", "kitchen", f"((on {ISLAND}) (near {ISLAND}))"], 2, "reference object"),
        (["resolve", "kitchen", "((pose (1 2)))"], 2, "not a pose"),
        (["resolve", "kitchen", "((for fork-1))"], 3, "no generator produced a candidate"),
        (["costmap", "kitchen", "((for fork-1))", "--out", "x.png"], 3, "no costmap rule"),
    ],
)
def test_cli_exit_codes(capsys, argv, code, text):
    assert main(argv) == code
    captured = capsys.readouterr()
    assert text in captured.err and captured.out == ""


def test_cli_reads_nan_in_a_scene_file(tmp_path, capsys):
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({**K, "objects": [{**PLATE, "yaw": "NaN"}]}))
    assert main(["inspect", str(scene)]) == 2
    assert "objects[0].yaw" in capsys.readouterr().err


def test_errors_leave_the_reasoner_usable(world, reasoner, unchanged):
    """After all the errors above, the shared reasoner answers like a fresh one."""
    fork = f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))"  # priority sampled
    for bad in ("((lft-of plate-1))", "((near plate-1) (far-from plate-1) (for fork-1))"):
        with pytest.raises(SpatialDesignatorError):
            reasoner.resolve(bad)
    fresh = SpatialReasoner(world, seed=0).resolve(fork, n=3).solutions
    assert reasoner.resolve(fork, n=3).solutions == fresh
