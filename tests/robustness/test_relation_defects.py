"""Issue 11, relations: references off the map, unknown references, one-valued keys, footprints.

The rotated-table scene (``tests/data/issue11/rotated_table.urdf``): a 1.2 x 0.8 m table top
``table_surface`` turned 30 degrees, centred at (0.5, 0.3) m, with plate-1 at table-local
(-0.05, -0.05) m. Every solution is re-checked here with this file's own geometry (table
frame, the plate's 0.13 m radius, the thesis's far-from radii).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.cli import main
from spatial_designators.costmaps import OutsideCostmapError
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.relations.properties import ConflictingValuesError
from spatial_designators.world import load_scene

DATA = Path(__file__).resolve().parent.parent / "data" / "issue11"
TABLE_XY = (0.5, 0.3)
TABLE_YAW = math.pi / 6
TABLE_HALF = (0.6, 0.4)
PLATE_RADIUS = 0.13
PLATE_1_LOCAL = (-0.05, -0.05)


def to_world(x: float, y: float) -> list[float]:
    c, s = math.cos(TABLE_YAW), math.sin(TABLE_YAW)
    return [TABLE_XY[0] + c * x - s * y, TABLE_XY[1] + s * x + c * y]


def to_table(x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(TABLE_YAW), math.sin(TABLE_YAW)
    dx, dy = x - TABLE_XY[0], y - TABLE_XY[1]
    return (c * dx + s * dy, -s * dx + c * dy)


def table_scene(*objects: dict) -> dict:
    return {"environment": str(DATA / "rotated_table.urdf"), "objects": list(objects)}


@pytest.fixture(scope="module")
def table_world():
    plate = {"name": "plate-1", "type": "plate", "position": to_world(*PLATE_1_LOCAL)}
    with load_scene(table_scene(plate), visual_shapes=False) as w:
        yield w


@pytest.fixture(scope="module")
def kitchen():
    scene = {
        "environment": "kitchen",
        "objects": [
            {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
            {"name": "far-plate", "type": "plate", "position": [50.0, 1.5, 0.0]},
        ],
    }
    with load_scene(scene, visual_shapes=False) as w:
        yield w


# --- the true footprint ----------------------------------------------------------------------


def test_the_scene_is_the_rotated_table(table_world):
    surface = table_world.surface("table_surface")
    assert surface.size_xy_m == pytest.approx((1.2, 0.8))
    assert surface.yaw_rad == pytest.approx(TABLE_YAW)
    assert surface.center_xy_in_world == pytest.approx(TABLE_XY)


def test_far_from_right_of_a_plate_fits_a_plate_by_its_radius(table_world):
    """Found: the old half-diagonal shrink (0.184 m) left no pose on this table."""
    reasoner = SpatialReasoner(table_world, seed=0)
    result = reasoner.resolve("((right-of plate-1) (far-from plate-1) (for plate-2))", n=3)
    assert result.solutions
    p1 = to_table(*table_world.object("plate-1").box_in_world.center.position[:2])
    assert p1 == pytest.approx(PLATE_1_LOCAL, abs=1e-6)
    s, pad = 2 * PLATE_RADIUS, 0.005  # plate size and padding (knowledge base)
    r_min = 0.5 * s + pad + 3 * pad + 1.5 * s  # equal sizes: room for a third plate
    r_max = r_min + s * 0.5 * 0.5
    half_diagonal = 0.5 * math.hypot(s, s)
    beyond_old_bound = False
    for placement in result.solutions:
        pose = placement.pose_in_world
        x, y = to_table(pose.x, pose.y)
        # the whole disc is on the table top
        assert abs(x) + PLATE_RADIUS <= TABLE_HALF[0] + 1e-9
        assert abs(y) + PLATE_RADIUS <= TABLE_HALF[1] + 1e-9
        assert placement.support == "table_surface"
        assert pose.z == pytest.approx(0.75 + 0.01, abs=1e-3)  # resting on the 0.75 m top
        # far from plate-1
        d = math.hypot(x - p1[0], y - p1[1])
        assert r_min - 0.01 <= d <= r_max + 0.01
        # right of it: plate-1 is nearest the table's right (-y) long edge; a viewer there
        # faces +y, so right is +x in the table frame
        assert x - p1[0] > abs(y - p1[1])
        beyond_old_bound |= abs(x) > TABLE_HALF[0] - half_diagonal
        beyond_old_bound |= abs(y) > TABLE_HALF[1] - half_diagonal
    assert beyond_old_bound  # where the old footprint rule found nothing


def test_a_fork_footprint_stays_on_the_table_at_its_yaw(table_world):
    """A non-round object: its oriented outline (not the disc of its half diagonal) fits."""
    reasoner = SpatialReasoner(table_world, seed=1)
    result = reasoner.resolve("((on table_surface) (for fork-1))", n=30)
    points = table_world.object_types.shape("fork").points_in_object[:, :2]
    for placement in result.solutions:
        pose = placement.pose_in_world
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        world = np.column_stack(
            [
                pose.x + c * points[:, 0] - s * points[:, 1],
                pose.y + s * points[:, 0] + c * points[:, 1],
            ]
        )
        local = np.array([to_table(x, y) for x, y in world])
        assert np.all(np.abs(local[:, 0]) <= TABLE_HALF[0] + 1e-9)
        assert np.all(np.abs(local[:, 1]) <= TABLE_HALF[1] + 1e-9)


# --- references off the map ------------------------------------------------------------------


@pytest.mark.parametrize(
    "designator",
    [
        "((near far-plate) (for fork-1))",
        "((far-from far-plate) (for fork-1))",
        "((left-of far-plate) (for fork-1))",  # was a fork at the map's corner, on the floor
        "((near plate-1) (behind far-plate) (for fork-1))",
    ],
)
def test_a_reference_off_the_map_names_the_object_and_the_extent(kitchen, designator):
    reasoner = SpatialReasoner(kitchen, seed=0)
    for call in (reasoner.resolve, reasoner.costmap):
        with pytest.raises(OutsideCostmapError) as e:
            call(designator)
        message = str(e.value)
        assert "reference 'far-plate' at (50.00, 1.50) m" in message
        xmin, ymin, xmax, ymax = e.value.extent_xy_m
        assert f"x [{xmin:.2f}, {xmax:.2f}] m, y [{ymin:.2f}, {ymax:.2f}] m" in message
        assert xmax < 50.0 and "-max-" not in message and "far-plate'" in message
        assert isinstance(e.value, InvalidInputError)


def test_a_reference_off_the_map_is_bad_input_on_the_command_line(tmp_path, capsys):
    scene = tmp_path / "scene.json"
    objects = [{"name": "plate-1", "type": "plate", "position": [50.0, 1.5, 0.0]}]
    scene.write_text(json.dumps({"environment": "kitchen", "objects": objects}))
    assert main(["resolve", str(scene), "((near plate-1) (for fork-1))"]) == 2
    err = capsys.readouterr().err
    assert "reference 'plate-1' at (50.00, 1.50) m lies outside the costmap extent" in err
    assert "near-max" not in err


# --- unknown references ----------------------------------------------------------------------


def test_an_unknown_reference_lists_the_known_objects(kitchen):
    reasoner = SpatialReasoner(kitchen)
    with pytest.raises(UnknownNameError, match="known: far-plate, plate-1"):
        reasoner.resolve("((near plate-2) (for fork-1))")


def test_an_unknown_reference_in_an_empty_world_says_there_are_none():
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as w:
        reasoner = SpatialReasoner(w)
        for call in (reasoner.resolve, reasoner.costmap):
            with pytest.raises(UnknownNameError, match="'plate-1'; the world has no objects"):
                call("((near plate-1) (for fork-1))")


# --- one value per single-valued key ---------------------------------------------------------


@pytest.mark.parametrize(
    ("designator", "key"),
    [
        ("((near plate-1) (for fork-1) (for plate-2))", "for"),
        ("((near plate-1) (for fork-9) (type fork) (type knife))", "type"),
        ("((left-of plate-1) (for fork-1) (viewpoint (0 0)) (viewpoint (1 1)))", "viewpoint"),
        (
            "((context table-setting) (object-count 2) (object-count 4)"
            " (on kitchen_island_surface) (for plate-2))",
            "object-count",
        ),
        (
            "((context table-setting) (object-count 2) (on kitchen_island_surface)"
            " (on table_surface) (for plate-2))",
            "on",
        ),
    ],
)
def test_a_single_valued_key_with_two_values_is_refused(kitchen, designator, key):
    reasoner = SpatialReasoner(kitchen)
    with pytest.raises(ConflictingValuesError, match=f"key '{key}' 2 different values") as e:
        reasoner.resolve(designator)
    assert e.value.key == key and len(e.value.values) == 2


def test_repeating_a_key_with_the_same_value_is_harmless(kitchen):
    reasoner = SpatialReasoner(kitchen, seed=0)
    once = reasoner.resolve("((near plate-1) (for fork-1))").solutions[0]
    twice = SpatialReasoner(kitchen, seed=0).resolve("((near plate-1) (for fork-1) (for fork-1))")
    assert twice.solutions[0].pose_in_world == once.pose_in_world
