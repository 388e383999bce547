"""A cost function from any vectorised numpy function of the world coordinates."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...errors import InvalidInputError
from ...typing import Bounds
from ..grid import Grid
from ..workspace import Workspace
from .base import CostFunction, check_bounds

CoordinateFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""``fn(x_m, y_m) -> values``: elementwise numpy code over broadcasting coordinate arrays."""


@dataclass(frozen=True)
class FunctionCost(CostFunction):
    """Wrap ``fn(x_m, y_m) -> values`` as a cost function.

    ``fn`` must be elementwise (numpy broadcasting) and return non-negative values. On the grid
    it receives the *open* mesh of cell centres, ``x_m`` of shape ``(1, cols)`` and ``y_m`` of
    shape ``(rows, 1)`` (float64, read-only), so work that depends on one coordinate only stays
    1-D; downcasting those vectors to float32 before the 2-D arithmetic halves its cost. On
    the sparse path (only the cells a costmap's product has not zeroed yet) it receives two
    1-D arrays of equal length. Set ``full_grid`` for a function that needs both arguments to
    have the full grid shape.

    Attributes:
        name: Identifies the function (required).
        score: Evaluation priority, highest first (required).
        fn: The function.
        bounds_xy_m: ``(xmin, ymin, xmax, ymax)`` (m) outside of which ``fn`` is 0, or None.
        full_grid: Pass full-shape (broadcast, read-only) coordinate arrays on the grid path.
    """

    name: str
    score: float
    fn: CoordinateFunction
    bounds_xy_m: Bounds | None = None
    full_grid: bool = False

    def __post_init__(self) -> None:
        self._check_name_and_score()
        if not callable(self.fn):
            raise InvalidInputError(f"fn must be callable, got {self.fn!r}")
        if self.bounds_xy_m is not None:
            object.__setattr__(self, "bounds_xy_m", check_bounds(self.bounds_xy_m, "bounds_xy_m"))

    def bounds(self) -> Bounds | None:
        """The declared bounds."""
        return self.bounds_xy_m

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """``fn(x_m, y_m)`` as an array."""
        return np.asarray(self.fn(x_m, y_m))

    def _grid_values(self, grid: Grid) -> np.ndarray:
        x, y = grid.xs[None, :], grid.ys[:, None]
        if self.full_grid:
            x, y = np.broadcast_to(x, grid.shape), np.broadcast_to(y, grid.shape)
        return self.values(x, y)

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Multiply ``fn`` on the open mesh of ``grid``'s centres into ``out``."""
        np.multiply(out, self._grid_values(grid), out=out, casting="unsafe")

    def assign_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Write ``fn`` on the open mesh of ``grid``'s centres into ``out``."""
        out[...] = self._grid_values(grid)
