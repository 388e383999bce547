"""Robot designators' pieces: base costmap, free floor, grasps, rays, validators, input errors."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.costmaps import Grid, RandomSampler
from spatial_designators.designators import Verdict
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.pose import Pose, rotation_matrix
from spatial_designators.robot.base_costmap import (
    BaseRing,
    FloorOccupancy,
    base_costmap,
    footprint_raster,
    furniture_boxes_xy,
)
from spatial_designators.robot.grasps import (
    SIDE_GRASP_PITCH_RAD,
    TOP_GRASP_MIN_HEIGHT_M,
    grasp_kind,
    grasp_pose,
    tool_pose_for_held_object,
)
from spatial_designators.robot.targets import NoRobotError
from spatial_designators.robot.visibility import ViewTarget, unoccluded_fraction
from spatial_designators.world import World, load_scene

PLATE_XY = (-0.85, 1.72)
ISLAND = (-1.0675, 1.7192, 0.8, 2.45)  # centre x, y, size x, y (the surface rectangle)


@pytest.fixture(scope="module")
def world():
    scene = {
        "environment": "kitchen",
        "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0], "torso_height_m": 0.31},
        "objects": [
            {"name": "plate-1", "type": "plate", "position": list(PLATE_XY)},
            {"name": "cup-1", "type": "cup", "position": [-1.2, 2.3]},
            {"name": "fork-1", "type": "fork", "position": [-1.2, 1.2], "yaw": 0.5},
        ],
    }
    with load_scene(scene, visual_shapes=False) as w:
        yield w


@pytest.fixture(scope="module")
def reasoner(world):
    return SpatialReasoner(world, seed=3)


@pytest.fixture(scope="module")
def bare_world():
    with load_scene({"environment": "kitchen", "objects": []}, visual_shapes=False) as w:
        yield w


# --- base costmap ----------------------------------------------------------------------------


def test_ring_contains_and_faces_its_centre():
    ring = BaseRing((1.0, 2.0), 1.0, 0.2, 0.38)
    assert ring.contains(1.5, 2.0) and not ring.contains(1.1, 2.0) and not ring.contains(2.5, 2)
    assert ring.facing_yaw(0.0, 2.0) == pytest.approx(0.0)
    assert ring.facing_yaw(1.0, 3.0) == pytest.approx(-math.pi / 2)


def test_furniture_excludes_the_floor_and_covers_the_island(world):
    boxes = furniture_boxes_xy(world)
    assert boxes and all(b.shape == (8, 2) for b in boxes)
    grid = Grid.from_size(6.4, 6.4, 0.02, origin_xy_m=(-4.2, -2.7))
    raster = footprint_raster(world, grid)
    occupied = lambda x, y: bool(raster[grid.cell_of(x, y)])  # noqa: E731
    assert occupied(-1.0675, 1.72) and occupied(1.5, 0.5)  # island, sink block
    assert not occupied(0.0, 0.0) and not occupied(-0.3, 1.7)  # open floor (not the floor box)
    assert occupied(-3.05, -1.55) and occupied(-2.5, -1.2)  # a table leg; its top is in the band


def test_free_floor_is_padded_cached_and_keyed_by_padding(world):
    occupancy = FloorOccupancy(world)
    grid = Grid.from_size(6.4, 6.4, 0.01, origin_xy_m=(-4.2, -2.7))
    free = occupancy.free_floor(grid, 0.38)
    assert occupancy.free_floor(grid, 0.38) is free
    assert occupancy.free_floor(grid, 0.2) is not free
    edge = ISLAND[0] + ISLAND[2] / 2  # the island surface's +x edge
    xs = np.array([edge + 0.30, edge + 0.37, edge + 0.40, edge + 1.0])
    values = free.values(xs, np.full(4, 1.7))
    assert values.tolist() == [0.0, 0.0, 1.0, 1.0]
    assert free.values(np.array([-3.9]), np.array([0.0]))[0] == 0.0  # 0.1 m from the wall


def test_base_costmap_samples_lie_in_the_ring_on_free_floor_facing_the_target(world):
    grid = Grid.from_size(6.4, 6.4, 0.01, origin_xy_m=(-4.2, -2.7))
    ring = BaseRing(PLATE_XY, 1.0, 0.2, 0.38)
    occupancy = FloorOccupancy(world)
    cm = base_costmap(ring, grid, occupancy, 5, math.radians(10))
    free = occupancy.free_floor(grid, 0.38)
    rng = np.random.default_rng(0)
    poses = [p for _, p in zip(range(200), cm.poses(RandomSampler(), rng), strict=False)]
    assert len(cm.orientations(0.0, 0.0)) == 5
    for p in poses:
        assert p.z == 0.0 and ring.contains(p.x, p.y, slack_m=0.01)
        assert free.values(np.array([p.x]), np.array([p.y]))[0] == 1.0
        off = math.remainder(p.yaw - ring.facing_yaw(p.x, p.y), 2 * math.pi)
        assert abs(off) <= math.radians(20) + 1e-6
    assert cm.window.extent[2] - cm.window.extent[0] <= 2.01  # evaluated on the ring's window


def test_costmap_rule_gives_robot_designators_the_base_costmap(reasoner):
    cm = reasoner.costmap("((to reach) (obj plate-1))")
    names = " ".join(cm.function_names)
    assert "robot-range" in names and "robot-free-floor" in names and "robot-gaussian" in names
    assert cm.heights(0.0, 0.0) == [0.0]
    cx, cy = reasoner.world.object("plate-1").box_in_world.center.position[:2]
    assert cm.value(cx, cy) == 0.0  # the target's own cell: on the island, inside the hole


# --- grasps ----------------------------------------------------------------------------------


def _tool_x(pose: Pose) -> np.ndarray:
    return rotation_matrix(pose.orientation)[:, 0]


def test_grasp_kinds_follow_the_object_shape(world):
    assert grasp_kind(world.object("plate-1").box_in_world) == "top"
    assert grasp_kind(world.object("fork-1").box_in_world) == "top"
    assert grasp_kind(world.object("cup-1").box_in_world) == "side"


def test_plate_rim_grasp_points_down_at_the_rim_nearest_the_arm(world):
    plate = world.object("plate-1").box_in_world
    grasp = grasp_pose(plate, (0.0, 1.72))
    tool = grasp.tool_pose_in_world
    assert grasp.kind == "top"
    np.testing.assert_allclose(_tool_x(tool), (0, 0, -1), atol=1e-9)
    centre = np.asarray(plate.center.position)
    assert tool.x - centre[0] == pytest.approx(0.13 - 0.02)  # on the arm's side of the rim
    assert tool.y == pytest.approx(centre[1])
    bottom = centre[2] - plate.half_extents_m[2]
    assert tool.z == pytest.approx(bottom + TOP_GRASP_MIN_HEIGHT_M)


def test_fork_grasp_closes_across_its_narrow_axis(world):
    fork = world.object("fork-1")
    tool = grasp_pose(fork.box_in_world, (0.0, 0.0)).tool_pose_in_world
    closing = rotation_matrix(tool.orientation)[:, 1]
    long_axis = np.array([math.cos(0.5), math.sin(0.5), 0.0])
    assert abs(closing @ long_axis) < 1e-9  # fingers close across the handle
    assert tool.position[:2] == pytest.approx(fork.box_in_world.center.position[:2])


def test_cup_side_grasp_approaches_from_the_shoulder_pitched_down(world):
    cup = world.object("cup-1").box_in_world
    tool = grasp_pose(cup, (-1.2, 1.0)).tool_pose_in_world  # arm on the cup's -y side
    x = _tool_x(tool)
    assert x[1] > 0 and abs(x[0]) < 1e-9
    assert math.asin(-x[2]) == pytest.approx(SIDE_GRASP_PITCH_RAD)
    assert tool.position[:2] == pytest.approx(cup.center.position[:2])


def test_held_object_offset_is_kept():
    object_in_tool = Pose((0.0, 0.0, -0.03), (0.0, 0.7071, 0.0, 0.7071))
    put_down = Pose.from_xyz_yaw(1.0, 2.0, 0.9, 0.4)
    tool = tool_pose_for_held_object(object_in_tool, put_down)
    assert (tool @ object_in_tool).is_close(put_down, 1e-9, 1e-6)


def test_a_held_symmetric_object_turns_to_face_the_arm():
    """A rim grip (off the axis) ends nearest the shoulder; a side grip points away from it."""
    put_down = Pose((1.0, 2.0, 0.9))
    rim = Pose((0.11, 0.0, 0.03), (0.0, 0.0, 0.0, 1.0)).inverse()  # tool 11 cm off the axis
    tool = tool_pose_for_held_object(rim, put_down, (1.0, 3.0))  # shoulder on the +y side
    assert tool.position == pytest.approx((1.0, 2.11, 0.93))
    assert (tool @ rim).position == pytest.approx(put_down.position)
    side = Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # tool x along the object's x
    tool = tool_pose_for_held_object(side, put_down, (3.0, 2.0))  # shoulder on the +x side
    assert _tool_x(tool) == pytest.approx((-1.0, 0.0, 0.0))
    assert tool_pose_for_held_object(side, put_down) == put_down  # no approach: no turn


# --- rays ------------------------------------------------------------------------------------


def test_rays_are_blocked_by_an_object_between_eye_and_target():
    with World(visual_shapes=False) as w:
        w.add_environment("kitchen")
        w.add_object("cup-1", "cup", (-1.2, 1.72))
        target = ViewTarget(
            tuple(w.object("cup-1").box_in_world.center.position), w.object("cup-1").box_in_world
        )
        eye = np.array([-0.4, 1.72, 0.91])
        assert unoccluded_fraction(w, eye, target) == 1.0
        w.add_object("cup-2", "cup", (-0.9, 1.72))
        assert unoccluded_fraction(w, eye, target) < 0.5
        point = ViewTarget((-1.2, 2.5, 0.95))  # a bare point in free space
        assert point.sample_points().shape == (1, 3) and target.sample_points().shape == (9, 3)
        assert unoccluded_fraction(w, eye, point) == 1.0


def test_the_robot_body_is_transparent_to_the_rays(world):
    cup = world.object("cup-1").box_in_world
    target = ViewTarget(tuple(cup.center.position), cup)
    eye = np.array([-0.4, 2.3, 1.2])
    before = unoccluded_fraction(world, eye, target)
    base = world.robot_base
    world.set_robot_base((-0.6, 2.3, 0.0))  # the robot stands between eye and cup
    try:
        assert unoccluded_fraction(world, eye, target) == before == 1.0
    finally:
        world.set_robot_base(base)


# --- validators ------------------------------------------------------------------------------


def test_floor_and_geometry_validators(reasoner):
    robot = reasoner.robot
    d = reasoner.location("((to reach) (obj plate-1))")
    cx, cy = reasoner.world.object("plate-1").box_in_world.center.position[:2]
    facing = Pose.from_xyz_yaw(cx + 0.6, cy, 0.0, math.pi)
    assert robot.validate_on_floor(d, facing) is Verdict.ACCEPT
    assert robot.validate_on_floor(d, Pose((0, 0, 0.5))) is Verdict.REJECT
    assert robot.validate_geometry(d, facing) is Verdict.ACCEPT
    assert robot.validate_geometry(d, Pose.from_xyz_yaw(cx + 0.6, cy, 0, 0.0)) is Verdict.REJECT
    assert robot.validate_geometry(d, Pose.from_xyz_yaw(cx + 1.2, cy, 0, math.pi)) is Verdict.REJECT
    placement = reasoner.location("((near plate-1) (for fork-1))")
    assert robot.validate_on_floor(placement, facing) is Verdict.UNKNOWN
    assert robot.validate_reachable_by(placement, facing) is Verdict.UNKNOWN


def test_base_collision_validator_rejects_a_base_in_the_island(reasoner):
    robot = reasoner.robot
    d = reasoner.location("((to see) (obj plate-1))")
    assert robot.validate_base(d, Pose.from_xyz_yaw(-0.3, 1.72, 0.0, math.pi)) is Verdict.ACCEPT
    assert robot.validate_base(d, Pose.from_xyz_yaw(-0.7, 1.72, 0.0, math.pi)) is Verdict.REJECT


def test_keys_and_validators_are_registered(reasoner):
    keys = reasoner.resolver.known_keys()
    assert {"to", "obj", "arm", "reachable-by"} <= keys
    names = reasoner.resolver.validators()
    for name in ("robot-location-on-floor", "robot-base-collision", "robot-reach", "reachable-by"):
        assert name in names
    assert names.index("collision") < names.index("reachable-by")


def test_installing_does_not_import_pinocchio():
    code = textwrap.dedent(
        """
        import sys
        from spatial_designators import SpatialReasoner
        from spatial_designators.world import load_scene
        w = load_scene({"environment": "kitchen", "robot": {"type": "pr2", "base": [0, 0, 0]},
                        "objects": [{"name": "plate-1", "type": "plate", "position": [-1, 1.5]}]},
                       visual_shapes=False)
        r = SpatialReasoner(w)
        r.resolve("((left-of plate-1) (for fork-1))")
        assert "pinocchio" not in sys.modules, "pinocchio imported"
        r.resolve("((to see) (obj plate-1))")
        assert "pinocchio" in sys.modules
        """
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


# --- input errors ----------------------------------------------------------------------------


def test_no_robot_is_a_clear_error(bare_world):
    reasoner = SpatialReasoner(bare_world)
    with pytest.raises(NoRobotError, match="needs a robot"):
        reasoner.resolve("((to reach) (pose (0.5 0 0.8)))")
    bare_world.add_object("plate-9", "plate", (-1.0, 1.5))
    with pytest.raises(NoRobotError):
        reasoner.resolve("((near plate-9) (for fork-1) (reachable-by pr2))")
    assert isinstance(NoRobotError("x"), InvalidInputError)


def test_unknown_names_list_the_alternatives(reasoner):
    with pytest.raises(UnknownNameError, match="reach, see"):
        reasoner.resolve("((to fly) (obj plate-1))")
    with pytest.raises(UnknownNameError, match="cup-1, fork-1, plate-1"):
        reasoner.resolve("((to reach) (obj plat-1))")
    with pytest.raises(UnknownNameError, match="left, right"):
        reasoner.resolve("((to reach) (obj plate-1) (arm middle))")
    with pytest.raises(UnknownNameError, match="pr2"):
        reasoner.resolve("((near plate-1) (for fork-2) (reachable-by pr3))")
    with pytest.raises(InvalidInputError, match=r"\(obj NAME\) or \(pose P\)"):
        reasoner.resolve("((to see))")
    with pytest.raises(UnknownNameError, match="reach, see"):
        reasoner.costmap("((to fly) (obj plate-1))")


def test_several_goals_share_the_intersection_of_their_rings():
    """Reach (0.2-1.0 m) inside see (0.2-3.0 m) gives the reach ring; disjoint rings: no pose."""
    from spatial_designators.errors import NoCandidatesError
    from spatial_designators.knowledge import Knowledge
    from spatial_designators.robot.base_costmap import goals_ring

    settings = Knowledge.default().settings
    both = goals_ring(settings, ("see", "reach"), (1.0, 2.0))
    assert (both.min_m, both.max_m) == (0.2, 1.0)
    assert goals_ring(settings, ("see",), (1.0, 2.0)).max_m == 3.0
    odd = Knowledge.default().merged_with(
        {"settings": {"visibility_costmap_size_m": 0.5, "reach_minimal_distance_m": 0.6}}
    )
    with pytest.raises(NoCandidatesError, match="do not overlap"):
        goals_ring(odd.settings, ("see", "reach"), (0.0, 0.0))
