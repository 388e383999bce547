"""Benchmark of the projection world; prints one JSON object of medians.

Run: PYTHONPATH=src python bench/world.py

- collision_query_us: ``World.contacts(name, pose_in_world=candidate)`` of a plate in the default
  kitchen with tableware on the island and the PR2 beside it (place, query, put back).
- copy_ms: ``World.copy()`` of that world (kitchen, 6 objects, PR2).
- restore_us: ``World.restore(snapshot)``; restore_then_query_us adds the next collision query,
  which pays the broadphase refresh that a restore defers.
"""

from __future__ import annotations

import json
import statistics
import time

from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.pose import Pose
from spatial_designators.world import World


def _median_us(fn, repeats: int, inner: int) -> float:  # type: ignore[no-untyped-def]
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        samples.append((time.perf_counter() - t0) / inner * 1e6)
    return statistics.median(samples)


def main() -> None:
    world = World()
    world.add_environment("kitchen")
    for i, (kind, x, y) in enumerate(
        [
            ("plate", -1.1, 1.2),
            ("cup", -0.85, 1.2),
            ("mug", -1.1, 1.6),
            ("bowl", -1.1, 2.0),
            ("fork", -1.1, 2.3),
            ("knife", -0.9, 2.3),
        ]
    ):
        world.add_object(f"{kind}-{i}", kind, (x, y))
    world.add_robot("pr2", base=(-0.2, 1.7, 3.14159), joint_positions={"torso_lift_joint": 0.2})

    free = world.resting_pose("plate-0", -1.1, 2.6)  # touches the island only
    crowded = world.resting_pose("plate-0", -1.1, 1.7)  # overlaps the mug and the bowl
    query_free = _median_us(lambda: world.contacts("plate-0", free), 21, 500)
    query_crowded = _median_us(lambda: world.contacts("plate-0", crowded), 21, 500)
    query_in_place = _median_us(lambda: world.contacts("cup-1"), 21, 500)

    copies = []
    for _ in range(11):
        t0 = time.perf_counter()
        other = world.copy()
        copies.append((time.perf_counter() - t0) * 1e3)
        other.close()

    t0 = time.perf_counter()
    snap = world.snapshot()
    snapshot_ms = (time.perf_counter() - t0) * 1e3

    def change_and_restore() -> None:
        world.move_object("cup-1", Pose.from_xyz_yaw(-0.9, 1.0, 0.911))
        world.restore(snap)

    moved = _median_us(change_and_restore, 21, 200)
    move_only = _median_us(
        lambda: world.move_object("cup-1", Pose.from_xyz_yaw(-0.9, 1.0, 0.911)), 21, 200
    )
    restore_only = _median_us(lambda: world.restore(snap), 21, 500)

    def restore_then_query() -> None:
        world.restore(snap)
        world.contacts("plate-0", free)  # pays the deferred broadphase refresh

    restore_query = _median_us(restore_then_query, 21, 200)
    robot_query = _median_us(lambda: world.robot_collisions(), 11, 50)

    world.close()
    print(
        json.dumps(
            {
                "collision_query_us": round(query_free, 2),
                "collision_query_crowded_us": round(query_crowded, 2),
                "collision_query_in_place_us": round(query_in_place, 2),
                "copy_ms": round(statistics.median(copies), 2),
                "restore_us": round(restore_only, 2),
                "restore_then_query_us": round(restore_query, 2),
                "move_and_restore_us": round(moved, 2),
                "move_object_us": round(move_only, 2),
                "snapshot_ms": round(snapshot_ms, 2),
                "robot_collisions_us": round(robot_query, 1),
            }
        )
    )


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
