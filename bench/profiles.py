"""Profiles of two workloads (issue 16): the top functions by own time, as one JSON object.

* ``on_designator``: 200 resolutions of ``((on kitchen_island_surface) (for plate-K))`` (a new K
  each time) in the built-in kitchen with 3 clutter objects on the island, after a warm-up;
* ``table_setting``: one 4-set table setting with the PR2 (seed 0), after a warm-up run.

Each list holds the ``TOP`` functions with the most own time under cProfile (``tottime_s``; also
``cumtime_s`` and ``calls``), and ``total_s`` the profiled wall time (cProfile slows Python code
about 2x: compare profiles with profiles, not with the other scripts' figures). Run:
``python bench/profiles.py [TOP]`` (not ``profile.py``: the standard library has that name);
keep the output of a commit to compare a later one with it.
"""

from __future__ import annotations

import cProfile
import json
import pstats
import sys
from pathlib import Path

from spatial_designators import SpatialReasoner
from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.scenarios.table_setting import (
    TableSetting,
    TableSettingConfig,
    kitchen_scene,
)
from spatial_designators.world import load_scene

ISLAND = "kitchen_island_surface"
REPO = Path(__file__).resolve().parent.parent


def top_functions(profile: cProfile.Profile, top: int) -> tuple[float, list[dict[str, object]]]:
    """The profile's total time and its ``top`` functions by own time."""
    stats = pstats.Stats(profile)
    rows: list[dict[str, object]] = []
    for (path, line, name), (_, calls, tottime, cumtime, _) in stats.stats.items():
        where = Path(path)
        label = str(where.relative_to(REPO)) if where.is_relative_to(REPO) else where.name
        rows.append(
            {
                "function": f"{label}:{line}({name})",
                "tottime_s": round(tottime, 4),
                "cumtime_s": round(cumtime, 4),
                "calls": calls,
            }
        )
    rows.sort(key=lambda r: -float(str(r["tottime_s"])))
    return round(stats.total_tt, 3), rows[:top]


def on_designator(top: int) -> dict[str, object]:
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as world:
        reasoner = SpatialReasoner(world, seed=1)
        for i, kind in enumerate(("cup", "bottle", "cereal")):
            d = f"((on {ISLAND}) (for {kind}-{i}) (sampler random))"
            world.add_object(f"{kind}-{i}", kind, reasoner.resolve(d).solutions[0].pose_in_world)
        reasoner = SpatialReasoner(world, seed=0)
        for k in range(20):
            reasoner.resolve(f"((on {ISLAND}) (for plate-{k}))")
        profile = cProfile.Profile()
        profile.enable()
        for k in range(20, 220):
            reasoner.resolve(f"((on {ISLAND}) (for plate-{k}))")
        profile.disable()
    total, rows = top_functions(profile, top)
    return {"resolutions": 200, "total_s": total, "top": rows}


def table_setting(top: int) -> dict[str, object]:
    with load_scene(kitchen_scene()) as world:
        TableSetting(world, TableSettingConfig(seed=100)).run()  # warm-up
    with load_scene(kitchen_scene()) as world:
        profile = cProfile.Profile()
        profile.enable()
        report = TableSetting(world, TableSettingConfig(seed=0)).run()
        profile.disable()
    total, rows = top_functions(profile, top)
    return {"placements": len(report.placements), "total_s": total, "top": rows}


def main(top: int = 10) -> None:
    print(json.dumps({"on_designator": on_designator(top), "table_setting": table_setting(top)}))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main(int(sys.argv[1]) if len(sys.argv) > 1 else 10)
