"""Exact Euclidean dilation of a binary grid by a disc.

Cell ``q`` of the result is set when some set cell ``p`` of the input has
``|q - p| <= radius`` (distances between cell centres, in cells): the disc is centred exactly
on every set cell. This is the threshold of the Euclidean distance transform.

opencv computes it (``cv2.distanceTransform``, ``DIST_MASK_PRECISE``): 2.3 ms against 17.7 ms
for the numpy passes below on a 640 x 640 grid at a radius of 38 cells (bench/dependencies.py
and a run of this session). Its float32 distances are within 1.3 ulp of the exact ones (3,000
random grids); the exact distances are square roots of integers, so a cell is inside when its
distance is below the midpoint between the root of the largest integer ``<= radius**2`` and the
next root: half that gap is at least 4 ulp up to a radius of 724 cells, which keeps the cells
exactly on the rim inside and every other cell where the exact rule puts it. Larger radii (7 m
at 1 cm) and grids whose squared diagonal reaches 2**24 cells (float32 integers stop being exact)
take the numpy passes, kept for them: the classic decomposition ``d(q)^2 = min_c'
(g(q_row, c')^2 + (q_col - c')^2)`` with ``g`` the vertical distance to the nearest set cell of
column ``c'``:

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

_OPENCV_MAX_RADIUS_SQUARED = 2**19
"""Radii (squared, cells) up to this take opencv: half the gap between consecutive roots near
the radius stays at least 4 float32 ulp (opencv's distances were seen within 1.3 ulp)."""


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
    largest = math.floor(r * r + _EPS)  # the largest integer squared distance inside
    if r * r <= _OPENCV_MAX_RADIUS_SQUARED and rows * rows + cols * cols < 2**24:
        import cv2

        free = np.ascontiguousarray(~occ, dtype=np.uint8)
        distance = cv2.distanceTransform(free, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        between = 0.5 * (math.sqrt(largest) + math.sqrt(largest + 1))
        return np.asarray(distance < between)
    # the same rule: the disc of the largest integer squared distance inside (both paths agree)
    return _dilate_disc_numpy(occ, math.sqrt(largest))


def _dilate_disc_numpy(occ: np.ndarray, r: float) -> np.ndarray:
    """:func:`dilate_disc` by the two separable passes of the module docstring (any size)."""
    rows, cols = occ.shape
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
