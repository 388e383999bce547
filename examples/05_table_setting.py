"""The main job: the PR2 sets the table for four in projection (thesis sections 10.3, 11).

Writes report.json, one costmap picture per stage, a top view and a 3D view of the table.
Run: ``python examples/05_table_setting.py [OUT_DIR]``
"""

import sys

from spatial_designators.scenarios.table_setting import (
    TableSetting,
    TableSettingConfig,
    kitchen_scene,
    write_outputs,
)
from spatial_designators.world import load_scene

out_dir = sys.argv[1] if len(sys.argv) > 1 else "out"
with load_scene(kitchen_scene()) as world:
    run = TableSetting(
        world, TableSettingConfig(sets=4, seed=0), progress=print, pictures_dir=out_dir
    )
    report = run.run()
    written = write_outputs(run, report, out_dir)
print(report.summary())
print(f"wrote {len(written)} files to {out_dir}/")
sys.exit(0 if report.success else 1)
