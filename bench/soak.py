"""Soak benchmark: memory over 10,000 resolutions, pybullet clients over 1,000 worlds, and the
worst time an impossible designator takes to fail at the default limit.

Prints one JSON object:

* ``memory_growth_mb``: resident memory (VmRSS) after ``--resolutions`` resolutions minus after
  a warm-up of ``--warmup``, MB (target < 50);
* ``leaked_clients``: connected pybullet clients after creating and closing ``--worlds``
  worlds, minus before (target 0);
* ``worst_unsatisfiable_s``: the slowest of several impossible designators (every candidate
  collides, priority and random sampled, for a new or an existing object; a priority-sampled
  map that runs out of cells; costmaps that vanish; robot designators where the robot fits
  nowhere), each failing with ``DesignatorResolutionError`` at the default limit of 200
  consecutive rejections, s (target < 1);
* ``unsatisfiable_s``: each of those, s;
* ``finite_chain_s``: every solution of a priority-sampled chain over a finite map, then its
  end, s (target < 5);
* ``time_limit_overrun_s``: how far past ``max_seconds = 0.2`` an endless search runs, s
  (target < 1);
* ``resolutions``, ``worlds``, ``seconds``;
* ``plate_ms`` (issue 16): median resolution of ``bench/resolve.py``'s ``plate`` designator (a
  4-seat table setting on the island beside a plate-1), after a warm-up, ms;
* ``worst_unsatisfiable_over_plate_ratio`` (issue 16): ``worst_unsatisfiable_s`` over
  ``plate_ms``, both of this run (reported, no target).

The tests (``tests/robustness/test_unsatisfiable.py``) assert the bounded work of the same
cases (candidates, validator verdicts, base poses, IK calls), never these seconds.

Run: ``python bench/soak.py`` (a minute or two); ``--resolutions 1000 --worlds 100`` is quick.
"""

from __future__ import annotations

import argparse
import gc
import itertools
import json
import statistics
import tempfile
import time
from pathlib import Path

import pybullet

from spatial_designators import DesignatorResolutionError, SpatialDesignatorError, SpatialReasoner
from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.world import World, load_scene

ISLAND = "kitchen_island_surface"
SCENE = {
    "environment": "kitchen",
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.2]},
        {"name": "bowl-1", "type": "bowl", "position": [-2.6, -1.1]},
    ],
}
# A mix: priority- and random-sampled, every relation, table setting, a few failures.
DESIGNATORS = [
    f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))",
    f"((right-of plate-1) (near plate-1) (for knife-1) (on {ISLAND}))",
    f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-1) (on {ISLAND}))",
    "((in-front-of cup-1) (near cup-1) (for spoon-1))",
    f"((on {ISLAND}) (for cup-2))",
    "((near bowl-1) (for cup-3) (sampler random))",
    "((far-from plate-1) (for plate-2))",
    "((left-of plate-1) (near plate-1) (viewpoint (-1.0 0.5)) (for knife-2))",
    "((on table_surface) (context table-setting) (object-count 4) (for plate-3))",
    "((left-of plate-1) (right-of plate-1) (for fork-2))",  # fails: vanished costmap
    "((lft-of plate-1) (for fork-2))",  # fails: unknown key
]
SLAB_URDF = """<robot name="slab"><link name="base">
<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
<collision><geometry><box size="3.0 3.0 0.3"/></geometry></collision></link></robot>"""
ON = f"(on {ISLAND})"
FORK = f"(for fork-9) {ON}"
UNSATISFIABLE = {
    "collides_priority": f"((left-of plate-1) (near plate-1) {FORK})",
    "collides_random": f"((on {ISLAND}) (for cup-9))",
    "collides_priority_explicit": f"((on {ISLAND}) (for cup-9) (sampler priority))",
    "collides_mug": f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-9) {ON})",
    "collides_existing_object": f"((on {ISLAND}) (for cup-1))",
    "exhausted_priority_map": f"({ON} (context table-setting) (object-count 1) (for plate-9))",
    "vanished_costmap": f"((left-of plate-1) (right-of plate-1) (near plate-1) {FORK})",
    "vanished_near_far": "((near plate-1) (far-from plate-1) (for fork-1) (sampler priority))",
    "vanished_other_table": "((near plate-1) (on table_surface) (for fork-1) (sampler random))",
    "vanished_slots": (
        f"({ON} (context table-setting) (object-count 4) (for plate-2) (far-from cup-1)"
        " (near cup-1))"
    ),
}
#: Issue 16: bench/resolve.py's ``plate`` designator and scene.
PLATE = f"({ON} (context table-setting) (object-count 4) (for plate-2))"
PLATE_SCENE = {
    "environment": "kitchen",
    "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
}
FINITE_CHAIN = f"({ON} (context table-setting) (object-count 1) (for plate-9))"
# With the PR2 and a 6 x 6 m slab at knee height: the robot fits nowhere, every
# reachability check (IK and base search, the expensive validators) fails.
ROBOT_UNSATISFIABLE = {
    "unreachable_put_down": f"((left-of plate-1) (near plate-1) {FORK} (reachable-by pr2))",
    "unreachable_on": f"({ON} (for plate-9) (reachable-by pr2))",
    "no_base_to_reach": "((to reach) (obj plate-1))",
    "no_base_to_see": "((to see) (obj plate-1))",
}


def rss_mb() -> float:
    """Resident memory of this process (VmRSS), MB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status")


def connected_clients(limit: int = 1024) -> int:
    """Connected pybullet clients of this process (probing ids 0 .. limit - 1)."""
    return sum(pybullet.getConnectionInfo(i)["isConnected"] for i in range(limit))


def soak_resolutions(count: int, warmup: int) -> tuple[float, int]:
    """Resolve designators ``warmup + count`` times; return (RSS growth MB, failures).

    Two of the designators always fail (2 of 11 resolutions, warm-up included).
    """
    failures = 0
    with load_scene(SCENE) as world:
        reasoner = SpatialReasoner(world, seed=0)
        snapshot = world.snapshot()
        cycle = itertools.cycle(enumerate(DESIGNATORS))
        start_mb = 0.0
        for k in range(warmup + count):
            if k == warmup:
                gc.collect()
                start_mb = rss_mb()
            i, description = next(cycle)
            try:
                result = reasoner.resolve(description, n=2)
            except SpatialDesignatorError:  # the two failing designators; anything else raises
                failures += 1
                continue
            if i % 3 == 0:  # place and remove objects too, as a planner would
                world.add_object("placed", "cup", result.solutions[0].pose_in_world)
                world.remove_object("placed")
            if k % 500 == 0:
                world.restore(snapshot)
                reasoner = SpatialReasoner(world, seed=k)  # fresh caches now and then
        gc.collect()
        return rss_mb() - start_mb, failures


def soak_worlds(count: int) -> int:
    """Create and close ``count`` worlds (some from scene files, some dropped); return leaks."""
    gc.collect()
    before = connected_clients()
    for k in range(count):
        if k % 10 == 0:
            world = load_scene(SCENE, visual_shapes=False)
        else:
            world = World()
            world.add_object("cup-1", "cup", (0.0, 0.0))
        if k % 50 == 25:
            del world  # never closed: the finalizer disconnects it
            gc.collect()
        else:
            world.close()
    gc.collect()
    return connected_clients() - before


def unsatisfiable() -> tuple[dict[str, float], float]:
    """Seconds each impossible designator takes to fail; the time-limit overrun, s."""
    with tempfile.TemporaryDirectory() as folder:
        slab = Path(folder) / "slab.urdf"
        slab.write_text(SLAB_URDF)
        big = Path(folder) / "floor_slab.urdf"
        big.write_text(SLAB_URDF.replace("3.0 3.0 0.3", "6.0 6.0 0.2"))
        scene = {
            **SCENE,
            "allow_overlaps": True,  # the slab lies on the plate and the cup on purpose
            "object_types": {"slab": {"urdf": str(slab)}},
            "objects": [
                *SCENE["objects"],
                {"name": "slab-1", "type": "slab", "position": [-1.07, 1.72, 1.0]},
            ],
        }
        blocked = {
            **scene,
            "robot": {"type": "pr2", "base": [0.45, 0.6, 0.0]},
            "object_types": {"slab": {"urdf": str(slab)}, "floor_slab": {"urdf": str(big)}},
            "objects": [
                *SCENE["objects"],
                {"name": "slab-1", "type": "floor_slab", "position": [-1.07, 1.72, 0.3]},
            ],
        }
        out = {}
        for world_scene, cases in ((scene, UNSATISFIABLE), (blocked, ROBOT_UNSATISFIABLE)):
            out.update(_time_failures(world_scene, cases))
        return out, _time_limit_overrun(scene)


def _time_limit_overrun(scene: dict) -> float:
    """Seconds past ``max_seconds = 0.2`` an endless search (10**9 rejections allowed) takes."""
    with load_scene(scene) as world:
        reasoner = SpatialReasoner(world, seed=0)
        reasoner.resolver.max_consecutive_rejections = 10**9
        reasoner.resolver.max_seconds = 0.2
        start = time.perf_counter()
        try:
            reasoner.resolve(UNSATISFIABLE["collides_random"])
        except DesignatorResolutionError:
            pass
        else:
            raise AssertionError("the endless search was resolved")
        return round(time.perf_counter() - start - 0.2, 4)


def finite_chain() -> float:
    """Seconds to draw every solution of a priority-sampled chain over a finite map."""
    with load_scene(SCENE) as world:
        start = time.perf_counter()
        designator = SpatialReasoner(world, seed=0).location(FINITE_CHAIN)
        count = sum(1 for _ in designator.solutions())
        if count == 0 or designator.current().next_solution() is not None:
            raise AssertionError(f"the chain of {FINITE_CHAIN} did not end after {count}")
        return round(time.perf_counter() - start, 4)


def _time_failures(scene: dict, cases: dict[str, str]) -> dict[str, float]:
    """Worst seconds over 5 seeds each impossible designator of ``cases`` takes to fail."""
    out = {}
    with load_scene(scene) as world:
        for key, description in cases.items():
            worst = 0.0
            for seed in range(5):
                reasoner = SpatialReasoner(world, seed=seed)
                start = time.perf_counter()
                try:
                    reasoner.resolve(description)
                except DesignatorResolutionError:
                    pass
                else:
                    raise AssertionError(f"{description} was resolved")
                worst = max(worst, time.perf_counter() - start)
            out[key] = round(worst, 4)
    return out


def plate_ms(repeats: int = 60, warmup: int = 5) -> float:
    """Median ms of ``PLATE`` on one reasoner after ``warmup`` resolutions (as resolve.py)."""
    with load_scene(PLATE_SCENE) as world:
        reasoner = SpatialReasoner(world, seed=0)
        for _ in range(warmup):
            reasoner.resolve(PLATE)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            reasoner.resolve(PLATE)
            times.append(time.perf_counter() - start)
        return 1000.0 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--resolutions", type=int, default=10_000)
    parser.add_argument("--warmup", type=int, default=200)
    parser.add_argument("--worlds", type=int, default=1_000)
    args = parser.parse_args()
    start = time.perf_counter()
    times, overrun = unsatisfiable()
    chain_s = finite_chain()
    plate = plate_ms()
    growth, failures = soak_resolutions(args.resolutions, args.warmup)
    leaked = soak_worlds(args.worlds)
    out = {
        "memory_growth_mb": round(growth, 2),
        "leaked_clients": leaked,
        "worst_unsatisfiable_s": max(times.values()),
        "unsatisfiable_s": times,
        "finite_chain_s": chain_s,
        "time_limit_overrun_s": overrun,
        "resolutions": args.resolutions,
        "failed_resolutions": failures,
        "worlds": args.worlds,
        "plate_ms": round(plate, 3),
        "worst_unsatisfiable_over_plate_ratio": round(1000.0 * max(times.values()) / plate, 1),
        "seconds": round(time.perf_counter() - start, 1),
        "targets": {
            "memory_growth_mb": 50.0,
            "leaked_clients": 0,
            "worst_unsatisfiable_s": 1.0,
            "finite_chain_s": 5.0,
            "time_limit_overrun_s": 1.0,
        },
    }
    print(json.dumps(out))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
