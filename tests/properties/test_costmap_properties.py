"""Hypothesis properties of costmaps: normalisation, sampling support, priority order,
merge order independence, world <-> cell round trips, window/full-grid agreement."""

from __future__ import annotations

from itertools import islice

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from spatial_designators.costmaps import (
    CostFunction,
    GaussianCost,
    Grid,
    LocationCostmap,
    MatrixCost,
    OrientedBoxCost,
    PolygonCost,
    PrioritySampler,
    RandomSampler,
    RangeCost,
    merge,
)
from spatial_designators.errors import InvalidDistributionError

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

coord = st.floats(-1.5, 1.5, allow_nan=False)
GRID = Grid.from_size(3.0, 3.0, 0.05, (-1.5, -1.5))
#: Products whose largest value is below this lie in float32's denormal range (~1e-38): hypothesis
#: found full-covariance gaussians far from a disc (max 2.6e-39) where flushing changes cells.
UNDERFLOW = 1e-30


@st.composite
def cost_functions(draw: st.DrawFn) -> CostFunction:
    kind = draw(st.sampled_from(["gaussian", "range", "box", "polygon"]))
    x, y = draw(coord), draw(coord)
    if kind == "gaussian":
        a, c = draw(st.floats(0.05, 2.0)), draw(st.floats(0.05, 2.0))
        b = draw(st.floats(-0.9, 0.9)) * (a * c) ** 0.5
        return GaussianCost((x, y), ((a, b), (b, c)))
    if kind == "range":
        return RangeCost((x, y), draw(st.floats(0.0, 2.0)), invert=draw(st.booleans()))
    if kind == "box":
        return OrientedBoxCost(
            (x, y),
            draw(st.floats(-3.2, 3.2)),
            (draw(st.floats(0.05, 1.5)), draw(st.floats(0.05, 1.5))),
            invert=draw(st.booleans()),
        )
    pts = draw(st.lists(st.tuples(coord, coord), min_size=3, max_size=6))
    return PolygonCost(tuple(pts), invert=draw(st.booleans()))


def build(fns: list[CostFunction], grid: Grid = GRID) -> LocationCostmap:
    cm = LocationCostmap(grid)
    for f in fns:
        cm.add_function(f)
    return cm


def matrix_or_none(cm: LocationCostmap) -> np.ndarray | None:
    try:
        return cm.matrix
    except InvalidDistributionError:
        return None


@FAST
@given(st.lists(cost_functions(), min_size=1, max_size=4))
def test_normalised_values_sum_to_one(fns: list[CostFunction]) -> None:
    m = matrix_or_none(build(fns))
    if m is not None:
        assert abs(float(m.sum(dtype=np.float64)) - 1.0) < 1e-5
        assert float(m.min()) >= 0.0


@FAST
@given(st.lists(cost_functions(), min_size=1, max_size=4))
def test_windowed_product_equals_the_full_grid_product(fns: list[CostFunction]) -> None:
    """Evaluating only the bounds' window gives the full-grid product of the functions."""
    m = matrix_or_none(build(fns))
    dense = np.ones(GRID.shape, np.float64)
    for f in {f.name: f for f in reversed(fns)}.values():  # one per name, the first registered
        dense *= f.evaluate(GRID)
    if np.isfinite(dense.max()) and dense.max() < UNDERFLOW:
        # float32 underflow: functions may flush such values (GaussianCost says so), so the
        # product may vanish or keep only some cells; it must still be a distribution
        assert m is None or (abs(float(m.sum()) - 1.0) < 1e-3 and float(m.min()) >= 0.0)
    elif m is None:
        assert dense.sum() == 0.0 or not np.isfinite(dense.sum())
    else:
        np.testing.assert_allclose(m, dense / dense.sum(), rtol=1e-4, atol=1e-7)


@FAST
@given(st.integers(0, 2**32 - 1), st.integers(1, 12), st.integers(1, 12), st.floats(0.05, 0.9))
def test_zero_cells_are_never_sampled(seed: int, rows: int, cols: int, density: float) -> None:
    rng = np.random.default_rng(seed)
    m = np.where(rng.random((rows, cols)) < density, rng.random((rows, cols)), 0.0)
    if not m.any():
        m[rng.integers(rows), rng.integers(cols)] = 1.0
    grid = Grid((0.0, 0.0), 1.0, (rows, cols))
    cm = build([MatrixCost(m, grid, name="m")], grid)
    for r, c in islice(RandomSampler(batch_size=8).cells(cm, rng), 200):
        assert m[r, c] > 0.0


@FAST
@given(
    st.integers(0, 2**32 - 1),
    st.integers(1, 15),
    st.integers(1, 15),
    st.integers(1, 5),
    st.integers(1, 40),
)
def test_priority_order_is_non_increasing_and_exhaustive(
    seed: int, rows: int, cols: int, levels: int, chunk: int
) -> None:
    rng = np.random.default_rng(seed)
    m = rng.integers(0, levels + 1, (rows, cols)).astype(float)  # many ties and zeros
    if not m.any():
        m[0, 0] = 1.0
    grid = Grid((0.0, 0.0), 1.0, (rows, cols))
    cm = build([MatrixCost(m, grid, name="m")], grid)
    cells = list(PrioritySampler(chunk=chunk).cells(cm, rng))
    assert sorted(cells) == sorted(map(tuple, np.argwhere(m > 0).tolist()))
    keys = [(-m[r, c], r, c) for r, c in cells]
    assert keys == sorted(keys)  # descending value, row-major among ties


@FAST
@given(st.lists(cost_functions(), min_size=1, max_size=4), st.randoms(use_true_random=False))
def test_merging_is_order_independent(fns: list[CostFunction], random) -> None:
    maps = [build([f]) for f in fns]
    shuffled = list(maps)
    random.shuffle(shuffled)
    a, b = matrix_or_none(merge(maps)), matrix_or_none(merge(*shuffled))
    assert (a is None and b is None) or np.array_equal(a, b)


@FAST
@given(
    st.floats(-100, 100),
    st.floats(-100, 100),
    st.floats(0.001, 2.0),
    st.integers(1, 500),
    st.integers(1, 500),
    st.data(),
)
def test_world_cell_round_trips(
    ox: float, oy: float, res: float, rows: int, cols: int, data
) -> None:
    g = Grid((ox, oy), res, (rows, cols))
    r, c = data.draw(st.integers(0, rows - 1)), data.draw(st.integers(0, cols - 1))
    x, y = g.cell_to_world(r, c)
    assert g.cell_of(float(x), float(y)) == (r, c)
    fx, fy = data.draw(st.floats(0.0, 1.0)), data.draw(st.floats(0.0, 1.0))
    px, py = ox + fx * cols * res, oy + fy * rows * res
    cell = g.cell_of(px, py)
    if cell is not None:
        cx, cy = g.cell_to_world(*cell)
        assert abs(px - float(cx)) <= 0.5 * res * (1 + 1e-9) + 1e-12
        assert abs(py - float(cy)) <= 0.5 * res * (1 + 1e-9) + 1e-12


@FAST
@given(cost_functions())
def test_grid_path_equals_pointwise_values(fn: CostFunction) -> None:
    """multiply_into (row intervals, separable factors, ...) agrees with values() per cell."""
    x, y = np.meshgrid(GRID.xs, GRID.ys)
    pointwise = np.broadcast_to(fn.values(x, y), GRID.shape).astype(np.float32)
    np.testing.assert_allclose(fn.evaluate(GRID), pointwise, rtol=1e-4, atol=1e-9)
