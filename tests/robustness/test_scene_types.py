"""Types declared in a scene's ``object_types`` are usable in every designator.

They used to be known to the world only: the knowledge base, which every relation rule asks
for sizes and paddings, answered "unknown object type 'ycb_mug'". ``knowledge_for_world``
derives an entry per world type from its geometry; the reasoner (and so the CLI) uses it.
"""

from __future__ import annotations

import json
import math

import pytest

from spatial_designators import SpatialReasoner, describe
from spatial_designators.cli import main
from spatial_designators.knowledge import Knowledge, knowledge_for_world
from spatial_designators.knowledge.world_types import footprint_area_m2, is_round_footprint
from spatial_designators.world import World, load_scene

ISLAND = "kitchen_island_surface"
ISLAND_TOP_M = 0.861


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    """A round jar (cylinder mesh, d 0.12 m), a long slab (box mesh) and a URDF block."""
    import trimesh

    folder = tmp_path_factory.mktemp("models")
    jar = trimesh.creation.cylinder(radius=0.06, height=0.08, sections=48)
    jar.apply_translation((0.03, -0.02, 0.04))  # frame off centre, bottom at z = 0, like YCB
    jar.export(folder / "jar.stl")
    trimesh.creation.box(extents=(0.3, 0.1, 0.05)).export(folder / "slab.stl")
    (folder / "block.urdf").write_text(
        '<robot name="block"><link name="base"><collision><geometry>'
        '<box size="0.1 0.1 0.1"/></geometry></collision></link></robot>'
    )
    return folder


@pytest.fixture(scope="module")
def scene_file(models):
    scene = {
        "environment": "kitchen",
        "object_types": {
            "jar": {"mesh": str(models / "jar.stl")},
            "slab": {"mesh": str(models / "slab.stl"), "mass_kg": 0.5},
            "block": {"urdf": str(models / "block.urdf")},
        },
        "objects": [
            {"name": "jar-1", "type": "jar", "position": [-1.0, 1.5]},
            {"name": "slab-1", "type": "slab", "position": [-1.0, 2.2]},
        ],
    }
    path = models / "scene.json"
    path.write_text(json.dumps(scene))
    return path


@pytest.fixture(scope="module")
def world(scene_file):
    with load_scene(scene_file, visual_shapes=False) as w:
        yield w


def test_round_footprints():
    """A disc's hull fills pi/4 of its square; a square fills all of it."""
    angles = [2 * math.pi * k / 64 for k in range(64)]
    disc = [(math.cos(a), math.sin(a), 0.0) for a in angles]
    square = [(x, y, 0.0) for x in (-1, 1) for y in (-1, 1)]
    assert footprint_area_m2([p[:2] for p in disc]) == pytest.approx(math.pi, rel=0.01)
    assert footprint_area_m2([p[:2] for p in square]) == pytest.approx(4.0)
    import numpy as np

    assert is_round_footprint(np.array(disc)) and not is_round_footprint(np.array(square))
    assert not is_round_footprint(np.array([(2 * x, y, z) for x, y, z in disc]))  # an ellipse


def test_world_types_get_entries_derived_from_their_geometry(world):
    kb = Knowledge.default()
    derived = knowledge_for_world(kb, world)
    default = kb.object_type("default", allow_default=True)
    jar, slab, block = (derived.object_type(n) for n in ("jar", "slab", "block"))
    assert jar.shape == "circle" and jar.rotationally_symmetric
    assert jar.nominal_extents_m == pytest.approx((0.12, 0.12, 0.08), abs=1e-3)
    assert slab.shape == "rectangle" and not slab.rotationally_symmetric
    assert slab.nominal_extents_m == pytest.approx((0.3, 0.1, 0.05))
    assert block.shape == "rectangle" and block.nominal_extents_m == pytest.approx((0.1,) * 3)
    for info in (jar, slab, block):
        assert info.padding_m == default.padding_m
        assert info.relation_threshold == default.relation_threshold
        assert not info.from_default
    assert derived.object_type("plate") == kb.object_type("plate")  # built-ins untouched
    with pytest.raises(KeyError):
        kb.object_type("jar")  # the input knowledge is not changed


def test_knowledge_entries_win_over_derived_ones(world):
    kb = Knowledge.default().with_type("jar", shape="oval", padding_m=0.03)
    info = knowledge_for_world(kb, world).object_type("jar")
    assert info.shape == "oval" and info.padding_m == 0.03


def test_nothing_to_add_returns_the_knowledge_itself():
    kb = Knowledge.default()
    with World(visual_shapes=False) as empty:
        assert knowledge_for_world(kb, empty) is kb


def test_names_that_cannot_be_knowledge_entries_are_skipped(models):
    with World(visual_shapes=False) as w:
        w.object_types.register_mesh("024_bowl", models / "jar.stl")
        w.object_types.register_mesh("jar", models / "jar.stl")
        derived = knowledge_for_world(Knowledge.default(), w)
    assert "jar" in derived.types and "024_bowl" not in derived.types


def test_a_reasoner_with_the_derived_knowledge_places_declared_types(world):
    kb = knowledge_for_world(Knowledge.default(), world)
    reasoner = SpatialReasoner(world, knowledge=kb, seed=0)
    on = reasoner.resolve(f"((on {ISLAND}) (for jar-2) (type jar))").solutions[0]
    assert on.support == ISLAND
    lowest = world.object_types.shape("jar").points_in_object[:, 2].min()
    assert on.pose_in_world.z + lowest == pytest.approx(ISLAND_TOP_M, abs=1e-3)
    near = reasoner.resolve("((near jar-1) (for slab-2))").solutions[0]
    world.add_object("slab-2", "slab", near.pose_in_world)
    try:
        assert "near" in describe(world, "slab-2", "jar-1", knowledge=kb)
        assert not world.contacts("slab-2").collides("object")
    finally:
        world.remove_object("slab-2")


def _resolve_json(capsys, scene, designator):
    code = main(["resolve", str(scene), designator, "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    return json.loads(captured.out)


def test_cli_resolves_on_for_a_declared_type(scene_file, world, capsys):
    out = _resolve_json(capsys, scene_file, f"((on {ISLAND}) (for jar-2) (type jar))")
    solution = out["solutions"][0]
    assert solution["support"] == ISLAND
    lowest = world.object_types.shape("jar").points_in_object[:, 2].min()
    assert solution["position"][2] + lowest == pytest.approx(ISLAND_TOP_M, abs=1e-3)


@pytest.mark.parametrize(
    ("designator", "reference", "placed"),
    [
        ("((near jar-1) (for slab-2))", "jar-1", "slab"),
        ("((near slab-1) (for jar-2))", "slab-1", "jar"),
        (f"((right-of slab-1) (near slab-1) (for block-1) (on {ISLAND}))", "slab-1", "block"),
    ],
)
def test_cli_relations_to_and_for_declared_types(
    scene_file, world, capsys, designator, reference, placed
):
    out = _resolve_json(capsys, scene_file, designator)
    position = out["solutions"][0]["position"]
    kb = knowledge_for_world(Knowledge.default(), world)
    world.add_object("probe-1", placed, position)
    try:
        assert "near" in describe(world, "probe-1", reference, knowledge=kb)
    finally:
        world.remove_object("probe-1")


@pytest.mark.shared
def test_cli_places_ycb_meshes(shared_testdata, tmp_path, capsys):
    """The issue's case: YCB scans declared in a scene, used in CLI designators."""
    ycb = shared_testdata / "ycb_tableware"
    scene = tmp_path / "ycb.json"
    scene.write_text(
        json.dumps(
            {
                "environment": "kitchen",
                "object_types": {
                    "ycb_mug": {"mesh": str(ycb / "025_mug.stl")},
                    "ycb_plate": {"mesh": str(ycb / "029_plate.stl")},
                },
                "objects": [{"name": "ycb_plate-1", "type": "ycb_plate", "position": [-1.0, 1.5]}],
            }
        )
    )
    on = _resolve_json(capsys, scene, f"((on {ISLAND}) (for ycb_mug-1) (type ycb_mug))")
    assert on["solutions"][0]["support"] == ISLAND
    assert on["solutions"][0]["position"][2] == pytest.approx(ISLAND_TOP_M, abs=5e-3)
    near = _resolve_json(capsys, scene, "((near ycb_plate-1) (for ycb_mug-1))")
    with load_scene(scene, visual_shapes=False) as w:
        kb = knowledge_for_world(Knowledge.default(), w)
        w.add_object("ycb_mug-1", "ycb_mug", near["solutions"][0]["position"])
        assert "near" in describe(w, "ycb_mug-1", "ycb_plate-1", knowledge=kb)
        assert not w.contacts("ycb_mug-1").collides("object")
