"""The costmap grid: a regular 2-D lattice of square cells over the x-y plane.

Conventions (see the "Decisions" table of the CRAM reference):

* rows are y, columns are x; ``matrix[row, col]``; row 0 holds the minimum y;
* a cell ``(row, col)`` stands for its **centre**
  ``(origin_x + (col + 0.5) * res, origin_y + (row + 0.5) * res)``, for evaluating cost
  functions and for sampling alike;
* the shape from a size uses rounding, ``round(size / res)``, never truncation
  (7.0 m / 0.01 m -> 700 cells, not 699).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError

# Tolerance, in cells, of the window arithmetic: a cell whose centre lies within this much of a
# window's border is included, so that float round-off never drops a cell a function touches.
_CELL_TOLERANCE = 1e-6

MAX_CELLS = 100_000_000
"""The most cells a grid may have (100 x 100 m at 1 cm): a float32 matrix of 400 MB. More is
an absurd extent or resolution (a 1 km surface, 1e-9 m cells) that would exhaust memory."""
#: Sub-grids a grid keeps (:meth:`Grid.subgrid`); more clear the store.
MAX_SUBGRIDS = 256


def _finite(value: float, what: str) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{what} must be a number, got {value!r}") from e
    if not math.isfinite(out):
        raise InvalidInputError(f"{what} must be finite, got {value!r}")
    return out


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class Grid:
    """A rectangular grid of square cells.

    Attributes:
        origin_xy_m: The minimum-x, minimum-y corner of cell (0, 0), metres.
        resolution_m: The side of one cell, metres (positive, finite).
        shape: ``(rows, cols)``: the number of cells along y and along x (each >= 0; at
            most :data:`MAX_CELLS` cells in all).
    """

    origin_xy_m: tuple[float, float]
    resolution_m: float
    shape: tuple[int, int]

    def __post_init__(self) -> None:
        try:
            ox, oy = self.origin_xy_m
            rows, cols = self.shape
        except (TypeError, ValueError) as e:
            raise InvalidInputError(
                f"origin_xy_m and shape must be pairs, got {self.origin_xy_m!r}, {self.shape!r}"
            ) from e
        origin = (_finite(ox, "origin x"), _finite(oy, "origin y"))
        res = _finite(self.resolution_m, "resolution_m")
        if res <= 0.0:
            raise InvalidInputError(f"resolution_m must be positive, got {self.resolution_m!r}")
        if int(rows) != rows or int(cols) != cols or rows < 0 or cols < 0:
            raise InvalidInputError(f"shape must be two integers >= 0, got {self.shape!r}")
        if int(rows) * int(cols) > MAX_CELLS:
            raise InvalidInputError(
                f"a grid of {int(rows)} x {int(cols)} cells at {res!r} m exceeds the limit of "
                f"{MAX_CELLS:,} cells: the extent or the resolution is out of range"
            )
        object.__setattr__(self, "origin_xy_m", origin)
        object.__setattr__(self, "resolution_m", res)
        object.__setattr__(self, "shape", (int(rows), int(cols)))

    @classmethod
    def from_size(
        cls,
        width_m: float,
        height_m: float,
        resolution_m: float,
        origin_xy_m: tuple[float, float] = (0.0, 0.0),
    ) -> Grid:
        """Build the grid covering ``width_m`` (x) by ``height_m`` (y) from ``origin_xy_m``.

        The shape is ``(round(height_m / resolution_m), round(width_m / resolution_m))``.
        """
        res = _finite(resolution_m, "resolution_m")
        if res <= 0.0:
            raise InvalidInputError(f"resolution_m must be positive, got {resolution_m!r}")
        w = _finite(width_m, "width_m")
        h = _finite(height_m, "height_m")
        if w < 0.0 or h < 0.0:
            raise InvalidInputError(f"sizes must be >= 0, got {width_m!r} x {height_m!r}")
        return cls(origin_xy_m, res, (round(h / res), round(w / res)))

    # --- geometry ------------------------------------------------------------------------------

    @property
    def rows(self) -> int:
        """Number of rows (cells along y)."""
        return self.shape[0]

    @property
    def cols(self) -> int:
        """Number of columns (cells along x)."""
        return self.shape[1]

    @property
    def size(self) -> int:
        """Number of cells."""
        return self.shape[0] * self.shape[1]

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """The covered rectangle ``(xmin, ymin, xmax, ymax)``, metres (cell borders)."""
        ox, oy = self.origin_xy_m
        r = self.resolution_m
        return (ox, oy, ox + self.cols * r, oy + self.rows * r)

    @cached_property
    def xs(self) -> NDArray[np.float64]:
        """Read-only x coordinates of the column centres, metres, shape ``(cols,)``."""
        ox = self.origin_xy_m[0]
        return _read_only(ox + (np.arange(self.cols) + 0.5) * self.resolution_m)

    @cached_property
    def ys(self) -> NDArray[np.float64]:
        """Read-only y coordinates of the row centres, metres, shape ``(rows,)``."""
        oy = self.origin_xy_m[1]
        return _read_only(oy + (np.arange(self.rows) + 0.5) * self.resolution_m)

    def cell_to_world(
        self, rows: ArrayLike, cols: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the centres ``(x, y)`` (metres) of cells ``(rows, cols)`` (broadcast arrays).

        Indices are not checked against the shape: an index outside the grid gives the centre
        the cell would have.
        """
        r = np.asarray(rows)
        c = np.asarray(cols)
        ox, oy = self.origin_xy_m
        return ox + (c + 0.5) * self.resolution_m, oy + (r + 0.5) * self.resolution_m

    def world_to_cell(
        self, x: ArrayLike, y: ArrayLike
    ) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Return the ``(rows, cols)`` of the cells containing the points ``(x, y)`` (metres).

        Cell ``(r, c)`` contains the half-open square ``[x_c - res/2, x_c + res/2)`` by
        ``[y_r - res/2, y_r + res/2)``. Points outside the grid (or not finite) get ``-1`` for
        both indices; test with ``rows >= 0`` or use :meth:`contains`. The results are arrays
        of the broadcast shape of ``x`` and ``y`` (0-d for scalars); :meth:`cell_of` is the
        scalar form.
        """
        fx, fy = self._fractional(x, y)
        inside = (fx >= 0) & (fx < self.cols) & (fy >= 0) & (fy < self.rows)
        rows = np.where(inside, np.floor(np.where(inside, fy, 0.0)), -1).astype(np.intp)
        cols = np.where(inside, np.floor(np.where(inside, fx, 0.0)), -1).astype(np.intp)
        return rows, cols

    def contains(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.bool_]:
        """Whether each point ``(x, y)`` (metres) lies in the grid (broadcast bool array)."""
        fx, fy = self._fractional(x, y)
        return (fx >= 0) & (fx < self.cols) & (fy >= 0) & (fy < self.rows)

    def cell_of(self, x: float, y: float) -> tuple[int, int] | None:
        """Return ``(row, col)`` of the cell containing the point, or None outside the grid."""
        rows, cols = self.world_to_cell(x, y)
        r, c = int(rows), int(cols)
        return None if r < 0 else (r, c)

    def _fractional(self, x: ArrayLike, y: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        ox, oy = self.origin_xy_m
        with np.errstate(invalid="ignore"):
            fx = (np.asarray(x, dtype=float) - ox) / self.resolution_m
            fy = (np.asarray(y, dtype=float) - oy) / self.resolution_m
        bx, by = np.broadcast_arrays(fx, fy)
        return bx, by

    # --- windows -------------------------------------------------------------------------------

    def cell_range(
        self, xmin: float, ymin: float, xmax: float, ymax: float
    ) -> tuple[int, int, int, int]:
        """Return ``(row0, row1, col0, col1)``: the cells whose centre lies in a closed box.

        The box is ``[xmin, xmax] x [ymin, ymax]`` (metres; infinite bounds allowed); the
        ranges are half-open and clipped to the grid. An empty result has ``row0 == row1`` or
        ``col0 == col1``. Centres within 1e-6 cells of the border count as inside, so float
        round-off never drops a cell a function's bounds touch.
        """
        for v in (xmin, ymin, xmax, ymax):
            if math.isnan(v):
                raise InvalidInputError(
                    f"window bounds must not be NaN, got {(xmin, ymin, xmax, ymax)}"
                )
        ox, oy = self.origin_xy_m
        res = self.resolution_m

        def lo(v: float, origin: float, n: int) -> int:
            f = (v - origin) / res - 0.5 - _CELL_TOLERANCE
            return int(min(max(math.ceil(f) if math.isfinite(f) else f, 0), n))

        def hi(v: float, origin: float, n: int) -> int:
            f = (v - origin) / res - 0.5 + _CELL_TOLERANCE
            return int(min(max(math.floor(f) + 1 if math.isfinite(f) else f, 0), n))

        r0, r1 = lo(ymin, oy, self.rows), hi(ymax, oy, self.rows)
        c0, c1 = lo(xmin, ox, self.cols), hi(xmax, ox, self.cols)
        return r0, max(r0, r1), c0, max(c0, c1)

    def subgrid(self, row0: int, row1: int, col0: int, col1: int) -> Grid:
        """Return the sub-grid of rows ``row0:row1`` and columns ``col0:col1`` (half-open).

        The sub-grid's centre coordinates (:attr:`xs`, :attr:`ys`) are the parent's, bit for
        bit, so a function evaluates identically on a window and on the full grid.
        """
        key = (row0, row1, col0, col1)
        # Sub-grids are immutable: the last ones made are kept (a costmap's window is asked
        # for by every build; making one costs ~8 us, a tenth of a counter's window build).
        made: dict[tuple[int, int, int, int], Grid] = self.__dict__.setdefault("_subgrids", {})
        sub = made.get(key)
        if sub is not None:
            return sub
        if not (0 <= row0 <= row1 <= self.rows and 0 <= col0 <= col1 <= self.cols):
            raise InvalidInputError(
                f"cell range rows {row0}:{row1}, cols {col0}:{col1} not within shape {self.shape}"
            )
        ox, oy = self.origin_xy_m
        res = self.resolution_m
        sub = Grid((ox + col0 * res, oy + row0 * res), res, (row1 - row0, col1 - col0))
        # Seed the cached coordinate vectors with the parent's values (read-only views).
        sub.__dict__["xs"] = self.xs[col0:col1]
        sub.__dict__["ys"] = self.ys[row0:row1]
        if len(made) >= MAX_SUBGRIDS:
            made.clear()
        made[key] = sub
        return sub

    def window(self, xmin: float, ymin: float, xmax: float, ymax: float) -> Grid:
        """Return the sub-grid of the cells whose centre lies in the box.

        See :meth:`cell_range`; the result is aligned to this grid's cells, clipped to it, and
        possibly empty.
        """
        return self.subgrid(*self.cell_range(xmin, ymin, xmax, ymax))

    def offset_of(self, window: Grid) -> tuple[int, int]:
        """Return ``(row0, col0)``: where ``window``'s cell (0, 0) lies in this grid.

        Raises:
            InvalidInputError: ``window`` has another resolution, is not aligned to this grid's
                cells, or does not lie inside it.
        """
        res = self.resolution_m
        if not math.isclose(window.resolution_m, res, rel_tol=1e-9):
            raise InvalidInputError(
                f"window resolution {window.resolution_m} differs from the grid's {res}"
            )
        fc = (window.origin_xy_m[0] - self.origin_xy_m[0]) / res
        fr = (window.origin_xy_m[1] - self.origin_xy_m[1]) / res
        r0, c0 = round(fr), round(fc)
        if abs(fr - r0) > 1e-6 or abs(fc - c0) > 1e-6:
            raise InvalidInputError("window is not aligned to the grid's cells")
        if not (
            r0 >= 0 and c0 >= 0 and r0 + window.rows <= self.rows and c0 + window.cols <= self.cols
        ):
            raise InvalidInputError(f"window {window} does not lie inside the grid {self}")
        return r0, c0

    def slices_of(self, window: Grid) -> tuple[slice, slice]:
        """Return ``(row_slice, col_slice)`` selecting ``window`` in an array of this shape."""
        r0, c0 = self.offset_of(window)
        return slice(r0, r0 + window.rows), slice(c0, c0 + window.cols)
