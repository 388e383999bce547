"""Determinism and isolation: same seed, scene and designator give the same poses, in one
process, across processes (with different hash seeds), and from several threads at once."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

from designator_gen import ISLAND, random_case, resolve_all

SCENE = {
    "environment": "kitchen",
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.2]},
        {"name": "bowl-1", "type": "bowl", "position": [-2.6, -1.1]},
    ],
}
DESIGNATORS = [
    f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))",
    f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-1) (on {ISLAND}))",
    f"((on {ISLAND}) (for cup-2))",  # random sampler
    "((near bowl-1) (for spoon-1) (sampler random))",
    "((far-from plate-1) (for plate-2))",
    "((left-of plate-1) (near plate-1) (viewpoint (-1.0 0.5)) (for knife-1))",
    "((on table_surface) (context table-setting) (object-count 4) (for plate-3))",
]

# What designator_gen.resolve_all prints in a fresh interpreter.
SCRIPT = f"""
import json, sys
sys.path.insert(0, {str(Path(__file__).parent)!r})
from designator_gen import resolve_all
from spatial_designators.outputs import native_output_to_stderr
with native_output_to_stderr():  # pybullet's native warnings must not reach stdout
    print(json.dumps(resolve_all(*json.loads(sys.argv[1]))))
"""


def poses(seed: int = 7) -> list:
    return resolve_all(SCENE, DESIGNATORS, seed)


def test_same_seed_same_poses_in_one_process():
    first = poses()
    assert poses() == first
    assert poses(seed=8) != first  # the seed matters (random-sampled designators)


def test_same_seed_same_poses_across_processes():
    argument = json.dumps([SCENE, DESIGNATORS, 7])
    outputs = []
    for hash_seed in ("1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        result = subprocess.run(
            [sys.executable, "-c", SCRIPT, argument],
            capture_output=True,
            text=True,
            timeout=600,
            env=env,
        )
        assert result.returncode == 0, result.stderr
        outputs.append(json.loads(result.stdout))
    assert outputs[0] == outputs[1] == poses()


def test_random_cases_are_reproducible():
    """The fuzz generator itself: the same seed gives the same case."""
    assert random_case(3) == random_case(3)
    assert random_case(3) != random_case(4)


def test_threads_give_the_sequential_results():
    """One world per thread, four threads at once, twice: the same poses as one by one."""
    seeds = range(4)
    expected = {seed: poses(seed) for seed in seeds}
    stdout_before = os.fstat(1)
    results: dict[int, list] = {}
    errors: list[BaseException] = []

    def work(seed: int) -> None:
        try:
            results[seed] = poses(seed)
        except BaseException as e:
            errors.append(e)

    for _ in range(2):
        threads = [threading.Thread(target=work, args=(seed,)) for seed in seeds]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=600)
        assert not errors, errors
        assert results == expected
    # Loading URDFs redirects file descriptor 1: concurrent loads must restore the real one.
    after = os.fstat(1)
    assert (after.st_dev, after.st_ino) == (stdout_before.st_dev, stdout_before.st_ino)
