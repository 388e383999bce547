"""Row-interval rasterisation: shapes whose intersection with each grid row is one interval.

Discs and (rotated) rectangles cut every row of cell centres in at most one interval of columns.
Computing those intervals is 1-D work (binary searches in the grid's centre vector). The 2-D
work is then: for a kept shape, one masked multiply over only the rows it touches (the other
rows are zeroed by slicing); for an excluded shape, one scatter of zeros over its own cells.
"""

from __future__ import annotations

import numpy as np

from ..grid import Grid
from ..workspace import Workspace

# Not cv2.circle / cv2.fillConvexPoly on a mask (bench/dependencies.py, a 6 m x 6 m room at
# 1 cm): drawing and one multiply take 177-198 us against 341-402 us here, but cv2 also marks
# the cells a shape's outline touches: 236 of 31,417 cells differ on a 1 m disc, 282 of 20,000
# on a yawed 2 x 1 m box, all outside by the cell-centre rule that every cost function and
# validator shares.

_LOOP_ROWS = 4  # up to this many rows, slicing row by row beats building a mask


def centre_columns(grid: Grid, x_lo: np.ndarray, x_hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return per-row column ranges ``[c0, c1)`` of the cell centres with ``x_lo <= x <= x_hi``.

    Found by binary search in ``grid.xs``, so a window and its parent grid (whose centre
    vectors are bit-identical) always agree on border cells.

    Args:
        grid: The grid whose columns are meant.
        x_lo: Lower x (m) per row, shape ``(rows,)``; ``+inf`` (with ``x_hi = -inf``) for none.
        x_hi: Upper x (m) per row, shape ``(rows,)``.

    Returns:
        ``(c0, c1)``, int arrays of shape ``(rows,)``, within ``[0, cols]``, ``c1 >= c0``.
    """
    c0 = grid.xs.searchsorted(x_lo, side="left")
    c1 = grid.xs.searchsorted(x_hi, side="right")
    return c0, np.maximum(c0, c1)


def centre_range(centres: np.ndarray, lo_m: float, hi_m: float) -> tuple[int, int]:
    """Return the index range ``[i0, i1)`` of the sorted centres in ``[lo_m, hi_m]``.

    Infinite ends are allowed; ``i1 >= i0``.
    """
    i0 = int(centres.searchsorted(lo_m, side="left"))
    i1 = int(centres.searchsorted(hi_m, side="right"))
    return i0, max(i0, i1)


def keep_block(out: np.ndarray, r0: int, r1: int, c0: int, c1: int) -> None:
    """Zero everything of ``out`` outside rows ``r0:r1`` and columns ``c0:c1``."""
    out[:r0] = 0.0
    out[r1:] = 0.0
    out[:, :c0] = 0.0
    out[:, c1:] = 0.0


def apply_row_intervals(
    out: np.ndarray,
    band: tuple[int, int],
    c0: np.ndarray,
    c1: np.ndarray,
    *,
    keep_inside: bool,
    work: Workspace,
) -> None:
    """Zero the cells of ``out`` outside (``keep_inside``) or inside a shape's row ranges.

    Args:
        out: Float32 matrix of shape ``(rows, cols)``, modified in place.
        band: ``(r0, r1)``: the rows the shape may touch; every other row is outside it.
        c0: First column of each band row's range, shape ``(r1 - r0,)``, within ``[0, cols]``.
        c1: One past the last column of each band row's range, same shape, ``>= c0``.
        keep_inside: True: the shape is 1 inside its ranges; False: 0 inside (inverted).
        work: Scratch buffers.
    """
    r0, r1 = band
    cols = out.shape[1]
    if keep_inside:
        out[:r0] = 0.0
        out[r1:] = 0.0
    if r1 <= r0:
        return
    if not keep_inside:
        # Zero the segments themselves: work proportional to the shape's area, not the band's.
        lengths = c1 - c0
        total = int(lengths.sum())
        if total:
            starts = (np.arange(r0, r1) * cols + c0) - (np.cumsum(lengths) - lengths)
            flat = np.repeat(starts, lengths) + np.arange(total)
            out.reshape(-1)[flat] = 0.0
        return
    if r1 - r0 <= _LOOP_ROWS:
        for r, a, b in zip(range(r0, r1), c0.tolist(), c1.tolist(), strict=True):
            out[r, :a] = 0.0
            out[r, b:] = 0.0
        return
    rows = out[r0:r1]
    # inside <=> 0 <= col - c0 < c1 - c0, one unsigned comparison after a subtraction
    shifted = work.scratch(rows.shape, 0, np.uintp)
    np.subtract(np.arange(cols, dtype=np.uintp)[None, :], c0.astype(np.uintp)[:, None], out=shifted)
    inside = work.scratch(rows.shape, 1, np.bool_)
    np.less(shifted, (c1 - c0).astype(np.uintp)[:, None], out=inside)
    np.multiply(rows, inside, out=rows)
