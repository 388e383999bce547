"""Benchmark (issue 18): one batch of 200 designator jobs and 40 table settings, 1 and 2 workers.

The batch runs as the ``spatial-designators batch`` command does
(:func:`spatial_designators.batch.cli.run_batch_file`: JOBS parsed and checked, results appended
to RESULTS with a flush per line), once on 1 worker process and once on 2, each from a fresh
pool (worker start-up, imports and world loading included: the wall time a user waits). The
designator jobs spread over four scene files unlike each other (tableware on the island, a
cluttered island, the PR2 with reachability checks, a tray and stacking); the table settings
are the thesis scenario with the PR2 (1 to 4 sets, seeds 0 to 39). Prints one JSON object:

* ``one_worker_s``, ``two_workers_s``, ``speedup_2_workers`` (the first over the second; goal
  >= 1.7 on a 2-core machine), ``identical_results`` (the two RESULTS files hold the same
  results, the seconds aside), ``failed_jobs``;
* when ray imports: ``ray_s`` (the same batch on 2 Ray actors, in a Ray started beforehand on
  this machine: ``ray_init_s``) and ``ray_local_over_process_ratio`` (``ray_s / two_workers_s``);
* ``append_us_per_line`` / ``append_fsync_us_per_line``: writing one result line flushed, and
  flushed and ``fsync``-ed (the command syncs at most once a second).

Run: ``python bench/batch.py``.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

from spatial_designators.batch import JobResult, iter_results, parse_job
from spatial_designators.batch.cli import run_batch_file
from spatial_designators.batch.run import default_workers

PR2 = {"type": "pr2", "base": [0.45, 0.6, 0.0]}
SCENES = {
    "island.json": {
        "environment": "kitchen",
        "objects": [
            {"name": "plate-1", "type": "plate", "position": [-0.95, 1.3]},
            {"name": "cup-1", "type": "cup", "position": [-1.1, 2.6]},
        ],
    },
    "clutter.json": {
        "environment": "kitchen",
        "objects": [
            {"name": "plate-1", "type": "plate", "position": [-0.9, 2.0]},
            {"name": "cereal-1", "type": "cereal", "position": [-1.15, 1.6]},
            {"name": "bottle-1", "type": "bottle", "position": [-0.8, 2.5]},
            {"name": "bowl-1", "type": "bowl", "position": [-1.0, 1.1]},
        ],
    },
    "robot.json": {
        "environment": "kitchen",
        "robot": PR2,
        "objects": [{"name": "plate-1", "type": "plate", "position": [-0.9, 1.0]}],
    },
    "stack.json": {
        "environment": "kitchen",
        "objects": [
            {
                "name": "tray-1",
                "type": "tray",
                "position": [1.0, 1.0],
                "surface": "sink_area_surface",
            },
            {"name": "plate-2", "type": "plate", "position": [-1.0, 1.8]},
            {"name": "mug-1", "type": "mug", "position": [-1.0, 2.4]},
        ],
    },
}
DESIGNATORS = {
    "island.json": [
        "((left-of plate-1) (near plate-1) (for fork-1))",
        "((right-of plate-1) (behind plate-1) (near plate-1) (for cup-2))",
        "((on kitchen_island_surface) (for plate-3))",
    ],
    "clutter.json": [
        "((far-from cereal-1) (on kitchen_island_surface) (for plate-4))",
        "((between bowl-1 plate-1) (for spoon-1))",
        "((next-to bottle-1) (for cup-2))",
    ],
    "robot.json": [
        "((left-of plate-1) (near plate-1) (for fork-1) (reachable-by pr2))",
        "((on kitchen_island_surface) (for cup-1) (reachable-by pr2))",
        "((to reach) (obj plate-1))",
    ],
    "stack.json": [
        "((in tray-1) (for fork-1))",
        "((on plate-2) (for bowl-1))",
        "((facing mug-1) (near mug-1) (for mug-2) (on kitchen_island_surface))",
    ],
}
DESIGNATOR_JOBS = 200
TABLE_SETTING_JOBS = 40


def jobs() -> list[dict]:
    out: list[dict] = []
    names = list(SCENES)
    for i in range(DESIGNATOR_JOBS):
        scene = names[i % len(names)]
        texts = DESIGNATORS[scene]
        job = {"scene": scene, "designator": texts[(i // len(names)) % len(texts)], "seed": i}
        if i % 5 == 0:
            job["n"] = 3
        out.append(job)
    for s in range(TABLE_SETTING_JOBS):
        scene = {"environment": "kitchen", "robot": PR2}
        out.append({"scene": scene, "table_setting": {"sets": 1 + s % 4}, "seed": s})
    return out


def timed_run(jobs_file: Path, out: Path, workers: int, ray: str | None = None) -> float:
    start = time.perf_counter()
    run_batch_file(jobs_file, out, workers=workers, ray=ray, quiet=True, force=True)
    return time.perf_counter() - start


def comparable(path: Path) -> dict[int, str]:
    out = {}
    for r in iter_results(path):
        r.pop("seconds")
        out[r["line"]] = json.dumps(r, sort_keys=True)
    return out


def append_cost_us(folder: Path, fsync: bool, lines: int = 240) -> float:
    """Microseconds to write one result line with a flush (and an fsync)."""
    job = parse_job({"scene": "kitchen", "designator": "((on kitchen_island_surface))"}, line=1)
    solution = {"position": [1.0, 2.0, 0.8], "orientation": [0, 0, 0, 1], "yaw": 0.0}
    result = JobResult(job, (solution,), None, {"candidates": 1}, 0.01, "0")
    data = (json.dumps(result.to_json(), separators=(",", ":")) + "\n").encode("ascii")
    path = folder / f"append-{fsync}.jsonl"
    with open(path, "ab") as f:
        start = time.perf_counter()
        for _ in range(lines):
            f.write(data)
            f.flush()
            if fsync:
                os.fsync(f.fileno())
        return 1e6 * (time.perf_counter() - start) / lines


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="bench-batch-") as tmp:
        folder = Path(tmp)
        for name, scene in SCENES.items():
            (folder / name).write_text(json.dumps(scene))
        all_jobs = jobs()
        jobs_file = folder / "jobs.jsonl"
        jobs_file.write_text("".join(json.dumps(j) + "\n" for j in all_jobs))
        one_s = timed_run(jobs_file, folder / "one.jsonl", 1)
        two_s = timed_run(jobs_file, folder / "two.jsonl", 2)
        one, two = comparable(folder / "one.jsonl"), comparable(folder / "two.jsonl")
        failed = sum(json.loads(t)["error"] is not None for t in two.values())
        report: dict[str, object] = {
            "designator_jobs": DESIGNATOR_JOBS,
            "designator_scenes": len(SCENES),
            "table_setting_jobs": TABLE_SETTING_JOBS,
            "cpus": default_workers(),
            "one_worker_s": round(one_s, 3),
            "two_workers_s": round(two_s, 3),
            "speedup_2_workers": round(one_s / two_s, 3),
            "target_speedup_2_workers": 1.7,
            "identical_results": one == two and len(one) == len(all_jobs),
            "failed_jobs": failed,
        }
        try:
            import ray
        except ImportError:
            report["ray"] = "not installed"
        else:
            start = time.perf_counter()
            ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
            report["ray_init_s"] = round(time.perf_counter() - start, 3)
            try:
                ray_s = timed_run(jobs_file, folder / "ray.jsonl", 2, ray="local")
            finally:
                ray.shutdown()
            report["ray_s"] = round(ray_s, 3)
            report["ray_local_over_process_ratio"] = round(ray_s / two_s, 3)
            report["ray_identical_results"] = comparable(folder / "ray.jsonl") == two
        report["append_us_per_line"] = round(append_cost_us(folder, fsync=False), 1)
        report["append_fsync_us_per_line"] = round(append_cost_us(folder, fsync=True), 1)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
