"""Benchmark: resolving the thesis designators on the built-in kitchen at 1 cm.

Prints one JSON object of medians (ms): each thesis designator's first solution on an
empty island (only the reference plate), and 3 forks + 3 knives placed one after another
around one plate with priority sampling (the thesis's Figure 11.1), and the same kind of
designators on furniture that is not one rectangle (issue 13: ``tests/data/issue13/``): the
``plate`` designator (a 4-seat table setting) on a round table (a cylinder top), on an L-shaped
counter (two boxes in one link) and on a shelf's lowest board (under two more), each with its
ratio to the rectangular ``plate_ms`` of the same run (goal <= 1.5); and a mug left of a cup on
that lowest board (``shelf_relation_ms``) with its ratio to the same designator on the island
(``island_relation_ms``). ``*_cold_ms`` resolve on a fresh reasoner each time (no eroded region
or raster cached by an earlier call), with ``*_cold_ratio`` to ``plate_cold_ms``. Run:
``python bench/resolve.py``. Issue 14's relations (``between_ms``, ``next_to_ms``,
``facing_ms``, ``on_object_ms``, ``in_ms``) resolve on the island with two plates, a tray and a
PR2, each with its ratio to ``plate_ms``; ``relations_plate_ms`` is the plate designator in that
scene.

Issue 16 (``targets_issue16``): ``(on kitchen_island_surface) (for plate-K)`` with 3, 10 and 30
clutter objects (cups, bottles, cereal boxes at random free spots on the island) beside a uniform
bounding-box rejection sampler written here (pybullet-planning's ``sample_placement`` idiom: the
same ``resting_pose`` and ``probe_contacts`` test), per clutter count N:

* ``on_ms_cN``: the library's median time per valid placement (a fresh designator, first solution);
* ``uniform_ms_cN``: the uniform sampler's median time per valid placement;
* ``uniform_tries_cN``: the uniform sampler's mean draws per valid placement;
* ``on_vs_uniform_ratio_cN``: ``on_ms_cN / uniform_ms_cN`` (goal <= 1.0);
* ``on_chain_ms_cN``: median time per solution of ``(sampler random)`` asked for 20 at once;
* ``on_chain_vs_uniform_ratio_cN``: ``on_chain_ms_cN / uniform_ms_cN`` (for information).
"""

from __future__ import annotations

import json
import math
import statistics
import time
from pathlib import Path

import numpy as np

from spatial_designators import SpatialReasoner
from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.world import load_scene

ISLAND = "kitchen_island_surface"
DESIGNATORS = {
    "plate": f"((on {ISLAND}) (context table-setting) (object-count 4) (for plate-2))",
    "cup": f"((right-of plate-1) (behind plate-1) (near plate-1) (for cup-1) (on {ISLAND}))",
    "mug": f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-1) (on {ISLAND}))",
    "fork": f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))",
    "knife": f"((right-of plate-1) (near plate-1) (for knife-1) (on {ISLAND}))",
    "far": f"((right-of plate-1) (far-from plate-1) (for plate-2) (on {ISLAND}))",
}
#: Issue 14's relations on the island, with more objects (``RELATION_OBJECTS``) and a robot.
RELATIONS = {
    "between": "((between plate-1 plate-3) (for cup-1))",
    "next_to": "((next-to plate-1) (for cup-1))",
    "facing": f"((on {ISLAND}) (facing robot) (for mug-1))",
    "on_object": "((on plate-1) (for cup-1))",
    "in": "((in tray-1) (for cup-1))",
}
RELATION_OBJECTS = [
    {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
    {"name": "plate-3", "type": "plate", "position": [-1.0, 2.1]},
    {"name": "tray-1", "type": "tray", "position": [-1.1, 0.9]},
]
SCENES = Path(__file__).resolve().parent.parent / "tests" / "data" / "issue13"
#: key -> (scene file, the reference cup's position and surface or None, designator)
FURNITURE = {
    "round_table": (
        "round_table.urdf",
        None,
        "((on round_table_surface) (context table-setting) (object-count 4) (for plate-2))",
    ),
    "l_counter": (
        "l_counter.urdf",
        None,
        "((on l_counter_surface) (context table-setting) (object-count 4) (for plate-2))",
    ),
    "shelf_level": (
        "shelf.urdf",
        None,
        "((on shelf_1_surface) (context table-setting) (object-count 4) (for plate-2))",
    ),
    "shelf_relation": (
        "shelf.urdf",
        ([-0.08, 0.1], "shelf_1_surface"),
        "((left-of cup-1) (near cup-1) (for mug-1))",
    ),
}
#: The shelf relation's rectangular twin: the same designator around a cup on the island.
ISLAND_RELATION = "((left-of cup-1) (near cup-1) (for mug-1))"
REPEATS = 60
WARMUP = 5
#: Issue 16: clutter counts on the island, the clutter types (in turn), the chain's length.
CLUTTER_COUNTS = (3, 10, 30)
CLUTTER_TYPES = ("cup", "bottle", "cereal")
CHAIN_SOLUTIONS = 20
CHAIN_REPEATS = 10
#: Uniform sampler: environment contacts deeper than this reject a draw, m (negative).
DEEP_OVERLAP_M = -0.01


def median_ms(fn, repeats: int = REPEATS) -> float:
    for _ in range(WARMUP):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000.0 * statistics.median(times)


def cold_median_ms(world, description: str, repeats: int = 15) -> float:
    """Median ms of a first resolution on a fresh reasoner (no cache of any earlier call)."""
    times = []
    for _ in range(repeats):
        reasoner = SpatialReasoner(world, seed=0)
        start = time.perf_counter()
        reasoner.resolve(description)
        times.append(time.perf_counter() - start)
    return 1000.0 * statistics.median(times)


def uniform_placement(world, surface, object_type: str, rng: np.random.Generator):
    """A uniform bounding-box rejection sampler (pybullet-planning's ``sample_placement``).

    The object's centre is drawn uniformly in the surface rectangle shrunk by the object's half
    size, its yaw uniformly; a draw is accepted when the object's hull at its resting pose
    penetrates no object and overlaps the environment by at most ``-DEEP_OVERLAP_M``. Returns
    the pose and the number of draws.
    """
    sx, sy = surface.size_xy_m
    cx, cy = surface.center_xy_in_world
    c, s = math.cos(surface.yaw_rad), math.sin(surface.yaw_rad)
    half = 0.5 * max(world.object_types.size_m(object_type)[:2])
    hx, hy = max(0.5 * sx - half, 0.0), max(0.5 * sy - half, 0.0)
    tries = 0
    while True:
        tries += 1
        u, v = rng.uniform(-hx, hx), rng.uniform(-hy, hy)
        yaw = rng.uniform(-math.pi, math.pi)
        pose = world.resting_pose(object_type, cx + c * u - s * v, cy + s * u + c * v, yaw, surface)
        report = world.probe_contacts(object_type, pose)
        if report.collides("object"):
            continue
        if any(contact.distance_m < DEEP_OVERLAP_M for contact in report.environment):
            continue
        return pose, tries


def clutter_figures(count: int) -> dict[str, float]:
    """Issue 16: the library's ``(on S) (for plate-K)`` against the uniform sampler, with
    ``count`` clutter objects on the island; the two interleaved, a fresh plate name each time."""
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as world:
        placer = SpatialReasoner(world, seed=0)
        for i in range(count):
            kind = CLUTTER_TYPES[i % len(CLUTTER_TYPES)]
            name = f"{kind}-{i + 1}"
            result = placer.resolve(f"((on {ISLAND}) (for {name}) (sampler random))")
            world.add_object(name, kind, result.solutions[0].pose_in_world)
        reasoner = SpatialReasoner(world, seed=0)
        surface = world.surface(ISLAND)
        rng = np.random.default_rng(count)
        plate = iter(range(1, 10**6))
        for _ in range(WARMUP):
            reasoner.resolve(f"((on {ISLAND}) (for plate-{next(plate)}))")
            uniform_placement(world, surface, "plate", rng)
        on_s, uniform_s, tries = [], [], []
        for _ in range(REPEATS):
            description = f"((on {ISLAND}) (for plate-{next(plate)}))"
            start = time.perf_counter()
            result = reasoner.resolve(description)
            on_s.append(time.perf_counter() - start)
            if not result.solutions:
                raise SystemExit(f"{description}: no solution")
            start = time.perf_counter()
            _, n = uniform_placement(world, surface, "plate", rng)
            uniform_s.append(time.perf_counter() - start)
            tries.append(n)
        chain_s = []
        for _ in range(CHAIN_REPEATS):
            description = f"((on {ISLAND}) (for plate-{next(plate)}) (sampler random))"
            start = time.perf_counter()
            result = reasoner.resolve(description, n=CHAIN_SOLUTIONS)
            chain_s.append((time.perf_counter() - start) / len(result.solutions))
    on_ms = 1000.0 * statistics.median(on_s)
    uniform_ms = 1000.0 * statistics.median(uniform_s)
    chain_ms = 1000.0 * statistics.median(chain_s)
    return {
        f"on_ms_c{count}": round(on_ms, 4),
        f"uniform_ms_c{count}": round(uniform_ms, 4),
        f"uniform_tries_c{count}": round(statistics.mean(tries), 3),
        f"on_vs_uniform_ratio_c{count}": round(on_ms / uniform_ms, 3),
        f"on_chain_ms_c{count}": round(chain_ms, 4),
        f"on_chain_vs_uniform_ratio_c{count}": round(chain_ms / uniform_ms, 3),
    }


def main() -> None:
    world = load_scene(
        {
            "environment": "kitchen",
            "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
        }
    )
    reasoner = SpatialReasoner(world, seed=0)
    out: dict[str, object] = {}
    for key, description in DESIGNATORS.items():
        out[f"{key}_ms"] = round(median_ms(lambda d=description: reasoner.resolve(d)), 3)
    out["plate_cold_ms"] = round(cold_median_ms(world, DESIGNATORS["plate"]), 3)

    snapshot = world.snapshot()
    candidates: list[int] = []

    def six_cutlery() -> None:
        world.restore(snapshot)
        total = 0
        for i in range(1, 4):
            for kind, relation in (("fork", "left-of"), ("knife", "right-of")):
                name = f"{kind}-{i}"
                d = f"(({relation} plate-1) (near plate-1) (for {name}) (on {ISLAND}))"
                result = reasoner.resolve(d)
                total += result.candidates
                world.add_object(name, kind, result.solutions[0].pose_in_world)
        candidates.append(total)

    out["six_cutlery_ms"] = round(median_ms(six_cutlery, repeats=20), 3)
    out["six_cutlery_candidates"] = statistics.median(candidates)
    world.restore(snapshot)
    for key, (scene_file, cup, description) in FURNITURE.items():
        scene: dict[str, object] = {"environment": str(SCENES / scene_file)}
        if cup is not None:
            position, surface = cup
            scene["objects"] = [
                {"name": "cup-1", "type": "cup", "position": position, "surface": surface}
            ]
        with load_scene(scene, visual_shapes=False) as furniture:
            r = SpatialReasoner(furniture, seed=0)
            out[f"{key}_ms"] = round(median_ms(lambda r=r, d=description: r.resolve(d)), 3)
            out[f"{key}_cold_ms"] = round(cold_median_ms(furniture, description), 3)
        if key != "shelf_relation":
            out[f"{key}_ratio"] = round(out[f"{key}_ms"] / out["plate_ms"], 3)
            out[f"{key}_cold_ratio"] = round(out[f"{key}_cold_ms"] / out["plate_cold_ms"], 3)
    island = load_scene(
        {
            "environment": "kitchen",
            "objects": [{"name": "cup-1", "type": "cup", "position": [-1.0, 1.5]}],
        },
        visual_shapes=False,
    )
    with island:
        r = SpatialReasoner(island, seed=0)
        out["island_relation_ms"] = round(median_ms(lambda: r.resolve(ISLAND_RELATION)), 3)
    out["shelf_relation_ratio"] = round(out["shelf_relation_ms"] / out["island_relation_ms"], 3)
    relation_scene = {
        "environment": "kitchen",
        "objects": RELATION_OBJECTS,
        "robot": {"type": "pr2", "base": [0.0, 1.5, math.pi]},
    }
    with load_scene(relation_scene, visual_shapes=False) as relation_world:
        r = SpatialReasoner(relation_world, seed=0)
        plate = f"((on {ISLAND}) (context table-setting) (object-count 4) (for plate-2))"
        out["relations_plate_ms"] = round(median_ms(lambda: r.resolve(plate)), 3)
        for key, description in RELATIONS.items():
            out[f"{key}_ms"] = round(median_ms(lambda d=description: r.resolve(d)), 3)
            out[f"{key}_ratio"] = round(out[f"{key}_ms"] / out["plate_ms"], 3)
    out["targets_ms"] = {"each_designator": 5.0, "six_cutlery": 50.0}
    out["targets_ratio"] = {
        "round_table": 1.5,
        "l_counter": 1.5,
        "shelf_level": 1.5,
        "shelf_relation": 1.5,
    }
    for count in CLUTTER_COUNTS:
        out.update(clutter_figures(count))
    out["targets_issue16"] = {f"on_vs_uniform_ratio_c{n}": 1.0 for n in CLUTTER_COUNTS}
    out["resolution_m"] = reasoner.knowledge.settings.costmap_resolution_m
    world.close()
    print(json.dumps(out))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
