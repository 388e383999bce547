"""Object sizes from shape classes, and the near / far-from annuli (reference 5.4).

An object's "size" is a diameter-like length (m) derived from its footprint extents by its
shape class: circle -> x-extent, rectangle -> the smaller extent, oval -> the larger extent,
complex -> x-extent minus the handle size. ``near`` and ``far-from`` keep the placed object in
an annulus around the reference whose radii come from both sizes and paddings.
"""

from __future__ import annotations

from typing import NamedTuple

from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..knowledge.model import ObjectTypeInfo
from ..typing import SHAPE_CLASSES, ShapeClass
from ._checks import choice, non_negative, xy


class RadiusRange(NamedTuple):
    """An annulus ``min_m <= distance <= max_m`` around a reference point, metres."""

    min_m: float
    max_m: float


def object_size(shape: ShapeClass, extents_xy_m: ArrayLike, handle_size_m: float = 0.0) -> float:
    """Return the size (m) of an object from its shape class and extents (reference 5.4).

    Args:
        shape: ``"circle"``, ``"rectangle"``, ``"oval"`` or ``"complex"``.
        extents_xy_m: The object's extents along its own x and y (a z is ignored), metres.
        handle_size_m: Subtracted from the x-extent of a ``complex`` object, metres.

    Raises:
        UnknownNameError: For an unknown shape class.
        InvalidInputError: For negative extents, or a handle longer than the x-extent.
    """
    choice(shape, SHAPE_CLASSES, "shape class")
    ex, ey = xy(extents_xy_m, "extents_xy_m")
    if ex < 0.0 or ey < 0.0:
        raise InvalidInputError(f"extents_xy_m must be >= 0, got {extents_xy_m!r}")
    if shape == "circle":
        return ex
    if shape == "rectangle":
        return min(ex, ey)
    if shape == "oval":
        return max(ex, ey)
    handle = non_negative(handle_size_m, "handle_size_m")
    if handle > ex:
        raise InvalidInputError(
            f"handle_size_m ({handle!r}) exceeds the x-extent ({ex!r}) of a complex object"
        )
    return ex - handle


def type_size(info: ObjectTypeInfo, extents_xy_m: ArrayLike | None = None) -> float:
    """Return the size (m) of an object of a known type (nominal extents by default).

    Raises:
        InvalidInputError: When neither ``extents_xy_m`` nor nominal extents are available.
    """
    if extents_xy_m is None:
        if info.nominal_extents_m is None:
            raise InvalidInputError(
                f"object type '{info.name}' has no nominal extents; pass extents_xy_m"
            )
        extents_xy_m = info.nominal_extents_m
    return object_size(info.shape, extents_xy_m, info.handle_size_m)


def _sizes(
    size_ref_m: float, padding_ref_m: float, size_for_m: float, padding_for_m: float, k: float
) -> tuple[float, float, float, float, float]:
    return (
        non_negative(size_ref_m, "size_ref_m"),
        non_negative(padding_ref_m, "padding_ref_m"),
        non_negative(size_for_m, "size_for_m"),
        non_negative(padding_for_m, "padding_for_m"),
        non_negative(k, "k"),
    )


def near_radii(
    size_ref_m: float,
    padding_ref_m: float,
    size_for_m: float,
    padding_for_m: float,
    k: float = 1.0,
) -> RadiusRange:
    """Return the annulus of ``near`` (reference 5.4): objects side by side, plus a band.

    ``r_min = s_R/2 + p_R + p_F + s_F/2`` and ``r_max = r_min + (s_R + s_F) * 0.5 * k``.

    Args:
        size_ref_m: Size of the reference object R, metres.
        padding_ref_m: Padding of R, metres.
        size_for_m: Size of the object to place F, metres.
        padding_for_m: Padding of F, metres.
        k: Width factor (knowledge ``near_width_factor``, 1.0).
    """
    s_r, p_r, s_f, p_f, k = _sizes(size_ref_m, padding_ref_m, size_for_m, padding_for_m, k)
    r_min = 0.5 * s_r + p_r + p_f + 0.5 * s_f
    return RadiusRange(r_min, r_min + (s_r + s_f) * 0.5 * k)


def far_radii(
    size_ref_m: float,
    padding_ref_m: float,
    size_for_m: float,
    padding_for_m: float,
    k: float = 0.5,
) -> RadiusRange:
    """Return the annulus of ``far-from`` (5.4): room for one more copy of the bigger object.

    If ``s_R > s_F``: ``r_min = 1.5 s_R + 3 p_R + p_F + s_F/2``, else
    ``r_min = s_R/2 + p_R + 3 p_F + 1.5 s_F``; ``r_max = r_min + (s_R + s_F) * 0.5 * k``.

    Args:
        size_ref_m: Size of the reference object R, metres.
        padding_ref_m: Padding of R, metres.
        size_for_m: Size of the object to place F, metres.
        padding_for_m: Padding of F, metres.
        k: Width factor (knowledge ``far_width_factor``: thesis 0.5, later CRAM 5.0).
    """
    s_r, p_r, s_f, p_f, k = _sizes(size_ref_m, padding_ref_m, size_for_m, padding_for_m, k)
    if s_r > s_f:
        r_min = 1.5 * s_r + 3.0 * p_r + p_f + 0.5 * s_f
    else:
        r_min = 0.5 * s_r + p_r + 3.0 * p_f + 1.5 * s_f
    return RadiusRange(r_min, r_min + (s_r + s_f) * 0.5 * k)
