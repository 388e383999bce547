"""``(aligned-with R)`` and ``(facing R)`` (issue 14): poses checked with the geometry below.

Every expected value is computed here from the URDF numbers, never by the code under test:

* the built-in kitchen's island ``kitchen_island_surface`` (``data/urdf/kitchen.urdf``): a box
  0.8 x 2.45 m centred at (-1.0675, 1.7192), yaw 0, top 0.861 m: x [-1.4675, -0.6675] m,
  y [0.4942, 2.9442] m;
* ``tests/data/issue13/round_table.urdf``: the disc of radius 0.45 m around (0.3, -0.2), top
  0.72 m; ``l_counter.urdf``: box A x [0, 2] y [0, 0.6] m and box B x [0, 0.6] y [0.6, 2] m,
  tops 0.90 m (its bounding square is 2 x 2 m, so no edge is preferred for its length);
* ``mug.urdf``: a body cylinder of radius 0.04 m, height 0.095 m, its frame at the body's
  centre, and a handle box 0.03 x 0.012 x 0.06 m at (0.054, 0, 0): **the handle is on +x**, so
  ``facing`` points a mug's handle at R. Its bounding box spans x [-0.04, 0.069] m, so its
  centre is 0.0145 m along the mug's +x from the frame. ``cup.urdf``: a cylinder of radius
  0.04 m, height 0.1 m; ``plate.urdf``: radius 0.13 m; ``fork.urdf``: 0.2 x 0.027 m;
  ``cereal.urdf``: a box (orientation does not matter, no handle).

The row line of ``aligned-with`` runs through R's bounding-box centre parallel to the edge of
R's support closest to that centre (the scenes keep that edge unambiguous); the lateral offset
is the distance of the placed object's bounding-box centre from the line. ``facing`` is
measured from the placed object's frame origin, where its +x axis starts.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.pose import Pose, quaternion_from_yaw
from spatial_designators.relations.contract import subject_of
from spatial_designators.relations.rules_alignment import AlignedWith, Facing
from spatial_designators.world import load_scene

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"
URDF = Path(__file__).resolve().parents[2] / "src" / "spatial_designators" / "data" / "urdf"
SEEDS = range(20)

#: knowledge settings (default.toml), written here
ALIGNED_OFFSET_M = 0.03
ALIGNED_TOLERANCE_RAD = math.radians(10.0)
FACING_TOLERANCE_RAD = math.radians(15.0)
DIRECTIONAL_CONE_RAD = math.radians(60.0)

ISLAND = "kitchen_island_surface"
ISLAND_BOX = (-1.4675, 0.4942, -0.6675, 2.9442)  # xmin, ymin, xmax, ymax, m
ISLAND_TOP_M = 0.861
PLATE_XY = (-1.0, 1.5)
MUG_1_XY, MUG_1_YAW = (-1.0, 2.3), 0.5
CUP_1_XY = (-0.9, 1.0)

TABLE_CENTER_XY = (0.3, -0.2)
TABLE_RADIUS_M = 0.45
TABLE_TOP_M = 0.72

L_BOX_A = (0.0, 0.0, 2.0, 0.6)
L_BOX_B = (0.0, 0.6, 0.6, 2.0)
L_TOP_M = 0.90
L_CUP_XY = (1.5, 0.2)  # on arm A: 0.2 m from y = 0, 0.4 from y = 0.6, 0.5 from x = 2
L_MUG_XY, L_MUG_YAW = (0.15, 1.4), 1.0  # on arm B: nearest x = 0

MUG_RADIUS_M = 0.04
MUG_HALF_HEIGHT_M = 0.0475
MUG_HANDLE_CENTER_X_M = 0.054
MUG_HANDLE_HALF_XY_M = (0.015, 0.006)
MUG_BOX_CENTER_X_M = 0.5 * (-0.04 + 0.069)
CUP_RADIUS_M = 0.04
CUP_HALF_HEIGHT_M = 0.05
PLATE_RADIUS_M = 0.13
REST_TOLERANCE_M = 0.005
INSIDE_TOLERANCE_M = 1e-3

#: near radii from the knowledge (sizes, paddings, width factor 1; reference 5.4):
#: cup-cup: 0.04 + 0.1 + 0.1 + 0.04 = 0.28 .. + (0.08 + 0.08) / 2 = 0.36 m;
#: plate-mug (mug size 0.109 - 0.04 handle): 0.13 + 0.005 + 0.01 + 0.0345 = 0.1795
#: .. + (0.26 + 0.069) / 2 = 0.344 m.
CUP_NEAR_CUP_M = (0.28, 0.36)
MUG_NEAR_PLATE_M = (0.1795, 0.344)

ROBOT_BASE = (-0.1, 1.7, math.pi)  # x, y (m), yaw (rad): beyond the island's back edge


# --- hand geometry -----------------------------------------------------------------------------


def register(reasoner: SpatialReasoner) -> SpatialReasoner:
    """Add the two relations unless the reasoner has them built in."""
    for relation in (AlignedWith(), Facing()):
        if relation.key not in reasoner.context.relations:
            reasoner.register_relation(relation)
    return reasoner


def reasoner_for(world, seed: int = 0) -> SpatialReasoner:
    return register(SpatialReasoner(world, seed=seed))


def box_centre_xy(type_name: str, x: float, y: float, yaw: float) -> tuple[float, float]:
    """The bounding-box centre of an object whose frame is at (x, y, yaw), m."""
    offset = MUG_BOX_CENTER_X_M if type_name == "mug" else 0.0
    return (x + offset * math.cos(yaw), y + offset * math.sin(yaw))


def inward_normal(box: tuple[float, float, float, float], xy: tuple[float, float]):
    """The inward normal of the box edge closest to ``xy`` (a unique one in these scenes)."""
    xmin, ymin, xmax, ymax = box
    px, py = xy
    edges = sorted(
        [
            (px - xmin, (1.0, 0.0)),
            (xmax - px, (-1.0, 0.0)),
            (py - ymin, (0.0, 1.0)),
            (ymax - py, (0.0, -1.0)),
        ]
    )
    assert edges[0][0] < edges[1][0] - 1e-3, ("ambiguous closest edge", xy, edges[:2])
    return edges[0][1]


def lateral_offset(point, line_point, normal) -> float:
    """Distance (m) of ``point`` from the line through ``line_point`` across ``normal``."""
    return abs((point[0] - line_point[0]) * normal[0] + (point[1] - line_point[1]) * normal[1])


def angle_diff(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2.0 * math.pi))


def mug_points(pose: Pose) -> np.ndarray:
    """Points over the mug's body disc and handle box, turned by the yaw, ``(N, 2)``, m."""
    angles = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
    body = [np.zeros((1, 2))] + [
        np.column_stack([r * np.cos(angles), r * np.sin(angles)])
        for r in (MUG_RADIUS_M / 2, MUG_RADIUS_M)
    ]
    u = np.linspace(-MUG_HANDLE_HALF_XY_M[0], MUG_HANDLE_HALF_XY_M[0], 5) + MUG_HANDLE_CENTER_X_M
    v = np.linspace(-MUG_HANDLE_HALF_XY_M[1], MUG_HANDLE_HALF_XY_M[1], 3)
    uu, vv = np.meshgrid(u, v)
    local = np.vstack([*body, np.column_stack([uu.ravel(), vv.ravel()])])
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return local @ np.array([[c, s], [-s, c]]) + np.array([pose.x, pose.y])


def in_box(x: float, y: float, box, tol: float = INSIDE_TOLERANCE_M) -> bool:
    xmin, ymin, xmax, ymax = box
    return xmin - tol <= x <= xmax + tol and ymin - tol <= y <= ymax + tol


def check_rests(pose: Pose, half_height_m: float, top_m: float) -> None:
    bottom = pose.z - half_height_m
    assert abs(bottom - top_m) <= REST_TOLERANCE_M, (pose, f"bottom {bottom:.4f}, top {top_m}")


def described(reasoner: SpatialReasoner, world, name: str, type_name: str, pose: Pose, ref: str):
    """The relations ``describe`` finds for the object put at ``pose`` (then removed)."""
    world.add_object(name, type_name, pose)
    try:
        return reasoner.describe(name, ref)
    finally:
        world.remove_object(name)


# --- the mug model -----------------------------------------------------------------------------


def test_the_mug_handle_is_on_plus_x():
    """mug.urdf: the second collision (the handle) is centred on +x, on the x axis."""
    root = ET.parse(URDF / "mug.urdf").getroot()
    origins = [c.find("origin").get("xyz") for c in root.iter("collision")]
    handle = [tuple(map(float, xyz.split())) for xyz in origins][1]
    assert handle == (MUG_HANDLE_CENTER_X_M, 0.0, 0.0)


# --- the built-in kitchen ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def kitchen():
    scene = {
        "environment": "kitchen",
        "objects": [
            {"name": "plate-1", "type": "plate", "position": list(PLATE_XY)},
            {"name": "mug-1", "type": "mug", "position": list(MUG_1_XY), "yaw": MUG_1_YAW},
            {"name": "cup-1", "type": "cup", "position": list(CUP_1_XY)},
        ],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


def check_on_island_mug(pose: Pose) -> None:
    outside = [(x, y) for x, y in mug_points(pose) if not in_box(x, y, ISLAND_BOX)]
    assert not outside, (pose, "mug footprint off the island", outside[:3])
    check_rests(pose, MUG_HALF_HEIGHT_M, ISLAND_TOP_M)


def test_facing_a_plate_on_the_island_20_seeds(kitchen):
    """The mug's +x (its handle) points at the plate's centre, within 15 deg; on the island."""
    for seed in SEEDS:
        reasoner = reasoner_for(kitchen, seed)
        d = f"((on {ISLAND}) (facing plate-1) (for mug-2))"
        pose = reasoner.resolve(d).solutions[0].pose_in_world
        to_plate = math.atan2(PLATE_XY[1] - pose.y, PLATE_XY[0] - pose.x)
        assert angle_diff(pose.yaw, to_plate) <= FACING_TOLERANCE_RAD, (seed, pose, to_plate)
        check_on_island_mug(pose)
        assert "facing" in described(reasoner, kitchen, "mug-2", "mug", pose, "plate-1"), seed


def test_facing_gives_exactly_the_direction(kitchen):
    """One yaw per cell, atan2 from the frame to the target: a point (x y) too."""
    reasoner = reasoner_for(kitchen)
    target = (0.5, 1.0)
    result = reasoner.resolve(f"((on {ISLAND}) (facing (0.5 1.0)) (for mug-2))", n=10)
    for placement in result.solutions:
        pose = placement.pose_in_world
        to_target = math.atan2(target[1] - pose.y, target[0] - pose.x)
        assert angle_diff(pose.yaw, to_target) < 1e-6, (pose, to_target)


def test_aligned_with_a_mug_on_the_island_20_seeds(kitchen):
    """mug-2 has mug-1's yaw and its centre within 3 cm of mug-1's row (along the back edge)."""
    ref_centre = box_centre_xy("mug", *MUG_1_XY, MUG_1_YAW)
    normal = inward_normal(ISLAND_BOX, ref_centre)
    assert normal == (-1.0, 0.0)  # the back edge x = -0.6675: the row runs along y
    for seed in SEEDS:
        reasoner = reasoner_for(kitchen, seed)
        pose = reasoner.resolve("((aligned-with mug-1) (for mug-2))").solutions[0].pose_in_world
        centre = box_centre_xy("mug", pose.x, pose.y, pose.yaw)
        offset = lateral_offset(centre, ref_centre, normal)
        assert offset <= ALIGNED_OFFSET_M + 1e-9, (seed, pose, offset)
        assert angle_diff(pose.yaw, MUG_1_YAW) <= ALIGNED_TOLERANCE_RAD, (seed, pose)
        check_on_island_mug(pose)
        assert "aligned-with" in described(reasoner, kitchen, "mug-2", "mug", pose, "mug-1")


def test_the_aligned_costmap_is_the_band(kitchen):
    """Its non-zero cells lie within 3 cm of mug-1's row, and it spans the island along it."""
    ref_centre = box_centre_xy("mug", *MUG_1_XY, MUG_1_YAW)
    cm = reasoner_for(kitchen).costmap("((aligned-with mug-1) (for mug-2))")
    rows, cols = np.nonzero(cm.window_matrix)
    xs, ys = cm.window.xs[cols], cm.window.ys[rows]
    assert np.abs(xs - ref_centre[0]).max() <= ALIGNED_OFFSET_M + 1e-9
    assert ys.min() < ISLAND_BOX[1] + 0.1 and ys.max() > ISLAND_BOX[3] - 0.1


def test_aligned_with_and_near_a_cup_20_seeds(kitchen):
    """A row of cups: cup-2 on cup-1's row (along y) and within cup-1's near ring."""
    normal = inward_normal(ISLAND_BOX, CUP_1_XY)
    assert normal == (-1.0, 0.0)
    for seed in SEEDS:
        reasoner = reasoner_for(kitchen, seed)
        d = "((aligned-with cup-1) (near cup-1) (for cup-2))"
        pose = reasoner.resolve(d).solutions[0].pose_in_world
        assert lateral_offset((pose.x, pose.y), CUP_1_XY, normal) <= ALIGNED_OFFSET_M + 1e-9
        distance = math.dist((pose.x, pose.y), CUP_1_XY)
        lo, hi = CUP_NEAR_CUP_M
        assert lo - 1e-9 <= distance <= hi + 1e-9, (seed, pose, distance)
        assert in_box(pose.x, pose.y, ISLAND_BOX, -CUP_RADIUS_M + INSIDE_TOLERANCE_M)
        check_rests(pose, CUP_HALF_HEIGHT_M, ISLAND_TOP_M)
        held = described(reasoner, kitchen, "cup-2", "cup", pose, "cup-1")
        assert {"aligned-with", "near"} <= held, (seed, pose, held)


def test_left_of_near_and_facing_a_plate_20_seeds(kitchen):
    """Left of the plate (-y, seen from the back edge), near it, its handle pointing at it."""
    normal = inward_normal(ISLAND_BOX, PLATE_XY)
    assert normal == (-1.0, 0.0)
    left = (-normal[1], normal[0])  # the viewer faces -x: left is -y
    for seed in SEEDS:
        reasoner = reasoner_for(kitchen, seed)
        d = "((left-of plate-1) (near plate-1) (facing plate-1) (for mug-2))"
        pose = reasoner.resolve(d).solutions[0].pose_in_world
        centre = box_centre_xy("mug", pose.x, pose.y, pose.yaw)
        dx, dy = centre[0] - PLATE_XY[0], centre[1] - PLATE_XY[1]
        distance = math.hypot(dx, dy)
        cone = math.acos((dx * left[0] + dy * left[1]) / distance)
        assert cone <= DIRECTIONAL_CONE_RAD + 1e-9, (seed, pose, math.degrees(cone))
        assert distance <= MUG_NEAR_PLATE_M[1] + 1e-9, (seed, pose, distance)
        to_plate = math.atan2(PLATE_XY[1] - pose.y, PLATE_XY[0] - pose.x)
        assert angle_diff(pose.yaw, to_plate) <= FACING_TOLERANCE_RAD, (seed, pose)
        check_on_island_mug(pose)
        held = described(reasoner, kitchen, "mug-2", "mug", pose, "plate-1")
        assert {"left-of", "near", "facing"} <= held, (seed, pose, held)


def test_a_fork_in_a_row_with_a_cup_keeps_its_edge_yaw(kitchen):
    """A cup has no yaw to copy: the fork points from the back edge into the island (-x)."""
    reasoner = reasoner_for(kitchen)
    for placement in reasoner.resolve("((aligned-with cup-1) (for fork-1))", n=6).solutions:
        pose = placement.pose_in_world
        assert angle_diff(pose.yaw, math.pi) <= math.radians(10.0) + 1e-6, pose
        assert lateral_offset((pose.x, pose.y), CUP_1_XY, (-1.0, 0.0)) <= ALIGNED_OFFSET_M + 1e-9


def test_a_row_on_the_floor_runs_along_world_y():
    """A box on the floor is seen from the world's front (facing +x): its row runs along y."""
    ref_xy, ref_yaw = (0.3, -1.0), 0.7  # free floor in front of the sink counter
    scene = {
        "environment": "kitchen",
        "objects": [{"name": "cereal-1", "type": "cereal", "position": list(ref_xy), "yaw": 0.7}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        reasoner = reasoner_for(world)
        d = "((aligned-with cereal-1) (near cereal-1) (for cereal-2))"
        for placement in reasoner.resolve(d, n=5).solutions:
            pose = placement.pose_in_world
            assert placement.support is None, placement
            assert abs(pose.x - ref_xy[0]) <= ALIGNED_OFFSET_M + 1e-9, pose
            assert angle_diff(pose.yaw, ref_yaw) <= ALIGNED_TOLERANCE_RAD, pose
            assert "aligned-with" in described(
                reasoner, world, "cereal-2", "cereal", pose, "cereal-1"
            )


# --- describe: the score's symmetry rule ---------------------------------------------------------


@pytest.fixture(scope="module")
def bare_kitchen():
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as world:
        yield world


@pytest.mark.parametrize(
    ("type_name", "yaw_offset", "lateral_m", "holds"),
    [
        ("mug", 0.0, 0.0, True),
        ("mug", math.radians(5.0), 0.02, True),
        ("mug", 0.0, 0.05, False),  # off the row
        ("mug", math.radians(20.0), 0.0, False),  # turned
        ("mug", math.pi, 0.0, False),  # the handle the other way: not the same yaw
        ("cereal", math.pi, 0.0, True),  # a box turned by a half turn looks the same
        ("cereal", 0.5 * math.pi, 0.0, False),
        ("fork", math.pi, 0.0, False),  # tines the other way
        ("cup", 1.3, 0.0, True),  # rotationally symmetric: yaw ignored
    ],
)
def test_describe_aligned_with_by_symmetry(bare_kitchen, type_name, yaw_offset, lateral_m, holds):
    """Two objects of one type 0.4 m apart along the row through the first (yaw 0.3).

    The first's centre (-0.9, 1.2) is nearest the island's back edge (0.23 m; front 0.57 m,
    the end y = 0.4942 0.71 m): the row runs along y.
    """
    reasoner = reasoner_for(bare_kitchen)
    ref_yaw, ref_centre = 0.3, (-0.9, 1.2)
    assert inward_normal(ISLAND_BOX, ref_centre) == (-1.0, 0.0)
    yaw = ref_yaw + yaw_offset
    names = (f"{type_name}-a", f"{type_name}-b")
    for name, (cx, cy), w in (
        (names[0], ref_centre, ref_yaw),
        (names[1], (ref_centre[0] + lateral_m, ref_centre[1] + 0.4), yaw),
    ):
        bx, by = box_centre_xy(type_name, 0.0, 0.0, w)  # frame = centre - offset
        bare_kitchen.add_object(name, type_name, (cx - bx, cy - by), yaw_rad=w)
    try:
        held = reasoner.describe(names[1], names[0])
    finally:
        for name in names:
            bare_kitchen.remove_object(name)
    assert ("aligned-with" in held) is holds, held


@pytest.mark.parametrize(("off_deg", "holds"), [(0.0, True), (10.0, True), (20.0, False)])
def test_describe_facing_by_angle(kitchen, off_deg, holds):
    """A mug 0.3 m from the plate, its +x turned ``off_deg`` from the plate's direction."""
    reasoner = reasoner_for(kitchen)
    x, y = PLATE_XY[0], PLATE_XY[1] + 0.3
    yaw = math.atan2(PLATE_XY[1] - y, PLATE_XY[0] - x) + math.radians(off_deg)
    pose = Pose((x, y, ISLAND_TOP_M + MUG_HALF_HEIGHT_M), quaternion_from_yaw(yaw))
    held = described(reasoner, kitchen, "mug-2", "mug", pose, "plate-1")
    assert ("facing" in held) is holds, held


# --- the robot ---------------------------------------------------------------------------------


def test_facing_the_robot_on_the_island_20_seeds():
    """The mug's handle points at the PR2's base (x, y) from every resolved pose."""
    scene = {
        "environment": "kitchen",
        "robot": {"type": "pr2", "base": list(ROBOT_BASE)},
        "objects": [{"name": "plate-1", "type": "plate", "position": list(PLATE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        for seed in SEEDS:
            reasoner = reasoner_for(world, seed)
            d = f"((on {ISLAND}) (facing robot) (for mug-1))"
            pose = reasoner.resolve(d).solutions[0].pose_in_world
            to_robot = math.atan2(ROBOT_BASE[1] - pose.y, ROBOT_BASE[0] - pose.x)
            assert angle_diff(pose.yaw, to_robot) <= FACING_TOLERANCE_RAD, (seed, pose)
            check_on_island_mug(pose)
            # describe takes object references only: the relation is asked as describe would
            world.add_object("mug-1", "mug", pose)
            try:
                facing = reasoner.context.relations.get("facing")
                subject = subject_of(reasoner.context, "mug-1")
                assert facing.holds(reasoner.context, ("robot",), subject), (seed, pose)
            finally:
                world.remove_object("mug-1")


# --- issue 13 furniture --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def round_table():
    scene = {
        "environment": str(DATA / "round_table.urdf"),
        "objects": [{"name": "plate-1", "type": "plate", "position": list(TABLE_CENTER_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


def check_mug_on_the_disc(pose: Pose) -> None:
    reach = np.hypot(*(mug_points(pose) - np.array(TABLE_CENTER_XY)).T)
    assert reach.max() <= TABLE_RADIUS_M + INSIDE_TOLERANCE_M, (pose, float(reach.max()))
    check_rests(pose, MUG_HALF_HEIGHT_M, TABLE_TOP_M)


def test_facing_the_round_tables_centre_plate_20_seeds(round_table):
    """Handles towards the plate at the centre; every footprint point on the disc."""
    for seed in SEEDS:
        reasoner = reasoner_for(round_table, seed)
        d = "((on round_table_surface) (facing plate-1) (for mug-1))"
        pose = reasoner.resolve(d).solutions[0].pose_in_world
        to_centre = math.atan2(TABLE_CENTER_XY[1] - pose.y, TABLE_CENTER_XY[0] - pose.x)
        assert angle_diff(pose.yaw, to_centre) <= FACING_TOLERANCE_RAD, (seed, pose)
        check_mug_on_the_disc(pose)
        assert math.dist((pose.x, pose.y), TABLE_CENTER_XY) >= PLATE_RADIUS_M, (seed, pose)
        assert "facing" in described(reasoner, round_table, "mug-1", "mug", pose, "plate-1")


def test_facing_away_keeps_the_handle_on_the_disc(round_table):
    """Handles towards -x, far off: the support check sees the real yaw, not yaw 0."""
    reasoner = reasoner_for(round_table)
    result = reasoner.resolve("((on round_table_surface) (facing (-5.0 -0.2)) (for mug-1))", n=40)
    assert len(result.solutions) == 40
    for placement in result.solutions:
        check_mug_on_the_disc(placement.pose_in_world)


@pytest.fixture(scope="module")
def l_counter():
    scene = {
        "environment": str(DATA / "l_counter.urdf"),
        "objects": [
            {"name": "cup-1", "type": "cup", "position": list(L_CUP_XY)},
            {"name": "mug-1", "type": "mug", "position": list(L_MUG_XY), "yaw": L_MUG_YAW},
        ],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


def on_the_l(x: float, y: float) -> bool:
    return in_box(x, y, L_BOX_A) or in_box(x, y, L_BOX_B)


def test_a_row_of_cups_along_arm_a_20_seeds(l_counter):
    """cup-1 is nearest the edge y = 0: cup-2 on the line y = 0.2 +- 3 cm, on the L."""
    normal = inward_normal(L_BOX_A, L_CUP_XY)
    assert normal == (0.0, 1.0)
    for seed in SEEDS:
        reasoner = reasoner_for(l_counter, seed)
        pose = reasoner.resolve("((aligned-with cup-1) (for cup-2))").solutions[0].pose_in_world
        assert lateral_offset((pose.x, pose.y), L_CUP_XY, normal) <= ALIGNED_OFFSET_M + 1e-9
        angles = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
        rim = np.column_stack([np.cos(angles), np.sin(angles)]) * CUP_RADIUS_M + [pose.x, pose.y]
        assert all(on_the_l(x, y) for x, y in rim), (seed, pose)
        check_rests(pose, CUP_HALF_HEIGHT_M, L_TOP_M)
        assert "aligned-with" in described(reasoner, l_counter, "cup-2", "cup", pose, "cup-1")


def test_a_row_of_mugs_along_arm_b_20_seeds(l_counter):
    """mug-1 is nearest the edge x = 0 (of B, and of the L): the row runs along y, yaw 1.0."""
    ref_centre = box_centre_xy("mug", *L_MUG_XY, L_MUG_YAW)
    normal = inward_normal(L_BOX_B, ref_centre)
    assert normal == (1.0, 0.0)
    for seed in SEEDS:
        reasoner = reasoner_for(l_counter, seed)
        pose = reasoner.resolve("((aligned-with mug-1) (for mug-2))").solutions[0].pose_in_world
        centre = box_centre_xy("mug", pose.x, pose.y, pose.yaw)
        assert lateral_offset(centre, ref_centre, normal) <= ALIGNED_OFFSET_M + 1e-9, pose
        assert angle_diff(pose.yaw, L_MUG_YAW) <= ALIGNED_TOLERANCE_RAD, (seed, pose)
        assert all(on_the_l(x, y) for x, y in mug_points(pose)), (seed, pose)
        check_rests(pose, MUG_HALF_HEIGHT_M, L_TOP_M)
        assert "aligned-with" in described(reasoner, l_counter, "mug-2", "mug", pose, "mug-1")


# --- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("description", "error", "words"),
    [
        (f"((on {ISLAND}) (facing robot) (for mug-2))", InvalidInputError, "no robot"),
        (f"((on {ISLAND}) (facing (1 2 3 4)) (for mug-2))", InvalidInputError, "(facing (1, 2"),
        (f"((on {ISLAND}) (facing 7) (for mug-2))", InvalidInputError, "(facing 7)"),
        (f"((on {ISLAND}) (facing nothing-1) (for mug-2))", UnknownNameError, "plate-1"),
        ("((aligned-with nothing-1) (for mug-2))", UnknownNameError, "plate-1"),
        ("((facing robot) (for mug-2))", InvalidInputError, "position"),
        ("((facing plate-1) (for mug-2))", InvalidInputError, "position"),
        (f"((on {ISLAND}) (facing mug-1) (for mug-1))", InvalidInputError, "itself"),
        ("((aligned-with mug-1) (for mug-1))", InvalidInputError, "itself"),
    ],
)
def test_bad_input_is_a_typed_error(kitchen, description, error, words):
    with pytest.raises(error) as info:
        reasoner_for(kitchen).resolve(description)
    assert words in str(info.value)
