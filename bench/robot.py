"""Benchmark of the robot layer: IK and robot location designators; prints one JSON object.

* ``ik_reachable_ms``: median IK solve of random reachable 6D targets (tool poses of random joint
  configurations, random torso heights, right arm), successes verified by forward kinematics;
  ``ik_success_rate`` over the same targets;
* ``ik_reject_us``: median rejection of targets 2 m away (the reach bound);
* ``base_pose_ms``: median resolution of ``((to reach) (obj plate-1))`` in the built-in kitchen,
  a plate on the island, a PR2 with its torso up, after warm-up, a fresh designator each time
  (costmap, sampling, collision checks, IK and the arm collision check included);
* ``see_pose_ms``: the same for ``((to see) (obj plate-1))``;
* ``reachable_by_ms``: the same for a fork put down right of the plate with ``(reachable-by pr2)``
  (the relation designator's own resolution included);
* ``tiago_ik_success_rate``, ``tiago_ik_reachable_ms``, ``tiago_ik_reject_us``: the IK figures
  for TIAGo's arm (``hand_grasping_frame``, the spec's 20 restarts);
* ``tiago_base_pose_ms`` (and ``tiago_see_pose_ms``, ``tiago_reachable_by_ms``): the designator
  figures with TIAGo in the same scene (torso at 0.15 m; reach checks raise it).

Run: ``python bench/robot.py [--targets 500] [--runs 50] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from spatial_designators import SpatialReasoner
from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.pose import Pose
from spatial_designators.robot.ik import ArmIK
from spatial_designators.robot.kinematics import RobotKinematics
from spatial_designators.world import load_scene

SCENES = {
    "pr2": {
        "environment": "kitchen",
        "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0], "torso_height_m": 0.31},
        "objects": [{"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]}],
    },
    "tiago": {
        "environment": "kitchen",
        "robot": {"type": "tiago", "base": [0.5, 0.0, 0.0]},
        "objects": [{"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]}],
    },
}
SCENE = SCENES["pr2"]
DESIGNATORS = {
    "base_pose_ms": "((to reach) (obj plate-1))",
    "see_pose_ms": "((to see) (obj plate-1))",
    "reachable_by_ms": "((right-of plate-1) (near plate-1) (for fork-1) (reachable-by ROBOT))",
}
ARM = {"pr2": "right", "tiago": "arm"}


def _median_ms(seconds: list[float]) -> float:
    return round(statistics.median(seconds) * 1e3, 4)


def bench_ik(targets: int, seed: int, robot: str = "pr2") -> dict[str, float]:
    kin = RobotKinematics.for_robot(robot)
    ik = ArmIK(kin)
    arm = ARM[robot]
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(targets):
        joints = kin.random_arm_configuration(arm, rng)
        torso = float(rng.uniform(*kin.torso_limits_m))
        cases.append((torso, kin.forward(arm, joints, torso)))
    solve_s, successes = [], 0
    for torso, target in cases:
        t0 = time.perf_counter()
        result = ik.solve(arm, target, torso, rng=rng)
        dt = time.perf_counter() - t0
        if result.success:
            reached = kin.forward(arm, result.joint_positions, torso)
            if reached.distance_to(target) <= 1e-3 and reached.angle_to(target) <= 1e-2:
                successes += 1
                solve_s.append(dt)
    reject_s = []
    for a in np.linspace(0.0, 6.2, 200):
        target = Pose((2.0 * np.cos(a), 2.0 * np.sin(a), 1.0))
        t0 = time.perf_counter()
        result = ik.solve(arm, target, kin.torso_limits_m[1])
        reject_s.append(time.perf_counter() - t0)
        if result.success or result.iterations != 0:
            raise SystemExit(f"unreachable target not rejected: {result}")
    return {
        "ik_reachable_ms": _median_ms(solve_s),
        "ik_reject_us": round(statistics.median(reject_s) * 1e6, 2),
        "ik_success_rate": round(successes / len(cases), 4),
    }


def bench_designators(runs: int, seed: int, robot: str = "pr2") -> dict[str, float]:
    out: dict[str, float] = {}
    with load_scene(SCENES[robot], visual_shapes=False) as world:
        reasoner = SpatialReasoner(world, seed=seed)
        t0 = time.perf_counter()
        reasoner.resolve(DESIGNATORS["base_pose_ms"])  # loads the robot model, builds the raster
        out["first_base_pose_ms"] = round((time.perf_counter() - t0) * 1e3, 3)
        for key, template in DESIGNATORS.items():
            text = template.replace("ROBOT", robot)
            for _ in range(3):
                reasoner.resolve(text)  # warm-up
            seconds, candidates = [], []
            for _ in range(runs):
                t0 = time.perf_counter()
                result = reasoner.resolve(text)  # a fresh designator each time
                seconds.append(time.perf_counter() - t0)
                candidates.append(result.candidates)
                if result.solutions[0].base is None:
                    raise SystemExit(f"{text}: no base pose in the solution")
            out[key] = _median_ms(seconds)
            out[key.replace("_ms", "_p90_ms")] = round(float(np.percentile(seconds, 90)) * 1e3, 3)
            out[key.replace("_ms", "_candidates")] = statistics.median(candidates)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--targets", type=int, default=500)
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    result = bench_ik(args.targets, args.seed)
    result.update(bench_designators(args.runs, args.seed))
    result.update({f"tiago_{k}": v for k, v in bench_ik(args.targets, args.seed, "tiago").items()})
    tiago = bench_designators(args.runs, args.seed, "tiago")
    result.update({f"tiago_{k}": v for k, v in tiago.items()})
    result["targets"] = args.targets
    result["runs"] = args.runs
    print(json.dumps(result))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
