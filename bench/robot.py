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

Issue 16 (``targets_issue16``):

* ``reach_reject_ms``: median time of a failing reachable-by check, the robot plug-in's
  put-down check called directly (``put_down_solution`` returning None every time) for
  ``fork-1`` 1.9 m high over the island's centre (``reach_reject_cases`` names the cases);
* ``reach_reject_over_ik_ratio``: ``reach_reject_ms / ik_reachable_ms`` (goal <= 10);
* ``reach_reject_cluttered_ms`` (and ``reach_reject_cluttered_over_ik_ratio``): the same for a
  fork on the island between two cereal boxes, a pose the PR2 reaches without them (checked);
* ``pink``: pink's version, or ``"not installed"`` (then the pink keys are null);
* ``pink_ik_ms``, ``pink_success_rate``: pink's ``solve_ik`` loop (a FrameTask on the PR2's right
  arm model with the torso locked at the target's height, model building not timed, the library's
  budgets: 100 iterations, 10 random restarts) on the IK targets above, successes verified by the
  library's forward kinematics (1e-3 m, 1e-2 rad);
* ``ik_over_pink_ratio``: ``ik_reachable_ms / pink_ik_ms``, medians per solved target.

Run: ``python bench/robot.py [--targets 500] [--runs 50] [--seed 0]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from spatial_designators import SpatialReasoner
from spatial_designators.designators.designator import LocationDesignator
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
ISLAND = "kitchen_island_surface"
#: Issue 16's failing put-downs of fork-1: (x, y, z or None: resting on the island), m.
REACH_REJECT = {"high": (-1.0675, 1.72, 1.9), "cluttered": (-0.8, 1.2, None)}
#: Two cereal boxes beside the cluttered case's fork, 2 cm from its long sides.
CLUTTER_GAP_M = 0.02
REACH_REJECT_RUNS = 20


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


def _fork_pose(world, case: str) -> Pose:
    x, y, z = REACH_REJECT[case]
    pose = world.resting_pose("fork", x, y, 0.0, ISLAND)
    return pose if z is None else Pose((x, y, z), pose.orientation)


def _reject_seconds(world, seed: int, runs: int, case: str) -> list[float]:
    """Seconds of ``runs`` put-down checks of ``case`` in ``world``, each returning None."""
    reasoner = SpatialReasoner(world, seed=seed)
    reasoner.resolve(DESIGNATORS["base_pose_ms"])  # loads the robot model, builds the raster
    designator = LocationDesignator([("for", "fork-1")], resolver=reasoner.resolver)
    pose = _fork_pose(world, case)
    seconds = []
    for k in range(runs + 2):  # the first two are a warm-up
        t0 = time.perf_counter()
        solution = reasoner.robot.put_down_solution(designator, pose)
        if k >= 2:
            seconds.append(time.perf_counter() - t0)
        if solution is not None:
            raise SystemExit(f"reach_reject {case}: the put-down at {pose} was found reachable")
    return seconds


def bench_reach_reject(seed: int, runs: int = REACH_REJECT_RUNS) -> dict[str, object]:
    """Issue 16: failing reachable-by checks of the PR2 (see the module docstring)."""
    out: dict[str, object] = {}
    with load_scene(SCENE, visual_shapes=False) as world:
        out["reach_reject_ms"] = _median_ms(_reject_seconds(world, seed, runs, "high"))
        reasoner = SpatialReasoner(world, seed=seed)
        free = LocationDesignator([("for", "fork-1")], resolver=reasoner.resolver)
        if reasoner.robot.put_down_solution(free, _fork_pose(world, "cluttered")) is None:
            raise SystemExit("reach_reject cluttered: not reachable even without the boxes")
        sizes = world.object_types
        # half the fork's width + half a box's + the gap
        offset = 0.5 * (sizes.size_m("fork")[1] + sizes.size_m("cereal")[1]) + CLUTTER_GAP_M
    x, y, _ = REACH_REJECT["cluttered"]
    boxes = [
        {"name": f"cereal-{i}", "type": "cereal", "position": [x, y + sign * offset]}
        for i, sign in ((1, 1.0), (2, -1.0))
    ]
    cluttered = {**SCENE, "objects": [*SCENE["objects"], *boxes]}
    with load_scene(cluttered, visual_shapes=False) as world:
        seconds = _reject_seconds(world, seed, runs, "cluttered")
        out["reach_reject_cluttered_ms"] = _median_ms(seconds)
    out["reach_reject_cases"] = {
        "high": f"fork-1 at {REACH_REJECT['high']} (1.9 m high over the island), PR2 scene",
        "cluttered": (
            f"fork-1 resting on the island at {(x, y)} between two cereal boxes "
            f"{CLUTTER_GAP_M} m from it (reachable without them)"
        ),
    }
    return out


def bench_pink(targets: int, seed: int) -> dict[str, object]:
    """Pink's IK on ``bench_ik``'s PR2 targets (the same seed draws the same targets)."""
    try:
        import pink
        import pinocchio as pin
        import qpsolvers
        from pink.tasks import FrameTask
    except ImportError:
        return {"pink": "not installed", "pink_ik_ms": None, "pink_success_rate": None}
    solvers = qpsolvers.available_solvers
    if not solvers:
        return {"pink": "no QP solver", "pink_ik_ms": None, "pink_success_rate": None}
    solver = "daqp" if "daqp" in solvers else solvers[0]
    kin = RobotKinematics.for_robot("pr2")
    arm = ARM["pr2"]
    chain = kin.chain(arm)
    tool = kin.tool_frame_name(arm)
    torso_joint = chain.model.getJointId(kin.torso_joint)
    lower, upper = chain.sample_lower, chain.sample_upper
    rng = np.random.default_rng(seed)
    cases = []
    for _ in range(targets):  # the draws of bench_ik, in its order
        joints = kin.random_arm_configuration(arm, rng)
        torso = float(rng.uniform(*kin.torso_limits_m))
        cases.append((torso, kin.forward(arm, joints, torso)))
    solve_s, successes = [], 0
    for torso, target in cases:
        # the arm alone, the torso locked at the target's height (not timed: built once in use)
        model = pin.buildReducedModel(
            chain.model, [torso_joint], chain.configuration(np.zeros(7), torso)
        )
        data = model.createData()
        matrix = target.matrix()
        goal = pin.SE3(matrix[:3, :3], matrix[:3, 3])
        t0 = time.perf_counter()
        task = FrameTask(tool, position_cost=1.0, orientation_cost=1.0, lm_damping=1e-3)
        task.set_target(goal)
        q = None
        for attempt in range(11):  # the library's budgets: 100 iterations, 10 restarts
            seed_angles = 0.5 * (lower + upper) if attempt == 0 else rng.uniform(lower, upper)
            configuration = pink.Configuration(
                model, data, chain.configuration(seed_angles, torso)[1:]
            )
            limits = [model.configuration_limit]
            for _ in range(100):
                placement = configuration.get_transform_frame_to_world(tool)
                position_error = np.linalg.norm(placement.translation - goal.translation)
                angle_error = np.linalg.norm(pin.log3(placement.rotation.T @ goal.rotation))
                if position_error <= 1e-3 and angle_error <= 1e-2:
                    q = configuration.q
                    break
                try:
                    v = pink.solve_ik(configuration, [task], 1.0, solver=solver, limits=limits)
                except Exception:  # pink's NoSolutionFound, NotWithinConfigurationLimits
                    break
                configuration.integrate_inplace(v, 1.0)
            if q is not None:
                break
        dt = time.perf_counter() - t0
        if q is not None:
            angles = chain.joint_positions(np.concatenate(([torso], q)))
            reached = kin.forward(arm, angles, torso)
            if reached.distance_to(target) <= 1e-3 and reached.angle_to(target) <= 1e-2:
                successes += 1
                solve_s.append(dt)
    return {
        "pink": f"{pink.__version__} ({solver})",
        "pink_ik_ms": _median_ms(solve_s) if solve_s else None,
        "pink_success_rate": round(successes / len(cases), 4),
    }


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
    result.update(bench_reach_reject(args.seed))
    ik_ms = result["ik_reachable_ms"]
    result["reach_reject_over_ik_ratio"] = round(result["reach_reject_ms"] / ik_ms, 3)
    result["reach_reject_cluttered_over_ik_ratio"] = round(
        result["reach_reject_cluttered_ms"] / ik_ms, 3
    )
    result.update(bench_pink(args.targets, args.seed))
    pink_ms = result["pink_ik_ms"]
    result["ik_over_pink_ratio"] = None if pink_ms is None else round(ik_ms / pink_ms, 3)
    result["targets_issue16"] = {"reach_reject_over_ik_ratio": 10.0, "ik_over_pink_ratio": 1.0}
    result["targets"] = args.targets
    result["runs"] = args.runs
    print(json.dumps(result))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
