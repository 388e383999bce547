"""``(on OBJ)`` with OBJ an object: stacked on its top face, resting there, stable, described back.

Every expected number is computed here from the models' URDF numbers, not by the code under
test:

* ``plate.urdf``: one cylinder, radius 0.13 m, length 0.02 m, its frame at the centre; resting
  on the island (top 0.861 m) its frame is at 0.871 m and its top at 0.881 m.
* ``cup.urdf``: one cylinder, radius 0.04 m, length 0.1 m, its frame at the centre: a cup on a
  plate has its frame 0.05 m above the plate's top, and its disc inside the plate's when its
  centre is at most 0.13 - 0.04 = 0.09 m from the plate's axis.
* scene types (``object_types``, URDFs written here): ``crate``, a 0.3 x 0.2 x 0.1 m box, and
  ``block``, a 0.1 m cube, both with their frame at the centre. A block on a crate has its four
  corners inside the crate's top rectangle (in the crate's frame) and the crate's yaw; a block
  on a block of its size stands centred: its centre within 25 % of the top's equivalent
  radius ``sqrt(0.01 / pi)`` = 0.0564 m, i.e. 0.0141 m, of the lower block's axis.
* ``tests/data/issue13/round_table.urdf``: the disc of radius 0.45 m around (0.3, -0.2) m, top
  at 0.72 m.

A placement ``(on OBJ)`` names OBJ as its support.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.relations.rules_stacking import OnObject
from spatial_designators.world import data_urdf_dir, load_scene
from spatial_designators.world.stability import STABLE_DISPLACEMENT_M, StabilityChecker

ISLAND = "kitchen_island_surface"
ISLAND_TOP_M = 0.861
PLATE_XY = (-1.0, 1.5)
CRATE_XY, CRATE_YAW_RAD = (-1.0, 1.1), 0.4
BLOCK_XY = (-1.0, 1.9)
CRATE_SIZE_M = (0.3, 0.2, 0.1)
BLOCK_SIZE_M = (0.1, 0.1, 0.1)
DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"
TABLE_CENTER_XY, TABLE_RADIUS_M, TABLE_TOP_M = (0.3, -0.2), 0.45, 0.72

SEEDS = range(20)
REST_TOLERANCE_M = 0.005
INSIDE_TOLERANCE_M = 1e-3


def cylinder(type_name: str) -> tuple[float, float]:
    """``(radius, length)`` of the one collision cylinder of a shipped URDF, m."""
    root = ET.parse(data_urdf_dir() / f"{type_name}.urdf").getroot()
    (geometry,) = root.iter("collision")
    c = geometry.find("geometry/cylinder")
    assert c is not None
    return float(c.get("radius", "nan")), float(c.get("length", "nan"))


PLATE_RADIUS_M, PLATE_LENGTH_M = cylinder("plate")
CUP_RADIUS_M, CUP_LENGTH_M = cylinder("cup")
#: mug.urdf: its body cylinder is 0.095 m long, its frame at the body's centre; the handle is
#: higher than the body's bottom.
MUG_HALF_HEIGHT_M = 0.0475


def box_urdf(name: str, size_m: tuple[float, float, float], mass_kg: float) -> str:
    """A one-box URDF with its frame at the centre."""
    sx, sy, sz = size_m
    i = mass_kg / 12.0
    inertia = (
        f'<inertia ixx="{i * (sy**2 + sz**2):.6g}" iyy="{i * (sx**2 + sz**2):.6g}"'
        f' izz="{i * (sx**2 + sy**2):.6g}" ixy="0" ixz="0" iyz="0"/>'
    )
    return (
        f'<robot name="{name}"><link name="{name}"><inertial><mass value="{mass_kg}"/>'
        f"{inertia}</inertial><collision><geometry><box size="
        f'"{sx} {sy} {sz}"/></geometry></collision></link></robot>'
    )


def add_relation(reasoner: SpatialReasoner) -> SpatialReasoner:
    """Register ``(on OBJ)`` unless the built-ins have it already."""
    if not any(isinstance(r, OnObject) for r in reasoner.context.relations):
        reasoner.register_relation(OnObject())
    return reasoner


def rests_on(world, name: str, top_z_m: float) -> None:
    bottom = world.object(name).aabb_in_world.min_m[2]
    assert bottom == pytest.approx(top_z_m, abs=REST_TOLERANCE_M), (name, bottom, top_z_m)


def stable(checker: StabilityChecker, name: str) -> None:
    moved = checker.displacements([name])[name]
    assert moved < STABLE_DISPLACEMENT_M, f"{name} moved {moved:.4f} m"


def rectangle_corners(xy, yaw_rad, size_xy_m):
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    hx, hy = 0.5 * size_xy_m[0], 0.5 * size_xy_m[1]
    return [
        (xy[0] + c * u - s * v, xy[1] + s * u + c * v)
        for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
    ]


def in_frame(point, origin, yaw_rad):
    dx, dy = point[0] - origin[0], point[1] - origin[1]
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return (c * dx + s * dy, -s * dx + c * dy)


# --- the kitchen: a cup on a plate, a plate on a plate ----------------------------------------


@pytest.fixture(scope="module")
def kitchen():
    scene = {
        "environment": "kitchen",
        "objects": [{"name": "plate-1", "type": "plate", "position": list(PLATE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


@pytest.fixture(scope="module")
def kitchen_reasoner(kitchen):
    return add_relation(SpatialReasoner(kitchen, seed=0))


@pytest.fixture(scope="module")
def kitchen_checker(kitchen):
    with StabilityChecker(kitchen) as checker:
        yield checker


def test_the_scene_plate_rests_on_the_island(kitchen):
    assert kitchen.object_pose("plate-1").z == pytest.approx(ISLAND_TOP_M + PLATE_LENGTH_M / 2)


def test_a_cup_on_a_plate(kitchen, kitchen_reasoner, kitchen_checker):
    """20 seeds: on the plate's top, inside its disc, support plate-1, 'on', stable."""
    plate = kitchen.object_pose("plate-1")
    plate_top = plate.z + PLATE_LENGTH_M / 2  # 0.881 m
    for seed in SEEDS:
        result = kitchen_reasoner.resolve("((on plate-1) (for cup-1))", seed=seed)
        placement = result.solutions[0]
        pose = placement.pose_in_world
        assert pose.z - CUP_LENGTH_M / 2 == pytest.approx(plate_top, abs=REST_TOLERANCE_M)
        reach = math.dist((pose.x, pose.y), (plate.x, plate.y)) + CUP_RADIUS_M
        assert reach <= PLATE_RADIUS_M + INSIDE_TOLERANCE_M, (seed, pose, reach)
        kitchen.add_object("cup-1", "cup", pose)
        try:
            assert "on" in kitchen_reasoner.describe("cup-1", "plate-1"), (seed, pose)
            rests_on(kitchen, "cup-1", plate_top)
            assert not kitchen.contacts("cup-1").collides("object")
            stable(kitchen_checker, "cup-1")
        finally:
            kitchen.remove_object("cup-1")
        assert placement.support == "plate-1", (seed, placement)


def test_a_plate_on_a_plate_of_its_size_is_centred(kitchen, kitchen_reasoner, kitchen_checker):
    """A plate on a plate (a charger): the faces are equal, so it stands centred (3.2 cm)."""
    plate = kitchen.object_pose("plate-1")
    plate_top = plate.z + PLATE_LENGTH_M / 2
    tolerance = 0.25 * PLATE_RADIUS_M  # 25 % of the face's radius: 0.0325 m
    for seed in range(5):
        placement = kitchen_reasoner.resolve("((on plate-1) (for plate-2))", seed=seed)
        pose = placement.solutions[0].pose_in_world
        assert pose.z - PLATE_LENGTH_M / 2 == pytest.approx(plate_top, abs=REST_TOLERANCE_M)
        assert math.dist((pose.x, pose.y), (plate.x, plate.y)) <= tolerance + 1e-6
        kitchen.add_object("plate-2", "plate", pose)
        try:
            assert "on" in kitchen_reasoner.describe("plate-2", "plate-1")
            stable(kitchen_checker, "plate-2")
        finally:
            kitchen.remove_object("plate-2")


def test_beside_or_above_the_plate_is_not_on_it(kitchen, kitchen_reasoner):
    """A cup on the island beside the plate, or hovering 2 cm over it, is not 'on' it."""
    px, py = PLATE_XY
    for name, position in (
        ("cup-1", (px + 0.25, py)),  # on the island
        ("cup-2", (px, py, ISLAND_TOP_M + PLATE_LENGTH_M + 0.02 + CUP_LENGTH_M / 2)),
        ("cup-3", (px + PLATE_RADIUS_M, py, ISLAND_TOP_M + PLATE_LENGTH_M + CUP_LENGTH_M / 2)),
    ):
        kitchen.add_object(name, "cup", position)
        try:
            assert "on" not in kitchen_reasoner.describe(name, "plate-1"), name
        finally:
            kitchen.remove_object(name)


# --- scene types: a block on a crate, a block on a block --------------------------------------


@pytest.fixture(scope="module")
def boxes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("stacking")
    (folder / "crate.urdf").write_text(box_urdf("crate", CRATE_SIZE_M, 1.0))
    (folder / "block.urdf").write_text(box_urdf("block", BLOCK_SIZE_M, 0.3))
    scene = {
        "environment": "kitchen",
        "object_types": {
            "crate": {"urdf": str(folder / "crate.urdf")},
            "block": {"urdf": str(folder / "block.urdf")},
        },
        "objects": [
            {"name": "crate-1", "type": "crate", "position": list(CRATE_XY), "yaw": CRATE_YAW_RAD},
            {"name": "block-1", "type": "block", "position": list(BLOCK_XY)},
        ],
    }
    with load_scene(scene, visual_shapes=False) as world, StabilityChecker(world) as checker:
        yield world, add_relation(SpatialReasoner(world, seed=0)), checker


def test_a_block_on_a_crate(boxes):
    """20 seeds: the block's corners on the crate's top, with the crate's yaw, 'on', stable."""
    world, reasoner, checker = boxes
    crate_top = ISLAND_TOP_M + CRATE_SIZE_M[2]
    for seed in SEEDS:
        placement = reasoner.resolve("((on crate-1) (for block-2))", seed=seed).solutions[0]
        pose = placement.pose_in_world
        assert pose.z - BLOCK_SIZE_M[2] / 2 == pytest.approx(crate_top, abs=REST_TOLERANCE_M)
        assert math.remainder(pose.yaw - CRATE_YAW_RAD, 2 * math.pi) == pytest.approx(0, abs=1e-6)
        for corner in rectangle_corners((pose.x, pose.y), pose.yaw, BLOCK_SIZE_M):
            u, v = in_frame(corner, CRATE_XY, CRATE_YAW_RAD)
            assert abs(u) <= CRATE_SIZE_M[0] / 2 + INSIDE_TOLERANCE_M, (seed, pose, u)
            assert abs(v) <= CRATE_SIZE_M[1] / 2 + INSIDE_TOLERANCE_M, (seed, pose, v)
        world.add_object("block-2", "block", pose)
        try:
            assert "on" in reasoner.describe("block-2", "crate-1")
            rests_on(world, "block-2", crate_top)
            stable(checker, "block-2")
        finally:
            world.remove_object("block-2")
        assert placement.support == "crate-1", (seed, placement)


def test_a_block_on_a_block_of_its_size_is_centred(boxes):
    """Equal faces: centred within 25 % of sqrt(0.01 / pi) m, stable."""
    world, reasoner, checker = boxes
    tolerance = 0.25 * math.sqrt(BLOCK_SIZE_M[0] * BLOCK_SIZE_M[1] / math.pi)  # 0.0141 m
    top = ISLAND_TOP_M + BLOCK_SIZE_M[2]
    for seed in SEEDS:
        pose = reasoner.resolve("((on block-1) (for block-2))", seed=seed).solutions[0]
        p = pose.pose_in_world
        assert math.dist((p.x, p.y), BLOCK_XY) <= tolerance + 1e-6, (seed, p)
        assert p.z - BLOCK_SIZE_M[2] / 2 == pytest.approx(top, abs=REST_TOLERANCE_M)
        world.add_object("block-2", "block", p)
        try:
            assert "on" in reasoner.describe("block-2", "block-1")
            stable(checker, "block-2")
        finally:
            world.remove_object("block-2")


# --- an issue 13 scene: a plate on the round table, a cup on that plate -----------------------


def test_a_cup_on_a_plate_on_the_round_table():
    scene = {"environment": str(DATA / "round_table.urdf")}
    with load_scene(scene, visual_shapes=False) as world, StabilityChecker(world) as checker:
        reasoner = add_relation(SpatialReasoner(world, seed=0))
        plate = reasoner.resolve("((on round_table_surface) (for plate-1))").solutions[0]
        world.add_object("plate-1", "plate", plate.pose_in_world)
        p = world.object_pose("plate-1")
        reach = math.dist((p.x, p.y), TABLE_CENTER_XY) + PLATE_RADIUS_M
        assert reach <= TABLE_RADIUS_M + INSIDE_TOLERANCE_M
        plate_top = TABLE_TOP_M + PLATE_LENGTH_M
        assert p.z + PLATE_LENGTH_M / 2 == pytest.approx(plate_top, abs=REST_TOLERANCE_M)
        for seed in SEEDS:
            placement = reasoner.resolve("((on plate-1) (for cup-1))", seed=seed).solutions[0]
            pose = placement.pose_in_world
            assert pose.z - CUP_LENGTH_M / 2 == pytest.approx(plate_top, abs=REST_TOLERANCE_M)
            reach = math.dist((pose.x, pose.y), (p.x, p.y)) + CUP_RADIUS_M
            assert reach <= PLATE_RADIUS_M + INSIDE_TOLERANCE_M, (seed, pose)
            world.add_object("cup-1", "cup", pose)
            try:
                assert "on" in reasoner.describe("cup-1", "plate-1")
                stable(checker, "cup-1")
            finally:
                world.remove_object("cup-1")
            assert placement.support == "plate-1", (seed, placement)


# --- combinations -----------------------------------------------------------------------------


def test_a_mug_on_a_plate_facing_the_robot():
    """``((on plate-1) (facing robot) (for mug-1))``: on the plate, its +x towards the robot."""
    module = pytest.importorskip("spatial_designators.relations.rules_alignment")
    facing = getattr(module, "Facing", None)
    if facing is None:
        pytest.skip("rules_alignment has no Facing relation")
    scene = {
        "environment": "kitchen",
        "robot": {"type": "pr2", "base": [0.0, 1.5, 0.0]},
        "objects": [{"name": "plate-1", "type": "plate", "position": list(PLATE_XY)}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        reasoner = add_relation(SpatialReasoner(world, seed=0))
        if "facing" not in reasoner.context.relations:
            reasoner.register_relation(facing())
        tolerance = reasoner.knowledge.settings.facing_tolerance_rad
        plate = world.object_pose("plate-1")
        robot_xy = world.robot_base[:2]
        for seed in range(5):
            d = "((on plate-1) (facing robot) (for mug-1))"
            pose = reasoner.resolve(d, seed=seed).solutions[0].pose_in_world
            world.add_object("mug-1", "mug", pose)
            try:
                body = world.object("mug-1").pose_in_world
                assert math.dist((body.x, body.y), (plate.x, plate.y)) <= PLATE_RADIUS_M
                assert body.z - MUG_HALF_HEIGHT_M == pytest.approx(
                    plate.z + PLATE_LENGTH_M / 2, abs=5e-3
                )
                towards = math.atan2(robot_xy[1] - pose.y, robot_xy[0] - pose.x)
                assert abs(math.remainder(pose.yaw - towards, 2 * math.pi)) <= tolerance
                assert {"on"} <= reasoner.describe("mug-1", "plate-1")
            finally:
                world.remove_object("mug-1")


# --- bad input --------------------------------------------------------------------------------


def test_a_plate_on_a_cup_is_too_big(kitchen, kitchen_reasoner):
    kitchen.add_object("cup-1", "cup", (PLATE_XY[0] + 0.3, PLATE_XY[1]))
    try:
        with pytest.raises(DesignatorResolutionError) as info:
            kitchen_reasoner.resolve("((on cup-1) (for plate-2))")
        assert "too small" in str(info.value) and "cup-1" in str(info.value)
    finally:
        kitchen.remove_object("cup-1")


def test_an_object_on_itself_is_refused(kitchen_reasoner):
    with pytest.raises(InvalidInputError, match="itself"):
        kitchen_reasoner.resolve("((on plate-1) (for plate-1))")


def test_an_unknown_name_lists_surfaces_and_objects(kitchen_reasoner):
    with pytest.raises(UnknownNameError) as info:
        kitchen_reasoner.resolve("((on plate-9) (for cup-1))")
    assert "plate-1" in info.value.known and ISLAND in info.value.known
