"""The table-setting scenario on the real IAI kitchen semantic map (a scene file)."""

from __future__ import annotations

import json

import pytest

from spatial_designators import describe
from spatial_designators.cli import main
from spatial_designators.scenarios.table_setting import TableSetting, TableSettingConfig
from spatial_designators.world import load_scene


def iai_scene(shared_testdata, tmp_path):
    kitchen = shared_testdata / "iai_kitchen"
    scene = {
        "environment": str(kitchen / "kitchen.urdf"),
        "packages": {"iai_kitchen": str(kitchen / "iai_kitchen")},
        "robot": {"type": "pr2", "base": [0.5, 0.6, 0.0]},
    }
    path = tmp_path / "iai.json"
    path.write_text(json.dumps(scene))
    return path


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_two_sets_on_the_iai_kitchen_island(shared_testdata, tmp_path, seed):
    """Two sets fit the IAI sink counter at setup for every seed (6 of 6 seeds tried).

    Three sets fitted before issue 13 only because the sink insert (``sink_area_sink``, inside
    the ``sink_area_surface`` box) counted as counter: cups and cutlery were staged on it.
    Without it, three sets fit for 0 of 6 seeds (the forks find no reachable spot left);
    staging over several surfaces is issue 15's.
    """
    with load_scene(iai_scene(shared_testdata, tmp_path)) as world:
        report = TableSetting(world, TableSettingConfig(sets=2, seed=seed)).run()
        assert report.success, report.summary()
        island = world.surface("kitchen_island_surface")
        for record in report.placements:
            obj = world.object(record.object)
            assert abs(obj.aabb_in_world.min_m[2] - island.top_z_m) < 2e-3
            assert record.stable and record.placement.base is not None
            if record.type == "fork":
                plate = record.object.replace("fork", "plate")
                assert {"left-of", "near"} <= describe(world, record.object, plate)


def test_cli_table_setting_with_a_scene_file(shared_testdata, tmp_path, capsys):
    scene = iai_scene(shared_testdata, tmp_path)
    assert main(["table-setting", "--scene", str(scene), "--sets", "1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["success"] and len(data["placements"]) == 4
