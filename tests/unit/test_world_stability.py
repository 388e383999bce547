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


def test_a_check_simulates_only_the_objects_that_can_touch_the_checked_one(world):
    """Free fall reaches g t^2 / 2 in t: farther objects are left out, touching ones kept."""
    from spatial_designators.world.stability import interacting

    world.add_object("cup-2", "cup", (1.5, 0.8 + 0.13 + 0.045))  # beside plate-1's rim
    # plate-2's rim is 0.04 m from plate-1's: within a 0.1 s fall (0.049 m) + 0.02 m margin,
    # beyond a 0.01 s one (0.0005 m + 0.02 m)
    assert interacting(world, ["plate-1"], 0.1) == {"plate-1", "cup-2", "plate-2"}
    assert interacting(world, ["plate-1"], 0.01) == {"plate-1", "cup-2"}
    # cup-2 is 0.3 m from plate-2: it reaches it only through plate-1 (transitively)
    assert interacting(world, ["cup-2"], 0.1) == {"plate-1", "cup-2", "plate-2"}
    assert interacting(world, ["cup-1"], 0.1) == {"cup-1"}  # alone on the island
    assert "cup-1" in interacting(world, ["plate-1"], 1.0)  # 4.9 m of fall reach everything
    world.add_object("cup-3", "cup", (-1.0, 1.5, 1.2))  # 0.2 m above cup-1: it lands on it
    assert interacting(world, ["cup-1"], 0.25) == {"cup-1", "cup-3"}


def test_the_checker_answers_as_a_simulation_of_all(world):
    """Same verdicts; the solver's round-off differs with the bodies simulated (sub-mm)."""
    world.add_object("cup-2", "cup", (1.5, 0.5, 1.2))  # falls onto plate-2
    world.add_object("cup-3", "cup", (-1.0, 2.5, 1.4))  # falls, far from the others
    with StabilityChecker(world) as checker:
        everything = checker.displacements(None, 0.3)
        for name in ("plate-1", "plate-2", "cup-1", "cup-2", "cup-3"):
            alone = checker.displacements([name], 0.3)[name]
            assert (alone < 0.01) == (everything[name] < 0.01), name
            assert alone == pytest.approx(everything[name], abs=1e-3), name
        assert everything["cup-2"] > 0.1 and everything["cup-3"] > 0.1


def test_the_checker_refuses_unknown_and_held_objects(world):
    from spatial_designators.errors import UnknownNameError

    palm = world.robot_link_pose("r_gripper_palm_link")
    world.add_object("cup-2", "cup", (palm.x - 0.12, palm.y, palm.z))
    world.attach("cup-2", "r_gripper_palm_link")
    before = state(world)
    with StabilityChecker(world) as checker:
        with pytest.raises(UnknownNameError, match="plate-1"):
            checker.displacements(["plate-9"])
        with pytest.raises(InvalidInputError, match="held by the robot"):
            checker.displacements(["cup-2"])
    assert state(world) == before
