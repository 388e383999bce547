"""Keys that no rule honours together are refused, never silently dropped (issue 11 section 3).

Before: ``((pose (1 2 0)) (near plate-1))`` resolved near the plate (the pose was dropped; now
the given pose is the only candidate and the relations validate it),
``((to reach) (obj plate-1) (on S))`` ended as exit 3 ("zero everywhere"), and ``(location foo)``
with a symbol was ignored.
"""

from __future__ import annotations

import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.cli import main
from spatial_designators.designators.keys import ConflictingKeysError
from spatial_designators.errors import InvalidInputError
from spatial_designators.world import load_scene

ISLAND = "kitchen_island_surface"


@pytest.fixture(scope="module")
def world():
    w = load_scene(
        {
            "environment": "kitchen",
            "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
        }
    )
    yield w
    w.close()


@pytest.mark.parametrize(
    ("description", "keys"),
    [
        ("((to reach) (obj plate-1) (on kitchen_island_surface))", ("to", "on")),
        ("((to see) (obj plate-1) (near plate-1))", ("to", "near")),
        ("((to reach) (pose (-1 1.5 0.9)) (left-of plate-1))", ("to", "left-of")),
    ],
)
def test_robot_goals_with_placement_keys_are_refused_naming_both(world, description, keys):
    with pytest.raises(ConflictingKeysError) as info:
        SpatialReasoner(world).resolve(description)
    assert set(info.value.keys) == set(keys)
    for key in keys:
        assert f"'{key}'" in str(info.value)


def test_a_given_pose_is_honoured_and_validated_by_the_relations(world):
    """(pose P) with relations: P itself if the relations hold there, else no solution.

    P is computed with the test's own geometry: on the island top, 0.28 m from the plate's
    centre (inside the near ring of a default-sized object, 0.195-0.375 m), or 1.2 m away
    (outside it).
    """
    reasoner = SpatialReasoner(world)
    island = world.surface(ISLAND)
    plate = world.object("plate-1").aabb_in_world
    px, py = (plate.min_m[0] + plate.max_m[0]) / 2, (plate.min_m[1] + plate.max_m[1]) / 2
    given = (px, py + 0.28, island.top_z_m)
    text = f"((pose ({given[0]!r} {given[1]!r} {given[2]!r})) (near plate-1) (on {ISLAND}))"
    p = reasoner.resolve(text).solutions[0]
    assert p.pose_in_world.position == pytest.approx(given)
    far = f"((pose ({px!r} {py + 1.2!r} {island.top_z_m!r})) (near plate-1) (on {ISLAND}))"
    with pytest.raises(DesignatorResolutionError) as info:
        reasoner.resolve(far)
    assert info.value.rejections.get("location-grounding", 0) > 0  # no other pose replaces it


def test_a_pose_alone_still_grounds(world):
    p = SpatialReasoner(world).resolve("((pose (1 2 0)))").solutions[0]
    assert p.pose_in_world.position == (1.0, 2.0, 0.0)


def test_location_needs_a_location_designator(world):
    with pytest.raises(InvalidInputError, match=r"\(location L\) needs a location designator"):
        SpatialReasoner(world).resolve("((location foo))")


def test_the_cli_exits_2_for_a_refused_combination(capsys, tmp_path):
    scene = tmp_path / "s.json"
    scene.write_text('{"environment": "kitchen", "robot": {"base": [0.3, 1.5, 3.14]}}')
    assert main(["resolve", str(scene), f"((to reach) (pose (-1 1.5 0.9)) (on {ISLAND}))"]) == 2
    assert "combines 'to' and 'on'" in capsys.readouterr().err
