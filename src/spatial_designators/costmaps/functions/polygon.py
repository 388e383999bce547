"""Polygon footprint indicator (even-odd rule), vectorised without a rasteriser."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import KW_ONLY, dataclass, field
from functools import cached_property
from typing import ClassVar

import numpy as np

from ...errors import InvalidInputError
from ...typing import Bounds
from ..grid import Grid
from ..workspace import Workspace
from .base import CostFunction

MASKS_KEPT = 8
"""Grids whose mask a :class:`PolygonCost` keeps (a costmap asks for one or two windows)."""


@dataclass(frozen=True)
class PolygonCost(CostFunction):
    """1 inside a polygon (even-odd crossing rule), 0 outside (or reversed with ``invert``).

    A point is inside when a ray from it towards +x crosses the boundary an odd number of
    times, counting an edge ``(x1, y1)-(x2, y2)`` when ``(y1 > y) != (y2 > y)`` and the
    crossing lies at ``x_cross > x``. The grid path computes each row's crossings once, sorts
    them, and keeps the column intervals ``[x_0, x_1), [x_2, x_3), ...``.

    Attributes:
        vertices_xy_m: The polygon's vertices ``((x, y), ...)``, metres, at least 3; the last
            connects back to the first.
        extra_rings_xy_m: More rings of the same region, each like ``vertices_xy_m``: its
            holes and its other parts (a support region with a sink cut-out, a counter with a
            gap); the even-odd rule counts every ring's crossings.
        invert: 0 inside and 1 outside instead.
        name: Default derived from the vertices.
        score: Default 3 (the semantic-map footprint / supporting-object score).
    """

    vertices_xy_m: tuple[tuple[float, float], ...]
    invert: bool = False
    _: KW_ONLY
    extra_rings_xy_m: tuple[tuple[tuple[float, float], ...], ...] = ()
    _masks: dict[tuple[object, ...], tuple[int, int, np.ndarray]] = field(
        default_factory=dict, init=False, compare=False, repr=False
    )
    name: str = ""
    score: float = 3.0
    _cheap: ClassVar[bool] = True
    _nonnegative: ClassVar[bool] = True

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices_xy_m, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3 or not np.all(np.isfinite(v)):
            raise InvalidInputError(
                f"vertices_xy_m must be >= 3 finite (x, y) pairs, got {self.vertices_xy_m!r}"
            )
        object.__setattr__(self, "vertices_xy_m", tuple((float(x), float(y)) for x, y in v))
        rings = []
        for ring in self.extra_rings_xy_m:
            r = np.asarray(ring, dtype=float)
            if r.ndim != 2 or r.shape[1] != 2 or r.shape[0] < 3 or not np.all(np.isfinite(r)):
                raise InvalidInputError(
                    f"each extra ring must be >= 3 finite (x, y) pairs, got {ring!r}"
                )
            rings.append(tuple((float(x), float(y)) for x, y in r))
        object.__setattr__(self, "extra_rings_xy_m", tuple(rings))
        if not self.name:
            desc = ";".join(f"{x:.6g},{y:.6g}" for x, y in self.vertices_xy_m)
            object.__setattr__(
                self, "name", f"{'polygon-invert' if self.invert else 'polygon'}({desc})"
            )
        self._check_name_and_score()

    @classmethod
    def from_sequence(
        cls,
        vertices_xy_m: Sequence[Sequence[float]] | np.ndarray,
        *,
        invert: bool = False,
        name: str = "",
        score: float = 3.0,
    ) -> PolygonCost:
        """Build from any sequence of ``(x, y)`` pairs (lists, an ``(n, 2)`` array, ...)."""
        pts = tuple((float(p[0]), float(p[1])) for p in vertices_xy_m)
        return cls(pts, invert, name=name, score=score)

    @classmethod
    def from_rings(
        cls,
        rings_xy_m: Sequence[np.ndarray | Sequence[Sequence[float]]],
        *,
        name: str = "",
        score: float = 3.0,
    ) -> PolygonCost:
        """1 inside a region given by all its rings (outlines and holes), even-odd rule."""
        as_tuples = [tuple((float(p[0]), float(p[1])) for p in ring) for ring in rings_xy_m]
        if not as_tuples:
            raise InvalidInputError("a region needs at least one ring")
        return cls(
            as_tuples[0], False, extra_rings_xy_m=tuple(as_tuples[1:]), name=name, score=score
        )

    def _rings(self) -> list[np.ndarray]:
        return [np.asarray(r) for r in (self.vertices_xy_m, *self.extra_rings_xy_m)]

    def _all_vertices(self) -> np.ndarray:
        return np.concatenate(self._rings())

    @cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        v = self._all_vertices()
        w = np.concatenate([np.roll(r, -1, axis=0) for r in self._rings()])
        return v[:, 0], v[:, 1], w[:, 0], w[:, 1]

    def bounds(self) -> Bounds | None:
        """The vertices' bounding box when not inverted, else None."""
        if self.invert:
            return None
        v = self._all_vertices()
        return (
            float(v[:, 0].min()),
            float(v[:, 1].min()),
            float(v[:, 0].max()),
            float(v[:, 1].max()),
        )

    def _crossings(self, y: np.ndarray) -> np.ndarray:
        """Return the x of each edge's crossing with the horizontal line at each ``y``.

        +inf where the edge does not cross the line. Shape ``y.shape + (edges,)``.
        """
        x1, y1, x2, y2 = self._edges
        yy = y[..., None]
        crosses = (y1 > yy) != (y2 > yy)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            t = x1 + (yy - y1) * (x2 - x1) / (y2 - y1)
        return np.where(crosses, t, np.inf)

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """1.0 / 0.0 at the points, float64."""
        x, y = np.broadcast_arrays(np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float))
        t = self._crossings(y)
        counted = (t > x[..., None]) & (t < np.inf)
        odd = (np.count_nonzero(counted, axis=-1) % 2) == 1
        return (odd != self.invert).astype(float)

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Zero the cells outside (inside, when inverted) the polygon.

        The mask of the last :data:`MASKS_KEPT` grids is kept: a region's function is asked for
        the same window by every designator on its surface (0.4 ms for a 64-sided region).
        """
        key = (grid.origin_xy_m, grid.resolution_m, grid.shape)
        found = self._masks.get(key)
        if found is None:
            found = self._mask(grid)
            if len(self._masks) >= MASKS_KEPT:
                self._masks.clear()
            self._masks[key] = found
        r0, r1, inside = found
        if r1 <= r0:
            if not self.invert:
                out[...] = 0.0
            return
        if not self.invert:
            out[:r0] = 0.0
            out[r1:] = 0.0
        band = out[r0:r1]
        np.multiply(band, inside, out=band)

    def _mask(self, grid: Grid) -> tuple[int, int, np.ndarray]:
        """``(r0, r1, inside)``: the rows the polygon spans and its cells on them (read-only).

        With ``invert``, ``inside`` is the complement on those rows (rows outside stay 1).
        """
        # Not cv2.fillPoly (bench/dependencies.py, 1 cm cells): it is 8x faster (11-12 us vs
        # 99-104 us on a yawed 2 x 1 m table) but also fills the cells its outline touches: 143
        # of 20,000 cells differ there (367 on an L with a hole), all outside by the cell-centre
        # rule that the validators and samplers share. Masks are cached per window: the 13 of a
        # 4-set table setting cost 1.2-1.3 ms, 0.1 % of it.
        t = np.sort(self._crossings(grid.ys), axis=1)  # (rows, edges), inf last
        n = grid.cols
        # First column whose centre is >= t (searching the centre vector itself).
        first: np.ndarray = np.searchsorted(grid.xs, t.ravel(), side="left").reshape(t.shape)
        pairs = first.shape[1] // 2
        live = np.flatnonzero(first[:, 0] < n) if pairs else np.empty(0, np.intp)
        if live.size == 0:
            return 0, 0, np.zeros((0, n), dtype=bool)
        r0, r1 = int(live[0]), int(live[-1]) + 1
        index = np.arange(n, dtype=np.intp)[None, :]
        inside = np.zeros((r1 - r0, n), dtype=bool)
        for k in range(pairs):
            a, b = first[r0:r1, 2 * k, None], first[r0:r1, 2 * k + 1, None]
            if np.all(a >= b):
                continue
            inside |= (index >= a) & (index < b)
        if self.invert:
            np.logical_not(inside, out=inside)
        inside.setflags(write=False)
        return r0, r1, inside
