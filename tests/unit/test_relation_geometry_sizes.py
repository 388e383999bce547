"""Object sizes from shape classes and the near / far-from annuli (reference 5.4, 14)."""

from __future__ import annotations

import pytest

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.knowledge import Knowledge
from spatial_designators.relations.sizes import (
    RadiusRange,
    far_radii,
    near_radii,
    object_size,
    type_size,
)


@pytest.mark.parametrize(
    ("shape", "extents", "handle", "size"),
    [
        ("circle", (0.26, 0.3), 0.0, 0.26),  # x-extent
        ("rectangle", (0.2, 0.027), 0.0, 0.027),  # smaller extent
        ("rectangle", (0.02, 0.2), 0.0, 0.02),
        ("oval", (0.05, 0.09), 0.0, 0.09),  # larger extent
        ("complex", (0.109, 0.08), 0.04, 0.069),  # x-extent minus handle
        ("complex", (0.36, 0.24, 0.15), 0.12, 0.24),  # a z is ignored
    ],
)
def test_object_size_by_shape_class(shape, extents, handle, size):
    assert object_size(shape, extents, handle) == pytest.approx(size)


def test_object_size_errors():
    with pytest.raises(UnknownNameError, match="circle"):
        object_size("triangle", (1, 1))
    with pytest.raises(InvalidInputError):
        object_size("circle", (-0.1, 0.1))
    with pytest.raises(InvalidInputError, match="handle"):
        object_size("complex", (0.03, 0.1), 0.04)


def test_type_size_uses_nominal_extents():
    kb = Knowledge.default()
    assert type_size(kb.object_type("plate")) == pytest.approx(0.26)
    assert type_size(kb.object_type("fork")) == pytest.approx(0.027)
    assert type_size(kb.object_type("mug")) == pytest.approx(0.069)
    assert type_size(kb.object_type("pot"), (0.36, 0.24)) == pytest.approx(0.24)
    with pytest.raises(InvalidInputError, match="nominal"):
        type_size(kb.object_type("pot"))


def test_near_radii_plate_and_fork():
    """Reference 14: s_R = 0.26, s_F = 0.02, paddings 0.005 -> 0.15 / 0.29."""
    r = near_radii(0.26, 0.005, 0.02, 0.005)
    assert isinstance(r, RadiusRange)
    assert r == pytest.approx((0.15, 0.29))
    assert (r.min_m, r.max_m) == pytest.approx((0.15, 0.29))


def test_far_radii_thesis_and_head():
    """Reference 14: far 2012 (k=0.5) 0.42 / 0.49; HEAD (k=5, fork padding 0.01) 0.425 / 1.125."""
    assert far_radii(0.26, 0.005, 0.02, 0.005) == pytest.approx((0.42, 0.49))
    assert far_radii(0.26, 0.005, 0.02, 0.01, k=5.0) == pytest.approx((0.425, 1.125))


def test_far_radii_when_the_placed_object_is_bigger():
    """s_R <= s_F: room for another copy of the placed object."""
    r = far_radii(0.02, 0.005, 0.26, 0.005)
    assert r.min_m == pytest.approx(0.01 + 0.005 + 0.015 + 0.39)
    assert r.max_m == pytest.approx(r.min_m + 0.28 * 0.25)


def test_near_radii_location_reference_defaults():
    """Reference 14: HEAD near with a location reference and no `for` (0.1 / 0.1) -> 0.3 / 0.4."""
    s = Knowledge.default().settings
    r = near_radii(
        s.default_reference_size_m,
        s.default_reference_padding_m,
        s.default_placed_size_m,
        s.default_placed_padding_m,
        s.near_width_factor,
    )
    assert r == pytest.approx((0.3, 0.4))


def test_radii_reject_negative_or_nan():
    with pytest.raises(InvalidInputError, match="padding_ref_m"):
        near_radii(0.26, -0.1, 0.02, 0.005)
    with pytest.raises(InvalidInputError, match="size_for_m"):
        far_radii(0.26, 0.005, float("nan"), 0.005)
