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

Issue 16 (``targets_issue16``):

* ``cli_s``: median wall time of 3 runs of the main command ``spatial-designators table-setting
  --out DIR`` (``cli``: how it was started; a fresh DIR each run, exit code 0 checked; start-up,
  imports, the scenario, the report and the pictures included);
* ``cli_over_scenario_ratio``: ``cli_s / scenario_s`` of this run (goal <= 1.5);
* ``import_s``: median wall time of ``python -c "import spatial_designators,
  spatial_designators.cli"`` minus that of ``python -c "pass"``, 3 runs each, s.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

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


CLI_RUNS = 3
IMPORT_RUNS = 3


def cli_command() -> list[str]:
    """``python -m spatial_designators.cli`` if it starts, else the console script."""
    command = [sys.executable, "-m", "spatial_designators.cli"]
    probe = subprocess.run([*command, "--help"], capture_output=True, check=False)
    if probe.returncode == 0:
        return command
    script = shutil.which("spatial-designators", path=str(Path(sys.executable).parent))
    script = script or shutil.which("spatial-designators")
    if script is None:
        raise SystemExit("neither python -m spatial_designators.cli nor spatial-designators runs")
    return [script]


def wall_s(command: list[str]) -> float:
    """Wall time of one subprocess, s; its exit code must be 0."""
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, check=False)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        tail = done.stderr.decode(errors="replace")[-2000:]
        raise SystemExit(f"{command} exited with {done.returncode}:\n{tail}")
    return seconds


def cli_s(robot: str) -> tuple[float, str]:
    """Median wall time of the main command (a fresh output folder each run), s; the command."""
    command = cli_command()
    seconds = []
    for _ in range(CLI_RUNS):
        with tempfile.TemporaryDirectory() as folder:
            out = Path(folder) / "out"  # new: the command creates it
            seconds.append(wall_s([*command, "table-setting", "--robot", robot, "--out", str(out)]))
            if not (out / "report.json").is_file():
                raise SystemExit(f"{command} table-setting wrote no report.json")
    return statistics.median(seconds), " ".join(command)


def import_s() -> float:
    """Median wall time of importing the package and its CLI minus a bare interpreter, s."""
    imports, bare = [], []
    for _ in range(IMPORT_RUNS):  # interleaved
        imports.append(
            wall_s([sys.executable, "-c", "import spatial_designators, spatial_designators.cli"])
        )
        bare.append(wall_s([sys.executable, "-c", "pass"]))
    return statistics.median(imports) - statistics.median(bare)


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
    # issue 16: the main command against the scenario alone, and the imports
    cli_seconds, out["cli"] = cli_s(robot)
    out["cli_s"] = round(cli_seconds, 3)
    out["cli_over_scenario_ratio"] = round(cli_seconds / scenario, 3)
    out["import_s"] = round(import_s(), 3)
    out["targets_issue16"] = {"cli_over_scenario_ratio": 1.5}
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
