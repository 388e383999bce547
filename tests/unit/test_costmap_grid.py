"""Grid: shape by rounding, cell-centre convention, world <-> cell, windows, validation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spatial_designators.costmaps import Grid
from spatial_designators.errors import InvalidInputError


def test_shape_rounds_instead_of_truncating() -> None:
    """7 m at 1 cm is 700 cells (truncation gives 699); 0.3 m at 0.1 m is 3 cells."""
    assert Grid.from_size(7.0, 7.0, 0.01, (-3.5, -3.5)).shape == (700, 700)
    assert Grid.from_size(0.3, 0.3, 0.1).shape == (3, 3)
    assert math.trunc(0.3 / 0.1) == 2  # the trap the rounding avoids


def test_rows_are_y_and_columns_are_x() -> None:
    """from_size(width, height): shape (height/res, width/res)."""
    g = Grid.from_size(2.0, 1.0, 0.5, (10.0, 20.0))
    assert g.shape == (2, 4)
    assert g.extent == pytest.approx((10.0, 20.0, 12.0, 21.0))


def test_cells_stand_for_their_centres() -> None:
    """xs / ys are origin + (i + 0.5) * res; they are read-only."""
    g = Grid((1.0, -2.0), 0.5, (2, 3))
    np.testing.assert_allclose(g.xs, [1.25, 1.75, 2.25])
    np.testing.assert_allclose(g.ys, [-1.75, -1.25])
    x, y = g.cell_to_world(1, 2)
    assert (float(x), float(y)) == pytest.approx((2.25, -1.25))
    with pytest.raises(ValueError):
        g.xs[0] = 0.0


def test_world_to_cell_marks_outside_points_with_minus_one() -> None:
    """A cell holds the half-open square around its centre; outside points map to (-1, -1)."""
    g = Grid((0.0, 0.0), 1.0, (2, 3))
    rows, cols = g.world_to_cell(
        [0.0, 2.99, 3.0, -0.01, 1.5, np.nan], [0.0, 1.99, 0.5, 0.5, 2.0, 0.5]
    )
    assert rows.tolist() == [0, 1, -1, -1, -1, -1]
    assert cols.tolist() == [0, 2, -1, -1, -1, -1]
    assert g.contains([0.5, 3.5], [0.5, 0.5]).tolist() == [True, False]
    assert g.cell_of(2.5, 1.5) == (1, 2)
    assert g.cell_of(3.5, 0.5) is None


def test_world_to_cell_inverts_cell_to_world() -> None:
    """Every cell's centre maps back to that cell (also at 1 cm with an awkward origin)."""
    g = Grid.from_size(7.0, 7.0, 0.01, (-3.5, -3.5))
    rows, cols = np.meshgrid(np.arange(g.rows), np.arange(g.cols), indexing="ij")
    x, y = g.cell_to_world(rows, cols)
    r2, c2 = g.world_to_cell(x, y)
    assert np.array_equal(r2, rows) and np.array_equal(c2, cols)


def test_window_keeps_the_cells_whose_centres_lie_in_the_box() -> None:
    """The window is aligned to the parent's cells, clipped to it, and may be empty."""
    g = Grid((0.0, 0.0), 1.0, (10, 10))
    w = g.window(1.5, 2.2, 4.5, 2.8)  # x centres 1.5 .. 4.5 (inclusive), y centre 2.5
    assert g.offset_of(w) == (2, 1) and w.shape == (1, 4)
    assert g.cell_range(1.5, 2.2, 4.5, 2.4) == (2, 2, 1, 5)  # no centre in [2.2, 2.4]
    assert g.window(-100, -100, 100, 100) == g
    assert g.window(-np.inf, 3.0, np.inf, np.inf).shape == (7, 10)
    empty = g.window(20.0, 20.0, 30.0, 30.0)
    assert empty.size == 0
    assert g.slices_of(w) == (slice(2, 3), slice(1, 5))


def test_window_coordinates_are_the_parents_bit_for_bit() -> None:
    """A sub-grid's centre vectors are slices of the parent's (identical evaluation)."""
    g = Grid.from_size(7.0, 7.0, 0.01, (-3.5, -3.5))
    w = g.window(0.123, -1.0, 1.5, 0.8)
    r, c = g.offset_of(w)
    assert np.array_equal(w.xs, g.xs[c : c + w.cols])
    assert np.array_equal(w.ys, g.ys[r : r + w.rows])


def test_offset_of_rejects_foreign_windows() -> None:
    """Another resolution, a misaligned origin or a window sticking out are errors."""
    g = Grid((0.0, 0.0), 1.0, (4, 4))
    with pytest.raises(InvalidInputError):
        g.offset_of(Grid((0.0, 0.0), 0.5, (2, 2)))
    with pytest.raises(InvalidInputError):
        g.offset_of(Grid((0.3, 0.0), 1.0, (2, 2)))
    with pytest.raises(InvalidInputError):
        g.offset_of(Grid((3.0, 0.0), 1.0, (2, 2)))


@pytest.mark.parametrize(
    "origin, res, shape",
    [
        ((0, 0), 0.0, (2, 2)),
        ((0, 0), -1.0, (2, 2)),
        ((np.nan, 0), 1.0, (2, 2)),
        ((0, np.inf), 1.0, (2, 2)),
        ((0, 0), np.inf, (2, 2)),
        ((0, 0), 1.0, (-1, 2)),
        ((0, 0), 1.0, (1.5, 2)),
    ],
)
def test_invalid_grids_raise(origin, res, shape) -> None:
    """Non-positive or non-finite resolution, non-finite origin, bad shapes."""
    with pytest.raises(InvalidInputError):
        Grid(origin, res, shape)


def test_from_size_validates() -> None:
    """Negative or non-finite sizes are rejected."""
    with pytest.raises(InvalidInputError):
        Grid.from_size(-1.0, 1.0, 0.1)
    with pytest.raises(InvalidInputError):
        Grid.from_size(1.0, np.inf, 0.1)
