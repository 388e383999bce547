"""Benchmark: the whole 4-set table setting in projection (thesis sections 10.3 and 11).

Runs the scenario several times in one process (after start-up: imports and the first world
are warmed up) on the built-in kitchen with the PR2, each run on a freshly loaded scene, and
prints one JSON object: the median wall time of the whole scenario (setup of the tableware on
the counter, 16 placements with find / reach / pick / put-down / stability check) and of its
designator resolution alone, beside the thesis's figures (16 min 46 s whole run, 3 min 41 s
for costmaps and sampling; 2012 laptop). Run: ``python bench/table_setting.py [RUNS] [ROBOT]``
(ROBOT ``pr2``, the default, or ``tiago``). Also (issue 15) the 8-set scenario's median time over
the 4-set one's (``sets8_over_sets4_ratio``) and the success rate over ``SD_CLUTTER_SEEDS``
(100) seeds with 1 to 3 clutter objects on the table (``clutter_success_rate``).
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time

from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.scenarios.table_setting import (
    TableSetting,
    TableSettingConfig,
    kitchen_scene,
)
from spatial_designators.world import load_scene

THESIS_SCENARIO_S = 16 * 60 + 46
THESIS_RESOLUTION_S = 3 * 60 + 41


def run_once(
    seed: int, robot: str = "pr2", sets: int = 4, clutter: int = 0
) -> tuple[float, float, int, bool]:
    world = load_scene(kitchen_scene(robot_type=robot))
    try:
        start = time.perf_counter()
        config = TableSettingConfig(sets=sets, seed=seed, clutter=clutter)
        report = TableSetting(world, config).run()
        seconds = time.perf_counter() - start
    finally:
        world.close()
    return seconds, report.resolution_s, len(report.placements), report.success


def main(runs: int = 7, robot: str = "pr2") -> None:
    run_once(100, robot)  # warm-up: model loading, first-use caches
    results = [run_once(seed, robot) for seed in range(runs)]
    scenario = statistics.median(r[0] for r in results)
    resolution = statistics.median(r[1] for r in results)
    out = {
        "robot": robot,
        "scenario_s": round(scenario, 3),
        "resolution_s": round(resolution, 3),
        "placements": statistics.median(r[2] for r in results),
        "successes": sum(r[3] for r in results),
        "runs": runs,
        "scenario_s_all": [round(r[0], 3) for r in results],
        "thesis_scenario_s": THESIS_SCENARIO_S,
        "thesis_resolution_s": THESIS_RESOLUTION_S,
        "speedup_scenario": round(THESIS_SCENARIO_S / scenario, 1),
        "speedup_resolution": round(THESIS_RESOLUTION_S / resolution, 1),
        "target_scenario_s": 1.0,
    }
    # issue 15: 8 sets against 4 in this run, and clutter on the table
    eight = [run_once(seed, robot, sets=8) for seed in range(runs)]
    out["sets8_s"] = round(statistics.median(r[0] for r in eight), 3)
    out["sets8_successes"] = sum(r[3] and r[2] == 32 for r in eight)
    out["sets8_over_sets4_ratio"] = round(out["sets8_s"] / scenario, 3)
    seeds = int(os.environ.get("SD_CLUTTER_SEEDS", "100"))
    cluttered = [run_once(seed, robot, clutter=1 + seed % 3) for seed in range(seeds)]
    out["clutter_seeds"] = seeds
    out["clutter_success_rate"] = round(sum(r[3] for r in cluttered) / seeds, 3)
    out["clutter_failed_seeds"] = [seed for seed, r in enumerate(cluttered) if not r[3]]
    out["clutter_s_median"] = round(statistics.median(r[0] for r in cluttered), 3)
    out["clutter_s_max"] = round(max(r[0] for r in cluttered), 3)
    out["targets_issue15"] = {"sets8_over_sets4_ratio": 2.5, "clutter_success_rate": 0.98}
    print(json.dumps(out))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main(
            int(sys.argv[1]) if len(sys.argv) > 1 else 7,
            sys.argv[2] if len(sys.argv) > 2 else "pr2",
        )
