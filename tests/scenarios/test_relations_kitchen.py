"""The thesis designators on the built-in kitchen: poses that really satisfy the relations."""

from __future__ import annotations

import math

import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.pose import normalize_angle
from spatial_designators.relations.describe import describe
from spatial_designators.world import load_scene

ISLAND = "kitchen_island_surface"
PLATE_XY = (-1.0, 1.5)

FORK = f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))"
KNIFE = f"((right-of plate-1) (near plate-1) (for knife-1) (on {ISLAND}))"
CUP = f"((right-of plate-1) (behind plate-1) (near plate-1) (for cup-1) (on {ISLAND}))"
MUG = f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-1) (on {ISLAND}))"


@pytest.fixture
def world():
    w = load_scene(
        {
            "environment": "kitchen",
            "objects": [{"name": "plate-1", "type": "plate", "position": PLATE_XY}],
        }
    )
    yield w
    w.close()


@pytest.fixture
def reasoner(world):
    return SpatialReasoner(world, seed=0)


def poses_of(world):
    return {n: world.object_pose(n) for n in world.object_names}


def place(world, name, placement):
    world.add_object(name, name.rsplit("-", 1)[0], placement.pose_in_world)


def assert_on_island(world, name):
    obj = world.object(name)
    island = world.surface(ISLAND)
    assert obj.aabb_in_world.min_m[2] == pytest.approx(island.top_z_m, abs=2e-3)
    for x, y, _ in obj.box_in_world.corners():
        assert island.contains_xy(x, y)


def assert_free(world, name):
    assert not world.contacts(name).collides("object"), world.contacts(name)


@pytest.mark.parametrize(
    ("description", "name", "expected"),
    [
        (FORK, "fork-1", {"left-of", "near"}),
        (KNIFE, "knife-1", {"right-of", "near"}),
        (CUP, "cup-1", {"right-of", "behind", "near"}),
        (MUG, "mug-1", {"right-of", "behind", "near"}),
    ],
)
def test_thesis_designators_hold_by_describe(reasoner, world, description, name, expected):
    before = poses_of(world)
    result = reasoner.resolve(description, n=5)
    assert poses_of(world) == before  # resolving never moves anything
    assert len(result.solutions) == 5
    for placement in result.solutions:
        assert placement.support == ISLAND
        place(world, name, placement)
        try:
            holds = describe(world, name, "plate-1")
            assert expected <= holds, (placement, holds)
            assert not {"left-of", "right-of"} <= holds
            assert_on_island(world, name)
            assert_free(world, name)
        finally:
            world.remove_object(name)


def test_cutlery_is_aligned_with_the_closest_edge(reasoner, world):
    """The plate is nearest the island's back edge (+x): cutlery points into the table (-x)."""
    for description in (FORK, KNIFE):
        for p in reasoner.resolve(description, n=6).solutions:
            offset = abs(normalize_angle(p.yaw - math.pi))
            assert offset < math.radians(10) + 1e-6
    yaws = {round(p.yaw, 6) for p in reasoner.resolve(FORK, n=3).solutions}
    assert len(yaws) == 3  # base, +10 and -10 degrees


def test_symmetric_objects_keep_yaw_zero(reasoner):
    for p in reasoner.resolve(CUP, n=3).solutions:
        assert p.yaw == pytest.approx(0.0)


def test_four_plates_fill_the_slots(reasoner, world):
    world.remove_object("plate-1")
    placed = []
    for k in range(1, 5):
        d = f"((on {ISLAND}) (context table-setting) (object-count 4) (for plate-{k}))"
        placement = reasoner.resolve(d).solutions[0]
        place(world, f"plate-{k}", placement)
        placed.append(placement.pose_in_world)
        assert_on_island(world, f"plate-{k}")
        assert_free(world, f"plate-{k}")
    island = world.surface(ISLAND)
    cx, cy = island.center_xy_in_world
    slots = sorted((round(p.x - cx, 2), round(p.y - cy, 2)) for p in placed)
    assert slots == [(-0.2, -0.4), (-0.2, 0.4), (0.19, -0.4), (0.19, 0.4)]


def test_far_from_is_beyond_the_near_radius(reasoner, world):
    result = reasoner.resolve(f"((far-from plate-1) (for plate-2) (on {ISLAND}))", n=10)
    for p in result.solutions:
        d = math.dist((p.pose_in_world.x, p.pose_in_world.y), PLATE_XY)
        assert d >= 0.26 * 1.5 + 3 * 0.005 + 0.005 + 0.13 - 0.01  # far r_min minus a cell
        place(world, "plate-2", p)
        try:
            assert {"far-from"} <= describe(world, "plate-2", "plate-1")
            assert "near" not in describe(world, "plate-2", "plate-1")
        finally:
            world.remove_object("plate-2")


def test_left_and_right_of_the_same_plate_fails_with_diagnostics(reasoner):
    with pytest.raises(DesignatorResolutionError) as info:
        reasoner.resolve("((left-of plate-1) (right-of plate-1) (for fork-1))")
    message = str(info.value)
    assert "left-of-plate-1" in message and "right-of-plate-1" in message
    assert info.value.candidates == 0


def test_three_forks_and_three_knives_around_one_plate(reasoner, world):
    for i in range(1, 4):
        for kind, relation in (("fork", "left-of"), ("knife", "right-of")):
            name = f"{kind}-{i}"
            d = f"(({relation} plate-1) (near plate-1) (for {name}) (on {ISLAND}))"
            place(world, name, reasoner.resolve(d).solutions[0])
            assert_free(world, name)
            assert {relation, "near"} <= describe(world, name, "plate-1")


def test_sampler_choice_is_automatic_and_overridable(reasoner):
    cm = reasoner.resolver.costmaps
    assert cm.choose_sampler(reasoner.location(FORK)) == "priority"
    assert cm.choose_sampler(reasoner.location(f"((on {ISLAND}) (for cup-1))")) == "random"
    assert cm.choose_sampler(reasoner.location("((near plate-1) (for cup-1))")) == "random"
    table = f"((on {ISLAND}) (context table-setting) (object-count 4) (for plate-2))"
    assert cm.choose_sampler(reasoner.location(table)) == "priority"
    a = reasoner.resolve(reasoner.location(FORK).with_properties(("sampler", "random")), n=5)
    a = a.solutions
    b = reasoner.resolve(FORK, n=5).solutions
    assert [p.pose_in_world for p in a] != [p.pose_in_world for p in b]


def test_plain_surface_placement_is_random_and_seeded(world):
    d = f"((on {ISLAND}) (for cup-1))"
    a = SpatialReasoner(world, seed=3).resolve(d, n=5).solutions
    b = SpatialReasoner(world, seed=3).resolve(d, n=5).solutions
    c = SpatialReasoner(world, seed=4).resolve(d, n=5).solutions
    assert a == b and a != c
    island = world.surface(ISLAND)
    for p in a:
        assert island.contains_xy(p.pose_in_world.x, p.pose_in_world.y)


def test_viewpoint_defines_left_and_right(reasoner, world):
    """A person standing at -y of the plate, looking at it (+y): their left is -x."""
    d = f"((left-of plate-1) (near plate-1) (for cup-1) (viewpoint (-1.0 0.5)) (on {ISLAND}))"
    for p in reasoner.resolve(d, n=5).solutions:
        assert p.pose_in_world.x < PLATE_XY[0]
        place(world, "cup-1", p)
        try:
            assert "left-of" in describe(world, "cup-1", "plate-1", viewpoint=(-1.0, 0.5))
        finally:
            world.remove_object("cup-1")


def test_relation_without_for_uses_the_default_size(reasoner):
    p = reasoner.resolve("((right-of plate-1) (near plate-1))").solutions[0].pose_in_world
    r_min = 0.13 + 0.005 + 0.1 + 0.05  # plate radius + paddings + default half size
    assert math.dist((p.x, p.y), PLATE_XY) >= r_min - 0.01
    assert p.z == pytest.approx(0.861, abs=1e-3)  # the island top


def test_bad_references_are_named(reasoner):
    with pytest.raises(UnknownNameError, match="plate-9"):
        reasoner.resolve("((left-of plate-9) (for fork-1))")
    with pytest.raises(InvalidInputError, match="itself"):
        reasoner.resolve("((left-of plate-1) (for plate-1))")
    with pytest.raises(UnknownNameError, match="kitchen_island_surface"):
        reasoner.resolve("((on kitchen_isle) (for fork-1))")
    with pytest.raises(UnknownNameError, match="did you mean 'left-of'"):
        reasoner.resolve("((lef-of plate-1) (for fork-1))")


def test_the_type_property_names_the_placed_type(reasoner):
    a = reasoner.resolve("((left-of plate-1) (near plate-1) (for thing) (type fork))")
    assert abs(normalize_angle(a.solutions[0].yaw - math.pi)) < 0.2
    with pytest.raises(UnknownNameError, match="object type"):
        reasoner.resolve("((left-of plate-1) (near plate-1) (for gizmo-1))")
