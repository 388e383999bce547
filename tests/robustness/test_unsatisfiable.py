"""Impossible designators end after bounded work with DesignatorResolutionError and counts.

The worst cases make every candidate pay for the collision validator: a 3 x 3 m slab lies
over the island, so every pose on it collides. Each case must end at the default limit of 200
consecutive rejections (the thesis value), with the priority sampler, with the random sampler,
and when the priority sampler runs out of cells before the limit. No test here measures time
(CI machines are shared): each asserts the work done (candidates generated, validator verdicts,
base poses checked, IK calls). The seconds are bench keys: ``bench/soak.py`` reports
``worst_unsatisfiable_s`` over the same cases.
"""

from __future__ import annotations

import pytest
from designator_gen import ISLAND, world_state

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.costmaps import Grid, LocationCostmap, PrioritySampler, RangeCost
from spatial_designators.designators import DEFAULT_MAX_CONSECUTIVE_REJECTIONS
from spatial_designators.designators import stream as resolver_module
from spatial_designators.robot.reachability import ARM_ATTEMPTS
from spatial_designators.world import load_scene

LIMIT = DEFAULT_MAX_CONSECUTIVE_REJECTIONS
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
            "allow_overlaps": True,  # the slab lies on the plate and the cup on purpose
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


def resolve_failure(reasoner, description) -> DesignatorResolutionError:
    with pytest.raises(DesignatorResolutionError) as info:
        reasoner.resolve(description)
    return info.value


@pytest.mark.parametrize("case", sorted(COVERED))
def test_all_rejected_ends_at_the_limit(covered, case):
    """Every candidate collides: exactly limit + 1 candidates, each rejected once."""
    before = world_state(covered)
    reasoner = SpatialReasoner(covered, seed=1)
    assert reasoner.resolver.max_consecutive_rejections == LIMIT
    error = resolve_failure(reasoner, COVERED[case])
    assert error.candidates == LIMIT + 1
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
    error = resolve_failure(reasoner, d)
    assert error.reason == "the generators have no more candidates"
    assert 0 < error.candidates < LIMIT
    assert sum(error.rejections.values()) == error.candidates
    assert error.candidates == int((reasoner.costmap(d).window_matrix > 0).sum())  # each once


def test_a_solution_chain_on_a_finite_map_ends_with_none(world):
    """A priority-sampled chain over k valid cells gives k solutions, then None.

    Bounded work: the chain draws each cell of the finite map at most once.
    """
    reasoner = SpatialReasoner(world)
    d = f"((on {ISLAND}) (context table-setting) (object-count 1) (for plate-9))"
    cells = int((reasoner.costmap(d).window_matrix > 0).sum())
    designator = reasoner.location(d)
    count = sum(1 for _ in designator.solutions())
    assert 0 < count <= cells < 2000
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
    """No candidate is generated, so no validator runs."""
    error = resolve_failure(SpatialReasoner(world), description)
    assert error.candidates == 0 and error.reason == "no generator produced a candidate"
    assert error.rejections == {}
    assert any(n.startswith("costmap: ") for n in error.notes)


class TickingClock:
    """A stand-in for the resolver's ``time`` module: each reading is 10 ms after the last."""

    def __init__(self) -> None:
        self.now = 0.0

    def perf_counter(self) -> float:
        self.now += 0.01
        return self.now


def test_the_time_limit_bounds_a_huge_rejection_limit(covered, monkeypatch):
    """With max_seconds, even a limit of 10**9 rejections on a random (endless) map ends.

    The resolver reads a clock that ticks 10 ms per reading (one reading per candidate), so
    0.2 s of "work" is about 20 candidates, whatever the machine's speed.
    """
    monkeypatch.setattr(resolver_module, "time", TickingClock())
    reasoner = SpatialReasoner(covered)
    reasoner.resolver.max_consecutive_rejections = 10**9
    reasoner.resolver.max_seconds = 0.2
    error = resolve_failure(reasoner, COVERED["random"])
    assert error.reason == "time limit of 0.2 s reached"
    assert 0 < error.candidates <= 20
    assert error.rejections["collision"] == error.candidates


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


def count_calls(monkeypatch, owner, name: str, counts: dict[str, int]) -> None:
    """Count the calls of ``owner.name`` in ``counts[name]`` (the method still runs)."""
    original = getattr(owner, name)
    counts[name] = 0

    def counted(*args, **kwargs):
        counts[name] += 1
        return original(*args, **kwargs)

    monkeypatch.setattr(owner, name, counted)


@pytest.mark.parametrize("case", sorted(ROBOT_CASES))
def test_impossible_robot_designators_end_after_bounded_work(blocked, case, monkeypatch):
    """Reachability checks cost tens of ms each: the search ends after a bounded number.

    ``reachable-by`` ends after ``max_unreachable_in_a_row`` unreachable candidates, each
    checking at most ``max_base_candidates`` base poses; ``to reach`` and ``to see`` check at
    most one base pose per candidate and end at the consecutive-rejection limit. IK runs only
    from a collision-free base, at most ``ARM_ATTEMPTS`` per arm.
    """
    before = world_state(blocked)
    reasoner = SpatialReasoner(blocked, seed=2)
    robot = reasoner.robot
    counts: dict[str, int] = {}
    count_calls(monkeypatch, robot.checker, "base_is_free", counts)
    count_calls(monkeypatch, robot.ik, "solve", counts)
    count_calls(monkeypatch, robot.ik, "solve_position", counts)
    count_calls(monkeypatch, robot.camera, "view", counts)
    error = resolve_failure(reasoner, ROBOT_CASES[case])
    assert sum(error.rejections.values()) == error.candidates > 0
    assert error.candidates <= LIMIT + 1
    ik_calls = counts["solve"] + counts["solve_position"]
    if case.startswith("reachable-by"):
        assert error.rejections["reachable-by"] == robot.max_unreachable_in_a_row
        assert "cannot be put down by the robot" in str(error)
        assert (
            0
            < counts["base_is_free"]
            <= (robot.max_unreachable_in_a_row * robot.max_base_candidates)
        )
    else:
        assert counts["base_is_free"] <= error.candidates
        assert counts["view"] <= error.candidates
    assert ik_calls <= 2 * ARM_ATTEMPTS * counts["base_is_free"]
    assert world_state(blocked) == before
