"""Issue 13, section 3: floor for the robot beside a lone desk, and an explicit (on S) honoured.

Scenes (``tests/data/issue13/``), every expected answer computed here from their geometry:

* ``lone_desk.urdf``: only a desk top ``desk_surface``, a 1.2 x 0.6 m box centred at the origin,
  top at 0.74 m (no floor link, no walls); cup-1 stands on it at (0, -0.15) m, 0.15 m from
  the front edge. The PR2's base is a 0.668 m square (half width 0.334 m): a base centre
  closer than that to the desk's footprint puts the base under the desk at every yaw.
* ``touching_tables.urdf``: ``table_a_surface`` x [-1, 0] m, ``table_b_surface`` x [0, 1] m,
  both y [-0.4, 0.4] m with tops at 0.75 m (A's right edge is B's left edge); plate-1 on A at
  (-0.2, 0.25) m, 0.15 m from A's back edge and 0.2 m from the shared edge.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.world import load_scene

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"

DESK_HALF_XY_M = (0.6, 0.3)
CUP_ON_DESK_XY = (0.0, -0.15)
PR2_BASE_HALF_WIDTH_M = 0.334
#: The base rings the README promises: reach 0.2-1.0 m, see up to 3 m.
RINGS_M = {"reach": (0.2, 1.0), "see": (0.2, 3.0)}

TABLE_A = (-1.0, -0.4, 0.0, 0.4)  # xmin, ymin, xmax, ymax, m
TABLE_B = (0.0, -0.4, 1.0, 0.4)
TABLE_TOP_M = 0.75
PLATE_XY = (-0.2, 0.25)
#: cup.urdf: a cylinder of radius 0.04 m and height 0.1 m, its frame at the centre.
CUP_RADIUS_M = 0.04
CUP_HALF_HEIGHT_M = 0.05


def distance_to_rectangle(x: float, y: float, half_x: float, half_y: float) -> float:
    """Distance (m) from (x, y) to the axis-aligned rectangle centred at the origin."""
    dx = max(abs(x) - half_x, 0.0)
    dy = max(abs(y) - half_y, 0.0)
    return math.hypot(dx, dy)


def desk_scene(with_robot: bool) -> dict:
    scene: dict = {
        "environment": str(DATA / "lone_desk.urdf"),
        "objects": [{"name": "cup-1", "type": "cup", "position": list(CUP_ON_DESK_XY)}],
    }
    if with_robot:
        scene["robot"] = {"type": "pr2", "base": [0.0, -1.5, math.pi / 2]}
    return scene


def check_base_beside_desk(base: tuple[float, float, float], pose_z: float, goal: str) -> None:
    x, y, _yaw = base
    assert pose_z == pytest.approx(0.0, abs=1e-9)  # on the floor
    gap = distance_to_rectangle(x, y, *DESK_HALF_XY_M)
    assert gap >= PR2_BASE_HALF_WIDTH_M, (base, gap)
    r_min, r_max = RINGS_M[goal]
    d = math.hypot(x - CUP_ON_DESK_XY[0], y - CUP_ON_DESK_XY[1])
    assert r_min - 0.01 <= d <= r_max + 0.01, (base, d)


@pytest.fixture(scope="module")
def desk_world():
    with load_scene(desk_scene(with_robot=True), visual_shapes=False) as world:
        yield world


@pytest.mark.parametrize("goal", ["reach", "see"])
def test_a_base_pose_exists_beside_a_lone_desk(desk_world, goal):
    """A desk-only map leaves floor around the desk: the PR2 stands beside it, in the ring."""
    reasoner = SpatialReasoner(desk_world, seed=0)
    solution = reasoner.resolve(f"((to {goal}) (obj cup-1))").solutions[0]
    assert solution.base is not None
    check_base_beside_desk(solution.base, solution.pose_in_world.z, goal)


def test_a_robot_added_after_the_reasoner_still_finds_floor_beside_the_desk():
    """The extent is fixed when the reasoner is made; a world without a robot leaves the room."""
    with load_scene(desk_scene(with_robot=False), visual_shapes=False) as world:
        reasoner = SpatialReasoner(world, seed=0)
        world.add_robot("pr2", base=(0.0, -1.5, math.pi / 2))
        solution = reasoner.resolve("((to reach) (obj cup-1))").solutions[0]
        assert solution.base is not None
        check_base_beside_desk(solution.base, solution.pose_in_world.z, "reach")


# --- an explicit (on S) over the reference's own surface --------------------------------------


def left_of_plate_on_table_a() -> tuple[float, float]:
    """The unit 'left' of a viewer at the edge of table A closest to the plate, facing into A.

    Edges as (distance from the plate, length, inward normal); the closest wins, the longer on
    a tie. The viewer faces the inward normal; left is that turned by +90 degrees.
    """
    xmin, ymin, xmax, ymax = TABLE_A
    px, py = PLATE_XY
    edges = [
        (px - xmin, ymax - ymin, (1.0, 0.0)),
        (xmax - px, ymax - ymin, (-1.0, 0.0)),
        (py - ymin, xmax - xmin, (0.0, 1.0)),
        (ymax - py, xmax - xmin, (0.0, -1.0)),
    ]
    _, _, (fx, fy) = min(edges, key=lambda e: (round(e[0], 9), -e[1]))
    return (-fy, fx)


@pytest.fixture(scope="module")
def tables_world():
    scene = {
        "environment": str(DATA / "touching_tables.urdf"),
        "objects": [{"name": "plate-1", "type": "plate", "position": list(PLATE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


def test_left_of_a_plate_on_table_a_is_found_on_the_touching_table_b(tables_world):
    """(on table_b_surface) is the support: the cup stands on B, left of the plate on A."""
    left = left_of_plate_on_table_a()
    assert left == pytest.approx((1.0, 0.0))  # the back edge: left points into B
    reasoner = SpatialReasoner(tables_world, seed=0)
    result = reasoner.resolve("((left-of plate-1) (on table_b_surface) (for cup-1))", n=5)
    assert len(result.solutions) == 5
    xmin, ymin, xmax, ymax = TABLE_B
    r = CUP_RADIUS_M
    for placement in result.solutions:
        x, y, z = placement.pose_in_world.position
        assert placement.support == "table_b_surface"
        assert xmin + r - 1e-6 <= x <= xmax - r + 1e-6, (x, y)
        assert ymin + r - 1e-6 <= y <= ymax - r + 1e-6, (x, y)
        assert abs(z - CUP_HALF_HEIGHT_M - TABLE_TOP_M) <= 0.005, z
        dx, dy = x - PLATE_XY[0], y - PLATE_XY[1]
        cos = (dx * left[0] + dy * left[1]) / math.hypot(dx, dy)
        assert cos > math.cos(math.pi / 4), (x, y, cos)


def test_without_on_the_reference_own_table_stays_the_support(tables_world):
    """No (on S): the relation keeps to the plate's own table A, as before."""
    reasoner = SpatialReasoner(tables_world, seed=0)
    result = reasoner.resolve("((left-of plate-1) (for cup-1))", n=3)
    xmin, ymin, xmax, ymax = TABLE_A
    for placement in result.solutions:
        x, y, _z = placement.pose_in_world.position
        assert placement.support == "table_a_surface"
        assert xmin <= x <= xmax and ymin <= y <= ymax, (x, y)


# --- the costmap extent itself ------------------------------------------------------------------


def costmap_bounds(reasoner: SpatialReasoner) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` (m) of the reasoner's costmap, from its rule-base facts."""
    rb = reasoner.resolver.rule_base
    origin = next(iter(rb.query("(costmap-origin ?x ?y)")))
    size = next(iter(rb.query("(costmap-size ?w ?h)")))
    ox, oy = float(origin["?x"]), float(origin["?y"])
    return ox, oy, ox + float(size["?w"]), oy + float(size["?h"])


def test_the_desk_costmap_reaches_a_pr2_beyond_the_reach_ring(desk_world):
    """Desk plus 1.47 m: the reach ring's 1.0 m and the PR2 base's 0.472 m circumradius."""
    xmin, ymin, xmax, ymax = costmap_bounds(SpatialReasoner(desk_world, seed=0))
    margin = 1.0 + 0.47
    hx, hy = DESK_HALF_XY_M
    assert xmin <= -hx - margin + 1e-9 and xmax >= hx + margin - 1e-9
    assert ymin <= -hy - margin + 1e-9 and ymax >= hy + margin - 1e-9
    assert xmin > -hx - margin - 0.02 and ymax < hy + margin + 0.02  # one cell of rounding


def test_the_walled_built_in_kitchen_keeps_its_extent():
    """Walls on all four sides (outer faces x -4.1 / 2.1, y -2.6 / 3.6 m) plus 0.1 m, as before."""
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as world:
        bounds = costmap_bounds(SpatialReasoner(world, seed=0))
    assert bounds == pytest.approx((-4.2, -2.7, 2.2, 3.7), abs=1e-9)
