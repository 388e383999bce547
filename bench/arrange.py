"""Benchmark: arrangements (issue 15) on the built-in kitchen's island at 1 cm.

Prints one JSON object of medians (ms): ``arrange3_ms``, one set arranged jointly (a new plate
on the island, a fork left of it, a knife right of it: the designators of ``bench/resolve.py``);
``arrange10_ms``, a plate with 3 forks, 3 knives, a saucer right of and behind it and a cup on the
saucer (``saucer`` is a scene type, ``tests/data/issue15/saucer.urdf``: a disc 0.15 m across, as
the built-in types have none); and each one's ratio to the same designators resolved one by one
in the same run, each object added to the world after it is resolved (``*_sequential_ms``; the
objects are placed in an order in which every reference exists, and nothing conflicts):
``arrange10_over_sequential_ratio`` (goal <= 3) and ``arrange3_over_sequential_ratio``. Also the
candidates and backtracks of one arrangement. Run: ``python bench/arrange.py``.
"""

from __future__ import annotations

import functools
import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path

from spatial_designators import SpatialReasoner
from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.world import World, load_scene

ISLAND = "kitchen_island_surface"
SAUCER_URDF = Path(__file__).resolve().parent.parent / "tests" / "data" / "issue15" / "saucer.urdf"
PLATE = f"((on {ISLAND}) (for plate-1))"
SET3 = {
    "plate-1": PLATE,
    "fork-1": f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))",
    "knife-1": f"((right-of plate-1) (near plate-1) (for knife-1) (on {ISLAND}))",
}
SET10 = {
    "plate-1": PLATE,
    **{
        f"fork-{i}": f"((left-of plate-1) (near plate-1) (for fork-{i}) (on {ISLAND}))"
        for i in range(1, 4)
    },
    **{
        f"knife-{i}": f"((right-of plate-1) (near plate-1) (for knife-{i}) (on {ISLAND}))"
        for i in range(1, 4)
    },
    "saucer-1": (
        f"((right-of plate-1) (behind plate-1) (near plate-1) (for saucer-1) (on {ISLAND}))"
    ),
    "cup-1": "((on saucer-1) (for cup-1))",
}
REPEATS = 15
WARMUP = 2


def median_ms(fn: Callable[[], object], repeats: int = REPEATS) -> float:
    for _ in range(WARMUP):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000.0 * statistics.median(times)


def sequential(world: World, reasoner: SpatialReasoner, designators: dict[str, str]) -> None:
    """Resolve the designators one by one (input order), adding each object; then undo."""
    snapshot = world.snapshot()
    try:
        for i, (name, description) in enumerate(designators.items()):
            pose = reasoner.resolve(description, seed=i).solutions[0].pose_in_world
            world.add_object(name, name.rsplit("-", 1)[0], pose)
    finally:
        world.restore(snapshot)


def main() -> None:
    scene = {"environment": "kitchen", "object_types": {"saucer": {"urdf": str(SAUCER_URDF)}}}
    out: dict[str, object] = {}
    with load_scene(scene, visual_shapes=False) as world:
        reasoner = SpatialReasoner(world, seed=0)
        for key, designators in (("arrange3", SET3), ("arrange10", SET10)):
            result = reasoner.arrange(designators, seed=0)
            if not result.success:
                raise SystemExit(f"{key} failed: {result.failures}")
            out[f"{key}_candidates"] = result.candidates
            out[f"{key}_backtracks"] = result.backtracks
            joint = median_ms(functools.partial(reasoner.arrange, designators, seed=0))
            one_by_one = median_ms(functools.partial(sequential, world, reasoner, designators))
            out[f"{key}_ms"] = round(joint, 3)
            out[f"{key}_sequential_ms"] = round(one_by_one, 3)
            out[f"{key}_over_sequential_ratio"] = round(joint / one_by_one, 3)
        out["targets_ratio"] = {"arrange10_over_sequential": 3.0}
        out["resolution_m"] = reasoner.knowledge.settings.costmap_resolution_m
    print(json.dumps(out))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
