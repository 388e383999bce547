"""Table-setting slots (reference 5.5, the HEAD algorithm) and their disc field.

A support's padded region gets two rows of slot points along its long axis, one on each side
of the short axis; the preferred side's row holds ``ceil(N/2)`` slots, the other ``floor(N/2)``,
each row centred on the region's middle with a spacing of ``min(long / ceil(N/2), max_slot)``.
The slot cost function is 1 on discs of radius ``position-deviation-threshold`` around the
points and 0 elsewhere.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from ..typing import SUPPORT_SIDES, SupportSide
from ._checks import choice, finite, non_negative, positive, size_xy, xy

_FLOOR_EPSILON = 1e-9
"""Slack of ``floor(long / min_slot)``: 1.5 / 0.5 computes as 2.9999999999999996 -> still 3."""

_DISC_TOLERANCE_M = 1e-9
"""A cell exactly on a slot disc's boundary (up to this much round-off) is inside."""


def _padded_region(
    support_size_xy: ArrayLike, paddings: Iterable[float]
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Return the padded size (Px, Py) and the offset o (support point = q - o), metres."""
    dx, dy = size_xy(support_size_xy, "support_size_xy")
    try:
        pads = [float(p) for p in paddings]
    except TypeError as e:
        raise InvalidInputError(
            f"paddings must be 4 numbers (x+, x-, y+, y-), got {paddings!r}"
        ) from e
    if len(pads) != 4:
        raise InvalidInputError(f"paddings must be 4 numbers (x+, x-, y+, y-), got {paddings!r}")
    xp, xm, yp, ym = (non_negative(p, "paddings") for p in pads)
    px, py = dx - xp - xm, dy - yp - ym
    if px <= 0.0 or py <= 0.0:
        raise InvalidInputError(
            f"paddings {tuple(pads)!r} leave no room on a support of size {(dx, dy)!r}"
        )
    return (px, py), (0.5 * (xp - xm), 0.5 * (yp - ym))


def max_slot_count(support_size_xy: ArrayLike, paddings: Iterable[float], min_slot_m: float) -> int:
    """``N_max = 2 * floor(long side of the padded region / min_slot_m)`` (reference 5.5)."""
    (px, py), _ = _padded_region(support_size_xy, paddings)
    ratio = max(px, py) / positive(min_slot_m, "min_slot_m")
    return 2 * math.floor(ratio + _FLOOR_EPSILON)


def slot_points(
    support_size_xy: ArrayLike,
    paddings: Iterable[float],
    n: int,
    min_slot_m: float,
    max_slot_m: float,
    preferred_side: SupportSide = "+",
) -> NDArray[np.float64]:
    """Return the slot points of a table setting, in the support frame (reference 5.5, HEAD).

    Args:
        support_size_xy: The support's extents along its own x and y, metres.
        paddings: Margins ``(x+, x-, y+, y-)`` kept free, metres (a
            :class:`~spatial_designators.knowledge.SupportPaddings` fits).
        n: The number of objects (>= 1); more than :func:`max_slot_count` is capped to it.
        min_slot_m: Smallest slot length, metres (> 0).
        max_slot_m: Largest slot spacing, metres (> 0).
        preferred_side: ``"+"`` or ``"-"``: the side of the short axis that gets the
            ``ceil(N/2)`` row.

    Returns:
        A read-only ``(N, 2)`` array of ``(x, y)`` in the support frame (metres): the
        preferred row first, each row from +long to -long.

    Raises:
        InvalidInputError: ``n < 1``; paddings that leave no room; a padded region shorter
            than ``min_slot_m`` (no slot fits) or narrower than ``min_slot_m`` across.
        UnknownNameError: For an unknown ``preferred_side``.
    """
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise InvalidInputError(f"n must be an integer >= 1, got {n!r}")
    if n < 1:
        raise InvalidInputError(f"n must be >= 1 (the object count), got {n!r}")
    side = choice(preferred_side, SUPPORT_SIDES, "preferred side")
    min_slot = positive(min_slot_m, "min_slot_m")
    max_slot = positive(max_slot_m, "max_slot_m")
    (px, py), (ox, oy) = _padded_region(support_size_xy, paddings)
    long_is_x = not py > px
    long_len, short_len = (px, py) if long_is_x else (py, px)
    n_max = max_slot_count(support_size_xy, paddings, min_slot)
    if n_max < 1:
        raise InvalidInputError(
            f"no slot of min_slot_m={min_slot!r} fits along the padded length {long_len!r} m"
        )
    if short_len < min_slot:
        raise InvalidInputError(
            f"the padded support is {short_len!r} m across, narrower than min_slot_m={min_slot!r}"
        )
    count = min(int(n), n_max)
    n1, n2 = math.ceil(count / 2), count // 2
    c = 0.5 * short_len - 0.5 * min_slot
    if side == "-":
        c = -c
    spacing = min(long_len / n1, max_slot)
    rows = [(0.5 * (n1 - 1) - k) * spacing for k in range(n1)]
    rows2 = [(0.5 * (n2 - 1) - k) * spacing for k in range(n2)]
    pts = [(a, c) for a in rows] + [(a, -c) for a in rows2]  # (long, short)
    out = np.array(pts, dtype=float)
    if not long_is_x:
        out = out[:, ::-1].copy()
    out -= (ox, oy)  # padded-region coordinates back to the support frame
    out += 0.0  # no negative zeros
    out.flags.writeable = False
    return out


def support_points_to_world(
    points_in_support: ArrayLike, support_center_xy: ArrayLike, support_yaw_rad: float
) -> NDArray[np.float64]:
    """Map ``(N, 2)`` support-frame points (m) to world ``(x, y)`` (m); a new array."""
    pts = np.asarray(points_in_support, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or not np.all(np.isfinite(pts)):
        raise InvalidInputError(f"points_in_support must be a finite (N, 2) array, got {pts!r}")
    cx, cy = xy(support_center_xy, "support_center_xy")
    yaw = finite(support_yaw_rad, "support_yaw_rad")
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    return pts @ rot.T + (cx, cy)


def slot_field(
    xs: ArrayLike, ys: ArrayLike, points_in_world: ArrayLike, radius_m: float
) -> NDArray[np.float64]:
    """1 within ``radius_m`` of any slot point (boundary included), else 0.

    On an open mesh (``xs`` of shape ``(1, C)``, ``ys`` of shape ``(R, 1)``, the costmap
    grid's layout) each point only touches the rows and columns of its disc's bounding box:
    the cost is O(R + C + cells in the discs) per point rather than O(R * C). Other
    broadcastable shapes (e.g. two 1-D arrays of sparse cells) are evaluated point by point
    over all cells.

    Args:
        xs: World x (m), broadcasting with ``ys``.
        ys: World y (m).
        points_in_world: ``(N, 2)`` slot points in the world, metres.
        radius_m: Disc radius (the position-deviation threshold), metres (>= 0).

    Returns:
        A new float64 array of the broadcast shape holding 0.0 and 1.0.
    """
    r = non_negative(radius_m, "radius_m") + _DISC_TOLERANCE_M
    pts = np.asarray(points_in_world, dtype=float)
    if pts.size == 0:
        pts = pts.reshape(0, 2)
    if pts.ndim != 2 or pts.shape[1] != 2 or not np.all(np.isfinite(pts)):
        raise InvalidInputError(f"points_in_world must be a finite (N, 2) array, got {pts!r}")
    x = np.asarray(xs, dtype=float)
    y = np.asarray(ys, dtype=float)
    try:
        shape = np.broadcast_shapes(x.shape, y.shape)
    except ValueError as e:
        raise InvalidInputError(f"xs and ys must be broadcastable: {e}") from e
    out = np.zeros(shape, dtype=float)
    r2 = r * r
    open_mesh = x.ndim == 2 and y.ndim == 2 and x.shape[0] == 1 and y.shape[1] == 1
    if open_mesh:
        x1, y1 = x[0], y[:, 0]
        for px, py in pts:
            cols = np.flatnonzero(np.abs(x1 - px) <= r)
            rows = np.flatnonzero(np.abs(y1 - py) <= r)
            if cols.size == 0 or rows.size == 0:
                continue
            d2 = (x1[cols] - px)[None, :] ** 2 + (y1[rows] - py)[:, None] ** 2
            block = np.ix_(rows, cols)
            out[block] = np.maximum(out[block], d2 <= r2)
        return out
    for px, py in pts:
        out[((x - px) ** 2 + (y - py) ** 2) <= r2] = 1.0
    return out
