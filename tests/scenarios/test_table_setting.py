"""The main job: setting a table in projection (thesis sections 10.3 and 11)."""

from __future__ import annotations

import json
import re

import pytest

from spatial_designators import describe
from spatial_designators.cli import main
from spatial_designators.outputs import MANIFEST_NAME
from spatial_designators.scenarios.table_setting import (
    SET_MAX_CANDIDATES,
    TableSetting,
    TableSettingConfig,
    cutlery_items,
    kitchen_scene,
)
from spatial_designators.world import load_scene

EXPECTED_RELATIONS = {
    "plate": set(),
    "cup": {"right-of", "behind", "near"},
    "mug": {"right-of", "behind", "near"},
    "fork": {"left-of", "near"},
    "knife": {"right-of", "near"},
}

SMALL_TABLE_URDF = """<?xml version="1.0"?>
<robot name="small">
  <link name="world"/>
  <link name="counter_surface">
    <collision><origin xyz="0 0 0.78"/><geometry><box size="0.6 1.6 0.04"/></geometry></collision>
  </link>
  <link name="small_table_surface">
    <collision><origin xyz="0 0 0.72"/><geometry><box size="0.3 0.3 0.04"/></geometry></collision>
  </link>
  <joint name="counter" type="fixed"><parent link="world"/><child link="counter_surface"/>
    <origin xyz="1.0 0 0"/></joint>
  <joint name="table" type="fixed"><parent link="world"/><child link="small_table_surface"/>
    <origin xyz="-1.0 0 0"/></joint>
</robot>
"""


def check_report(world, report, table="kitchen_island_surface"):
    """Every placement: relations by describe, on the table, collision-free, stable."""
    surface = world.surface(table)
    for record in report.placements:
        name, kind = record.object, record.type
        obj = world.object(name)
        assert record.stable and record.displacement_m < 0.01
        assert obj.pose_in_world.is_close(record.placement.pose_in_world, 1e-6, 1e-6)
        assert obj.aabb_in_world.min_m[2] == pytest.approx(surface.top_z_m, abs=2e-3)
        for x, y, _ in obj.box_in_world.corners():
            assert surface.contains_xy(x, y), name
        assert not world.contacts(name).collides("object"), name
        if kind != "plate":
            plate = re.search(r"\((?:left-of|right-of) (plate-\d+)\)", record.designator)[1]
            assert EXPECTED_RELATIONS[kind] <= describe(world, name, plate), name
        if world.robot is not None:
            assert record.placement.base is not None and record.placement.arm in ("left", "right")


@pytest.mark.parametrize("seed", range(20))
def test_four_sets_succeed_for_many_seeds(seed):
    with load_scene(kitchen_scene()) as world:
        report = TableSetting(world, TableSettingConfig(sets=4, seed=seed)).run()
        assert report.success, report.summary()
        assert len(report.placements) == 16
        check_report(world, report)
        assert not world.attachments  # nothing left in the gripper


def test_cluttered_table():
    with load_scene(kitchen_scene()) as world:
        report = TableSetting(world, TableSettingConfig(sets=4, clutter=3, seed=1)).run()
        assert report.success, report.summary()
        assert {"cereal-1", "bottle-2", "cereal-3"} <= set(world.object_names)
        check_report(world, report)


@pytest.mark.parametrize("seed", range(20))
def test_cluttered_tables_succeed_for_20_seeds(seed):
    """1 to 3 random clutter objects (cereal boxes, bottles) on the island: every set is laid.

    Each set is arranged jointly: a plate whose fork or knife the clutter leaves no room (or
    no reachable spot) moves, or its layout shifts along the edge.
    """
    clutter = 1 + seed % 3
    with load_scene(kitchen_scene()) as world:
        report = TableSetting(world, TableSettingConfig(sets=4, clutter=clutter, seed=seed)).run()
        assert report.success, report.summary()
        assert len(report.placements) == 16
        check_report(world, report)
        assert [s.objects[0] for s in report.arrangements] == [
            "plate-1",
            "plate-2",
            "plate-3",
            "plate-4",
        ]
        assert all(s.arranged for s in report.arrangements)


def test_eight_sets_succeed():
    """32 items crowd the sink counter at setup: the rest is staged on the dining table."""
    with load_scene(kitchen_scene()) as world:
        report = TableSetting(world, TableSettingConfig(sets=8, seed=0)).run()
        assert report.success, report.summary()
        assert len(report.placements) == 32
        check_report(world, report)
        assert len(report.arrangements) == 8 and all(s.arranged for s in report.arrangements)


def test_forks_and_knives_around_one_plate():
    """Thesis Figure 11.1: 3 forks and 3 knives around one plate with priority sampling."""
    with load_scene(kitchen_scene()) as world:
        config = TableSettingConfig(sets=1, sampler="priority")
        report = TableSetting(world, config, items=cutlery_items(config)).run()
        assert report.success, report.summary()
        assert [r.object for r in report.placements] == [
            "plate-1",
            "fork-1",
            "fork-2",
            "fork-3",
            "knife-1",
            "knife-2",
            "knife-3",
        ]
        check_report(world, report)


def test_a_too_small_table_fails_with_a_clear_report(tmp_path):
    (tmp_path / "small.urdf").write_text(SMALL_TABLE_URDF)
    scene = {"environment": str(tmp_path / "small.urdf")}
    with load_scene(scene) as world:
        config = TableSettingConfig(sets=2, table="small_table_surface", counter="counter_surface")
        report = TableSetting(world, config).run()
    assert not report.success and not report.placements
    messages = {f.object: f.message for f in report.failures}
    assert "small_table_surface" in messages["plate-1"]
    assert "0.300 x 0.300 m" in messages["plate-1"]
    assert "its plate plate-1 was not placed" in messages["fork-1"]
    assert "FAILED" in report.summary()


def test_without_a_robot_objects_are_moved_directly():
    with load_scene(kitchen_scene(None)) as world:
        report = TableSetting(world, TableSettingConfig(sets=2, seed=3)).run()
        assert report.success, report.summary()
        assert all(r.placement.base is None for r in report.placements)
        check_report(world, report)


def test_mugs_instead_of_cups():
    with load_scene(kitchen_scene()) as world:
        report = TableSetting(world, TableSettingConfig(sets=2, cup_type="mug")).run()
        assert report.success, report.summary()
        check_report(world, report)


def test_cli_writes_report_and_pictures(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["table-setting", "--sets", "2", "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["success"] is True and len(data["placements"]) == 8
    assert data == json.loads((out / "report.json").read_text())
    for p in data["placements"]:
        assert set(p) >= {
            "object", "type", "designator", "position", "orientation", "yaw", "support",
            "base", "arm", "candidates", "rejections", "ms",
        }  # fmt: skip
        assert p["support"] == "kitchen_island_surface" and p["arm"] in ("left", "right")
    assert [a["objects"] for a in data["arrangements"]] == [
        ["plate-1", "cup-1", "fork-1", "knife-1"],
        ["plate-2", "cup-2", "fork-2", "knife-2"],
    ]
    for a in data["arrangements"]:
        assert a["arranged"] is True and set(a["designators"]) == set(a["objects"])
        assert a["failures"] == [] and a["attempts"] >= 1
        # every object judged at least once, at most the search bound per attempt
        assert 4 <= a["candidates"] <= a["attempts"] * SET_MAX_CANDIDATES
    names = {p.name for p in out.iterdir()}
    assert {"report.json", "table_top_view.png", "table_3d.png"} <= names
    assert len([n for n in names if n.startswith("costmap_")]) == 8
    assert data["interrupted"] is False
    assert names == {MANIFEST_NAME, "report.json", *data["files"]}  # the report lists them all


def test_cli_out_folder_holds_exactly_one_run(tmp_path, capsys):
    """A 1-set run over a 2-set output removes the older run's pictures first."""
    out = tmp_path / "out"
    assert main(["table-setting", "--sets", "2", "--out", str(out)]) == 0
    assert len([p for p in out.iterdir() if p.name.startswith("costmap_")]) == 8
    assert main(["table-setting", "--sets", "1", "--out", str(out)]) == 0
    report = json.loads((out / "report.json").read_text())
    assert report["sets"] == 1
    assert sorted(p.name for p in out.iterdir() if p.name.startswith("costmap_")) == [
        "costmap_01_plate-1.png",
        "costmap_02_cup-1.png",
        "costmap_03_fork-1.png",
        "costmap_04_knife-1.png",
    ]
    assert {p.name for p in out.iterdir()} == {MANIFEST_NAME, "report.json", *report["files"]}
    manifest = json.loads((out / MANIFEST_NAME).read_text())
    assert set(manifest["files"]) == {"report.json", *report["files"]}


def test_cli_refuses_a_folder_of_someone_elses_files(tmp_path, capsys):
    """Exit 2 with a message and the folder untouched; --force writes beside them."""
    out = tmp_path / "mine"
    out.mkdir()
    (out / "report.json").write_text("the user's own report")
    (out / "notes.txt").write_text("notes")
    assert main(["table-setting", "--sets", "1", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "did not write" in err and "notes.txt, report.json" in err and "--force" in err
    assert {p.name: p.read_text() for p in out.iterdir()} == {
        "report.json": "the user's own report",
        "notes.txt": "notes",
    }
    assert main(["table-setting", "--sets", "1", "--out", str(out), "--force"]) == 0
    assert (out / "notes.txt").read_text() == "notes"
    assert json.loads((out / "report.json").read_text())["sets"] == 1


def test_cli_summary_and_failure_exit_code(tmp_path, capsys):
    (tmp_path / "small.urdf").write_text(SMALL_TABLE_URDF)
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"environment": "small.urdf"}))
    args = ["table-setting", "--scene", str(scene), "--sets", "1"]
    code = main([*args, "--table", "small_table_surface", "--counter", "counter_surface"])
    assert code == 3
    captured = capsys.readouterr()
    assert "table setting FAILED" in captured.out and "plate-1" in captured.err


def test_bad_options_are_typed_errors():
    from spatial_designators.errors import InvalidInputError, UnknownNameError

    with pytest.raises(InvalidInputError):
        TableSettingConfig(sets=0)
    with pytest.raises(InvalidInputError):
        TableSettingConfig(cup_type="glass")
    with (
        load_scene(kitchen_scene(None)) as world,
        pytest.raises(UnknownNameError, match="kitchen_island_surface"),
    ):
        TableSetting(world, TableSettingConfig(table="dining")).run()


def test_an_interrupted_run_writes_a_report_of_what_it_did(tmp_path):
    """KeyboardInterrupt after 3 placements: report.json marked interrupted beside 3 pictures."""
    out = tmp_path / "out"
    lines: list[str] = []

    def progress(line: str) -> None:
        lines.append(line)
        if len(lines) == 3:
            raise KeyboardInterrupt

    with load_scene(kitchen_scene()) as world:
        run = TableSetting(world, TableSettingConfig(sets=2), progress=progress, pictures_dir=out)
        with pytest.raises(KeyboardInterrupt):
            run.run()
    assert run.report is not None and run.report.interrupted and not run.report.success
    data = json.loads((out / "report.json").read_text())
    assert data["interrupted"] is True and data["success"] is False
    assert [p["object"] for p in data["placements"]] == ["plate-1", "cup-1", "fork-1"]
    assert data["files"] == [
        "costmap_01_plate-1.png",
        "costmap_02_cup-1.png",
        "costmap_03_fork-1.png",
    ]
    assert {p.name for p in out.iterdir()} == {MANIFEST_NAME, "report.json", *data["files"]}
