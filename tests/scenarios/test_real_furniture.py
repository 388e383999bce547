"""Issue 13 acceptance: real furniture (shelf boards, a round table, an L counter, a sink).

Scenes (``tests/data/issue13/``), every expected answer computed here from their geometry:

* ``shelf.urdf``: three boards, each a 0.40 x 1.0 x 0.02 m box centred at (0, 0) in xy, so
  x [-0.2, 0.2] m (depth) by y [-0.5, 0.5] m (width); tops at 0.10 m (``shelf_1_surface``),
  0.45 m (``shelf_2_surface``) and 0.80 m (``shelf_3_surface``); side panels just outside
  y = +-0.5 m and a back panel over x [0.2, 0.22] m, all standing on the floor. cup-1 stands
  on one board at (-0.08, 0.1) m: 0.12 m from the front edge x = -0.2 m, its closest edge
  (back 0.28 m, ends 0.4 and 0.6 m), so a viewer there faces +x and left is +y. Every board
  has the same footprint: only the height tells them apart.
* ``round_table.urdf``: the top ``round_table_surface`` is ONE cylinder, the disc of radius
  0.45 m around (0.3, -0.2) m with its top at 0.72 m; the corners of its bounding square lie up
  to 0.19 m off the table. plate-1 at (0.3, -0.5) m, 0.30 m from the centre towards -y (its
  own rim 0.02 m inside the table's): the closest rim point is (0.3, -0.65) m, where a viewer
  faces +y and right is +x; right of the plate and near it, the table's bounding square
  reaches beyond the disc.
* ``l_counter.urdf``: ONE link ``l_counter_surface`` with two boxes, tops at 0.90 m: A over
  x [0, 2.0] y [0, 0.6] m and B over x [0, 0.6] y [0.6, 2.0] m, an L of 2.04 m^2. The L's
  bounding square is 4 m^2: its missing corner x (0.6, 2.0] y (0.6, 2.0] m is no counter.
* the IAI kitchen (``../shared/testdata``, skipped when absent): the box of
  ``sink_area_surface`` runs under the basin ``sink_area_sink``, whose xy box is computed here
  from the URDF's joints and the vertices of its mesh ``Sink.obj``.

Footprints are checked on points sampled over the placed object's shape (its disc; a 7 x 7
lattice over a box), turned by the pose's yaw; the shapes' numbers are written below from the
type's URDF in ``src/spatial_designators/data/urdf/``.
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from spatial_designators import SpatialReasoner, describe
from spatial_designators.cli import main
from spatial_designators.pose import Pose
from spatial_designators.world import World, load_scene

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"

#: cup.urdf: a cylinder of radius 0.04 m and height 0.1 m, its frame at the centre.
CUP_RADIUS_M = 0.04
CUP_HALF_HEIGHT_M = 0.05
#: mug.urdf: a body cylinder of radius 0.04 m and height 0.095 m, its frame at the body's
#: centre; the handle, a 0.03 x 0.012 x 0.06 m box centred at (0.054, 0, 0), is higher than
#: the body's bottom, so the body's bottom is the mug's lowest point.
MUG_RADIUS_M = 0.04
MUG_HALF_HEIGHT_M = 0.0475
MUG_HANDLE_CENTER_XY_M = (0.054, 0.0)
MUG_HANDLE_HALF_XY_M = (0.015, 0.006)
#: fork.urdf: a 0.2 x 0.027 x 0.016 m box, its frame at the centre, tines towards +x.
FORK_HALF_XY_M = (0.1, 0.0135)
FORK_HALF_HEIGHT_M = 0.008
#: plate.urdf: a cylinder of radius 0.13 m and height 0.02 m, its frame at the centre.
PLATE_RADIUS_M = 0.13

HALF_HEIGHT_M = {"cup": CUP_HALF_HEIGHT_M, "mug": MUG_HALF_HEIGHT_M, "fork": FORK_HALF_HEIGHT_M}
REST_TOLERANCE_M = 0.005
INSIDE_TOLERANCE_M = 1e-3

BOARD = (-0.2, -0.5, 0.2, 0.5)  # xmin, ymin, xmax, ymax of every shelf board, m
BOARD_TOP_M = {"shelf_1_surface": 0.10, "shelf_2_surface": 0.45, "shelf_3_surface": 0.80}
CUP_ON_BOARD_XY = (-0.08, 0.1)

TABLE_CENTER_XY = (0.3, -0.2)
TABLE_RADIUS_M = 0.45
TABLE_TOP_M = 0.72
PLATE_ON_TABLE_XY = (0.3, -0.5)
#: The disc may be kept as a polygon: the normal of its edge closest to the plate is then
#: within half an edge's angle of the radial one; this much slack (radians) covers 18 edges.
DISC_EDGE_SLACK_RAD = math.radians(10.0)

L_BOX_A = (0.0, 0.0, 2.0, 0.6)  # xmin, ymin, xmax, ymax, m
L_BOX_B = (0.0, 0.6, 0.6, 2.0)
L_TOP_M = 0.90

#: The IAI sink basin's xy box (x [1.277, 1.782], y [-0.612, 0.252] m), as measured from the
#: URDF's mesh; the test recomputes it from the URDF and checks it against these numbers.
SINK_XY_BOX = (1.277, -0.612, 1.782, 0.252)
#: ``../shared/testdata/PROVENANCE.md``: the surface box ``sink_area_surface`` tops at 0.85 m,
#: the counter's mesh ``sink_area`` at 0.8547 m under a downward ray (either is the real top).
SINK_COUNTER_TOPS_M = (0.85, 0.8547)


# --- footprints -------------------------------------------------------------------------------


def disc_points(radius_m: float, center_xy: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """The centre and three rings of 24 points over a disc, ``(73, 2)``, m."""
    angles = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
    rings = [
        np.column_stack([r * np.cos(angles), r * np.sin(angles)])
        for r in (radius_m / 3, 2 * radius_m / 3, radius_m)
    ]
    return np.vstack([np.zeros((1, 2)), *rings]) + np.asarray(center_xy)


def box_points(
    half_xy_m: tuple[float, float], center_xy: tuple[float, float] = (0.0, 0.0)
) -> np.ndarray:
    """A 7 x 7 lattice over a rectangle, corners included, ``(49, 2)``, m."""
    u = np.linspace(-half_xy_m[0], half_xy_m[0], 7)
    v = np.linspace(-half_xy_m[1], half_xy_m[1], 7)
    uu, vv = np.meshgrid(u, v)
    return np.column_stack([uu.ravel(), vv.ravel()]) + np.asarray(center_xy)


FOOTPRINT_IN_OBJECT = {
    "cup": disc_points(CUP_RADIUS_M),
    "mug": np.vstack(
        [disc_points(MUG_RADIUS_M), box_points(MUG_HANDLE_HALF_XY_M, MUG_HANDLE_CENTER_XY_M)]
    ),
    "fork": box_points(FORK_HALF_XY_M),
}


def footprint_in_world(type_name: str, pose: Pose) -> np.ndarray:
    """The type's footprint points turned by the pose's yaw and moved to its xy, ``(N, 2)``."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    rotation = np.array([[c, -s], [s, c]])
    return FOOTPRINT_IN_OBJECT[type_name] @ rotation.T + np.array([pose.x, pose.y])


def in_box(x: float, y: float, box: tuple[float, float, float, float], tol: float) -> bool:
    xmin, ymin, xmax, ymax = box
    return xmin - tol <= x <= xmax + tol and ymin - tol <= y <= ymax + tol


def inside_l(x: float, y: float, tol: float = INSIDE_TOLERANCE_M) -> bool:
    """Whether (x, y), m, lies on the L counter: in box A or in box B."""
    return in_box(x, y, L_BOX_A, tol) or in_box(x, y, L_BOX_B, tol)


def points_outside(points: np.ndarray, inside) -> list[tuple[float, float]]:
    """The points (rounded to 0.1 mm) for which ``inside(x, y)`` is false."""
    pairs = ((float(x), float(y)) for x, y in points)
    return [(round(x, 4), round(y, 4)) for x, y in pairs if not inside(x, y)]


def check_rests_on(type_name: str, pose: Pose, top_m: float) -> None:
    bottom = pose.z - HALF_HEIGHT_M[type_name]
    assert abs(bottom - top_m) <= REST_TOLERANCE_M, (
        f"{type_name} at {pose} has its bottom at {bottom:.4f} m, not on the top at {top_m} m"
    )


def inward_normal_of_closest_edge(
    box: tuple[float, float, float, float], xy: tuple[float, float]
) -> tuple[float, float]:
    """The inward normal of the box edge closest to ``xy`` (the longer on a tie), m.

    A viewer at that edge faces the normal; left is the normal turned by +90 degrees.
    """
    xmin, ymin, xmax, ymax = box
    px, py = xy
    edges = [
        (px - xmin, ymax - ymin, (1.0, 0.0)),
        (xmax - px, ymax - ymin, (-1.0, 0.0)),
        (py - ymin, xmax - xmin, (0.0, 1.0)),
        (ymax - py, xmax - xmin, (0.0, -1.0)),
    ]
    _, _, normal = min(edges, key=lambda e: (round(e[0], 9), -e[1]))
    return normal


# --- the shelf: relations and (on S) keep to the reference's own board -------------------------


@pytest.fixture(scope="module", params=list(BOARD_TOP_M))
def shelf_world(request):
    """The shelf with cup-1 on one board (the lowest, the middle, the top one: the control)."""
    board = request.param
    scene = {
        "environment": str(DATA / "shelf.urdf"),
        "objects": [
            {"name": "cup-1", "type": "cup", "position": list(CUP_ON_BOARD_XY), "surface": board}
        ],
    }
    with load_scene(scene, visual_shapes=False) as world:
        cup = world.object_pose("cup-1")  # the scene itself, not the logic under test
        assert cup.z - CUP_HALF_HEIGHT_M == pytest.approx(BOARD_TOP_M[board], abs=1e-6), cup
        yield board, world


def test_left_of_a_cup_on_a_board_stays_on_that_board(shelf_world):
    """The mug rests on the cup's own board, inside it, left of the cup (+y from the front)."""
    board, world = shelf_world
    fx, fy = inward_normal_of_closest_edge(BOARD, CUP_ON_BOARD_XY)
    assert (fx, fy) == (1.0, 0.0)  # the front edge x = -0.2: the viewer faces +x
    left = (-fy, fx)
    reasoner = SpatialReasoner(world, seed=0)
    result = reasoner.resolve("((left-of cup-1) (near cup-1) (for mug-1))", n=5)
    assert len(result.solutions) == 5
    for placement in result.solutions:
        pose = placement.pose_in_world
        assert placement.support == board, (pose, f"support {placement.support!r}, not {board}")
        check_rests_on("mug", pose, BOARD_TOP_M[board])
        outside = points_outside(
            footprint_in_world("mug", pose), lambda x, y: in_box(x, y, BOARD, 1e-6)
        )
        assert not outside, (pose, f"{len(outside)} footprint points off the board", outside[:4])
        dx, dy = pose.x - CUP_ON_BOARD_XY[0], pose.y - CUP_ON_BOARD_XY[1]
        assert dx * left[0] + dy * left[1] > 0.0, (pose, "not left of cup-1 (+y)")


def test_on_a_board_is_that_board(shelf_world):
    """(on shelf_k_surface) rests the cup on board k: its support is named, never None."""
    board, world = shelf_world
    result = SpatialReasoner(world, seed=0).resolve(f"((on {board}) (for cup-2))", n=5)
    assert len(result.solutions) == 5
    for placement in result.solutions:
        pose = placement.pose_in_world
        assert placement.support == board, (pose, f"support {placement.support!r}, not {board}")
        check_rests_on("cup", pose, BOARD_TOP_M[board])
        outside = points_outside(
            footprint_in_world("cup", pose), lambda x, y: in_box(x, y, BOARD, 1e-6)
        )
        assert not outside, (pose, f"{len(outside)} footprint points off the board", outside[:4])


def test_describe_a_mug_left_of_the_cup_on_its_board(shelf_world):
    """A mug put at a resolved left-of pose is described as left of cup-1 and on its board."""
    board, world = shelf_world
    reasoner = SpatialReasoner(world, seed=0)
    placement = reasoner.resolve("((left-of cup-1) (near cup-1) (for mug-1))").solutions[0]
    pose = placement.pose_in_world
    world.add_object("mug-x", "mug", pose)
    try:
        bottom = world.object_pose("mug-x").z - MUG_HALF_HEIGHT_M
        relations = describe(world, "mug-x", "cup-1")
    finally:
        world.remove_object("mug-x")
    assert bottom == pytest.approx(BOARD_TOP_M[board], abs=REST_TOLERANCE_M), (
        pose,
        f"mug-x rests at {bottom:.4f} m, not on {board} at {BOARD_TOP_M[board]} m",
    )
    # "on" in describe means stacked on the reference since issue 14; the board is the support
    assert placement.support == board, (pose, placement.support)
    assert "left-of" in relations and "on" not in relations, (pose, sorted(relations))
    assert "right-of" not in relations, (pose, sorted(relations))


# --- the round table: the disc, not its bounding square ------------------------------------------


def check_cup_on_the_round_table(placement) -> None:
    pose = placement.pose_in_world
    assert placement.support == "round_table_surface", (pose, f"support {placement.support!r}")
    reach = math.hypot(pose.x - TABLE_CENTER_XY[0], pose.y - TABLE_CENTER_XY[1]) + CUP_RADIUS_M
    assert reach <= TABLE_RADIUS_M + INSIDE_TOLERANCE_M, (
        f"cup at {pose} reaches {reach:.4f} m from the table's centre (radius {TABLE_RADIUS_M})"
    )
    check_rests_on("cup", pose, TABLE_TOP_M)


@pytest.fixture(scope="module")
def round_table_world():
    scene = {
        "environment": str(DATA / "round_table.urdf"),
        "objects": [{"name": "plate-1", "type": "plate", "position": list(PLATE_ON_TABLE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


def test_on_the_round_table_keeps_every_cup_on_the_disc(round_table_world):
    """30 cups on the table: each cup's disc lies inside the table's disc, resting at 0.72 m."""
    reasoner = SpatialReasoner(round_table_world, seed=0)
    result = reasoner.resolve("((on round_table_surface) (for cup-1))", n=30)
    assert len(result.solutions) == 30
    for placement in result.solutions:
        check_cup_on_the_round_table(placement)


def test_right_of_a_plate_on_the_round_table_stays_on_the_disc(round_table_world):
    """Right of the plate as seen from the rim point closest to it (+x), and on the disc."""
    px, py = PLATE_ON_TABLE_XY
    cx, cy = TABLE_CENTER_XY
    out = math.hypot(px - cx, py - cy)
    fx, fy = (cx - px) / out, (cy - py) / out  # inward normal at the closest rim point
    assert (fx, fy) == pytest.approx((0.0, 1.0))
    assert out + PLATE_RADIUS_M <= TABLE_RADIUS_M  # the scene: the plate is on the table
    right = (fy, -fx)
    reasoner = SpatialReasoner(round_table_world, seed=0)
    result = reasoner.resolve("((right-of plate-1) (near plate-1) (for cup-1))", n=10)
    assert len(result.solutions) == 10
    for placement in result.solutions:
        check_cup_on_the_round_table(placement)
        pose = placement.pose_in_world
        dx, dy = pose.x - px, pose.y - py
        cos = (dx * right[0] + dy * right[1]) / math.hypot(dx, dy)
        assert cos > -math.sin(DISC_EDGE_SLACK_RAD), (pose, "not right of plate-1 (+x)", cos)


# --- the L counter: the union, not its bounding square -------------------------------------------


@pytest.fixture(scope="module")
def l_counter_world():
    with load_scene({"environment": str(DATA / "l_counter.urdf")}, visual_shapes=False) as world:
        yield world


@pytest.mark.parametrize(("type_name", "n"), [("mug", 30), ("fork", 20)])
def test_on_the_l_counter_keeps_every_footprint_on_the_l(l_counter_world, type_name, n):
    """Every footprint point lies in box A or box B (none in the missing corner), at 0.90 m."""
    reasoner = SpatialReasoner(l_counter_world, seed=0)
    result = reasoner.resolve(f"((on l_counter_surface) (for {type_name}-1))", n=n)
    assert len(result.solutions) == n
    for placement in result.solutions:
        pose = placement.pose_in_world
        assert placement.support == "l_counter_surface", (pose, f"support {placement.support!r}")
        outside = points_outside(footprint_in_world(type_name, pose), inside_l)
        assert not outside, (pose, f"{len(outside)} footprint points off the L", outside[:4])
        check_rests_on(type_name, pose, L_TOP_M)


# --- the IAI sink counter: no cup in the basin ---------------------------------------------------


def origin_matrix(element: ET.Element | None) -> np.ndarray:
    """The 4 x 4 transform of a URDF ``<origin xyz rpy>`` (fixed axes: R = Rz Ry Rx)."""
    if element is None:
        return np.eye(4)
    x, y, z = (float(v) for v in element.get("xyz", "0 0 0").split())
    roll, pitch, yaw = (float(v) for v in element.get("rpy", "0 0 0").split())
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    m = np.eye(4)
    m[:3, :3] = (
        np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
        @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    )
    m[:3, 3] = (x, y, z)
    return m


def link_mesh_xy_box(
    urdf: Path, link_name: str, packages: dict[str, Path]
) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` (m) of a link's collision mesh vertices in the URDF root.

    Read with ElementTree and the OBJ's ``v`` lines: the joint chain composed from the link up
    to the root, then the collision origin; no code of the library.
    """
    robot = ET.parse(urdf).getroot()
    parent_joint = {j.find("child").get("link"): j for j in robot.findall("joint")}
    link = next(e for e in robot.findall("link") if e.get("name") == link_name)
    collision = link.find("collision")
    pose = origin_matrix(collision.find("origin"))
    name = link_name
    while name in parent_joint:
        joint = parent_joint[name]
        pose = origin_matrix(joint.find("origin")) @ pose
        name = joint.find("parent").get("link")
    filename = collision.find("geometry/mesh").get("filename")
    package, relative = filename.removeprefix("package://").split("/", 1)
    lines = (packages[package] / relative).read_text().splitlines()
    vertices = np.array([[float(v) for v in s.split()[1:4]] for s in lines if s.startswith("v ")])
    in_root = vertices @ pose[:3, :3].T + pose[:3, 3]
    (xmin, ymin), (xmax, ymax) = in_root[:, :2].min(axis=0), in_root[:, :2].max(axis=0)
    return float(xmin), float(ymin), float(xmax), float(ymax)


def distance_to_box(x: float, y: float, box: tuple[float, float, float, float]) -> float:
    """Distance (m) from (x, y) to the axis-aligned box; 0 inside it."""
    xmin, ymin, xmax, ymax = box
    return math.hypot(max(xmin - x, 0.0, x - xmax), max(ymin - y, 0.0, y - ymax))


@pytest.mark.shared
def test_cups_on_the_iai_sink_counter_stay_out_of_the_basin(shared_testdata):
    """20 cups on sink_area_surface: none overlaps the basin's box, all rest on the counter."""
    root = shared_testdata / "iai_kitchen"
    urdf, packages = root / "kitchen.urdf", {"iai_kitchen": root / "iai_kitchen"}
    sink = link_mesh_xy_box(urdf, "sink_area_sink", packages)
    assert sink == pytest.approx(SINK_XY_BOX, abs=1e-3)
    with World(visual_shapes=False) as world:
        world.add_environment(urdf, packages)
        reasoner = SpatialReasoner(world, seed=0)
        result = reasoner.resolve("((on sink_area_surface) (for cup-1))", n=20)
    assert len(result.solutions) == 20
    for placement in result.solutions:
        pose = placement.pose_in_world
        assert placement.support == "sink_area_surface", (pose, f"support {placement.support!r}")
        gap = distance_to_box(pose.x, pose.y, sink)
        assert gap >= CUP_RADIUS_M - INSIDE_TOLERANCE_M, (
            pose,
            f"the cup's centre is {gap:.4f} m from the sink's box (radius {CUP_RADIUS_M} m)",
        )
        bottom = pose.z - CUP_HALF_HEIGHT_M
        assert any(abs(bottom - top) <= REST_TOLERANCE_M for top in SINK_COUNTER_TOPS_M), (
            pose,
            f"bottom at {bottom:.4f} m, counter tops {SINK_COUNTER_TOPS_M}",
        )


# --- inspect --json: per-surface shape fields -----------------------------------------------------


def corners(box: tuple[float, float, float, float]) -> list[tuple[float, float]]:
    xmin, ymin, xmax, ymax = box
    return [(xmin, ymin), (xmax, ymin), (xmax, ymax), (xmin, ymax)]


def near_the_disc(x: float, y: float) -> bool:
    """Whether (x, y) lies on the table's disc grown by 1 % (a polygon's vertices may be out)."""
    return math.hypot(x - TABLE_CENTER_XY[0], y - TABLE_CENTER_XY[1]) <= 1.01 * TABLE_RADIUS_M


@dataclass(frozen=True)
class ExpectedSurface:
    """What ``inspect --json`` must say of one surface.

    Attributes:
        shape: ``"box"``, ``"disc"`` or ``"union"``.
        area_m2: The region's area, m^2 (the outline's too, within 1 %).
        height_m: The top's z, m.
        level: Its rank from the lowest surface of the scene (0).
        inside: Whether an outline vertex (x, y), m, lies on the region.
        corners_xy: Vertices the outline must have (none for the disc: a polygon of it may
            start anywhere, inscribed or not, so its vertices may lie within 1 % of the rim).
    """

    shape: str
    area_m2: float
    height_m: float
    level: int
    inside: Callable[[float, float], bool]
    corners_xy: tuple[tuple[float, float], ...] = ()


EXPECTED_SURFACES = {
    "shelf.urdf": {
        board: ExpectedSurface(
            "box", 0.4 * 1.0, top, level, lambda x, y: in_box(x, y, BOARD, 1e-6), corners(BOARD)
        )
        for level, (board, top) in enumerate(BOARD_TOP_M.items())
    },
    "round_table.urdf": {
        "round_table_surface": ExpectedSurface(
            "disc", math.pi * TABLE_RADIUS_M**2, TABLE_TOP_M, 0, near_the_disc
        )
    },
    "l_counter.urdf": {
        "l_counter_surface": ExpectedSurface(
            "union",
            2.0 * 0.6 + 0.6 * 1.4,
            L_TOP_M,
            0,
            lambda x, y: inside_l(x, y, 1e-6),
            ((0.0, 0.0), (2.0, 0.0), (2.0, 0.6), (0.6, 0.6), (0.6, 2.0), (0.0, 2.0)),
        )
    },
}
NEW_FIELDS = {"shape", "vertex_count", "area", "height", "level", "holes", "outline"}


def ring_vertices(ring: list[list[float]]) -> np.ndarray:
    """A ring's distinct vertices (a closing repeat of the first one dropped), ``(N, 2)``, m."""
    points = np.asarray(ring, dtype=float).reshape(-1, 2)
    if len(points) > 1 and math.dist(points[0], points[-1]) < 1e-9:
        points = points[:-1]
    return points


def shoelace_area(points: np.ndarray) -> float:
    """Area (m^2) of the polygon with vertices ``points``, ``(N, 2)``, m."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))


@pytest.mark.parametrize("urdf", list(EXPECTED_SURFACES))
def test_inspect_json_reports_each_surface_region(urdf, tmp_path, capsys):
    """shape, vertex_count, area, height, level, holes and outline describe the true region."""
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"environment": str(DATA / urdf)}))
    assert main(["inspect", str(scene), "--json"]) == 0
    surfaces = {s["name"]: s for s in json.loads(capsys.readouterr().out)["surfaces"]}
    assert set(surfaces) == set(EXPECTED_SURFACES[urdf])
    for name, expected in EXPECTED_SURFACES[urdf].items():
        s = surfaces[name]
        assert not NEW_FIELDS - set(s), (name, "missing", sorted(NEW_FIELDS - set(s)), s)
        assert s["shape"] == expected.shape, (name, s["shape"])
        assert s["area"] == pytest.approx(expected.area_m2, rel=0.01), (name, s["area"])
        assert s["height"] == pytest.approx(expected.height_m, abs=1e-6), (name, s["height"])
        assert s["level"] == expected.level, (name, s["level"])
        assert s["holes"] == [], (name, s["holes"])
        assert len(s["outline"]) == 1, (name, s["outline"])
        ring = ring_vertices(s["outline"][0])
        assert type(s["vertex_count"]) is int, (name, s["vertex_count"])
        assert s["vertex_count"] == len(ring), (name, s["vertex_count"], ring.tolist())
        assert shoelace_area(ring) == pytest.approx(expected.area_m2, rel=0.01), (name, ring)
        assert not points_outside(ring, expected.inside), (name, ring.tolist())
        for corner in expected.corners_xy:
            assert np.hypot(*(ring - corner).T).min() < 1e-6, (name, corner, ring.tolist())
        if expected.shape == "box":
            assert s["vertex_count"] == 4, (name, ring.tolist())
        if expected.shape == "union":  # 6 corners, perhaps a collinear point on y = 0.6
            assert s["vertex_count"] >= 6, (name, ring.tolist())
        if expected.shape == "disc":  # every vertex within 1 % of the rim
            radii = np.hypot(ring[:, 0] - TABLE_CENTER_XY[0], ring[:, 1] - TABLE_CENTER_XY[1])
            assert radii.min() >= 0.99 * TABLE_RADIUS_M, (name, radii.min(), ring.tolist())
