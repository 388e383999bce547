"""Exact Euclidean dilation of a binary grid by a disc, in O(cells) numpy operations.

Cell ``q`` of the result is set when some set cell ``p`` of the input has
``|q - p| <= radius`` (distances between cell centres, in cells): the disc is centred exactly
on every set cell. This is the threshold of the Euclidean distance transform computed by its
two separable passes (the classic decomposition ``d(q)^2 = min_c' (g(q_row, c')^2 +
(q_col - c')^2)`` with ``g`` the vertical distance to the nearest set cell of column ``c'``):

1. per column, the vertical distance ``g`` to the nearest set cell (two cumulative scans);
2. every cell with ``g <= radius`` covers the row interval of half width
   ``floor(sqrt(radius^2 - g^2))`` around it; the union of the intervals of a row is taken
   with a difference array and one cumulative sum.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidInputError

_EPS = 1e-9  # cells: a cell exactly on the disc's rim counts as inside


def dilate_disc(occupied: np.ndarray, radius_cells: float) -> np.ndarray:
    """Return the dilation of a boolean grid by a centred disc.

    Args:
        occupied: Boolean array of shape ``(rows, cols)`` (truthy cells are set).
        radius_cells: Disc radius in cells (>= 0; need not be an integer).

    Returns:
        A new boolean array of the input's shape.
    """
    occ = np.asarray(occupied).astype(bool)
    if occ.ndim != 2:
        raise InvalidInputError(f"occupied must be 2-D, got shape {occ.shape}")
    r = float(radius_cells)
    if not math.isfinite(r) or r < 0.0:
        raise InvalidInputError(f"radius_cells must be finite and >= 0, got {radius_cells!r}")
    rows, cols = occ.shape
    if occ.size == 0 or not occ.any():
        return occ.copy()
    big = rows + cols + int(r) + 2
    idx = np.arange(rows)[:, None]
    above = np.maximum.accumulate(np.where(occ, idx, -big), axis=0)
    below = np.minimum.accumulate(np.where(occ, idx, 2 * big)[::-1], axis=0)[::-1]
    g = np.minimum(idx - above, below - idx)  # vertical distance to the nearest set cell
    src_r, src_c = np.nonzero(g <= r + _EPS)
    gv = g[src_r, src_c].astype(float)
    half = np.floor(np.sqrt(np.maximum(r * r - gv * gv, 0.0)) + _EPS).astype(np.intp)
    start = np.clip(src_c - half, 0, cols)
    stop = np.clip(src_c + half + 1, 0, cols)
    width = cols + 1
    diff = np.bincount(src_r * width + start, minlength=rows * width)
    diff -= np.bincount(src_r * width + stop, minlength=rows * width)
    return np.cumsum(diff.reshape(rows, width), axis=1)[:, :cols] > 0
