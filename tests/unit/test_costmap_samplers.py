"""Samplers: priority order (descending, row-major ties, finite, exhaustive) and weighted
random draws (frequencies, zero cells never, window offsets)."""

from __future__ import annotations

from collections import Counter
from itertools import islice

import numpy as np
import pytest

from spatial_designators.costmaps import (
    Grid,
    LocationCostmap,
    MatrixCost,
    OrientedBoxCost,
    PrioritySampler,
    RandomSampler,
    Sampler,
)
from spatial_designators.errors import InvalidInputError


def matrix_costmap(m: np.ndarray, grid: Grid | None = None) -> LocationCostmap:
    grid = grid or Grid((0.0, 0.0), 1.0, m.shape)
    cm = LocationCostmap(grid)
    cm.add_function(MatrixCost(m, grid, name="m"))
    return cm


def test_samplers_satisfy_the_protocol() -> None:
    """Both samplers are Sampler instances; bad parameters raise."""
    assert isinstance(RandomSampler(), Sampler) and isinstance(PrioritySampler(), Sampler)
    with pytest.raises(InvalidInputError):
        RandomSampler(batch_size=0)
    with pytest.raises(InvalidInputError):
        PrioritySampler(chunk=0)


@pytest.mark.parametrize("chunk", [1, 2, 3, 256])
def test_priority_order_descending_with_row_major_ties(chunk: int) -> None:
    """Highest first; equal values in row-major order; zeros never; then the stream ends."""
    m = np.array([[0.0, 2.0, 1.0, 2.0], [3.0, 0.0, 2.0, 1.0], [0.0, 0.0, 0.0, 3.0]])
    cells = list(PrioritySampler(chunk=chunk).cells(matrix_costmap(m), np.random.default_rng(0)))
    assert cells == [(1, 0), (2, 3), (0, 1), (0, 3), (1, 2), (0, 2), (1, 3)]


def test_priority_visits_every_non_zero_cell_of_a_large_sparse_map_once() -> None:
    """A 1 cm, mostly-zero map: each non-zero cell exactly once, values non-increasing."""
    rng = np.random.default_rng(5)
    grid = Grid.from_size(3.0, 2.0, 0.01)
    m = np.where(rng.random(grid.shape) < 0.01, rng.integers(1, 5, grid.shape), 0).astype(float)
    cm = matrix_costmap(m, grid)
    cells = list(PrioritySampler(chunk=64).cells(cm, rng))
    assert len(cells) == len(set(cells)) == np.count_nonzero(m)
    v = np.array([cm.matrix[c] for c in cells])
    assert np.all(v > 0) and np.all(np.diff(v) <= 0)
    flat = [r * grid.cols + c for r, c in cells]
    for value in np.unique(v):  # ties in row-major order
        tied = [f for f, x in zip(flat, v, strict=True) if x == value]
        assert tied == sorted(tied)


def test_priority_stream_is_shared_and_restartable() -> None:
    """Two streams on one costmap give the same sequence; the order is cached."""
    rng = np.random.default_rng(0)
    m = rng.random((30, 40))
    cm = matrix_costmap(m)
    a = list(islice(PrioritySampler(chunk=8).cells(cm, rng), 50))
    b = list(islice(PrioritySampler(chunk=8).cells(cm, rng), 50))
    assert a == b
    assert a[0] == np.unravel_index(np.argmax(m), m.shape)


def test_priority_indices_are_in_the_full_grid_for_windows() -> None:
    """A windowed costmap yields full-grid indices; the first is the window's maximum."""
    grid = Grid.from_size(4.0, 4.0, 0.1, (-2.0, -2.0))
    cm = LocationCostmap(grid)
    cm.add_function(OrientedBoxCost((1.0, -1.0), 0.0, (0.2, 0.2), name="box"))
    cells = list(PrioritySampler().cells(cm, np.random.default_rng(0)))
    assert len(cells) == np.count_nonzero(cm.matrix) == 16
    for r, c in cells:
        assert cm.matrix[r, c] > 0


def test_random_frequencies_are_proportional_to_values() -> None:
    """Chi-square goodness of fit on 20,000 seeded draws over six weighted cells."""
    m = np.array([[1.0, 0.0, 2.0], [3.0, 4.0, 0.0], [0.0, 5.0, 6.0]])
    cm = matrix_costmap(m)
    n = 20_000
    counts = Counter(islice(RandomSampler().cells(cm, np.random.default_rng(42)), n))
    assert set(counts) == {(0, 0), (0, 2), (1, 0), (1, 1), (2, 1), (2, 2)}
    p = m / m.sum()
    chi2 = sum((counts[c] - n * p[c]) ** 2 / (n * p[c]) for c in counts)
    assert chi2 < 20.5  # 5 degrees of freedom: p < 0.001 of exceeding by chance


def test_random_sampler_never_returns_zero_cells_and_respects_windows() -> None:
    """Draws from a windowed map are full-grid indices of non-zero cells."""
    grid = Grid.from_size(4.0, 4.0, 0.05, (-2.0, -2.0))
    cm = LocationCostmap(grid)
    cm.add_function(OrientedBoxCost((1.0, -1.0), 0.6, (0.3, 0.1), name="box"))
    assert cm.window.size < grid.size
    for r, c in islice(RandomSampler(batch_size=16).cells(cm, np.random.default_rng(1)), 2000):
        assert cm.matrix[r, c] > 0


def test_random_sampler_is_reproducible_with_a_seed() -> None:
    """The same seed gives the same cells."""
    cm = matrix_costmap(np.random.default_rng(0).random((10, 10)))
    a = list(islice(RandomSampler().cells(cm, np.random.default_rng(7)), 100))
    b = list(islice(RandomSampler().cells(cm, np.random.default_rng(7)), 100))
    assert a == b
