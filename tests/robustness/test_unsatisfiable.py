"""Impossible designators end quickly with DesignatorResolutionError and per-validator counts.

The worst cases make every candidate pay for the collision validator: a 3 x 3 m slab lies
over the island, so every pose on it collides. Each case must end within 1 s at the default
limit of 200 consecutive rejections (the thesis value), with the priority sampler, with the
random sampler, and when the priority sampler runs out of cells before the limit.
"""

from __future__ import annotations

import time

import pytest
from designator_gen import ISLAND, world_state

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.costmaps import Grid, LocationCostmap, PrioritySampler, RangeCost
from spatial_designators.designators import DEFAULT_MAX_CONSECUTIVE_REJECTIONS
from spatial_designators.world import load_scene

LIMIT_S = 1.0
SLAB_URDF = """<robot name="slab"><link name="base">
<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
<collision><geometry><box size="3.0 3.0 0.3"/></geometry></collision></link></robot>"""

COVERED = {
    "priority": f"((left-of plate-1) (near plate-1) (for fork-9) (on {ISLAND}))",
    "random": f"((on {ISLAND}) (for cup-9))",
    "priority-explicit": f"((on {ISLAND}) (for cup-9) (sampler priority))",
    "mug": f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-9) (on {ISLAND}))",
    "existing-object": f"((on {ISLAND}) (for cup-1))",
}


@pytest.fixture(scope="module")
def covered(tmp_path_factory):
    """The kitchen with a plate and a cup on the island, and a slab lying over all of it."""
    folder = tmp_path_factory.mktemp("slab")
    (folder / "slab.urdf").write_text(SLAB_URDF)
    world = load_scene(
        {
            "environment": "kitchen",
            "object_types": {"slab": {"urdf": str(folder / "slab.urdf")}},
            "objects": [
                {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
                {"name": "cup-1", "type": "cup", "position": [-1.2, 2.2]},
                {"name": "slab-1", "type": "slab", "position": [-1.07, 1.72, 1.0]},
            ],
        }
    )
    yield world
    world.close()


def resolve_failure(reasoner, description) -> tuple[DesignatorResolutionError, float]:
    start = time.perf_counter()
    with pytest.raises(DesignatorResolutionError) as info:
        reasoner.resolve(description)
    return info.value, time.perf_counter() - start


@pytest.mark.parametrize("case", sorted(COVERED))
def test_all_rejected_ends_at_the_limit_within_a_second(covered, case):
    before = world_state(covered)
    reasoner = SpatialReasoner(covered, seed=1)
    assert reasoner.resolver.max_consecutive_rejections == DEFAULT_MAX_CONSECUTIVE_REJECTIONS
    error, seconds = resolve_failure(reasoner, COVERED[case])
    assert seconds < LIMIT_S
    assert error.candidates == DEFAULT_MAX_CONSECUTIVE_REJECTIONS + 1
    assert sum(error.rejections.values()) == error.candidates
    assert error.rejections.get("collision", 0) > 0
    assert "201 consecutive candidates rejected (limit 200" in str(error)
    for validator, count in error.rejections.items():
        assert f"{validator}: {count}" in str(error)
    assert world_state(covered) == before


def test_an_exhausted_priority_map_ends_before_the_limit(covered):
    """A slot disc has fewer cells than the limit: the priority sampler runs out first."""
    reasoner = SpatialReasoner(covered)
    reasoner.resolver.max_consecutive_rejections = 10**9  # only the map can end it
    d = f"((on {ISLAND}) (context table-setting) (object-count 1) (for plate-9))"
    error, seconds = resolve_failure(reasoner, d)
    assert seconds < LIMIT_S
    assert error.reason == "the generators have no more candidates"
    assert 0 < error.candidates < DEFAULT_MAX_CONSECUTIVE_REJECTIONS
    assert sum(error.rejections.values()) == error.candidates
    assert error.candidates == int((reasoner.costmap(d).window_matrix > 0).sum())  # each once


def test_a_solution_chain_on_a_finite_map_ends_with_none(world):
    """A priority-sampled chain over k valid cells gives k solutions, then None."""
    reasoner = SpatialReasoner(world)
    d = f"((on {ISLAND}) (context table-setting) (object-count 1) (for plate-9))"
    start = time.perf_counter()
    designator = reasoner.location(d)
    count = sum(1 for _ in designator.solutions())
    assert 0 < count < 2000 and time.perf_counter() - start < 5 * LIMIT_S
    assert designator.current().next_solution() is None


@pytest.mark.parametrize(
    "description",
    [
        f"((left-of plate-1) (right-of plate-1) (for fork-1) (on {ISLAND}))",
        "((near plate-1) (far-from plate-1) (for fork-1) (sampler priority))",
        "((near plate-1) (on table_surface) (for fork-1) (sampler random))",
        f"((on {ISLAND}) (context table-setting) (object-count 4) (for plate-2) (far-from cup-1)"
        " (near cup-1))",
    ],
)
def test_a_vanished_costmap_ends_at_once(world, description):
    error, seconds = resolve_failure(SpatialReasoner(world), description)
    assert seconds < LIMIT_S / 10
    assert error.candidates == 0 and error.reason == "no generator produced a candidate"
    assert any(n.startswith("costmap: ") for n in error.notes)


def test_the_time_limit_bounds_a_huge_rejection_limit(covered):
    """With max_seconds, even a limit of 10**9 rejections on a random (endless) map ends."""
    reasoner = SpatialReasoner(covered)
    reasoner.resolver.max_consecutive_rejections = 10**9
    reasoner.resolver.max_seconds = 0.2
    error, seconds = resolve_failure(reasoner, COVERED["random"])
    assert error.reason == "time limit of 0.2 s reached"
    assert seconds < 0.2 + LIMIT_S
    assert error.rejections["collision"] == error.candidates > 0


def test_the_priority_sampler_yields_each_cell_once_then_ends():
    grid = Grid.from_size(1.0, 1.0, 0.01, (-0.5, -0.5))
    cm = LocationCostmap(grid)
    cm.add_function(RangeCost((0.0, 0.0), 0.05))
    cells = list(PrioritySampler().cells(cm, None))
    assert len(cells) == len(set(cells)) == int((cm.window_matrix > 0).sum())
    assert list(PrioritySampler().cells(cm, None)) == cells  # a second stream: same, finite


ROBOT_CASES = {
    "reachable-by": (
        f"((left-of plate-1) (near plate-1) (for fork-9) (on {ISLAND}) (reachable-by pr2))"
    ),
    "reachable-by-on": f"((on {ISLAND}) (for plate-9) (reachable-by pr2))",
    "to-reach": "((to reach) (obj plate-1))",
    "to-see": "((to see) (obj plate-1))",
}


@pytest.fixture(scope="module")
def blocked(tmp_path_factory):
    """The kitchen and the PR2 with a 6 x 6 m slab at knee height: the robot fits nowhere."""
    folder = tmp_path_factory.mktemp("blocked")
    (folder / "slab.urdf").write_text(SLAB_URDF.replace("3.0 3.0 0.3", "6.0 6.0 0.2"))
    world = load_scene(
        {
            "environment": "kitchen",
            "robot": {"type": "pr2", "base": [0.45, 0.6, 0.0]},
            "object_types": {"slab": {"urdf": str(folder / "slab.urdf")}},
            "objects": [
                {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
                {"name": "slab-1", "type": "slab", "position": [-1.07, 1.72, 0.3]},
            ],
        }
    )
    yield world
    world.close()


@pytest.mark.parametrize("case", sorted(ROBOT_CASES))
def test_impossible_robot_designators_end_within_a_second(blocked, case):
    """Reachability checks cost tens of ms each: the search still ends in bounded time."""
    before = world_state(blocked)
    reasoner = SpatialReasoner(blocked, seed=2)
    error, seconds = resolve_failure(reasoner, ROBOT_CASES[case])
    assert seconds < LIMIT_S, (seconds, str(error))
    assert sum(error.rejections.values()) == error.candidates > 0
    if case.startswith("reachable-by"):
        assert error.rejections["reachable-by"] == reasoner.robot.max_unreachable_in_a_row
        assert "cannot be put down by the robot" in str(error)
    assert world_state(blocked) == before
