"""Issue 13, section 3: free floor is the floor inside the room, never behind a wall.

Scene ``tests/data/issue13/walled_room.urdf``, every expected answer computed here from its
geometry: four walls 2.5 m high and 0.1 m thick whose inner faces enclose x [-2, 2] m,
y [-2, 2] m (outer faces at +-2.1 m), no floor link, and one table ``room_table_surface``, a
1.0 x 0.6 m top at 0.75 m centred at (0, 0.5) on four legs. plate-1 lies on the floor at
(1.8, -1.0), 0.2 m from the east wall's inner face (its rim 0.07 m from it).

A relation to an object on the floor uses the world axes viewed from the front (world -x):
``behind`` is +x, towards the east wall. ``near`` keeps a cup at least
``r_min = s_plate / 2 + p_plate + p_cup + s_cup / 2`` (0.13 + 0.005 + 0.1 + 0.04 = 0.275 m)
from the plate's centre, more than the plate's 0.2 m to the wall: the best cells behind the
plate lie in or behind the wall, which is the defect ("cups placed behind the wall, outside
the room").
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.costmaps import Grid
from spatial_designators.robot.base_costmap import FloorOccupancy
from spatial_designators.world import load_scene
from spatial_designators.world.floor import FloorPlan, clearance_mask, room_mask

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"

ROOM_HALF_M = 2.0  # inner faces of the walls: x, y in [-2, 2] m
WALL_THICKNESS_M = 0.1
PLATE_XY = (1.8, -1.0)
#: knowledge base: plate 0.26 m, padding 0.005 m; cup 0.08 m, padding 0.1 m.
PLATE_SIZE_M, PLATE_PADDING_M = 0.26, 0.005
CUP_SIZE_M, CUP_PADDING_M = 0.08, 0.1
NEAR_MIN_M = PLATE_SIZE_M / 2 + PLATE_PADDING_M + CUP_PADDING_M + CUP_SIZE_M / 2
#: cup.urdf: a cylinder of radius 0.04 m and height 0.1 m, its frame at the centre.
CUP_RADIUS_M = 0.04
CUP_HALF_HEIGHT_M = 0.05
PR2_BASE_HALF_WIDTH_M = 0.334
ROBOT_BASE = (-1.0, -1.2, 0.0)
#: Directions of a floor reference (world axes, viewer at world -x).
DIRECTIONS = {
    "right-of": (0.0, -1.0),
    "left-of": (0.0, 1.0),
    "behind": (1.0, 0.0),
    "in-front-of": (-1.0, 0.0),
}


def room_scene(with_robot: bool) -> dict:
    scene: dict = {
        "environment": str(DATA / "walled_room.urdf"),
        "objects": [{"name": "plate-1", "type": "plate", "position": list(PLATE_XY)}],
    }
    if with_robot:
        scene["robot"] = {"type": "pr2", "base": list(ROBOT_BASE)}
    return scene


def inside_room(x: float, y: float, clearance_m: float) -> bool:
    """Whether (x, y) keeps ``clearance_m`` (m) from the walls' inner faces."""
    limit = ROOM_HALF_M - clearance_m
    return -limit < x < limit and -limit < y < limit


@pytest.fixture(scope="module")
def room_world():
    with load_scene(room_scene(with_robot=False), visual_shapes=False) as world:
        yield world


@pytest.fixture(scope="module")
def robot_room_world():
    with load_scene(room_scene(with_robot=True), visual_shapes=False) as world:
        yield world


# --- objects on the floor ------------------------------------------------------------------


def test_the_near_ring_behind_the_plate_starts_beyond_the_wall():
    """The scene makes the defect: behind the plate, near begins past the wall's inner face."""
    assert abs(NEAR_MIN_M - 0.275) < 1e-12
    assert PLATE_XY[0] + NEAR_MIN_M * DIRECTIONS["behind"][0] > ROOM_HALF_M


@pytest.mark.parametrize("relation", list(DIRECTIONS))
def test_cups_near_a_plate_on_the_floor_by_a_wall_stay_in_the_room(room_world, relation):
    """Every cup is inside the walls (its whole disc) and rests on the floor."""
    reasoner = SpatialReasoner(room_world, seed=0)
    # 10 each: "behind" points at the wall, and since issue 14 it holds only within 60 deg of
    # its axis, which leaves 12 distinct cells in the room there
    result = reasoner.resolve(f"(({relation} plate-1) (near plate-1) (for cup-1))", n=10)
    assert len(result.solutions) == 10
    for placement in result.solutions:
        x, y, z = placement.pose_in_world.position
        assert inside_room(x, y, CUP_RADIUS_M), (relation, x, y)
        assert z == pytest.approx(CUP_HALF_HEIGHT_M, abs=0.005), (relation, z)
        dx, dy = x - PLATE_XY[0], y - PLATE_XY[1]
        ux, uy = DIRECTIONS[relation]
        # on the relation's side of the plate, within 60 deg of its axis
        assert dx * ux + dy * uy >= 0.5 * math.hypot(dx, dy) - 1e-9, (relation, x, y)


def test_the_room_function_is_zero_behind_the_wall(room_world):
    """The costmap of a relation to the floor plate vanishes between and beyond the walls."""
    reasoner = SpatialReasoner(room_world, seed=0)
    cm = reasoner.costmap("((behind plate-1) (near plate-1) (for cup-1))")
    y = PLATE_XY[1]
    assert cm.value(ROOM_HALF_M + WALL_THICKNESS_M + 0.05, y) == 0.0  # behind the east wall
    assert cm.value(ROOM_HALF_M + WALL_THICKNESS_M / 2, y) == 0.0  # in it
    assert cm.value(ROOM_HALF_M - CUP_RADIUS_M / 2, y) == 0.0  # the cup would touch it


# --- robot base poses ------------------------------------------------------------------------


@pytest.mark.parametrize("goal", ["reach", "see"])
def test_robot_base_poses_for_a_plate_by_the_wall_lie_in_the_room(robot_room_world, goal):
    """The see ring (3 m) reaches far beyond the east wall; every base stays inside."""
    reasoner = SpatialReasoner(robot_room_world, seed=0)
    result = reasoner.resolve(f"((to {goal}) (obj plate-1))", n=5)
    assert len(result.solutions) == 5
    for solution in result.solutions:
        assert solution.base is not None
        x, y, _yaw = solution.base
        assert inside_room(x, y, PR2_BASE_HALF_WIDTH_M), (goal, solution.base)


def test_robot_free_floor_on_a_grid_beyond_the_walls_is_the_room(robot_room_world):
    """On a 6 x 6 m grid, floor 0.9 m outside the walls is free of furniture but not the room."""
    grid = Grid.from_size(6.0, 6.0, 0.02, origin_xy_m=(-3.0, -3.0))
    free = FloorOccupancy(robot_room_world).free_floor(grid, 0.38)
    outside = ROOM_HALF_M + WALL_THICKNESS_M + 0.5  # 0.5 m beyond the outer face
    xs = np.array([outside, -outside, 0.0, 0.0, -1.0, 1.0])
    ys = np.array([0.0, 0.0, outside, -outside, -1.0, -1.0])
    assert free.values(xs, ys).tolist() == [0.0, 0.0, 0.0, 0.0, 1.0, 1.0]


# --- room_mask on a hand-made occupancy --------------------------------------------------------

#: 10 x 10 cells of 0.1 m from the origin; a wall fills columns 5 and 6 (x 0.5-0.7 m).
UNIT_GRID = Grid((0.0, 0.0), 0.1, (10, 10))


def split_occupancy() -> np.ndarray:
    occupied = np.zeros(UNIT_GRID.shape, dtype=bool)
    occupied[:, 5:7] = True
    return occupied


def test_a_seed_selects_only_its_side_of_a_wall():
    """Seeds left of the wall give columns 0-4; right of it, columns 7-9."""
    occupied = split_occupancy()
    left = np.zeros_like(occupied)
    left[:, :5] = True
    right = np.zeros_like(occupied)
    right[:, 7:] = True
    assert np.array_equal(room_mask(occupied, UNIT_GRID, [(0.25, 0.55)]), left)
    assert np.array_equal(room_mask(occupied, UNIT_GRID, [(0.85, 0.05)]), right)
    assert np.array_equal(room_mask(occupied, UNIT_GRID, [(0.25, 0.5), (0.85, 0.5)]), ~occupied)


def test_a_seed_on_the_wall_snaps_to_the_nearest_free_cell():
    """Column 6's centre (x 0.65) is one cell from column 7, two from column 4: the right."""
    occupied = split_occupancy()
    right = np.zeros_like(occupied)
    right[:, 7:] = True
    assert np.array_equal(room_mask(occupied, UNIT_GRID, [(0.65, 0.45)]), right)
    left = np.zeros_like(occupied)
    left[:, :5] = True
    assert np.array_equal(room_mask(occupied, UNIT_GRID, [(0.55, 0.45)]), left)
    # beyond the snap distance the seed is ignored: every free cell
    assert np.array_equal(
        room_mask(occupied, UNIT_GRID, [(0.65, 0.45)], max_snap_m=0.05), ~occupied
    )


def test_no_usable_seed_gives_every_free_cell():
    """No seed, or only seeds off the grid: the mask is the free cells."""
    occupied = split_occupancy()
    assert np.array_equal(room_mask(occupied, UNIT_GRID, []), ~occupied)
    assert np.array_equal(room_mask(occupied, UNIT_GRID, [(-1.0, 0.5), (0.5, 7.0)]), ~occupied)


def test_rooms_touch_only_through_edges_not_corners():
    """4-connectivity: two free cells meeting at a corner are two rooms."""
    grid = Grid((0.0, 0.0), 1.0, (2, 2))
    occupied = np.array([[False, True], [True, False]])
    expected = np.array([[True, False], [False, False]])
    assert np.array_equal(room_mask(occupied, grid, [(0.5, 0.5)]), expected)


def test_clearance_keeps_the_cells_farther_than_the_radius_from_the_wall():
    """Column 4's centre is 0.1 m from the wall, column 3's 0.2 m; the grid border stays."""
    occupied = split_occupancy()
    left = room_mask(occupied, UNIT_GRID, [(0.25, 0.55)])
    expected = np.zeros_like(occupied)
    expected[:, :4] = True
    assert np.array_equal(clearance_mask(left, UNIT_GRID, 0.1), expected)
    assert np.array_equal(clearance_mask(left, UNIT_GRID, 0.0), left)
    assert np.array_equal(clearance_mask(left, UNIT_GRID, 0.15), expected)
    expected[:, 3] = False  # exactly 0.2 m from the wall: the rim goes
    assert np.array_equal(clearance_mask(left, UNIT_GRID, 0.2), expected)


def test_the_floor_plan_caches_its_rooms(room_world):
    """One read-only raster per grid; seeds in the same room give the same Room object."""
    plan = FloorPlan(room_world)
    grid = Grid.from_size(6.0, 6.0, 0.02, origin_xy_m=(-3.0, -3.0))
    occupied = plan.occupied(grid)
    assert plan.occupied(grid) is occupied and not occupied.flags.writeable
    inside = plan.room(grid, [PLATE_XY])
    assert plan.room(grid, [(-1.5, 1.5)]) is inside
    assert not inside.mask.flags.writeable
    outside = plan.room(grid, [(2.6, 0.0)])
    assert outside is not inside and not (outside.mask & inside.mask).any()
    assert plan.is_free(grid, *PLATE_XY) and not plan.is_free(grid, ROOM_HALF_M + 0.05, 0.0)
    row, col = grid.cell_of(*PLATE_XY)
    assert inside.mask[row, col] and not inside.mask[grid.cell_of(2.6, 0.0)]
