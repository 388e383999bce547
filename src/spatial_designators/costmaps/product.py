"""Evaluating a costmap's product of cost functions: window, order, sparsity, normalisation.

The steps, each a decision recorded in the CRAM reference's "Decisions" table or in the
performance notes:

1. **Window**: the product is zero outside the intersection of the functions' bounds, so only
   the grid cells whose centres lie in it are evaluated (a counter in a room costs the
   counter's cells). Disjoint bounds raise :class:`InvalidDistributionError`.
2. **Order**: the first function writes the window matrix, each later one multiplies into it.
3. **Sparsity**: before an expensive function (``cheap`` False), the non-zero cells are
   counted; when at most ``SPARSE_FRACTION`` times the number of expensive functions still
   to come (capped at ``SPARSE_FRACTION_MAX``) of the window is non-zero, the remaining
   functions are evaluated only on those cells (``values`` on 1-D coordinate arrays) and
   scattered back. Cheap functions (about two passes or less) are applied densely until
   then: gathering costs more than they do.
4. **Normalisation**: the matrix is divided by its sum. A zero (or non-finite, or negative)
   result raises :class:`InvalidDistributionError` naming the functions.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InvalidDistributionError, NoCostFunctionsError
from ..typing import Bounds
from .functions.base import MATRIX_DTYPE, CostFunction, bounds_empty, intersect_bounds
from .grid import Grid
from .workspace import Workspace

SPARSE_FRACTION = 0.07
"""Per expensive function still to come: the non-zero fraction below which the rest of the
product is evaluated on the non-zero cells only. Measured at 1 cm on a 6 m room with scattered
non-zero cells: one |cos| field or full gaussian breaks even at 5-10 %, two at about 20 %."""

SPARSE_FRACTION_MAX = 0.25
"""Cap of the sparse threshold."""


def evaluation_order(functions: Sequence[CostFunction]) -> list[CostFunction]:
    """Deduplicate by name and sort for evaluation.

    The **first registered** function of each name is kept (later ones with the same name are
    dropped: a name promises the same function). The survivors are sorted by score, highest
    first, ties by name, so the order (and the float32 result) does not depend on the order
    of registration or of merging.
    """
    seen: dict[str, CostFunction] = {}
    for f in functions:
        seen.setdefault(f.name, f)
    return sorted(seen.values(), key=lambda f: (-f.score, f.name))


def evaluation_window(grid: Grid, functions: Sequence[CostFunction]) -> Grid:
    """Return the sub-grid covering the intersection of the functions' bounds.

    Raises:
        InvalidDistributionError: the bounds do not overlap inside the grid; names the bounded
            functions up to the one that emptied the intersection.
    """
    box: Bounds | None = None
    cells = (0, grid.rows, 0, grid.cols)
    bounded: list[str] = []
    for f in functions:
        b = f.bounds()
        if b is None:
            continue
        bounded.append(f.name)
        box = intersect_bounds(box, b)
        empty = bounds_empty(box)
        if box is not None and not empty:
            cells = grid.cell_range(*box)
        if empty or cells[0] == cells[1] or cells[2] == cells[3]:
            raise InvalidDistributionError(
                f"the bounds of cost functions {bounded} do not overlap inside the grid "
                f"{grid.extent} (m): their product is zero everywhere",
                bounded,
            )
    return grid if box is None else grid.subgrid(*cells)


def compute_product(
    grid: Grid, functions: Sequence[CostFunction], work: Workspace
) -> tuple[Grid, np.ndarray]:
    """Evaluate the normalised product of ``functions`` (already in evaluation order).

    Returns:
        ``(window, matrix)``: the evaluated sub-grid of ``grid`` and its float32 matrix of shape
        ``window.shape`` whose entries sum to 1.

    Raises:
        NoCostFunctionsError: ``functions`` is empty.
        InvalidDistributionError: the product vanishes, or is negative or not finite.
    """
    if not functions:
        raise NoCostFunctionsError("the costmap has no cost functions registered")
    window = evaluation_window(grid, functions)
    out = np.empty(window.shape, dtype=MATRIX_DTYPE)
    functions[0].assign_into(window, out, work)
    sparse: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
    for i in range(1, len(functions)):
        f = functions[i]
        if sparse is None and not f.cheap:
            expensive = sum(1 for g in functions[i:] if not g.cheap)
            limit = min(SPARSE_FRACTION * expensive, SPARSE_FRACTION_MAX)
            sparse = _enter_sparse(window, out, [g.name for g in functions[:i]], limit)
        if sparse is None:
            f.multiply_into(window, out, work)
            continue
        idx, px, py, vals = sparse
        vals *= np.asarray(f.values(px, py), dtype=MATRIX_DTYPE)
        keep = vals != 0.0
        if np.count_nonzero(keep) * 2 < vals.size:  # compact once half the cells died
            sparse = (idx[keep], px[keep], py[keep], vals[keep])
    if sparse is not None:
        out[...] = 0.0
        out.ravel()[sparse[0]] = sparse[3]
    _normalise(out, functions)
    return window, out


def _enter_sparse(
    window: Grid, out: np.ndarray, names: list[str], limit: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """Return ``(flat indices, x, y, values)`` of the non-zero cells, or None if too many.

    "Too many" is more than the fraction ``limit`` of the window.
    """
    mask = out != 0.0
    nnz = int(np.count_nonzero(mask))
    if nnz == 0:
        raise InvalidDistributionError(
            f"the product of cost functions {names} is zero everywhere on the window "
            f"{window.extent} (m)",
            names,
        )
    if nnz > limit * out.size:
        return None
    idx = np.flatnonzero(mask)
    rows, cols = np.divmod(idx, window.cols)
    return idx, window.xs[cols], window.ys[rows], out.ravel()[idx]


def _normalise(out: np.ndarray, functions: Sequence[CostFunction]) -> None:
    """Divide ``out`` by its sum; refuse a non-finite, negative or vanishing product.

    The search for negative values (a pass over the window) runs only when some function is
    not non-negative by construction (:attr:`CostFunction.nonnegative`).
    """
    total = float(out.sum())
    if not math.isfinite(total):
        names = [f.name for f in functions]
        raise InvalidDistributionError(
            f"the product of cost functions {names} has non-finite values", names
        )
    if not all(f.nonnegative for f in functions) and out.size and float(out.min()) < 0.0:
        names = [f.name for f in functions]
        raise InvalidDistributionError(
            f"the product of cost functions {names} has negative values", names
        )
    if total <= 0.0:
        names = [f.name for f in functions]
        raise InvalidDistributionError(
            f"the product of cost functions {names} is zero everywhere", names
        )
    np.multiply(out, MATRIX_DTYPE(1.0 / total), out=out)
