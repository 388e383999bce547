"""Benchmark of the arm IK (Pinocchio) of the PR2 and TIAGo: prints one JSON object of medians.

Targets are the tool poses of random joint configurations within the limits (so reachable),
random torso heights, the PR2's right arm / TIAGo's arm, base frame; every success is verified
by forward kinematics. The PR2's keys are ``ik_*``, ``model_load_*``; TIAGo's the same with a
``tiago_`` prefix (its solver has the spec's 20 restarts).
Run: ``python bench/robot_ik.py [--targets 500] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.pose import Pose
from spatial_designators.robot.ik import ArmIK
from spatial_designators.robot.kinematics import RobotKinematics

ARM = {"pr2": "right", "tiago": "arm"}


def _ms(seconds: list[float]) -> float:
    return round(statistics.median(seconds) * 1e3, 4)


def bench(robot: str, targets: int, seed: int) -> dict[str, float]:
    """The IK figures of ``robot``'s first arm."""
    clock = time.perf_counter
    t0 = clock()
    RobotKinematics.for_robot(robot)
    first_load_s = clock() - t0
    load_s = []
    for _ in range(5):
        t0 = clock()
        kin = RobotKinematics.for_robot(robot)
        load_s.append(clock() - t0)
    ik = ArmIK(kin)
    arm = ARM[robot]
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(targets):
        joints = kin.random_arm_configuration(arm, rng)
        torso = float(rng.uniform(*kin.torso_limits_m))
        cases.append((joints, torso, kin.forward(arm, joints, torso)))

    solve_s, iterations, successes, first_attempt = [], [], 0, 0
    for _, torso, target in cases:
        t0 = clock()
        result = ik.solve(arm, target, torso, rng=rng)
        dt = clock() - t0
        if result.success:
            reached = kin.forward(arm, result.joint_positions, torso)
            if reached.distance_to(target) <= 1e-3 and reached.angle_to(target) <= 1e-2:
                successes += 1
                solve_s.append(dt)
                iterations.append(result.iterations)
                first_attempt += result.restarts == 0

    position_s = []
    for _, torso, target in cases:
        t0 = clock()
        result = ik.solve_position(arm, target.position, torso, rng=rng)
        position_s.append(clock() - t0)

    # Warm start: a target 2 cm and ~3 degrees from a solved one, starting from that solution.
    warm_s, warm_iterations, cold_iterations = [], [], []
    for joints, torso, _ in cases[:200]:
        nearby = joints + rng.normal(0.0, 0.02, 7)
        nearby = np.clip(nearby, *kin.arm(arm).sampling_bounds())
        target = kin.forward(arm, nearby, torso)
        t0 = clock()
        warm = ik.solve(arm, target, torso, initial=joints, rng=rng)
        warm_s.append(clock() - t0)
        warm_iterations.append(warm.iterations)
        cold_iterations.append(ik.solve(arm, target, torso, rng=rng).iterations)

    reject_s = []
    far = [Pose((2.0 * np.cos(a), 2.0 * np.sin(a), 1.0)) for a in np.linspace(0, 6.2, 200)]
    for target in far:
        t0 = clock()
        result = ik.solve(arm, target, kin.torso_limits_m[1])
        reject_s.append(clock() - t0)
        if result.success or result.iterations != 0:
            raise SystemExit(f"unreachable target not rejected: {result}")

    # Inside the distance bounds but unreachable (above the shoulder): proved by iterating.
    # Points the bound rejects or the arm reaches are skipped (TIAGo's bound is tighter).
    fail_s = []
    shoulder = kin.shoulder_position_in_base(arm, 0.0)
    reach = kin.reach(arm)
    top = reach.lift_to_wrist_m + reach.tool_offset_m
    for _ in range(2000):
        if len(fail_s) == 50:
            break
        up = rng.uniform(0.85, 1.0) * top
        point = shoulder + np.array([*rng.uniform(-0.05, 0.05, 2), up])
        t0 = clock()
        result = ik.solve_position(arm, point, 0.0, rng=rng)
        dt = clock() - t0
        if not result.success and result.iterations > 0:
            fail_s.append(dt)
    if not fail_s:
        raise SystemExit(f"{robot}: no unreachable target inside the bounds found")

    return {
        "ik_reachable_ms": _ms(solve_s),
        "ik_reachable_iterations": statistics.median(iterations),
        "ik_first_attempt_rate": round(first_attempt / len(cases), 4),
        "ik_reject_us": round(statistics.median(reject_s) * 1e6, 2),
        "ik_warm_ms": _ms(warm_s),
        "ik_warm_iterations": statistics.median(warm_iterations),
        "ik_cold_iterations_same_targets": statistics.median(cold_iterations),
        "ik_position_only_ms": _ms(position_s),
        "ik_success_rate": round(successes / len(cases), 4),
        "ik_unreachable_in_bound_ms": _ms(fail_s),
        "model_load_ms": _ms(load_s),
        "model_load_first_ms": round(first_load_s * 1e3, 3),
        "targets": len(cases),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--targets", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    result = bench("pr2", args.targets, args.seed)
    tiago = bench("tiago", args.targets, args.seed)
    result.update({f"tiago_{k}": v for k, v in tiago.items() if k != "targets"})
    print(json.dumps(result))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
