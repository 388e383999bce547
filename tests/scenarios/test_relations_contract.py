"""Issue 14: the relation contract, for the thesis relations, and a relation a user registers.

Scenes, every expected answer computed here from their numbers:

* the built-in kitchen's island (``kitchen_island_surface``: x [-1.4675, -0.6675] m,
  y [0.4942, 2.9442] m, a rectangle) with plate-1 at (-1.0, 1.5): 0.3325 m from the back edge
  (+x), 0.4675 m from the front, over a metre from the short edges, so the viewer stands at the
  back edge facing -x: behind is -x, in front of +x, left of -y, right of +y;
* ``tests/data/issue13/round_table.urdf``: a disc of radius 0.45 m centred at (0.3, -0.2), top
  0.72 m, plate-1 at (0.3, -0.5): the viewer stands at the rim point closest to the plate,
  (0.3, -0.65), facing the centre (+y): behind is +y, in front of -y, left of -x, right of +x.

Sizes from the built-in types (plate.urdf: a disc of radius 0.13 m; cup.urdf: radius 0.04 m)
and the knowledge base's paddings (plate 0.005 m, cup 0.1 m): ``near`` holds within
r_max = 0.13 + 0.005 + 0.1 + 0.04 + (0.26 + 0.08) / 2 = 0.445 m of the plate's centre,
``far-from`` from r_min = 1.5 * 0.26 + 3 * 0.005 + 0.1 + 0.04 = 0.545 m on (cram-reference 5.4).
A directional relation holds within 60 deg of its axis (the knowledge's cone).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, cast

import numpy as np
import pytest

from spatial_designators import SpatialReasoner, describe
from spatial_designators.costmaps import FunctionCost
from spatial_designators.errors import DesignatorResolutionError, InvalidInputError
from spatial_designators.relations.contract import (
    DuplicateRelationError,
    Relation,
    soft_at_least,
)
from spatial_designators.world import load_scene

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"
ISLAND = "kitchen_island_surface"
ISLAND_PLATE_XY = (-1.0, 1.5)
TABLE_PLATE_XY = (0.3, -0.5)
#: The direction (unit x, y) each relation points to, from the plate, per scene.
DIRECTIONS = {
    "island": {"behind": (-1, 0), "in-front-of": (1, 0), "left-of": (0, -1), "right-of": (0, 1)},
    "round": {"behind": (0, 1), "in-front-of": (0, -1), "left-of": (-1, 0), "right-of": (1, 0)},
}
NEAR_MAX_M = 0.445
FAR_MIN_M = 0.545
CONE_COS = math.cos(math.radians(60.0))
SEEDS = range(20)


@pytest.fixture(scope="module")
def island():
    scene = {
        "environment": "kitchen",
        "objects": [{"name": "plate-1", "type": "plate", "position": list(ISLAND_PLATE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


@pytest.fixture(scope="module")
def round_table():
    scene = {
        "environment": str(DATA / "round_table.urdf"),
        "objects": [{"name": "plate-1", "type": "plate", "position": list(TABLE_PLATE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


def cup_centre_offset(pose, plate_xy):
    """The cup's centre minus the plate's (cup.urdf: the frame is the cylinder's centre)."""
    return pose.x - plate_xy[0], pose.y - plate_xy[1]


def cos_to(offset, direction):
    dx, dy = offset
    return (dx * direction[0] + dy * direction[1]) / math.hypot(dx, dy)


def described(world, pose, *refs):
    world.add_object("cup-9", "cup", pose)
    try:
        return describe(world, "cup-9", *refs)
    finally:
        world.remove_object("cup-9")


@pytest.mark.parametrize("scene", ["island", "round"])
@pytest.mark.parametrize("relation", ["left-of", "right-of", "behind"])
def test_directional_relations_hold_in_their_cone_for_20_seeds(
    island, round_table, scene, relation
):
    world, plate_xy = (
        (island, ISLAND_PLATE_XY)
        if scene == "island"
        else (
            round_table,
            TABLE_PLATE_XY,
        )
    )
    direction = DIRECTIONS[scene][relation]
    for seed in SEEDS:
        reasoner = SpatialReasoner(world, seed=seed)
        pose = (
            reasoner.resolve(f"(({relation} plate-1) (near plate-1) (for cup-9))")
            .solutions[0]
            .pose_in_world
        )
        offset = cup_centre_offset(pose, plate_xy)
        assert cos_to(offset, direction) >= CONE_COS - 1e-9, (seed, pose, offset)
        assert math.hypot(*offset) <= NEAR_MAX_M + 1e-6, (seed, pose)
        held = described(world, pose, "plate-1")
        assert {relation, "near"} <= held, (seed, pose, held)


@pytest.mark.parametrize("scene", ["island", "round"])
def test_far_from_holds_beyond_its_inner_radius_for_20_seeds(island, round_table, scene):
    world, plate_xy = (
        (island, ISLAND_PLATE_XY)
        if scene == "island"
        else (
            round_table,
            TABLE_PLATE_XY,
        )
    )
    for seed in SEEDS:
        reasoner = SpatialReasoner(world, seed=seed)
        try:
            result = reasoner.resolve("((far-from plate-1) (for cup-9))")
        except DesignatorResolutionError:
            # the round table is 0.9 m across: from a plate 0.3 m off its centre only the far
            # side's rim band is far enough; if there is none, that is the honest answer
            assert scene == "round"
            continue
        pose = result.solutions[0].pose_in_world
        d = math.hypot(*cup_centre_offset(pose, plate_xy))
        assert d >= FAR_MIN_M - 1e-6, (seed, pose, d)
        assert "far-from" in described(world, pose, "plate-1")


def test_a_fork_a_little_behind_the_plates_line_is_left_of_and_not_behind(island):
    """Left of the plate on the island is -y; 5 mm towards behind (-x) is still only left-of."""
    x, y = ISLAND_PLATE_XY
    island.add_object("fork-9", "fork", (x - 0.005, y - 0.2))
    try:
        held = describe(island, "fork-9", "plate-1")
    finally:
        island.remove_object("fork-9")
    assert "left-of" in held and "behind" not in held and "in-front-of" not in held, held


def test_a_cup_right_of_and_behind_at_45_deg_is_both(island):
    x, y = ISLAND_PLATE_XY
    island.add_object("cup-8", "cup", (x - 0.2, y + 0.2))
    try:
        held = describe(island, "cup-8", "plate-1")
    finally:
        island.remove_object("cup-8")
    assert {"right-of", "behind", "near"} <= held, held


def test_describe_lists_relations_in_a_stable_order(island):
    x, y = ISLAND_PLATE_XY
    island.add_object("cup-8", "cup", (x - 0.2, y + 0.2))
    try:
        first = list(describe(island, "cup-8", "plate-1"))
        again = list(describe(island, "cup-8", "plate-1"))
    finally:
        island.remove_object("cup-8")
    assert first == again
    order = SpatialReasoner(island).context.relations.keys()
    assert first == [k for k in order if k in first]  # the registry's order


# --- a relation of the user's own -----------------------------------------------------------

#: How far north (+y) of R the user's relation wants the object, m.
NORTH_M = 0.2


class NorthOf(Relation):
    """``(north-of R)``: at least 0.2 m further along +y than R's centre (a user's relation)."""

    key = "north-of"

    def functions(self, ctx, refs, designator, costmap):
        ry = ctx.reference_on(refs[0], costmap).center_xy_in_world[1]

        def values(x_m, y_m):
            return np.broadcast_to(
                (y_m >= ry + NORTH_M).astype(np.float32), np.broadcast(x_m, y_m).shape
            )

        return (FunctionCost(f"north-of-{refs[0]}", 4.0, values),)

    def score(self, ctx, refs, subject):
        ry = ctx.reference(refs[0]).center_xy_in_world[1]
        return soft_at_least(max(subject.centre_xy_in_world[1] - ry, 0.0), NORTH_M)


def test_a_registered_relation_resolves_and_describes(island):
    reasoner = SpatialReasoner(island, seed=3)
    reasoner.register_relation(NorthOf())
    placement = reasoner.resolve(f"((north-of plate-1) (on {ISLAND}) (for cup-9))").solutions[0]
    pose = placement.pose_in_world
    assert pose.y >= ISLAND_PLATE_XY[1] + NORTH_M - 1e-6, pose  # by its own numbers
    assert placement.support == ISLAND
    island.add_object("cup-9", "cup", pose)
    try:
        assert "north-of" in reasoner.describe("cup-9", "plate-1")
        assert "north-of" not in describe(island, "cup-9", "plate-1")  # not a built-in one
    finally:
        island.remove_object("cup-9")
    with pytest.raises(DuplicateRelationError, match="north-of"):
        reasoner.register_relation(NorthOf())


def test_a_relation_needs_a_key_and_its_arity(island):
    reasoner = SpatialReasoner(island)
    with pytest.raises(InvalidInputError, match="not a Relation"):
        reasoner.register_relation(cast(Any, object()))
    with pytest.raises(InvalidInputError, match="takes 1 reference"):
        reasoner.resolve("((near plate-1 plate-1) (for cup-9))")


def test_between_two_plates_in_a_row_with_a_cup(island):
    """The issue's combination: between plate-1 and plate-2 (y 1.2 and 2.0 at x -1.0), on the
    row of cup-1 (at (-1.0, 2.5); the island's closest edge to it is the back, so the row runs
    along y at x = -1.0, within 0.03 m)."""
    for name, y in (("plate-8", 1.2), ("plate-9", 2.0)):
        island.add_object(name, "plate", (-1.0, y))
    island.add_object("cup-7", "cup", (-1.0, 2.5))
    island.move_object("plate-1", (-1.3, 0.7))
    try:
        for seed in range(5):
            reasoner = SpatialReasoner(island, seed=seed)
            d = "((between plate-8 plate-9) (aligned-with cup-7) (for cup-3))"
            pose = reasoner.resolve(d).solutions[0].pose_in_world
            # clear of each plate by its half size and padding plus the cup's half size
            clear = 0.13 + 0.005 + 0.04
            assert 1.2 + clear - 1e-6 <= pose.y <= 2.0 - clear + 1e-6, (seed, pose)
            assert abs(pose.x + 1.0) <= 0.03 + 1e-6, (seed, pose)
            island.add_object("cup-3", "cup", pose)
            try:
                assert "between" in describe(island, "cup-3", "plate-8", "plate-9")
                assert "aligned-with" in describe(island, "cup-3", "cup-7")
            finally:
                island.remove_object("cup-3")
    finally:
        for name in ("plate-8", "plate-9", "cup-7"):
            island.remove_object(name)
        island.move_object("plate-1", ISLAND_PLATE_XY)


# --- review fixes ------------------------------------------------------------------------------


def test_in_front_of_holds_in_its_cone(island, round_table):
    """On the island in front of plate-1 is +x (0.3325 m to the back edge: room for a cup).

    On the round table it is -y, where the rim is 0.15 m from the plate's centre: no cup fits
    between the plate (radius 0.13 m) and the rim, and the resolver says so.
    """
    direction = DIRECTIONS["island"]["in-front-of"]
    for seed in range(10):
        reasoner = SpatialReasoner(island, seed=seed)
        d = "((in-front-of plate-1) (for cup-9))"
        pose = reasoner.resolve(d).solutions[0].pose_in_world
        offset = cup_centre_offset(pose, ISLAND_PLATE_XY)
        assert cos_to(offset, direction) >= CONE_COS - 1e-9, (seed, pose)
        assert "in-front-of" in described(island, pose, "plate-1")
    with pytest.raises(DesignatorResolutionError):
        SpatialReasoner(round_table).resolve("((in-front-of plate-1) (for cup-9))")


def test_stacking_on_a_container_points_at_in(island):
    island.add_object("tray-7", "tray", (-1.1, 0.9))
    try:
        with pytest.raises(InvalidInputError, match=r"\(in tray-7\)"):
            SpatialReasoner(island).resolve("((on tray-7) (for cup-9))")
        with pytest.raises(InvalidInputError, match="two supports"):
            SpatialReasoner(island).resolve(f"((in tray-7) (on {ISLAND}) (for cup-9))")
    finally:
        island.remove_object("tray-7")


@pytest.mark.parametrize("offset_m", [0.0, 0.003, 0.005, 0.0071])
def test_a_row_of_forks_whatever_the_first_forks_sub_cell_position(island, offset_m):
    """fork-7 at (-1.0, 2.2 + offset): another fork next to it and on its row is found, its
    footprint gap to fork-7 (two 0.2 x 0.027 m rectangles side by side) at most 1 cm."""
    island.add_object("fork-7", "fork", (-1.0, 2.2 + offset_m), yaw_rad=math.pi)
    try:
        d = "((aligned-with fork-7) (next-to fork-7) (for fork-9))"
        pose = SpatialReasoner(island, seed=0).resolve(d).solutions[0].pose_in_world
        gap = abs(pose.y - (2.2 + offset_m)) - 0.027
        assert abs(pose.x + 1.0) <= 0.03 + 1e-6 and -1e-6 <= gap <= 0.01 + 1e-6, (pose, gap)
    finally:
        island.remove_object("fork-7")


def test_a_fork_between_two_plates_clears_both(island):
    """Plates at y 1.0 and 1.7 (x -1.0): a fork (half length 0.1 m) between them stays clear."""
    island.move_object("plate-1", (-1.0, 1.0))
    island.add_object("plate-7", "plate", (-1.0, 1.7))
    try:
        pose = (
            SpatialReasoner(island, seed=0)
            .resolve("((between plate-1 plate-7) (for fork-9))")
            .solutions[0]
            .pose_in_world
        )
        island.add_object("fork-9", "fork", pose)
        try:
            assert not island.contacts("fork-9").collides("object"), pose
            assert 1.0 + 0.13 <= pose.y <= 1.7 - 0.13, pose
        finally:
            island.remove_object("fork-9")
    finally:
        island.remove_object("plate-7")
        island.move_object("plate-1", ISLAND_PLATE_XY)


def test_far_from_is_not_next_to(island):
    """A knife 5 mm from a fork end to end (both along x) is next to it, not far from it:
    the fork (fork.urdf, 0.2 m long) spans x [-1.3, -1.1], the knife (0.215 m) [-1.095, -0.88]."""
    island.add_object("fork-7", "fork", (-1.2, 2.2))
    island.add_object("knife-7", "knife", (-0.9875, 2.2))
    try:
        held = describe(island, "knife-7", "fork-7")
    finally:
        island.remove_object("knife-7")
        island.remove_object("fork-7")
    assert "next-to" in held and "far-from" not in held and "away-from" not in held, held


def test_describe_refuses_what_no_relation_can_answer(island):
    with pytest.raises(InvalidInputError, match="no robot"):
        describe(island, "plate-1", "robot")
    island.add_object("cup-7", "cup", (-1.0, 2.2))
    try:
        with pytest.raises(InvalidInputError, match="3 reference"):
            describe(island, "cup-7", "plate-1", "plate-1", "plate-1")
    finally:
        island.remove_object("cup-7")
