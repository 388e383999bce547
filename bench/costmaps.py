"""Costmap benchmark: build and sampling medians at 5, 2 and 1 cm; prints one JSON object.

Run: PYTHONPATH=src python bench/costmaps.py

Every repetition builds a fresh LocationCostmap (the matrix cache never hides work). The
"room" figures evaluate the whole 6 m x 6 m grid (no function restricts the window: the
support box spans the room); the "window" figure restricts evaluation to a 2.45 m x 0.8 m
counter through the support box's bounds. Costmaps share one Workspace, as a resolver would;
the *_private_workspace figure shows the cost without one.

Issue 16 (``targets_issue16``):

* ``window_floor_ms``: a numpy floor on arrays of the window's shape, interleaved with the
  builds: the product of four preallocated, filled float32 arrays into a preallocated output
  (``np.multiply(..., out=)``), normalisation in place (divided by its sum) and argmax;
* ``window_floor_ratio``: ``window_1cm_build_ms / window_floor_ms`` (goal <= 4).
"""

from __future__ import annotations

import json
import math
import statistics
import sys
import time
from collections.abc import Callable
from itertools import islice

import numpy as np

from spatial_designators.costmaps import (
    FunctionCost,
    GaussianCost,
    Grid,
    LocationCostmap,
    OrientedBoxCost,
    PrioritySampler,
    RandomSampler,
    RangeCost,
    Workspace,
)
from spatial_designators.outputs import native_output_to_stderr

REF_XY = (0.3, 0.2)  # the reference object (a plate), m
SIGMA_M = 1.0
R_MIN_M = 0.15
THRESHOLD = 0.0
COUNTER_CENTRE = (0.5, 0.3)
COUNTER_HALF = (1.225, 0.4)


def directional_field(
    ref_xy: tuple[float, float], support_yaw_rad: float, threshold: float
) -> FunctionCost:
    """|cos| field of reference 5.3 for axis Y, predicate '>' (left of the reference).

    Value ``v / |d|`` where ``d`` is the offset from the reference and ``v`` its component
    along the support's y axis, if ``v > 0`` and ``v / |d| > threshold``, else 0. With a
    world-aligned support ``v`` depends on the row only, so the half-plane test stays 1-D.
    """
    rx, ry = ref_xy
    c, s = math.cos(support_yaw_rad), math.sin(support_yaw_rad)
    tiny = np.float32(1e-30)  # keeps |d| > 0 at the reference point itself (value 0 there)

    def fn(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        dx = (x - rx).astype(np.float32)
        dy = (y - ry).astype(np.float32)
        # the offset's component along the support's y axis, clipped to the half-plane v > 0:
        # (rows, 1) with a world-aligned support, so the half-plane test stays 1-D
        v = np.maximum(dy * np.float32(c) if s == 0.0 else c * dy - s * dx, 0.0)
        m = dx * dx + (dy * dy + tiny)
        np.sqrt(m, out=m)
        np.divide(v, m, out=m)
        if threshold > 0.0:
            m *= m > threshold
        return m

    return FunctionCost("field", 7.0, fn)


def functions(room: bool, yaw: float = 0.0) -> list:
    box = (
        OrientedBoxCost((0.0, 0.0), 0.0, (3.0, 3.0), name="supporting-object", score=3.0)
        if room
        else OrientedBoxCost(COUNTER_CENTRE, yaw, COUNTER_HALF, name="supporting-object", score=3.0)
    )
    return [
        GaussianCost.isotropic(REF_XY, SIGMA_M, name="gaussian", score=6.0),
        directional_field(REF_XY, 0.0, THRESHOLD),
        RangeCost(REF_XY, R_MIN_M, invert=True, name="range-invert", score=2.0),
        box,
    ]


def build(grid: Grid, fns: list, work: Workspace | None) -> LocationCostmap:
    cm = LocationCostmap(grid, workspace=work)
    for f in fns:
        cm.add_function(f)
    cm.window_matrix  # noqa: B018 - forces the computation
    return cm


def interleaved_medians_ms(
    cases: dict[str, tuple[Callable[[], object], int]], rounds: int = 8
) -> dict[str, float]:
    """Median per case over ``rounds`` rounds of ``reps`` calls each, the cases interleaved
    round by round so that a burst of load on a shared machine hits them all alike."""
    times: dict[str, list[float]] = {k: [] for k in cases}
    for fn, _ in cases.values():
        fn()  # warm-up
    for _ in range(rounds):
        for key, (fn, reps) in cases.items():
            for _ in range(reps):
                t0 = time.perf_counter()
                fn()
                times[key].append(time.perf_counter() - t0)
    return {k: 1000.0 * statistics.median(v) for k, v in times.items()}


def naive_functions() -> list[tuple[float, Callable[[float, float], float]]]:
    """The same four functions as scalar Python closures, with their scores."""
    rx, ry = REF_XY
    norm = 1.0 / (2.0 * math.pi * SIGMA_M * SIGMA_M)

    def gaussian(x: float, y: float) -> float:
        dx, dy = x - rx, y - ry
        return norm * math.exp(-0.5 * (dx * dx + dy * dy) / (SIGMA_M * SIGMA_M))

    def field(x: float, y: float) -> float:
        dx, dy = x - rx, y - ry
        d = math.sqrt(dx * dx + dy * dy)
        if dy > 0.0 and dy / d > THRESHOLD:
            return dy / d
        return 0.0

    def range_invert(x: float, y: float) -> float:
        return 0.0 if math.hypot(x - rx, y - ry) <= R_MIN_M else 1.0

    def support(x: float, y: float) -> float:
        return 1.0 if abs(x) <= 3.0 and abs(y) <= 3.0 else 0.0

    return [(7.0, field), (6.0, gaussian), (3.0, support), (2.0, range_invert)]


def naive_build(grid: Grid) -> np.ndarray:
    """Naive per-cell evaluation: a Python loop calling each scalar function at every cell."""
    ox, oy = grid.origin_xy_m
    res = grid.resolution_m
    fns = [f for _, f in naive_functions()]
    m = np.empty(grid.shape)
    for r in range(grid.rows):
        y = oy + (r + 0.5) * res
        for c in range(grid.cols):
            x = ox + (c + 0.5) * res
            v = 1.0
            for f in fns:
                v *= f(x, y)
            m[r, c] = v
    return m / m.sum()


def cram_style_build(grid: Grid) -> np.ndarray:
    """The original's algorithm (reference 2.3) in its style: per function, by score, a Python
    loop over the cells calling a scalar closure only where the product is still non-zero."""
    ox, oy = grid.origin_xy_m
    res = grid.resolution_m
    m = [[1.0] * grid.cols for _ in range(grid.rows)]
    for _, f in sorted(naive_functions(), key=lambda sf: -sf[0]):
        for r in range(grid.rows):
            y = oy + (r + 0.5) * res
            row = m[r]
            for c in range(grid.cols):
                if row[c] != 0.0:
                    row[c] *= f(ox + (c + 0.5) * res, y)
    total = sum(sum(row) for row in m)
    return np.asarray(m) / total


def median_of_runs_ms(fn: Callable[[], np.ndarray], runs: int) -> tuple[float, np.ndarray]:
    times, result = [], np.empty(0)
    for _ in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return 1000.0 * statistics.median(times), result


def numpy_floor(shape: tuple[int, int], rng: np.random.Generator) -> Callable[[], int]:
    """The least numpy work of a window build: four filled float32 arrays of ``shape`` (made
    once), multiplied into a preallocated output, normalised in place, then the argmax."""
    a, b, c, d = (rng.uniform(0.1, 1.0, shape).astype(np.float32) for _ in range(4))
    out = np.empty(shape, dtype=np.float32)

    def floor() -> int:
        np.multiply(a, b, out=out)
        np.multiply(out, c, out=out)
        np.multiply(out, d, out=out)
        np.divide(out, out.sum(), out=out)
        return int(out.argmax())

    return floor


def main() -> None:
    work = Workspace()
    rooms = {cm: Grid.from_size(6.0, 6.0, cm / 100.0, (-3.0, -3.0)) for cm in (5, 2, 1)}
    room1 = rooms[1]
    reps = {5: 100, 2: 40, 1: 15}
    cases: dict[str, tuple[Callable[[], object], int]] = {
        f"room_{res}cm_build_ms": (lambda g=grid: build(g, functions(True), work), reps[res])
        for res, grid in rooms.items()
    }
    cases["room_1cm_build_private_workspace_ms"] = (
        lambda: build(room1, functions(True), None),
        15,
    )
    cases["window_1cm_build_ms"] = (lambda: build(room1, functions(False), work), 150)
    cases["window_1cm_rotated30_build_ms"] = (
        lambda: build(room1, functions(False, math.radians(30)), work),
        100,
    )
    probe = build(room1, functions(False), work)
    window_shape = tuple(probe.window.shape)
    cases["window_floor_ms"] = (numpy_floor(window_shape, np.random.default_rng(1)), 150)
    out: dict[str, object] = dict(interleaved_medians_ms(cases))
    out["window_1cm_shape"] = list(window_shape)
    window_ms = float(out["window_1cm_build_ms"])  # type: ignore[arg-type]
    out["window_floor_ratio"] = window_ms / float(out["window_floor_ms"])  # type: ignore[arg-type]

    rng = np.random.default_rng(0)

    def sampling(sampler, n: int, poses: bool = True) -> float:
        """Median time to the n-th pose (or cell) of a fresh, built 1 cm room costmap."""
        pool = [build(room1, functions(True), work) for _ in range(40)]
        times = []
        for cm in pool:
            t0 = time.perf_counter()
            stream = cm.poses(sampler, rng) if poses else sampler.cells(cm, rng)
            got = sum(1 for _ in islice(stream, n))
            times.append(time.perf_counter() - t0)
            assert got == n
        return 1000.0 * statistics.median(times)

    for label, sampler in (("random", RandomSampler()), ("priority", PrioritySampler())):
        out[f"{label}_first_sample_1cm_ms"] = sampling(sampler, 1)
        out[f"{label}_100_samples_1cm_ms"] = sampling(sampler, 100)
        out[f"{label}_100_cells_1cm_ms"] = sampling(sampler, 100, poses=False)

    room2 = rooms[2]
    fast = build(room2, functions(True), work).matrix
    naive_ms, naive = median_of_runs_ms(lambda: naive_build(room2), 3)
    cram_ms, cram = median_of_runs_ms(lambda: cram_style_build(room2), 3)
    room2_ms = float(out["room_2cm_build_ms"])  # type: ignore[arg-type]
    out["naive_room_2cm_build_ms"] = naive_ms
    out["naive_ratio"] = naive_ms / room2_ms
    out["cram_style_skip_zero_room_2cm_build_ms"] = cram_ms
    out["cram_style_skip_zero_ratio"] = cram_ms / room2_ms
    out["naive_max_abs_difference"] = float(
        max(np.max(np.abs(naive - fast)), np.max(np.abs(cram - fast)))
    )
    out["targets"] = {
        "window_1cm_build_ms": 0.2,
        "room_1cm_build_ms": 2.0,
        "priority_first_sample_1cm_ms": 1.0,
        "naive_ratio": 100.0,
    }
    out["targets_issue16"] = {"window_floor_ratio": 4.0}
    out["notes"] = (
        "medians of fresh costmaps (function objects included) sharing one Workspace; "
        "*_samples_* time poses (sampler table + Pose objects, matrix already built), "
        "*_cells_* the bare cell stream; naive = per-cell Python loop over all four scalar "
        "functions; cram_style = the original algorithm (per function, skipping zero cells)"
    )
    out["python"] = sys.version.split()[0]
    out["numpy"] = np.__version__
    for k, v in out.items():
        if isinstance(v, float) and "difference" not in k:
            out[k] = round(v, 4)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    with native_output_to_stderr():  # pybullet's warnings to stderr: stdout is pure JSON
        main()
