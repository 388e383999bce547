"""Issue 14 section 3: ``(between A B)``, ``(next-to R)`` and ``(away-from R)``.

Two scenes, every expected answer computed here with small geometry of our own:

* the built-in kitchen's island (box x [-1.4675, -0.6675], y [0.4942, 2.9442] m, top 0.861 m,
  from ``data/urdf/kitchen.urdf``: centre (-1.0675, 1.7192), 0.8 x 2.45 m) with plate-1 at
  (-1.0, 1.3), plate-2 at (-1.0, 1.9), a cereal box turned by 0.4 rad at (-0.9, 2.5) and cup-2
  at (-1.3, 1.9) m;
* the L counter of issue 13 (``tests/data/issue13/l_counter.urdf``: box A x [0, 2] y [0, 0.6],
  box B x [0, 0.6] y [0.6, 2] m, top 0.90 m) with plate-1 at (0.3, 0.3), plate-2 at (1.2, 0.3)
  and the cereal box turned by 0.5 rad at (0.3, 1.4) m.

The numbers (URDFs in ``src/spatial_designators/data/urdf/``, paddings and shape classes in the
default knowledge base): a plate is a disc of radius 0.13 m (size 0.26, padding 0.005 m); a cup
a disc of radius 0.04 m (size 0.08, padding 0.1 m); a cereal box a 0.19 x 0.07 m rectangle
(padding 0.01 m); a fork a 0.2 x 0.027 m rectangle. The definitions checked:

* between: along the axis A -> B, ``s_X/2 + p_X + s_F/2`` from each centre (a cup between two
  plates: 0.175 m), laterally within ``min(s_A, s_B) / 2`` (0.13 m);
* next-to: the gap between the footprints in [0, max(p_R, 0.01 m)] (at least a costmap cell);
* away-from: centres at least near's outer radius apart, ``r_min + (s_R + s_F) / 2`` with
  ``r_min = s_R/2 + p_R + p_F + s_F/2`` (a cup and a plate: 0.275 + 0.17 = 0.445 m).

Each first solution of 20 seeds is checked by that geometry and described back.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.errors import InvalidInputError, NoCandidatesError, UnknownNameError
from spatial_designators.pose import Pose
from spatial_designators.relations.contract import Relation, subject_of
from spatial_designators.relations.rules_between import Between
from spatial_designators.relations.rules_proximity import AwayFrom, NextTo
from spatial_designators.world import World, load_scene

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"
SEEDS = range(20)
TOL_M = 1e-9

PLATE_RADIUS_M, PLATE_SIZE_M, PLATE_PADDING_M = 0.13, 0.26, 0.005
#: next-to's largest gap: the reference's padding, at least one 1 cm costmap cell.
CELL_M = 0.01
PLATE_GAP_M = max(PLATE_PADDING_M, CELL_M)
CUP_RADIUS_M, CUP_SIZE_M, CUP_PADDING_M = 0.04, 0.08, 0.1
CEREAL_HALF_XY_M, CEREAL_PADDING_M = (0.095, 0.035), 0.01
FORK_HALF_XY_M = (0.1, 0.0135)

#: A cup between two plates: clear of each plate's centre by r + padding + the cup's radius.
CUP_CLEARANCE_M = PLATE_SIZE_M / 2 + PLATE_PADDING_M + CUP_SIZE_M / 2
CORRIDOR_HALF_WIDTH_M = PLATE_SIZE_M / 2
#: near's outer radius for a cup around a plate (thesis formula, width factor 1).
NEAR_R_MIN_M = PLATE_SIZE_M / 2 + PLATE_PADDING_M + CUP_PADDING_M + CUP_SIZE_M / 2
NEAR_R_MAX_M = NEAR_R_MIN_M + (PLATE_SIZE_M + CUP_SIZE_M) / 2

ISLAND = "kitchen_island_surface"
ISLAND_BOX = (-1.4675, 0.4942, -0.6675, 2.9442)  # xmin, ymin, xmax, ymax, m
L_BOX_A = (0.0, 0.0, 2.0, 0.6)
L_BOX_B = (0.0, 0.6, 0.6, 2.0)


def in_box(x: float, y: float, box: tuple[float, float, float, float], tol: float = 1e-6) -> bool:
    xmin, ymin, xmax, ymax = box
    return xmin - tol <= x <= xmax + tol and ymin - tol <= y <= ymax + tol


def disc_inside(x: float, y: float, r: float, inside: Callable[[float, float], bool]) -> bool:
    """Whether 24 rim points and the centre of a disc (m) are all inside."""
    angles = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
    points = [(x, y), *((x + r * math.cos(a), y + r * math.sin(a)) for a in angles)]
    return all(inside(px, py) for px, py in points)


@dataclass
class Scene:
    """A world, its support, where a footprint point may be, and its objects' poses."""

    world: World
    support: str
    inside: Callable[[float, float], bool]
    xy: dict[str, tuple[float, float]]
    yaw: dict[str, float]
    reasoners: list[SpatialReasoner]


def with_relations(reasoner: SpatialReasoner) -> SpatialReasoner:
    """The reasoner with the three relations (before and after they are built in)."""
    relation: Relation
    for relation in (Between(), NextTo(), AwayFrom()):
        if relation.key not in reasoner.context.relations:
            reasoner.register_relation(relation)
    return reasoner


def make_scene(environment: str, support: str, inside, objects: list[dict]) -> Scene:
    spec = {"environment": environment, "objects": objects}
    world = load_scene(spec, visual_shapes=False)
    xy = {o["name"]: tuple(o["position"]) for o in objects}
    yaw = {o["name"]: float(o.get("yaw", 0.0)) for o in objects}
    reasoners = [with_relations(SpatialReasoner(world, seed=k)) for k in SEEDS]
    return Scene(world, support, inside, xy, yaw, reasoners)


@pytest.fixture(scope="module")
def kitchen():
    scene = make_scene(
        "kitchen",
        ISLAND,
        lambda x, y: in_box(x, y, ISLAND_BOX),
        [
            {"name": "plate-1", "type": "plate", "position": [-1.0, 1.3]},
            {"name": "plate-2", "type": "plate", "position": [-1.0, 1.9]},
            {"name": "cereal-1", "type": "cereal", "position": [-0.9, 2.5], "yaw": 0.4},
            {"name": "cup-2", "type": "cup", "position": [-1.3, 1.9]},
        ],
    )
    yield scene
    scene.world.close()


@pytest.fixture(scope="module")
def l_counter():
    surface = "l_counter_surface"
    scene = make_scene(
        str(DATA / "l_counter.urdf"),
        surface,
        lambda x, y: in_box(x, y, L_BOX_A) or in_box(x, y, L_BOX_B),
        [
            {"name": "plate-1", "type": "plate", "position": [0.3, 0.3], "surface": surface},
            {"name": "plate-2", "type": "plate", "position": [1.2, 0.3], "surface": surface},
            {
                "name": "cereal-1",
                "type": "cereal",
                "position": [0.3, 1.4],
                "yaw": 0.5,
                "surface": surface,
            },
        ],
    )
    yield scene
    scene.world.close()


@pytest.fixture(scope="module", params=["kitchen", "l_counter"])
def scene(request) -> Scene:
    return request.getfixturevalue(request.param)


# --- our own geometry ------------------------------------------------------------------------


def corridor_coordinates(
    p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]
) -> tuple[float, float, float]:
    """``(t, n, |AB|)``: along coordinate from A towards B, lateral offset, length, m."""
    length = math.dist(a, b)
    ux, uy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    dx, dy = p[0] - a[0], p[1] - a[1]
    return dx * ux + dy * uy, abs(dx * uy - dy * ux), length


def distance_to_box(
    p: tuple[float, float], centre: tuple[float, float], yaw: float, half: tuple[float, float]
) -> float:
    """Distance (m) from a point to a rectangle turned by ``yaw`` about its centre (0 inside)."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = p[0] - centre[0], p[1] - centre[1]
    u, v = c * dx + s * dy, -s * dx + c * dy  # the point in the box frame
    return math.hypot(max(abs(u) - half[0], 0.0), max(abs(v) - half[1], 0.0))


def resolve_first(reasoner: SpatialReasoner, description: str):
    result = reasoner.resolve(description)
    assert len(result.solutions) == 1, result
    return result.solutions[0]


def described(scene: Scene, reasoner, name: str, pose: Pose, *refs: str):
    """The relations that hold for ``name`` put at ``pose`` (removed again afterwards)."""
    scene.world.add_object(name, name.rsplit("-", 1)[0], pose)
    try:
        return reasoner.describe(name, *refs)
    finally:
        scene.world.remove_object(name)


# --- between ---------------------------------------------------------------------------------


@pytest.mark.parametrize("sampler", ["auto", "random"])
def test_a_cup_between_two_plates_is_in_their_corridor(scene, sampler):
    """t in [0.175, |AB| - 0.175] m, n <= 0.13 m; the priority sampler takes the middle."""
    a, b = scene.xy["plate-1"], scene.xy["plate-2"]
    extra = "" if sampler == "auto" else " (sampler random)"
    description = f"((between plate-1 plate-2) (for cup-3){extra})"
    lateral = []
    for reasoner in scene.reasoners:
        placement = resolve_first(reasoner, description)
        pose = placement.pose_in_world
        t, n, length = corridor_coordinates((pose.x, pose.y), a, b)
        assert CUP_CLEARANCE_M - TOL_M <= t <= length - CUP_CLEARANCE_M + TOL_M, (pose, t)
        assert n <= CORRIDOR_HALF_WIDTH_M + TOL_M, (pose, n)
        if sampler == "auto":  # the best cell: within a cell's half-diagonal of the middle
            assert abs(t - length / 2) <= 0.0075 and n <= 0.0075, (pose, t, n)
        lateral.append(n)
        assert placement.support == scene.support
        assert disc_inside(pose.x, pose.y, CUP_RADIUS_M, scene.inside), pose
        holds = described(scene, reasoner, "cup-3", pose, "plate-1", "plate-2")
        assert "between" in holds, (pose, holds)
    if sampler == "random":
        assert max(lateral) > 0.02  # the draws spread over the corridor


def test_between_is_half_way_true_at_the_corridor_side(kitchen):
    """Score 0.5 at the middle of the corridor's side, ~1 at its middle, low outside."""
    reasoner = kitchen.reasoners[0]
    relation = reasoner.context.relations.get("between")
    ctx = reasoner.context
    # plate-1 (-1.0, 1.3) -> plate-2 (-1.0, 1.9): the axis is +y, the middle (-1.0, 1.6)
    cases = {
        (-1.0, 1.6): (0.99, 1.0),
        (-1.0 + CORRIDOR_HALF_WIDTH_M, 1.6): (0.5 - 1e-9, 0.5 + 1e-9),
        (-1.0, 1.3 + CUP_CLEARANCE_M): (0.5 - 1e-9, 0.5 + 1e-9),
        (-1.0 + 1.3 * CORRIDOR_HALF_WIDTH_M, 1.6): (0.0, 0.2),
        (-1.0, 1.2): (0.0, 1e-3),
    }
    for (x, y), (lo, hi) in cases.items():
        kitchen.world.add_object("cup-9", "cup", (x, y, 0.911))
        try:
            score = relation.score(ctx, ("plate-1", "plate-2"), subject_of(ctx, "cup-9"))
        finally:
            kitchen.world.remove_object("cup-9")
        assert lo <= score <= hi, ((x, y), score)


def test_between_with_an_explicit_surface_on_the_island(kitchen):
    reasoner = kitchen.reasoners[0]
    d = f"((between plate-1 plate-2) (on {ISLAND}) (for cup-3) (sampler random))"
    for placement in reasoner.resolve(d, n=5).solutions:
        pose = placement.pose_in_world
        t, n, length = corridor_coordinates((pose.x, pose.y), (-1.0, 1.3), (-1.0, 1.9))
        assert CUP_CLEARANCE_M - TOL_M <= t <= length - CUP_CLEARANCE_M + TOL_M, pose
        assert n <= CORRIDOR_HALF_WIDTH_M + TOL_M, pose
        assert placement.support == ISLAND
        assert "between" in described(kitchen, reasoner, "cup-3", pose, "plate-1", "plate-2")


def test_between_two_objects_without_room_names_both_and_the_numbers(kitchen):
    """plate-2 and cup-2 are 0.3 m apart; a plate needs 0.265 + 0.270 m of clearance."""
    reasoner = kitchen.reasoners[0]
    with pytest.raises(DesignatorResolutionError) as info:
        reasoner.resolve("((between plate-2 cup-2) (for plate-3))")
    message = str(info.value)
    for part in ("plate-2", "cup-2", "0.300 m", "0.265 m", "0.270 m", "0.535 m"):
        assert part in message, message
    designator = reasoner.location("((between plate-2 cup-2) (for plate-3))")
    costmap = reasoner.costmap(f"((on {ISLAND}) (for plate-3))")
    with pytest.raises(NoCandidatesError, match="no room"):
        Between().functions(reasoner.context, ("plate-2", "cup-2"), designator, costmap)


# --- next-to ---------------------------------------------------------------------------------


def test_a_cup_next_to_a_plate_is_within_its_padding(scene):
    """gap = |c_cup - c_plate| - 0.13 - 0.04 in [0, 0.01] m (the padding, at least a cell)."""
    px, py = scene.xy["plate-1"]
    for reasoner in scene.reasoners:
        placement = resolve_first(reasoner, "((next-to plate-1) (for cup-1))")
        pose = placement.pose_in_world
        gap = math.hypot(pose.x - px, pose.y - py) - PLATE_RADIUS_M - CUP_RADIUS_M
        assert -TOL_M <= gap <= PLATE_GAP_M + TOL_M, (pose, gap)
        assert placement.support == scene.support
        assert disc_inside(pose.x, pose.y, CUP_RADIUS_M, scene.inside), pose
        assert "next-to" in described(scene, reasoner, "cup-1", pose, "plate-1"), pose


def test_a_cup_next_to_a_turned_box_is_within_its_padding(scene):
    """gap = distance(cup centre, the turned 0.19 x 0.07 m rectangle) - 0.04 in [0, 0.01] m."""
    centre, yaw = scene.xy["cereal-1"], scene.yaw["cereal-1"]
    sides = set()
    for reasoner in scene.reasoners:
        placement = resolve_first(reasoner, "((next-to cereal-1) (for cup-1))")
        pose = placement.pose_in_world
        gap = distance_to_box((pose.x, pose.y), centre, yaw, CEREAL_HALF_XY_M) - CUP_RADIUS_M
        assert -TOL_M <= gap <= max(CEREAL_PADDING_M, CELL_M) + TOL_M, (pose, gap)
        assert placement.support == scene.support
        assert disc_inside(pose.x, pose.y, CUP_RADIUS_M, scene.inside), pose
        assert "next-to" in described(scene, reasoner, "cup-1", pose, "cereal-1"), pose
        c, s = math.cos(yaw), math.sin(yaw)
        u = c * (pose.x - centre[0]) + s * (pose.y - centre[1])
        v = -s * (pose.x - centre[0]) + c * (pose.y - centre[1])
        sides.add((round(u / CEREAL_HALF_XY_M[0]), round(v / CEREAL_HALF_XY_M[1])))
    assert len(sides) >= 3  # beside the box on several sides


def test_a_fork_next_to_a_plate_leaves_a_gap_at_its_yaw(scene):
    """gap = distance(plate centre, the fork's rectangle at the pose's yaw) - 0.13 in [0, p]."""
    plate = scene.xy["plate-1"]
    for reasoner in scene.reasoners:
        placement = resolve_first(reasoner, "((next-to plate-1) (for fork-1))")
        pose = placement.pose_in_world
        fork_box_gap = distance_to_box(plate, (pose.x, pose.y), pose.yaw, FORK_HALF_XY_M)
        gap = fork_box_gap - PLATE_RADIUS_M
        assert -TOL_M <= gap <= PLATE_GAP_M + TOL_M, (pose, gap)
        assert placement.support == scene.support
        assert "next-to" in described(scene, reasoner, "fork-1", pose, "plate-1"), pose


# --- away-from -------------------------------------------------------------------------------


def test_a_cup_away_from_a_plate_is_beyond_near(scene):
    """|c_cup - c_plate| >= 0.445 m; described as away-from and not near."""
    px, py = scene.xy["plate-1"]
    for reasoner in scene.reasoners:
        placement = resolve_first(reasoner, "((away-from plate-1) (for cup-1))")
        pose = placement.pose_in_world
        assert math.hypot(pose.x - px, pose.y - py) >= NEAR_R_MAX_M - TOL_M, pose
        assert placement.support == scene.support
        assert disc_inside(pose.x, pose.y, CUP_RADIUS_M, scene.inside), pose
        holds = described(scene, reasoner, "cup-1", pose, "plate-1")
        assert "away-from" in holds and "near" not in holds and "next-to" not in holds, holds


# --- combinations ----------------------------------------------------------------------------


def test_next_to_and_right_of_a_plate(kitchen):
    """The viewer stands at the island's +x edge (0.33 m from plate-1; the others 0.47, 0.81
    and 1.64 m) facing -x, so right is +y: the cup's offset within 60 deg of +y."""
    px, py = kitchen.xy["plate-1"]
    distances = (
        ISLAND_BOX[2] - px,
        px - ISLAND_BOX[0],
        py - ISLAND_BOX[1],
        ISLAND_BOX[3] - py,
    )
    assert min(distances) == distances[0]  # the +x edge
    for reasoner in kitchen.reasoners[:5]:
        placement = resolve_first(reasoner, "((next-to plate-1) (right-of plate-1) (for cup-1))")
        pose = placement.pose_in_world
        d = math.hypot(pose.x - px, pose.y - py)
        assert -TOL_M <= d - PLATE_RADIUS_M - CUP_RADIUS_M <= PLATE_GAP_M + TOL_M, pose
        assert (pose.y - py) / d >= math.cos(math.radians(60.0)), pose
        holds = described(kitchen, reasoner, "cup-1", pose, "plate-1")
        assert {"next-to", "right-of"} <= holds, holds


def test_away_from_a_plate_on_the_island(kitchen):
    px, py = kitchen.xy["plate-1"]
    reasoner = kitchen.reasoners[0]
    result = reasoner.resolve(f"((away-from plate-1) (on {ISLAND}) (for cup-1))", n=10)
    assert len(result.solutions) == 10
    for placement in result.solutions:
        pose = placement.pose_in_world
        assert math.hypot(pose.x - px, pose.y - py) >= NEAR_R_MAX_M - TOL_M, pose
        assert placement.support == ISLAND
        assert disc_inside(pose.x, pose.y, CUP_RADIUS_M, kitchen.inside), pose
        assert "away-from" in described(kitchen, reasoner, "cup-1", pose, "plate-1")


def test_next_to_and_away_from_the_same_plate_is_a_contradiction(kitchen):
    """Beside the plate is 0.17-0.175 m from its centre, away from it 0.445 m or more."""
    with pytest.raises(DesignatorResolutionError) as info:
        kitchen.reasoners[0].resolve("((next-to plate-1) (away-from plate-1) (for cup-1))")
    assert "next-to" in str(info.value) and "away-from" in str(info.value)


# --- bad input -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "description",
    [
        "((between plate-1) (for cup-1))",
        "((between plate-1 plate-1) (for cup-1))",
        "((between plate-1 plate-2 cereal-1) (for cup-1))",
        "((between plate-1 plate-2) (for plate-1))",
        "((next-to plate-1) (for plate-1))",
        "((away-from plate-1) (for plate-1))",
    ],
)
def test_malformed_relations_are_invalid_input(kitchen, description):
    with pytest.raises(InvalidInputError):
        kitchen.reasoners[0].resolve(description)


@pytest.mark.parametrize(
    "description",
    [
        "((between plate-1 plate-9) (for cup-1))",
        "((between plate-9 plate-2) (for cup-1))",
        "((next-to plate-9) (for cup-1))",
        "((away-from plate-9) (for cup-1))",
    ],
)
def test_unknown_references_list_the_objects(kitchen, description):
    with pytest.raises(UnknownNameError) as info:
        kitchen.reasoners[0].resolve(description)
    message = str(info.value)
    assert "plate-9" in message
    assert all(name in message for name in ("plate-1", "plate-2", "cereal-1", "cup-2")), message
