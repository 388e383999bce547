"""``(in CONTAINER)``: inside a container's interior, on its bottom, clear of its walls.

Every expected number is computed here from the models' URDF numbers, not by the code under
test:

* ``tray.urdf`` (built in): a bottom box and four rim walls; the inner rectangle is the
  bottom's top face inside the walls, read from the boxes below (x in [-0.19, 0.19], y in
  [-0.14, 0.14] in the tray's frame, at z = -0.015; the tray's frame 0.025 m above its lowest
  point).
* ``cup.urdf``: one cylinder, radius 0.04 m, length 0.1 m, its frame at the centre.
  ``fork.urdf``: one box 0.2 x 0.027 x 0.016 m, its frame at the centre.
* ``tests/data/issue13/round_table.urdf``: the disc of radius 0.45 m around (0.3, -0.2) m,
  top at 0.72 m.
* ``tests/data/issue14/drawer_cabinet.urdf``: the link ``drawer_link``, whose interior is, in
  the world, x in [0.812, 1.188], y in [0.262, 0.75] at z = 0.562 (the numbers of its header
  comment, checked against its boxes below); ``cabinet`` is a solid box.
* ``tests/data/issue14/rimmed_bowl.urdf``: a bottom disc (top at z = -0.02) and 12 wall boxes
  whose inner faces form a regular 12-gon of apothem 0.07 m.
* the IAI kitchen (``../shared``): the basin ``sink_area_sink`` has its bottom rectangle x in
  [1.3354, 1.7241], y in [-0.559, -0.2723] at z = 0.6713 m (its mesh's lowest upward
  triangles).

Poses are accepted with the wall clearance of 5 mm kept (1 mm of slack for round-off) and the
bottom within 5 mm of the interior's bottom; every pose is described back.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.errors import (
    InvalidInputError,
    NoCandidatesError,
    SceneFileError,
    UnknownNameError,
)
from spatial_designators.relations.rules_containment import In, is_in
from spatial_designators.world import data_urdf_dir, load_scene
from spatial_designators.world.containers import NoInteriorError

ISLAND_TOP_M = 0.861
TRAY_XY, TRAY_YAW_RAD = (-1.0, 1.5), 0.4
TABLE_CENTER_XY, TABLE_TOP_M = (0.3, -0.2), 0.72
DATA = Path(__file__).resolve().parent.parent / "data"
SEEDS = range(20)
CLEARANCE_M = 0.005
SLACK_M = 1e-3
REST_TOLERANCE_M = 0.005


def boxes(path: Path, link: str | None = None) -> list[tuple[tuple[float, ...], tuple[float, ...]]]:
    """``(origin xyz, size)`` of every collision box of a URDF (of one link), m."""
    out = []
    for element in ET.parse(path).getroot().iter("link"):
        if link is not None and element.get("name") != link:
            continue
        for collision in element.iter("collision"):
            box = collision.find("geometry/box")
            if box is None:
                continue
            origin = collision.find("origin")
            xyz = (0.0, 0.0, 0.0) if origin is None else origin.get("xyz", "0 0 0")
            xyz = tuple(map(float, xyz.split())) if isinstance(xyz, str) else xyz
            out.append((xyz, tuple(map(float, box.get("size", "").split()))))
    return out


def tray_inside() -> tuple[float, float, float, float]:
    """``(half x, half y, bottom top z, lowest z)`` of the tray's inside, from its URDF, m."""
    parts = boxes(data_urdf_dir() / "tray.urdf")
    bottom = min(parts, key=lambda p: p[0][2] + 0.5 * p[1][2])
    walls = [p for p in parts if p is not bottom]
    # walls along y bound the inside in x, walls along x bound it in y
    half_x = min(abs(o[0]) - 0.5 * s[0] for o, s in walls if s[1] > s[0])
    half_y = min(abs(o[1]) - 0.5 * s[1] for o, s in walls if s[0] > s[1])
    top = bottom[0][2] + 0.5 * bottom[1][2]
    lowest = min(o[2] - 0.5 * s[2] for o, s in parts)
    return half_x, half_y, top, lowest


def cylinder(type_name: str) -> tuple[float, float]:
    """``(radius, length)`` of the one collision cylinder of a shipped URDF, m."""
    root = ET.parse(data_urdf_dir() / f"{type_name}.urdf").getroot()
    (collision,) = root.iter("collision")
    c = collision.find("geometry/cylinder")
    assert c is not None
    return float(c.get("radius", "nan")), float(c.get("length", "nan"))


def in_frame(x: float, y: float, frame_xy: tuple[float, float], yaw: float) -> tuple[float, float]:
    """World (x, y) in a frame at ``frame_xy`` yawed ``yaw``, m."""
    dx, dy = x - frame_xy[0], y - frame_xy[1]
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * dx + s * dy, -s * dx + c * dy)


@pytest.fixture
def with_in():
    def install(reasoner: SpatialReasoner) -> SpatialReasoner:
        if "in" not in reasoner.context.relations:
            reasoner.register_relation(In())
        return reasoner

    return install


def kitchen_with_tray():
    return load_scene(
        {
            "environment": "kitchen",
            "objects": [
                {"name": "tray-1", "type": "tray", "position": list(TRAY_XY), "yaw": TRAY_YAW_RAD},
                {"name": "plate-1", "type": "plate", "position": [-1.0, 2.2]},
            ],
        }
    )


@pytest.fixture(scope="module")
def kitchen():
    world = kitchen_with_tray()
    yield world
    world.close()


def test_the_tray_urdf_has_the_documented_inside():
    half_x, half_y, top, lowest = tray_inside()
    assert (half_x, half_y, top, lowest) == pytest.approx((0.19, 0.14, -0.015, -0.025))


def assert_cup_in_tray(world, pose, tray="tray-1"):
    """The cup's disc inside the tray's inner rectangle (clearance kept), resting on its bottom."""
    half_x, half_y, top, _ = tray_inside()
    radius, length = cylinder("cup")
    tray_pose = world.object_pose(tray)
    u, v = in_frame(pose.x, pose.y, (tray_pose.x, tray_pose.y), tray_pose.yaw)
    assert abs(u) + radius <= half_x - CLEARANCE_M + SLACK_M, (u, v)
    assert abs(v) + radius <= half_y - CLEARANCE_M + SLACK_M, (u, v)
    bottom_top = tray_pose.z + top
    assert pose.z - 0.5 * length == pytest.approx(bottom_top, abs=REST_TOLERANCE_M)


def describe_back(reasoner, world, name, type_name, pose, container):
    world.add_object(name, type_name, pose)
    try:
        assert "in" in reasoner.describe(name, container)
        assert not world.contacts(name).collides("object"), world.contacts(name)
    finally:
        world.remove_object(name)


def test_a_cup_in_a_tray_on_the_island(kitchen, with_in):
    tray = kitchen.object_pose("tray-1")
    _, _, top, lowest = tray_inside()
    # the tray rests on the island: its lowest point on the top, its bottom 1 cm above
    assert tray.z + lowest == pytest.approx(ISLAND_TOP_M, abs=1e-6)
    assert tray.z + top == pytest.approx(ISLAND_TOP_M + 0.01, abs=1e-6)
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    spots = set()
    for seed in SEEDS:
        placement = reasoner.resolve("((in tray-1) (for cup-1))", seed=seed).solutions[0]
        pose = placement.pose_in_world
        assert_cup_in_tray(kitchen, pose)
        describe_back(reasoner, kitchen, "cup-1", "cup", pose, "tray-1")
        spots.add((round(pose.x, 3), round(pose.y, 3)))
    assert len(spots) >= 10  # random sampling over the inside, not one spot


def test_a_fork_in_the_tray_lies_along_it(kitchen, with_in):
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    half_x, half_y, _, _ = tray_inside()
    tray = kitchen.object_pose("tray-1")
    for placement in reasoner.resolve("((in tray-1) (for fork-1))", n=6).solutions:
        offset = abs(math.remainder(placement.yaw - TRAY_YAW_RAD, math.pi))
        assert offset <= math.radians(10) + 1e-6
        kitchen.add_object("fork-1", "fork", placement.pose_in_world)
        try:
            for x, y, _ in kitchen.object("fork-1").box_in_world.corners():
                u, v = in_frame(x, y, (tray.x, tray.y), tray.yaw)
                assert abs(u) <= half_x - CLEARANCE_M + SLACK_M
                assert abs(v) <= half_y - CLEARANCE_M + SLACK_M
            assert "in" in reasoner.describe("fork-1", "tray-1")
        finally:
            kitchen.remove_object("fork-1")


def test_a_mug_in_the_tray_has_the_tray_s_yaw(kitchen, with_in):
    """A mug is not round (its handle): it is aligned with the tray, its box inside the rim."""
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    half_x, half_y, _, _ = tray_inside()
    tray = kitchen.object_pose("tray-1")
    ((handle_xyz, handle_size),) = boxes(data_urdf_dir() / "mug.urdf")
    body = next(ET.parse(data_urdf_dir() / "mug.urdf").getroot().iter("cylinder"))
    body_radius = float(body.get("radius", "nan"))
    for seed in range(10):
        placement = reasoner.resolve("((in tray-1) (for mug-1))", seed=seed).solutions[0]
        assert placement.yaw == pytest.approx(TRAY_YAW_RAD, abs=1e-9)
        pose = placement.pose_in_world
        # the mug's body disc (its frame's axis) and its handle box's corners, in the tray frame
        u, v = in_frame(pose.x, pose.y, (tray.x, tray.y), tray.yaw)
        assert abs(u) + body_radius <= half_x - CLEARANCE_M + SLACK_M
        assert abs(v) + body_radius <= half_y - CLEARANCE_M + SLACK_M
        c, s = math.cos(placement.yaw), math.sin(placement.yaw)
        for dx in (-0.5 * handle_size[0], 0.5 * handle_size[0]):
            for dy in (-0.5 * handle_size[1], 0.5 * handle_size[1]):
                hx, hy = handle_xyz[0] + dx, handle_xyz[1] + dy
                x, y = pose.x + c * hx - s * hy, pose.y + s * hx + c * hy
                u, v = in_frame(x, y, (tray.x, tray.y), tray.yaw)
                assert abs(u) <= half_x - CLEARANCE_M + SLACK_M
                assert abs(v) <= half_y - CLEARANCE_M + SLACK_M
        kitchen.add_object("mug-1", "mug", pose)
        try:
            assert "in" in reasoner.describe("mug-1", "tray-1")
            assert not kitchen.contacts("mug-1").collides("object")
        finally:
            kitchen.remove_object("mug-1")


def test_in_is_described_only_inside(kitchen, with_in):
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    _, length = cylinder("cup")
    kitchen.add_object("cup-9", "cup", (-1.0, 1.95))  # beside the tray, on the island
    try:
        assert "in" not in reasoner.describe("cup-9", "tray-1")
        assert "in" not in reasoner.describe("cup-9", "plate-1")  # no interior: not "in"
        assert not is_in(kitchen, "cup-9", "tray-1")
    finally:
        kitchen.remove_object("cup-9")
    tray = kitchen.object_pose("tray-1")
    _, _, top, _ = tray_inside()
    above = (tray.x, tray.y, tray.z + top + 0.5 * length + 0.05)  # 5 cm over the bottom
    kitchen.add_object("cup-9", "cup", above)
    try:
        assert "in" not in reasoner.describe("cup-9", "tray-1")
    finally:
        kitchen.remove_object("cup-9")


def test_a_cup_in_a_tray_on_the_round_table(with_in):
    scene = {
        "environment": str(DATA / "issue13" / "round_table.urdf"),
        "objects": [{"name": "tray-1", "type": "tray", "position": [0.35, -0.25], "yaw": 0.7}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        tray = world.object_pose("tray-1")
        _, _, _, lowest = tray_inside()
        assert tray.z + lowest == pytest.approx(TABLE_TOP_M, abs=1e-6)
        reasoner = with_in(SpatialReasoner(world, seed=0))
        for seed in SEEDS:
            placement = reasoner.resolve("((in tray-1) (for cup-1))", seed=seed).solutions[0]
            assert_cup_in_tray(world, placement.pose_in_world)
            describe_back(reasoner, world, "cup-1", "cup", placement.pose_in_world, "tray-1")


# --- link containers ---------------------------------------------------------------------------

DRAWER_X_M, DRAWER_Y_M, DRAWER_BOTTOM_M = (0.812, 1.188), (0.262, 0.75), 0.562


def test_the_drawer_urdf_has_the_documented_inside():
    """The drawer's boxes (link frame at (1.0, 0.5, 0.55), yawed 90 deg) give its header's box."""
    parts = boxes(DATA / "issue14" / "drawer_cabinet.urdf", "drawer_link")
    bottom = min(parts, key=lambda p: p[0][2] + 0.5 * p[1][2])
    back = min(parts, key=lambda p: p[0][0])
    sides = [p for p in parts if abs(p[0][1]) > 0.1]
    # link frame: x from the back panel's inner face to the bottom's front edge, |y| to the sides
    x0 = back[0][0] + 0.5 * back[1][0]
    x1 = bottom[0][0] + 0.5 * bottom[1][0]
    half_y = min(abs(o[1]) - 0.5 * s[1] for o, s in sides)
    top = bottom[0][2] + 0.5 * bottom[1][2]
    # yawed +90 deg at (1.0, 0.5): link x -> world +y, link y -> world -x
    assert (1.0 - half_y, 1.0 + half_y) == pytest.approx(DRAWER_X_M)
    assert (0.5 + x0, 0.5 + x1) == pytest.approx(DRAWER_Y_M)
    assert 0.55 + top == pytest.approx(DRAWER_BOTTOM_M)


def drawer_scene(containers):
    return {"environment": str(DATA / "issue14" / "drawer_cabinet.urdf"), "containers": containers}


def test_a_cup_and_a_fork_in_a_drawer_link(with_in):
    radius, length = cylinder("cup")
    with load_scene(drawer_scene(["drawer_link"]), visual_shapes=False) as world:
        reasoner = with_in(SpatialReasoner(world, seed=0))
        for seed in range(10):
            pose = reasoner.resolve("((in drawer_link) (for cup-1))", seed=seed).solutions[0]
            pose = pose.pose_in_world
            assert DRAWER_X_M[0] + radius + CLEARANCE_M - SLACK_M <= pose.x
            assert pose.x <= DRAWER_X_M[1] - radius - CLEARANCE_M + SLACK_M
            assert DRAWER_Y_M[0] + radius + CLEARANCE_M - SLACK_M <= pose.y
            assert pose.y <= DRAWER_Y_M[1] - radius - CLEARANCE_M + SLACK_M
            assert pose.z - 0.5 * length == pytest.approx(DRAWER_BOTTOM_M, abs=REST_TOLERANCE_M)
            world.add_object("cup-1", "cup", pose)
            try:
                assert is_in(world, "cup-1", "drawer_link")
                report = world.contacts("cup-1")
                assert report.is_free or all(not c.penetrating for c in report.environment)
            finally:
                world.remove_object("cup-1")
        for placement in reasoner.resolve("((in drawer_link) (for fork-1))", n=4).solutions:
            # along the drawer's long axis (world y: the link's x), within the 10 deg samples
            assert abs(math.remainder(placement.yaw - math.pi / 2, math.pi)) <= math.radians(10.01)
            world.add_object("fork-1", "fork", placement.pose_in_world)
            try:
                for x, y, _ in world.object("fork-1").box_in_world.corners():
                    assert DRAWER_X_M[0] - SLACK_M <= x <= DRAWER_X_M[1] + SLACK_M
                    assert DRAWER_Y_M[0] - SLACK_M <= y <= DRAWER_Y_M[1] + SLACK_M
                assert is_in(world, "fork-1", "drawer_link")
            finally:
                world.remove_object("fork-1")


@pytest.mark.shared
def test_a_cup_in_the_iai_sink_basin(shared_testdata, with_in):
    root = shared_testdata / "iai_kitchen"
    scene = {
        "environment": str(root / "kitchen.urdf"),
        "packages": {"iai_kitchen": str(root / "iai_kitchen")},
        "containers": ["sink_area_sink"],
    }
    basin_x, basin_y, basin_z = (1.3354, 1.7241), (-0.559, -0.2723), 0.6713
    radius, length = cylinder("cup")
    with load_scene(scene, visual_shapes=False) as world:
        reasoner = with_in(SpatialReasoner(world, seed=0))
        for seed in range(5):
            result = reasoner.resolve("((in sink_area_sink) (for cup-1))", seed=seed)
            pose = result.solutions[0].pose_in_world
            assert basin_x[0] + radius + CLEARANCE_M - SLACK_M <= pose.x
            assert pose.x <= basin_x[1] - radius - CLEARANCE_M + SLACK_M
            assert basin_y[0] + radius + CLEARANCE_M - SLACK_M <= pose.y
            assert pose.y <= basin_y[1] - radius - CLEARANCE_M + SLACK_M
            assert pose.z - 0.5 * length == pytest.approx(basin_z, abs=1e-3)
            world.add_object("cup-1", "cup", pose)
            try:
                assert is_in(world, "cup-1", "sink_area_sink")
                # the collision validator accepted it: the concave basin mesh is touched
                # (pybullet's 1 mm mesh margin), never entered by 1 cm
                basin = [
                    c for c in world.contacts("cup-1").environment if c.link == "sink_area_sink"
                ]
                assert basin and all(c.distance_m > -0.01 for c in basin)
            finally:
                world.remove_object("cup-1")


# --- a bowl with an interior, and the built-in solid bowl --------------------------------------


def test_a_cup_in_a_rimmed_bowl_type(with_in):
    scene = {
        "environment": "kitchen",
        "object_types": {"rimmed_bowl": {"urdf": str(DATA / "issue14" / "rimmed_bowl.urdf")}},
        "objects": [
            {"name": "rimmed_bowl-1", "type": "rimmed_bowl", "position": [-1.0, 1.5]},
            {"name": "bowl-1", "type": "bowl", "position": [-1.0, 2.0]},
        ],
    }
    apothem_m, bottom_in_bowl_m = 0.07, -0.02
    radius, length = cylinder("cup")
    with load_scene(scene, visual_shapes=False) as world:
        reasoner = with_in(SpatialReasoner(world, seed=0))
        bowl = world.object_pose("rimmed_bowl-1")
        for seed in range(10):
            pose = reasoner.resolve("((in rimmed_bowl-1) (for cup-1))", seed=seed).solutions[0]
            pose = pose.pose_in_world
            # inside the 12-gon (its inscribed circle of radius 0.07 m holds the cup's disc)
            centre = math.dist((pose.x, pose.y), (bowl.x, bowl.y))
            assert centre + radius <= apothem_m - CLEARANCE_M + SLACK_M
            bottom = bowl.z + bottom_in_bowl_m
            assert pose.z - 0.5 * length == pytest.approx(bottom, abs=REST_TOLERANCE_M)
            describe_back(reasoner, world, "cup-1", "cup", pose, "rimmed_bowl-1")
        with pytest.raises(NoInteriorError) as info:
            reasoner.resolve("((in bowl-1) (for cup-1))")
        assert "bowl-1" in str(info.value) and "rimmed_bowl-1" in str(info.value)


# --- bad input ---------------------------------------------------------------------------------


def test_a_container_without_an_interior_is_invalid_input(kitchen, with_in):
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    with pytest.raises(InvalidInputError) as info:
        reasoner.resolve("((in plate-1) (for cup-1))")
    assert "plate-1" in str(info.value) and "tray-1" in str(info.value)  # the containers


def test_an_unknown_container_lists_the_containers(kitchen, with_in):
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    with pytest.raises(UnknownNameError) as info:
        reasoner.resolve("((in tray-2) (for cup-1))")
    assert info.value.name == "tray-2" and info.value.known == ("tray-1",)


def test_a_container_in_itself_and_an_object_too_big(kitchen, with_in):
    reasoner = with_in(SpatialReasoner(kitchen, seed=0))
    with pytest.raises(InvalidInputError) as info:
        reasoner.resolve("((in tray-1) (for tray-1))")
    assert "itself" in str(info.value)
    with pytest.raises((NoCandidatesError, DesignatorResolutionError)) as too_big:
        reasoner.resolve("((in tray-1) (for tray-2))")  # a tray does not fit in a tray
    assert "too small" in str(too_big.value)


@pytest.mark.parametrize(
    ("containers", "field", "words"),
    [
        (["drawr_link"], "containers[0]", ("drawr_link", "drawer_link")),
        (["drawer_link", "cabinet"], "containers[1]", ("cabinet", "no interior")),
        (["drawer_link", ""], "containers[1]", ("non-empty",)),
        ("drawer_link", "containers", ("list",)),
    ],
)
def test_bad_container_links_in_a_scene(containers, field, words):
    with pytest.raises(SceneFileError) as info:
        load_scene(drawer_scene(containers), visual_shapes=False)
    assert info.value.field == field
    for word in words:
        assert word in str(info.value)
