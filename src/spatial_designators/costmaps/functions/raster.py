"""Cost functions given as rasters: a matrix with its own grid, and padded occupancy."""

from __future__ import annotations

import math
from dataclasses import KW_ONLY, dataclass, field
from typing import ClassVar

import numpy as np

from ...errors import InvalidInputError
from ...typing import Bounds
from ..grid import Grid
from ..morphology import dilate_disc
from ..workspace import Workspace
from .base import MATRIX_DTYPE, CostFunction


def _read_only_copy(a: np.ndarray, dtype: type[np.generic]) -> np.ndarray:
    out = np.array(a, dtype=dtype, copy=True)
    out.flags.writeable = False
    return out


def _source_indices(
    centres: np.ndarray, origin: float, res: float, n: int
) -> tuple[int, int, np.ndarray]:
    """Source indices of the target centres that fall in ``[0, n)``: ``(first, stop, idx)``.

    The indices are non-decreasing, so the covered target centres form one range
    ``first:stop``; ``idx`` holds their source indices.
    """
    f = np.floor((centres - origin) / res)
    ok = np.flatnonzero((f >= 0) & (f < n))
    if ok.size == 0:
        return 0, 0, np.empty(0, dtype=np.intp)
    first, stop = int(ok[0]), int(ok[-1]) + 1
    return first, stop, f[first:stop].astype(np.intp)


@dataclass(frozen=True, eq=False)
class MatrixCost(CostFunction):
    """A matrix laid out on its own grid, inserted into the costmap over the overlap.

    The value at a point is the matrix value of the source cell containing the point
    (nearest-cell resampling when the resolutions differ) and 0 outside the source grid.
    The reference's ``matrix`` function adds the matrix into a zero matrix: the same thing.

    Attributes:
        matrix: Non-negative finite values, shape ``source.shape`` (stored as a read-only
            float32 copy).
        source: The grid the matrix is laid out on (its own origin and resolution).
        name: Required; identifies the matrix for deduplication.
        score: Default 5.
    """

    matrix: np.ndarray
    source: Grid
    _: KW_ONLY
    name: str
    score: float = 5.0
    _cheap: ClassVar[bool] = True
    _nonnegative: ClassVar[bool] = True

    def __post_init__(self) -> None:
        self._check_name_and_score()
        m = _read_only_copy(self.matrix, MATRIX_DTYPE)
        if m.shape != self.source.shape:
            raise InvalidInputError(
                f"matrix shape {m.shape} differs from its grid's {self.source.shape}"
            )
        if not np.all(np.isfinite(m)) or (m.size and m.min() < 0.0):
            raise InvalidInputError("matrix values must be finite and >= 0")
        object.__setattr__(self, "matrix", m)

    @classmethod
    def from_origin(
        cls,
        matrix: np.ndarray,
        origin_xy_m: tuple[float, float],
        resolution_m: float,
        *,
        name: str,
        score: float = 5.0,
    ) -> MatrixCost:
        """Build from a matrix (rows = y), its minimum corner (m) and its resolution (m)."""
        m = np.asarray(matrix)
        if m.ndim != 2:
            raise InvalidInputError(f"matrix must be 2-D, got shape {m.shape}")
        return cls(m, Grid(origin_xy_m, resolution_m, m.shape), name=name, score=score)

    def bounds(self) -> Bounds | None:
        """The source grid's extent."""
        return self.source.extent

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Matrix values at the points (0 outside), float32."""
        rows, cols = self.source.world_to_cell(x_m, y_m)
        inside = rows >= 0
        return np.where(inside, self.matrix[np.maximum(rows, 0), np.maximum(cols, 0)], 0.0).astype(
            MATRIX_DTYPE
        )

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Multiply the resampled matrix into ``out``; zero outside the source grid."""
        src = self.source
        r0, r1, ri = _source_indices(grid.ys, src.origin_xy_m[1], src.resolution_m, src.rows)
        c0, c1, ci = _source_indices(grid.xs, src.origin_xy_m[0], src.resolution_m, src.cols)
        out[:r0] = 0.0
        out[r1:] = 0.0
        out[:, :c0] = 0.0
        out[:, c1:] = 0.0
        if r0 == r1 or c0 == c1:
            return
        rows_step = ri.size < 2 or bool(np.all(np.diff(ri) == 1))
        cols_step = ci.size < 2 or bool(np.all(np.diff(ci) == 1))
        if rows_step and cols_step:  # same resolution and aligned: a plain slice
            sub = self.matrix[ri[0] : ri[-1] + 1, ci[0] : ci[-1] + 1]
        else:
            sub = self.matrix[np.ix_(ri, ci)]
        band = out[r0:r1, c0:c1]
        np.multiply(band, sub, out=band)


@dataclass(frozen=True, eq=False)
class PaddedOccupancyCost(CostFunction):
    """An occupancy grid dilated by a padding radius: 1 on the padded obstacles, else 0.

    Occupied cells are those with a value > 0. The padded set is every cell whose centre lies
    within ``padding_m`` of an occupied cell's centre (an exact Euclidean disc, see
    :func:`~spatial_designators.costmaps.morphology.dilate_disc`); the source grid is grown by
    the padding on each side first so the disc is not cut at its border. With ``invert`` the
    function is 1 on the free (unpadded) cells instead. Outside the grown source grid the value
    is 0 either way (unknown space is not free), so :meth:`bounds` is the grown extent.

    Attributes:
        occupancy: The occupancy values, shape ``source.shape``.
        source: The grid the occupancy is laid out on.
        padding_m: Padding radius, metres (>= 0).
        invert: Keep the free space instead of the padded obstacles.
        name: Required.
        score: Default 10 (the reference's collision score).
    """

    occupancy: np.ndarray
    source: Grid
    padding_m: float
    invert: bool = False
    _: KW_ONLY
    name: str
    score: float = 10.0
    _cheap: ClassVar[bool] = True
    _nonnegative: ClassVar[bool] = True
    padded: MatrixCost = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._check_name_and_score()
        occ = np.asarray(self.occupancy)
        if occ.shape != self.source.shape:
            raise InvalidInputError(
                f"occupancy shape {occ.shape} differs from its grid's {self.source.shape}"
            )
        pad = float(self.padding_m)
        if not math.isfinite(pad) or pad < 0.0:
            raise InvalidInputError(f"padding_m must be finite and >= 0, got {self.padding_m!r}")
        res = self.source.resolution_m
        grow = math.ceil(pad / res - 1e-9)
        grown = np.zeros((occ.shape[0] + 2 * grow, occ.shape[1] + 2 * grow), dtype=bool)
        grown[grow : grow + occ.shape[0], grow : grow + occ.shape[1]] = occ > 0
        padded = dilate_disc(grown, pad / res)
        if self.invert:
            padded = ~padded
        ox, oy = self.source.origin_xy_m
        grid = Grid((ox - grow * res, oy - grow * res), res, padded.shape)
        object.__setattr__(self, "occupancy", _read_only_copy(occ, occ.dtype.type))
        object.__setattr__(self, "padding_m", pad)
        object.__setattr__(
            self, "padded", MatrixCost(padded, grid, name=f"{self.name}/padded", score=self.score)
        )

    def bounds(self) -> Bounds | None:
        """The grown source grid's extent."""
        return self.padded.bounds()

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """1.0 / 0.0 at the points, float32."""
        return self.padded.values(x_m, y_m)

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Multiply the padded (or free) indicator into ``out``."""
        self.padded.multiply_into(grid, out, work)
