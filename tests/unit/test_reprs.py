"""Plain ``repr`` says what an object is (names, counts), never a memory address (issue 17)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.arrangements import Arrangement, Failure
from spatial_designators.designators import LocationDesignator, ObjectDesignator
from spatial_designators.pose import Pose
from spatial_designators.reasoner import Placement
from spatial_designators.world import World, load_scene

SCENE = {
    "environment": "kitchen",
    "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
}
ISLAND = "kitchen_island_surface"


@pytest.fixture(scope="module")
def world() -> Iterator[World]:
    with load_scene(SCENE, visual_shapes=False) as w:
        yield w


@pytest.fixture(scope="module")
def reasoner(world: World) -> SpatialReasoner:
    return SpatialReasoner(world, seed=0)


def _no_address(text: str) -> str:
    assert " at 0x" not in text, text
    return text


def test_world_repr_names_environments_and_counts(world: World) -> None:
    text = _no_address(repr(world))
    assert text.startswith("<World: environments ['kitchen'], ")
    assert f"{len(world.surfaces)} surfaces, 1 object, no robot>" in text


def test_empty_robot_and_closed_world_reprs() -> None:
    w = World(visual_shapes=False)
    assert repr(w) == "<World: environments [], 0 surfaces, 0 objects, no robot>"
    w.add_robot("pr2", base=(0.0, 0.0, 0.0))
    assert repr(w) == "<World: environments [], 0 surfaces, 0 objects, robot pr2>"
    w.close()
    assert repr(w) == "<World: closed>"


def test_reasoner_repr_summarises_world_sampler_relations(reasoner: SpatialReasoner) -> None:
    text = _no_address(repr(reasoner))
    assert text.startswith("<SpatialReasoner: <World: environments ['kitchen'], ")
    relations = sum(1 for _ in reasoner.context.relations)
    assert relations > 0
    assert f"sampler auto, {relations} relations, plugins ['robot']>" in text


def test_placement_repr_rounds_the_pose() -> None:
    pose = Pose.from_xyz_yaw(-1.23456, 0.0004, 0.9, yaw_rad=1.5707963)
    text = _no_address(repr(Placement(pose, ISLAND)))
    assert text == f"<Placement: (-1.235, 0.000, 0.900) m, yaw 1.571 rad, on {ISLAND}>"
    tiny = Placement(Pose.from_xyz_yaw(-0.0004, 0.0, 0.0), None, base=(1.0, -2.0, 0.5), arm="left")
    assert repr(tiny) == (
        "<Placement: (0.000, 0.000, 0.000) m, yaw 0.000 rad, no support, "
        "base (1.000, -2.000, 0.500), arm left>"
    )


def test_resolution_repr_names_text_counts_and_first_solution(
    reasoner: SpatialReasoner,
) -> None:
    result = reasoner.resolve(f"((on {ISLAND}) (for cup-1))", n=2)
    text = _no_address(repr(result))
    first = result.solutions[0]
    x, y, z = (f"{round(v, 3) + 0.0:.3f}" for v in first.pose_in_world.position)
    assert text.startswith(f"<Resolution: '((on {ISLAND}) (for cup-1))', 2 solutions, ")
    assert f", {result.candidates} candidates, first ({x}, {y}, {z}) m, yaw " in text
    assert text.endswith(f" rad, on {ISLAND}>")
    assert f"({x}, {y}, {z}) m" in repr(first)


def test_arrangement_repr_success_and_failure(reasoner: SpatialReasoner) -> None:
    ok = reasoner.arrange({"cup-1": f"((on {ISLAND}))"}, seed=0)
    assert ok.success
    text = _no_address(repr(ok))
    assert text.startswith("<Arrangement: 1 placed (cup-1), ")
    c, b = ok.candidates, ok.backtracks
    assert f", {c} candidate{'s' * (c != 1)}, {b} backtrack{'s' * (b != 1)}, " in text
    failed = Arrangement(
        False,
        {},
        candidates=7,
        backtracks=2,
        seconds=0.5,
        failures=(Failure("fork-1", "x" * 300), Failure("fork-1", "again")),
        reason="no place " * 40,
    )
    text = _no_address(repr(failed))
    assert text.startswith("<Arrangement: failed: 'no place no place")
    assert ", unplaced fork-1, 7 candidates, 2 backtracks, 0.50 s>" in text
    assert len(text) < 200


def test_designator_repr_kind_text_and_state(reasoner: SpatialReasoner) -> None:
    d = reasoner.location(f"((on {ISLAND}) (for cup-1))")
    assert repr(d) == f"<LocationDesignator: '((on {ISLAND}) (for cup-1))', unresolved>"
    d.reference()
    assert _no_address(repr(d)).endswith(", resolved>")
    long = ObjectDesignator([("name", "n" * 200)])
    text = _no_address(repr(long))
    assert text.startswith("<ObjectDesignator: '((name nnnn")
    assert text.endswith(" ...', unresolved>")
    assert len(text) < 120

    class Probe(LocationDesignator):
        pass

    assert repr(Probe("((near plate-1))")).startswith("<Probe (location): ")


def test_a_world_held_by_another_thread_reprs_without_waiting():
    import threading

    from spatial_designators.world import load_scene

    with load_scene({"environment": "kitchen"}, visual_shapes=False) as world:
        held, release = threading.Event(), threading.Event()

        def hold() -> None:
            with world.lock:
                held.set()
                release.wait(10)

        t = threading.Thread(target=hold)
        t.start()
        held.wait(10)
        try:
            assert repr(world) == "<World: busy>"
        finally:
            release.set()
            t.join(10)
        assert repr(world).startswith("<World: environments ['kitchen']")
