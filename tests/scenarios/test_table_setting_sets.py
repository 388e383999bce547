"""Table setting on arrangements (issue 15): a set is placed jointly; staging spreads out.

The scenes here are not the built-in kitchen: a hall with a sideboard (the counter), a square
table turned by 0.4 rad, and a bench; no robot, so objects are moved directly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.scenarios.table_setting import TableSetting, TableSettingConfig
from spatial_designators.world import load_scene

TABLE_CENTRE = (0.3, -0.2)
TABLE_YAW = 0.4
TABLE_HALF = 0.45  # a 0.9 m square
TABLE_TOP = 0.72

HALL_URDF = f"""<?xml version="1.0"?>
<robot name="hall">
  <link name="world"/>
  <link name="sideboard_surface">
    <collision><origin xyz="0 0 0.80"/><geometry><box size="0.5 1.8 0.04"/></geometry></collision>
  </link>
  <link name="square_table_surface">
    <collision><origin xyz="0 0 0.70"/><geometry><box size="0.9 0.9 0.04"/></geometry></collision>
  </link>
  <link name="bench_surface">
    <collision><origin xyz="0 0 0.45"/><geometry><box size="0.4 1.2 0.04"/></geometry></collision>
  </link>
  <joint name="a" type="fixed"><parent link="world"/><child link="sideboard_surface"/>
    <origin xyz="0 2.0 0" rpy="0 0 1.5707963"/></joint>
  <joint name="b" type="fixed"><parent link="world"/><child link="square_table_surface"/>
    <origin xyz="{TABLE_CENTRE[0]} {TABLE_CENTRE[1]} 0" rpy="0 0 {TABLE_YAW}"/></joint>
  <joint name="c" type="fixed"><parent link="world"/><child link="bench_surface"/>
    <origin xyz="-2.0 0 0"/></joint>
</robot>
"""

TINY_COUNTER_URDF = """<?xml version="1.0"?>
<robot name="tiny">
  <link name="world"/>
  <link name="shelf_surface">
    <collision><origin xyz="0 0 0.90"/><geometry><box size="0.3 0.6 0.04"/></geometry></collision>
  </link>
  <link name="long_table_surface">
    <collision><origin xyz="0 0 0.72"/><geometry><box size="2.0 0.9 0.04"/></geometry></collision>
  </link>
  <joint name="a" type="fixed"><parent link="world"/><child link="shelf_surface"/>
    <origin xyz="0 2.0 0"/></joint>
  <joint name="b" type="fixed"><parent link="world"/><child link="long_table_surface"/>
    <origin xyz="0 0 0"/></joint>
</robot>
"""

TABLE = "square_table_surface"
PLATE = f"((on {TABLE}) (context table-setting) (object-count 1) (for plate-1))"
FORK = f"((left-of plate-1) (near plate-1) (for fork-1) (on {TABLE}))"


@pytest.fixture
def hall(tmp_path):
    path = tmp_path / "hall.urdf"
    path.write_text(HALL_URDF)
    return {"environment": str(path)}


def config(sets: int = 1) -> TableSettingConfig:
    return TableSettingConfig(sets=sets, seed=0, table=TABLE, counter="sideboard_surface")


def in_table_frame(x: float, y: float) -> np.ndarray:
    c, s = math.cos(TABLE_YAW), math.sin(TABLE_YAW)
    dx, dy = x - TABLE_CENTRE[0], y - TABLE_CENTRE[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy])


def viewer_left(plate_uv: np.ndarray) -> np.ndarray:
    """Left of a diner at the table edge closest to the plate, facing the table (table frame)."""
    u, v = plate_uv
    gaps = {(-1.0, 0.0): TABLE_HALF - u, (1.0, 0.0): TABLE_HALF + u}
    gaps |= {(0.0, -1.0): TABLE_HALF - v, (0.0, 1.0): TABLE_HALF + v}
    inward = np.array(min(gaps, key=gaps.__getitem__))  # from the edge towards the centre
    return np.array([-inward[1], inward[0]])


def check_on_table(world, name):
    obj = world.object(name)
    assert obj.aabb_in_world.min_m[2] == pytest.approx(TABLE_TOP, abs=2e-3), name
    for x, y, _ in obj.box_in_world.corners():
        assert np.all(np.abs(in_table_frame(x, y)) <= TABLE_HALF + 1e-6), name
    assert not world.contacts(name).collides("object"), name


def test_a_plate_moves_when_its_fork_finds_no_room(hall):
    """A tray left of the plate's slot: the plate alone fits there, its fork does not."""
    with load_scene(hall) as world:
        reasoner = SpatialReasoner(world, seed=0)
        first = reasoner.resolve(PLATE).solutions[0].pose_in_world
        toward_fork = viewer_left(in_table_frame(first.x, first.y))  # table frame
        c, s = math.cos(TABLE_YAW), math.sin(TABLE_YAW)
        left = np.array(
            [c * toward_fork[0] - s * toward_fork[1], s * toward_fork[0] + c * toward_fork[1]]
        )
        tray_w = world.object_types.size_m("tray")[1]
        x, y = np.array([first.x, first.y]) + left * (0.13 + tray_w / 2 + 0.005)
        yaw = math.atan2(left[1], left[0]) + math.pi / 2  # the tray's short side along `left`
        world.add_object(
            "tray-1", "tray", world.resting_pose("tray", x, y, yaw, world.surface(TABLE))
        )
        # the plate alone still takes that slot, and then no fork fits left of it
        probe = SpatialReasoner(world, seed=0)
        alone = probe.resolve(PLATE).solutions[0].pose_in_world
        assert math.dist(alone.position[:2], first.position[:2]) < 0.02
        world.add_object("plate-1", "plate", alone)
        with pytest.raises(DesignatorResolutionError):
            probe.resolve(FORK)
        world.remove_object("plate-1")

        report = TableSetting(world, config()).run()
        assert report.success, report.summary()
        plate = world.object_pose("plate-1")
        assert math.dist(plate.position[:2], first.position[:2]) > 0.1  # another slot
        for name in ("plate-1", "cup-1", "fork-1", "knife-1"):
            check_on_table(world, name)
        plate_uv = in_table_frame(plate.x, plate.y)
        left_uv = viewer_left(plate_uv)
        for name, side in (("fork-1", 1.0), ("knife-1", -1.0)):
            p = world.object_pose(name)
            d = in_table_frame(p.x, p.y) - plate_uv
            assert side * float(d @ left_uv) > 0.5 * float(np.linalg.norm(d)), name  # 60° cone
            assert float(np.linalg.norm(d)) < 0.4, name
        (record,) = report.arrangements
        assert record.arranged and record.objects == ("plate-1", "cup-1", "fork-1", "knife-1")
        assert set(record.designators) == set(record.objects) and record.attempts >= 1
        assert report.to_json()["arrangements"][0]["arranged"] is True


def surface_of(world, name):
    """The surface an object stands on, by its own box (centre over it, bottom at its top)."""
    box = world.object(name).aabb_in_world
    x, y, _ = box.center_m
    for surface in world.surfaces.values():
        if surface.contains_xy(x, y) and abs(box.min_m[2] - surface.top_z_m) < 5e-3:
            return surface.name
    return None


def test_staging_spreads_over_the_free_surfaces(hall):
    """Random spots cover at most half a staging surface while another one has room."""
    with load_scene(hall) as world:
        failures = TableSetting(world, config(sets=6)).prepare()
        assert failures == []
        covered: dict[str, float] = {}
        plates: dict[str, float] = {}
        for name in world.object_names:
            where = surface_of(world, name)
            assert where in ("sideboard_surface", "bench_surface"), name
            sx, sy, _ = world.object_types.size_m(world.object_type(name))
            into = plates if world.object_type(name) == "plate" else covered
            into[where] = into.get(where, 0.0) + sx * sy
        assert plates == {"sideboard_surface": pytest.approx(6 * 0.26 * 0.26, rel=0.05)}
        assert covered.get("bench_surface", 0.0) > 0.0  # the sideboard ran out of budget
        for where, area in covered.items():
            sx, sy = world.surface(where).size_xy_m
            assert area + plates.get(where, 0.0) <= 0.5 * sx * sy + 1e-9, where


def test_a_staging_failure_is_searched_and_reported_once(tmp_path):
    """A shelf that holds two plates: each object left over is one failure; the same or a
    larger footprint fails without another search."""
    (tmp_path / "tiny.urdf").write_text(TINY_COUNTER_URDF)
    with load_scene({"environment": str(tmp_path / "tiny.urdf")}) as world:
        cfg = TableSettingConfig(sets=3, table="long_table_surface", counter="shelf_surface")
        run = TableSetting(world, cfg)
        failures = run.prepare()
        failed = [f.object for f in failures]
        assert len(failed) == len(set(failed))  # once each
        assert all(f.stage == "setup" for f in failures)
        assert {"cup-1", "cup-2", "cup-3"} <= set(failed)
        assert sorted(n for n in world.object_names if world.object_type(n) == "plate") == [
            "plate-1",
            "plate-2",
        ]
        searched = [f for f in failures if "no staging place has room" not in f.message]
        skipped = [f for f in failures if "no staging place has room" in f.message]
        # one search per footprint class that failed (plate, cup, fork, knife), no more
        assert len(searched) <= 4 and len(skipped) >= 5
        assert all("shelf_surface" in f.message for f in skipped)


NARROW_SHELF_URDF = """<?xml version="1.0"?>
<robot name="narrow">
  <link name="world"/>
  <link name="narrow_shelf_surface">
    <collision><origin xyz="0 0 0.90"/><geometry><box size="0.24 1.2 0.04"/></geometry></collision>
  </link>
  <link name="long_table_surface">
    <collision><origin xyz="0 0 0.72"/><geometry><box size="2.0 0.9 0.04"/></geometry></collision>
  </link>
  <joint name="a" type="fixed"><parent link="world"/><child link="narrow_shelf_surface"/>
    <origin xyz="0 2.0 0"/></joint>
  <joint name="b" type="fixed"><parent link="world"/><child link="long_table_surface"/>
    <origin xyz="0 0 0"/></joint>
</robot>
"""


def test_a_set_whose_plate_could_not_be_staged_is_skipped_not_arranged(tmp_path):
    """The plate (0.26 m) fits no 0.24 m shelf; its cup, fork and knife do: they are skipped."""
    (tmp_path / "narrow.urdf").write_text(NARROW_SHELF_URDF)
    with load_scene({"environment": str(tmp_path / "narrow.urdf")}) as world:
        cfg = TableSettingConfig(sets=1, table="long_table_surface", counter="narrow_shelf_surface")
        report = TableSetting(world, cfg).run()
        assert not report.success and not report.placements and report.arrangements == []
        stages = [(f.object, f.stage) for f in report.failures]
        assert ("plate-1", "setup") in stages
        assert {"cup-1", "fork-1", "knife-1"} <= set(world.object_names)  # staged
        for name in ("cup-1", "fork-1", "knife-1"):
            (failure,) = [f for f in report.failures if f.object == name]
            assert failure.stage == "placement"
            assert "its plate plate-1 was not placed" in failure.message


DINING_URDF = """<?xml version="1.0"?>
<robot name="dining">
  <link name="world"/>
  <link name="round_table_surface">
    <collision><geometry><cylinder radius="0.55" length="0.03"/></geometry></collision>
  </link>
  <link name="l_counter_surface">
    <collision><origin xyz="1.0 0.3 0.45"/>
      <geometry><box size="2.0 0.6 0.9"/></geometry></collision>
    <collision><origin xyz="0.3 1.3 0.45"/>
      <geometry><box size="0.6 1.4 0.9"/></geometry></collision>
  </link>
  <link name="buffet_surface">
    <collision><origin xyz="0 0 0.85"/><geometry><box size="0.5 2.0 0.04"/></geometry></collision>
  </link>
  <joint name="a" type="fixed"><parent link="world"/><child link="round_table_surface"/>
    <origin xyz="-1.5 -1.0 0.705"/></joint>
  <joint name="b" type="fixed"><parent link="world"/><child link="l_counter_surface"/>
    <origin xyz="0 0 0"/></joint>
  <joint name="c" type="fixed"><parent link="world"/><child link="buffet_surface"/>
    <origin xyz="-3.5 1.0 0"/></joint>
</robot>
"""
ROUND_CENTRE = np.array([-1.5, -1.0])
ROUND_RADIUS = 0.55
#: The L: two rectangles (xmin, ymin, xmax, ymax) whose union is the counter's top at 0.9 m.
L_PARTS = ((0.0, 0.0, 2.0, 0.6), (0.0, 0.6, 0.6, 2.0))


@pytest.fixture
def dining(tmp_path):
    path = tmp_path / "dining.urdf"
    path.write_text(DINING_URDF)
    return {"environment": str(path)}


@pytest.mark.parametrize("clutter", [0, 1])
def test_sets_are_arranged_on_a_round_table(dining, clutter):
    with load_scene(dining) as world:
        cfg = TableSettingConfig(
            sets=4, seed=2, clutter=clutter, table="round_table_surface", counter="buffet_surface"
        )
        report = TableSetting(world, cfg).run()
        assert report.success, report.summary()
        assert len(report.arrangements) == 4 and all(s.arranged for s in report.arrangements)
        for record in report.placements:
            obj = world.object(record.object)
            assert obj.aabb_in_world.min_m[2] == pytest.approx(0.72, abs=2e-3), record.object
            for x, y, _ in obj.box_in_world.corners():
                assert np.hypot(*(np.array([x, y]) - ROUND_CENTRE)) <= ROUND_RADIUS + 1e-6
            assert not world.contacts(record.object).collides("object"), record.object
        for k in range(1, 5):
            plate = np.array(world.object_pose(f"plate-{k}").position[:2])
            inward = (ROUND_CENTRE - plate) / np.linalg.norm(ROUND_CENTRE - plate)
            left = np.array([-inward[1], inward[0]])  # of a diner at the rim facing the centre
            for name, side in ((f"fork-{k}", 1.0), (f"knife-{k}", -1.0)):
                d = np.array(world.object_pose(name).position[:2]) - plate
                assert side * float(d @ left) > 0.5 * float(np.linalg.norm(d)), name


def test_sets_are_arranged_on_an_l_shaped_counter(dining):
    with load_scene(dining) as world:
        cfg = TableSettingConfig(
            sets=3, seed=2, clutter=1, table="l_counter_surface", counter="buffet_surface"
        )
        report = TableSetting(world, cfg).run()
        assert report.success, report.summary()
        assert len(report.arrangements) == 3 and all(s.arranged for s in report.arrangements)
        for record in report.placements:
            obj = world.object(record.object)
            assert obj.aabb_in_world.min_m[2] == pytest.approx(0.9, abs=2e-3), record.object
            for x, y, _ in obj.box_in_world.corners():
                assert any(
                    a - 1e-6 <= x <= c + 1e-6 and b - 1e-6 <= y <= d + 1e-6
                    for a, b, c, d in L_PARTS
                ), record.object
            assert not world.contacts(record.object).collides("object"), record.object
