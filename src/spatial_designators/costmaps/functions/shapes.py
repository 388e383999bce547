"""Indicator cost functions of simple shapes: discs, half-planes, oriented boxes.

Each is 1 on its shape and 0 elsewhere (or the reverse with ``invert``). Every grid row cuts
these shapes in at most one interval, so the grid path is 1-D arithmetic plus one masked
multiply over the rows the shape touches (see :mod:`._rows`).
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import KW_ONLY, dataclass
from types import MappingProxyType
from typing import ClassVar, get_args

import numpy as np

from ...errors import InvalidInputError
from ...typing import Axis, Bounds, Comparison
from ..grid import Grid
from ..workspace import Workspace
from ._rows import apply_row_intervals, centre_columns, centre_range, keep_block
from .base import CostFunction

#: Element types of a point that :func:`_point` checks without numpy.
_NUMBER_TYPES = (float, int, np.float64, np.float32)

_COMPARISONS: Mapping[str, Callable[[np.ndarray, float], np.ndarray]] = MappingProxyType(
    {"<": operator.lt, ">": operator.gt, "<=": operator.le, ">=": operator.ge}
)


def _point(p: object, what: str) -> tuple[float, float]:
    # Plain tuples of numbers (what the rules pass) skip numpy: np.asarray + np.all on two
    # numbers cost ~6 us a call, a third of building the bench's window (bench/costmaps.py).
    if type(p) is tuple and len(p) in (2, 3) and all(type(v) in _NUMBER_TYPES for v in p):
        x, y = float(p[0]), float(p[1])
        if all(math.isfinite(v) for v in p):
            return (x, y)
    a = np.asarray(p, dtype=float).ravel()
    if a.size not in (2, 3) or not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{what} must be 2 (or 3) finite numbers (m), got {p!r}")
    return (float(a[0]), float(a[1]))


def _nonnegative(v: float, what: str) -> float:
    f = float(v)
    if not math.isfinite(f) or f < 0.0:
        raise InvalidInputError(f"{what} must be finite and >= 0, got {v!r}")
    return f


@dataclass(frozen=True)
class RangeCost(CostFunction):
    """Disc indicator: 1 where the distance to ``centre_xy_m`` is ``<= radius_m``, else 0.

    With ``invert`` it is 0 on the closed disc (the boundary counts as inside) and 1 outside.
    A 3-D centre's z is ignored (the reference keeps the cell at the centre's height).

    Attributes:
        centre_xy_m: Disc centre, metres.
        radius_m: Disc radius, metres (>= 0).
        invert: Exclude the disc instead of keeping it.
        name: Default derived from the parameters, so equal discs deduplicate and others not.
        score: Default 2 (the reference's range-generator score).
    """

    centre_xy_m: tuple[float, float]
    radius_m: float
    invert: bool = False
    _: KW_ONLY
    name: str = ""
    score: float = 2.0
    _cheap: ClassVar[bool] = True
    _nonnegative: ClassVar[bool] = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre_xy_m", _point(self.centre_xy_m, "centre_xy_m"))
        object.__setattr__(self, "radius_m", _nonnegative(self.radius_m, "radius_m"))
        if not self.name:
            kind = "range-invert" if self.invert else "range"
            cx, cy = self.centre_xy_m
            object.__setattr__(self, "name", f"{kind}({cx:.6g},{cy:.6g},{self.radius_m:.6g})")
        self._check_name_and_score()

    def bounds(self) -> Bounds | None:
        """The disc's bounding square when not inverted, else None."""
        if self.invert:
            return None
        (cx, cy), r = self.centre_xy_m, self.radius_m
        return (cx - r, cy - r, cx + r, cy + r)

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """1.0 / 0.0 at the points, float64."""
        dx = np.asarray(x_m, dtype=float) - self.centre_xy_m[0]
        dy = np.asarray(y_m, dtype=float) - self.centre_xy_m[1]
        inside = dx * dx + dy * dy <= self.radius_m * self.radius_m
        return (inside != self.invert).astype(float)

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Zero the cells outside (inside, when inverted) the disc."""
        (cx, cy), r = self.centre_xy_m, self.radius_m
        band = centre_range(grid.ys, cy - r, cy + r)
        dy = grid.ys[band[0] : band[1]] - cy
        w2 = r * r - dy * dy
        hit = w2 >= 0.0
        w = np.sqrt(np.where(hit, w2, 0.0))
        lo = np.where(hit, cx - w, np.inf)
        hi = np.where(hit, cx + w, -np.inf)
        c0, c1 = centre_columns(grid, lo, hi)
        apply_row_intervals(out, band, c0, c1, keep_inside=not self.invert, work=work)


@dataclass(frozen=True)
class AxisBoundaryCost(CostFunction):
    """Half-plane indicator: 1 where ``coordinate(axis) <predicate> bound``, else 0.

    Attributes:
        axis: ``"x"`` or ``"y"``.
        bound_m: The boundary coordinate, metres.
        predicate: One of ``<``, ``>``, ``<=``, ``>=``.
        name: Default derived from the parameters.
        score: Default 5 (the reference's side-generator score).
    """

    axis: Axis
    bound_m: float
    predicate: Comparison = "<"
    _: KW_ONLY
    name: str = ""
    score: float = 5.0
    _cheap: ClassVar[bool] = True
    _nonnegative: ClassVar[bool] = True

    def __post_init__(self) -> None:
        if self.axis not in get_args(Axis):
            raise InvalidInputError(f"axis must be one of {get_args(Axis)}, got {self.axis!r}")
        if self.predicate not in _COMPARISONS:
            raise InvalidInputError(
                f"predicate must be one of {tuple(_COMPARISONS)}, got {self.predicate!r}"
            )
        b = float(self.bound_m)
        if math.isnan(b):
            raise InvalidInputError("bound_m must not be NaN")
        object.__setattr__(self, "bound_m", b)
        if not self.name:
            object.__setattr__(self, "name", f"axis({self.axis}{self.predicate}{b:.6g})")
        self._check_name_and_score()

    def bounds(self) -> Bounds | None:
        """The half-plane as an infinite rectangle."""
        b, inf = self.bound_m, math.inf
        below = self.predicate in ("<", "<=")
        if self.axis == "x":
            return (-inf, -inf, b, inf) if below else (b, -inf, inf, inf)
        return (-inf, -inf, inf, b) if below else (-inf, b, inf, inf)

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """1.0 / 0.0 at the points, float64."""
        c = np.asarray(x_m if self.axis == "x" else y_m, dtype=float)
        v = _COMPARISONS[self.predicate](c, self.bound_m).astype(float)
        return np.broadcast_to(v, np.broadcast_shapes(np.shape(x_m), np.shape(y_m)))

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Zero the rows or columns on the wrong side (slicing, no full pass)."""
        centres = grid.xs if self.axis == "x" else grid.ys
        keep = np.flatnonzero(_COMPARISONS[self.predicate](centres, self.bound_m))
        lo, hi = (int(keep[0]), int(keep[-1]) + 1) if keep.size else (0, 0)
        if self.axis == "x":
            out[:, :lo] = 0.0
            out[:, hi:] = 0.0
        else:
            out[:lo] = 0.0
            out[hi:] = 0.0


@dataclass(frozen=True)
class OrientedBoxCost(CostFunction):
    """Oriented rectangle indicator: 1 on the closed box, 0 elsewhere (or reversed).

    A point ``p`` is inside when ``|u| <= hx + padding`` and ``|v| <= hy + padding``, where
    ``(u, v) = R(-yaw) (p - centre)`` are its coordinates in the box frame.

    Attributes:
        centre_xy_m: Box centre, metres.
        yaw_rad: Rotation of the box's x axis from world x, radians.
        half_size_xy_m: Half extents along the box's x and y axes, metres (>= 0).
        padding_m: Added to both half extents, metres (may be negative; the padded half
            extents must stay >= 0).
        invert: 0 on the box and 1 outside instead.
        name: Default derived from the parameters.
        score: Default 3 (the 2012 supporting-object score).
    """

    centre_xy_m: tuple[float, float]
    yaw_rad: float
    half_size_xy_m: tuple[float, float]
    padding_m: float = 0.0
    invert: bool = False
    _: KW_ONLY
    name: str = ""
    score: float = 3.0
    _cheap: ClassVar[bool] = True
    _nonnegative: ClassVar[bool] = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre_xy_m", _point(self.centre_xy_m, "centre_xy_m"))
        hx, hy = _point(self.half_size_xy_m, "half_size_xy_m")
        pad = float(self.padding_m)
        yaw = float(self.yaw_rad)
        if not (math.isfinite(pad) and math.isfinite(yaw)):
            raise InvalidInputError(f"padding_m and yaw_rad must be finite, got {pad!r}, {yaw!r}")
        _nonnegative(hx + pad, "padded half size x")
        _nonnegative(hy + pad, "padded half size y")
        _nonnegative(hx, "half size x")
        _nonnegative(hy, "half size y")
        object.__setattr__(self, "half_size_xy_m", (hx, hy))
        object.__setattr__(self, "padding_m", pad)
        object.__setattr__(self, "yaw_rad", yaw)
        if not self.name:
            (cx, cy), kind = self.centre_xy_m, "box-invert" if self.invert else "box"
            desc = f"{cx:.6g},{cy:.6g},{yaw:.6g},{hx:.6g},{hy:.6g},{pad:.6g}"
            object.__setattr__(self, "name", f"{kind}({desc})")
        self._check_name_and_score()

    @property
    def padded_half_size_xy_m(self) -> tuple[float, float]:
        """Half extents including the padding, metres."""
        return (self.half_size_xy_m[0] + self.padding_m, self.half_size_xy_m[1] + self.padding_m)

    def bounds(self) -> Bounds | None:
        """The rotated box's axis-aligned bounding box when not inverted, else None."""
        return None if self.invert else self._aabb()

    def _aabb(self) -> Bounds:
        a, b = self.padded_half_size_xy_m
        c, s = abs(math.cos(self.yaw_rad)), abs(math.sin(self.yaw_rad))
        ex, ey = c * a + s * b, s * a + c * b
        cx, cy = self.centre_xy_m
        return (cx - ex, cy - ey, cx + ex, cy + ey)

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """1.0 / 0.0 at the points, float64."""
        a, b = self.padded_half_size_xy_m
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        dx = np.asarray(x_m, dtype=float) - self.centre_xy_m[0]
        dy = np.asarray(y_m, dtype=float) - self.centre_xy_m[1]
        inside = (np.abs(c * dx + s * dy) <= a) & (np.abs(c * dy - s * dx) <= b)
        return (inside != self.invert).astype(float)

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Zero the cells outside (inside, when inverted) the box, row interval by row."""
        a, b = self.padded_half_size_xy_m
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        if abs(s) < 1e-12 or abs(c) < 1e-12:  # axis-aligned: a block of rows and columns
            ex, ey = (a, b) if abs(s) < 1e-12 else (b, a)
            cx, cy = self.centre_xy_m
            r0, r1 = centre_range(grid.ys, cy - ey, cy + ey)
            k0, k1 = centre_range(grid.xs, cx - ex, cx + ex)
            if not self.invert:
                keep_block(out, r0, r1, k0, k1)
            else:
                out[r0:r1, k0:k1] = 0.0
            return
        _, ymin, _, ymax = self._aabb()
        band = centre_range(grid.ys, ymin, ymax)
        dy = grid.ys[band[0] : band[1]] - self.centre_xy_m[1]
        lo = np.full(dy.shape, -np.inf)
        hi = np.full(dy.shape, np.inf)
        # |c X + s dy| <= a and |c dy - s X| <= b, with X = x - cx: two slabs in X per row.
        for k, off, half in ((c, s * dy, a), (-s, c * dy, b)):
            if abs(k) > 1e-12:
                e0, e1 = (-half - off) / k, (half - off) / k
                lo = np.maximum(lo, np.minimum(e0, e1))
                hi = np.minimum(hi, np.maximum(e0, e1))
            else:
                empty = np.abs(off) > half
                lo = np.where(empty, np.inf, lo)
                hi = np.where(empty, -np.inf, hi)
        cx = self.centre_xy_m[0]
        c0, c1 = centre_columns(grid, lo + cx, hi + cx)
        apply_row_intervals(out, band, c0, c1, keep_inside=not self.invert, work=work)
