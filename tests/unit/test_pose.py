"""Pose and quaternion helpers: conventions (x, y, z, w), composition, inverses."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from spatial_designators.errors import InvalidInputError
from spatial_designators.pose import (
    Pose,
    normalize_angle,
    quaternion_from_axis_angle,
    quaternion_from_matrix,
    quaternion_from_yaw,
    rotation_matrix,
    yaw_from_quaternion,
)

finite = st.floats(-10, 10, allow_nan=False)
angles = st.floats(-math.pi, math.pi, allow_nan=False)


def test_yaw_quaternion_convention():
    q = quaternion_from_yaw(math.pi / 2)
    assert q == pytest.approx((0, 0, math.sqrt(0.5), math.sqrt(0.5)))
    # x axis maps to y axis (REP-103, counter-clockwise about +z)
    assert rotation_matrix(q) @ np.array([1, 0, 0]) == pytest.approx([0, 1, 0])


def test_invalid_pose_values():
    with pytest.raises(InvalidInputError):
        Pose((0, float("nan"), 0))
    with pytest.raises(InvalidInputError):
        Pose((0, 0, 0), (0, 0, 0, 0))
    with pytest.raises(InvalidInputError):
        Pose((0, 0))


def test_orientation_is_normalised():
    assert Pose((0, 0, 0), (0, 0, 2, 0)).orientation == (0, 0, 1, 0)


@given(
    st.tuples(finite, finite, finite, finite).filter(lambda q: max(map(abs, q)) > 1e-3),
    st.integers(-1000, 1000),
)
def test_normalisation_ignores_the_scale(q, exponent):
    """A quaternion and any finite multiple of it (by 2**k: exact) give the same unit one."""
    scaled = tuple(math.ldexp(v, exponent) for v in q)
    if not all(math.isfinite(v) for v in scaled):
        return
    unit = Pose((0, 0, 0), q).orientation
    assert Pose((0, 0, 0), scaled).orientation == pytest.approx(unit, abs=1e-15)


@given(finite, finite, finite, angles, finite, finite, angles)
def test_compose_and_inverse(x, y, z, yaw, x2, y2, yaw2):
    a = Pose.from_xyz_yaw(x, y, z, yaw)
    b = Pose.from_xyz_yaw(x2, y2, 0.0, yaw2)
    ab = a @ b
    assert (a.inverse() @ ab).is_close(b, 1e-9, 1e-6)
    assert np.allclose(ab.matrix(), a.matrix() @ b.matrix())
    assert normalize_angle(ab.yaw - (yaw + yaw2)) == pytest.approx(0.0, abs=1e-9)


@given(st.tuples(finite, finite, finite).filter(lambda v: np.linalg.norm(v) > 1e-3), angles)
def test_matrix_round_trip(axis, angle):
    q = quaternion_from_axis_angle(axis, angle)
    q2 = quaternion_from_matrix(rotation_matrix(q))
    assert Pose((0, 0, 0), q).angle_to(Pose((0, 0, 0), q2)) < 1e-6


def test_yaw_of_pure_yaw():
    for yaw in (-3.0, -1.0, 0.0, 0.5, 3.1):
        assert yaw_from_quaternion(quaternion_from_yaw(yaw)) == pytest.approx(yaw)


def test_normalize_angle():
    assert normalize_angle(3 * math.pi) == pytest.approx(math.pi)
    assert normalize_angle(-math.pi) == pytest.approx(math.pi)
    assert normalize_angle(0.25) == pytest.approx(0.25)


@pytest.mark.parametrize("position", [("1", 0, 0), (True, 0, 0), "123", (0, b"1", 0)])
def test_text_and_booleans_are_not_coordinates(position):
    """``Pose(("1", 0, 0))`` and ``Pose((True, 0, 0))`` used to become 1.0 silently."""
    with pytest.raises(InvalidInputError):
        Pose(position)
