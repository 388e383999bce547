"""Physics stability checks (settle, StabilityChecker) and object-designator grounding."""

from __future__ import annotations

import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.errors import InvalidInputError
from spatial_designators.world import load_scene
from spatial_designators.world.stability import StabilityChecker


@pytest.fixture
def world():
    w = load_scene(
        {
            "environment": "kitchen",
            "robot": {"type": "pr2", "base": [0.0, 1.5, 3.14159]},
            "objects": [
                {"name": "plate-1", "type": "plate", "position": [1.5, 0.8]},
                {"name": "plate-2", "type": "plate", "position": [1.5, 0.5]},
                {"name": "cup-1", "type": "cup", "position": [-1.0, 1.5]},
            ],
        }
    )
    yield w
    w.close()


def state(world):
    return (
        {n: world.object_pose(n) for n in world.object_names},
        world.robot_base,
        world.joint_positions(),
    )


def test_resting_objects_are_stable_and_falling_ones_not(world):
    before = state(world)
    moved = world.settle(duration_s=0.1)
    assert set(moved) == {"plate-1", "plate-2", "cup-1"}
    assert max(moved.values()) < 1e-3
    world.add_object("cup-2", "cup", (-1.0, 2.5, 1.4))  # half a metre above the island
    # 0.2 s of *simulated* time (pybullet steps, not the wall clock): it falls over 0.1 m
    fallen_m = world.settle(["cup-2"], duration_s=0.2)["cup-2"]
    assert fallen_m > 0.1
    world.remove_object("cup-2")
    assert state(world) == before  # the simulation is undone


def test_checker_mirrors_the_world_without_the_robot(world):
    with StabilityChecker(world) as checker:
        before = state(world)
        assert checker.is_stable("plate-1")
        world.add_object("cup-2", "cup", (-1.0, 2.5, 1.4))
        assert not checker.is_stable("cup-2")
        world.move_object("cup-2", (-1.0, 2.5))
        assert checker.is_stable("cup-2")
        world.remove_object("cup-2")
        assert set(checker.displacements()) == {"plate-1", "plate-2", "cup-1"}
        assert state(world) == before


def test_settle_rejects_bad_durations(world):
    with pytest.raises(InvalidInputError):
        world.settle(duration_s=float("nan"))
    with pytest.raises(InvalidInputError):
        world.settle(duration_s=60.0)


def test_object_designators_ground_in_the_world(world):
    resolver = SpatialReasoner(world).resolver
    plates = resolver.object("((type plate) (on sink_area_surface))")
    assert list(plates.solutions()) == ["plate-1", "plate-2"]
    assert resolver.object("((name cup-1))").reference() == "cup-1"
    assert resolver.object("((type cup) (on kitchen_island_surface))").reference() == "cup-1"
    with pytest.raises(DesignatorResolutionError):
        resolver.object("((type plate) (on kitchen_island_surface))").reference()
