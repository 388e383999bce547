"""Poses and small frame helpers.

Conventions: metres and radians; ROS REP-103 frames (x forward, y left, z up); quaternions as
``(x, y, z, w)`` like pybullet. A :class:`Pose` is a frozen value: position in metres and a unit
quaternion, both expressed in the frame the caller names (``pose_in_world``, ``pose_in_surface``).

Numbers are checked where they enter: every coordinate must be finite and at most
:data:`MAX_COORDINATE_M` in magnitude, every angle finite, and a quaternion finite and not all
zero. Anything else (NaN, infinity, an integer too large for a float, ``(0, 0, 0, 0)``) raises
:class:`~spatial_designators.errors.InvalidInputError`. Quaternions of any finite non-zero
magnitude are normalised robustly (scaled by their largest component first), so
``(1e200, 0, 0, 0)`` and ``(1e-200, 0, 0, 0)`` both give ``(1, 0, 0, 0)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import SupportsFloat

import numpy as np

from .errors import InvalidInputError
from .typing import Quaternion as Quaternion
from .typing import Vector3 as Vector3

IDENTITY_QUATERNION: Quaternion = (0.0, 0.0, 0.0, 1.0)


MAX_COORDINATE_M = 1.0e6
"""The largest coordinate magnitude of a pose's position, m (1000 km: far beyond any
building, small enough that squares and products of coordinates stay finite)."""


def _shown(value: object, limit: int = 80) -> str:
    """``repr(value)``, shortened to about ``limit`` characters (a 400-digit integer is noise)."""
    text = repr(value)
    return text if len(text) <= limit else f"{text[: limit - 20]}...{text[-12:]}"


def _number(value: object) -> float:
    """``value`` as a float; text and booleans are not numbers (``"1"``, ``True``)."""
    if type(value) is float or type(value) is np.float64:  # the common case, without the
        return float(value)  # Protocol check below (12 us a call: a fifth of a resolution)
    if isinstance(value, str | bytes | bool | np.bool_) or not isinstance(value, SupportsFloat):
        raise TypeError(f"not a number: {value!r}")
    return float(value)


def _finite_tuple(values: Sequence[float] | np.ndarray, n: int, what: str) -> tuple[float, ...]:
    if isinstance(values, str | bytes):
        raise InvalidInputError(f"{what} must be {n} finite numbers, got {_shown(values)}")
    try:
        out = tuple(_number(v) for v in values)
    except (TypeError, ValueError, OverflowError) as e:
        raise InvalidInputError(f"{what} must be {n} finite numbers, got {_shown(values)}") from e
    if len(out) != n:
        raise InvalidInputError(f"{what} must be {n} numbers, got {len(out)}: {_shown(values)}")
    if not all(math.isfinite(v) for v in out):
        raise InvalidInputError(f"{what} must be finite, got {_shown(values)}")
    return out


def _coordinates(values: Sequence[float], what: str) -> Vector3:
    """``values`` as 3 finite floats of magnitude at most :data:`MAX_COORDINATE_M`, m."""
    out = _finite_tuple(values, 3, what)
    if any(abs(v) > MAX_COORDINATE_M for v in out):
        raise InvalidInputError(
            f"{what} coordinates must be within +-{MAX_COORDINATE_M:g} m, got {_shown(values)}"
        )
    return (out[0], out[1], out[2])


def finite_number(value: object, what: str, unit: str = "") -> float:
    """Return ``value`` (anything a caller passed) as a finite float.

    Text and booleans are not numbers. ``unit`` (e.g. ``"rad"``) is named in the messages.

    Raises:
        InvalidInputError: not a number (also too large for a float), NaN or infinite; the
            message names ``what``.
    """
    suffix = f" ({unit})" if unit else ""
    try:
        v = _number(value)
    except (TypeError, ValueError, OverflowError) as e:
        raise InvalidInputError(
            f"{what} must be a finite number{suffix}, got {_shown(value)}"
        ) from e
    if not math.isfinite(v):
        raise InvalidInputError(f"{what} must be finite{suffix}, got {_shown(value)}")
    return v


def finite_angle(value: float, what: str = "angle") -> float:
    """Return ``value`` (radians) as a float; :class:`InvalidInputError` unless finite."""
    return finite_number(value, what, "rad")


def _unit(values: tuple[float, ...], what: str, kind: str) -> tuple[float, ...]:
    """Normalise a finite vector robustly: scale by its largest magnitude, then by its norm."""
    scale = max(abs(v) for v in values)
    if scale == 0.0:
        raise InvalidInputError(f"{what} must be a non-zero {kind}, got {_shown(values)}")
    scaled = [v / scale for v in values]  # largest entry +-1: the norm is in [1, 2]
    norm = math.sqrt(sum(v * v for v in scaled))
    return tuple(v / norm for v in scaled)


def normalized_quaternion(q: Sequence[float]) -> Quaternion:
    """Return ``q`` ``(x, y, z, w)`` scaled to unit length.

    Raises:
        InvalidInputError: ``q`` is not 4 finite numbers, or all four are zero.
    """
    x, y, z, w = _unit(_finite_tuple(q, 4, "orientation"), "orientation", "quaternion")
    return (x, y, z, w)


def quaternion_from_yaw(yaw_rad: float) -> Quaternion:
    """Return the unit quaternion ``(x, y, z, w)`` of a rotation by ``yaw_rad`` about +z.

    Raises:
        InvalidInputError: ``yaw_rad`` is not a finite number.
    """
    half = 0.5 * finite_angle(yaw_rad, "yaw_rad")
    return (0.0, 0.0, math.sin(half), math.cos(half))


def quaternion_from_axis_angle(axis: Sequence[float], angle_rad: float) -> Quaternion:
    """Return the unit quaternion of a rotation by ``angle_rad`` about ``axis`` (any length).

    Raises:
        InvalidInputError: a non-finite axis or angle, or a zero axis.
    """
    a = _unit(_finite_tuple(axis, 3, "axis"), "rotation axis", "vector")
    half = 0.5 * finite_angle(angle_rad, "angle_rad")
    s = math.sin(half)
    return (a[0] * s, a[1] * s, a[2] * s, math.cos(half))


def yaw_from_quaternion(q: Sequence[float]) -> float:
    """Return the rotation about +z (radians, in (-pi, pi]) of quaternion ``(x, y, z, w)``.

    For a general rotation this is the yaw of its z-y-x Euler decomposition.
    """
    x, y, z, w = (float(v) for v in q)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


# pinocchio.Quaternion's product with the conversion from and to tuples: 3.6-3.7 us against
# 0.91-0.94 us here; scipy's Rotation 36 us (bench/dependencies.py).
def quaternion_multiply(a: Sequence[float], b: Sequence[float]) -> Quaternion:
    """Return the Hamilton product ``a * b`` of two ``(x, y, z, w)`` quaternions."""
    ax, ay, az, aw = (float(v) for v in a)
    bx, by, bz, bw = (float(v) for v in b)
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def quaternion_conjugate(q: Sequence[float]) -> Quaternion:
    """Return the conjugate (the inverse of a unit quaternion)."""
    x, y, z, w = (float(v) for v in q)
    return (-x, -y, -z, w)


def rotation_matrix(q: Sequence[float]) -> np.ndarray:
    """Return the 3x3 rotation matrix of the unit quaternion ``(x, y, z, w)``."""
    x, y, z, w = (float(v) for v in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_from_matrix(m: np.ndarray) -> Quaternion:
    """Return the unit quaternion ``(x, y, z, w)`` (w >= 0) of a 3x3 rotation matrix."""
    m = np.asarray(m, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = (0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s)
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = ((m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = ((m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s)
    if q[3] < 0:
        q = (-q[0], -q[1], -q[2], -q[3])
    n = math.sqrt(sum(v * v for v in q))
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def normalize_angle(angle_rad: float) -> float:
    """Wrap an angle to (-pi, pi]."""
    a = math.fmod(float(angle_rad) + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


@dataclass(frozen=True)
class Pose:
    """A rigid transform: ``position`` in metres and unit ``orientation`` quaternion (x, y, z, w).

    The frame is the one the caller's variable name says (``pose_in_world``). The quaternion is
    normalised on construction (any finite non-zero magnitude, see :func:`normalized_quaternion`).

    Raises:
        InvalidInputError: a coordinate that is not finite or exceeds :data:`MAX_COORDINATE_M`
            in magnitude; a quaternion that is not finite or is all zeros.
    """

    position: Vector3 = (0.0, 0.0, 0.0)
    orientation: Quaternion = IDENTITY_QUATERNION

    def __post_init__(self) -> None:
        position = _coordinates(self.position, "position")
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "orientation", normalized_quaternion(self.orientation))

    @classmethod
    def from_xyz_yaw(cls, x: float, y: float, z: float = 0.0, yaw_rad: float = 0.0) -> Pose:
        """Build a pose from a position (m) and a rotation ``yaw_rad`` about +z.

        Raises:
            InvalidInputError: a non-finite or too large coordinate, a non-finite yaw.
        """
        return cls((x, y, z), quaternion_from_yaw(yaw_rad))

    @classmethod
    def from_matrix(cls, matrix: np.ndarray) -> Pose:
        """Build a pose from a 4x4 homogeneous transform."""
        m = np.asarray(matrix, dtype=float)
        if m.shape != (4, 4):
            raise InvalidInputError(f"expected a 4x4 matrix, got shape {m.shape}")
        return cls(tuple(m[:3, 3]), quaternion_from_matrix(m[:3, :3]))

    @property
    def x(self) -> float:
        """The x coordinate, m."""
        return self.position[0]

    @property
    def y(self) -> float:
        """The y coordinate, m."""
        return self.position[1]

    @property
    def z(self) -> float:
        """The z coordinate, m."""
        return self.position[2]

    @property
    def yaw(self) -> float:
        """The rotation about +z, radians in (-pi, pi]."""
        return yaw_from_quaternion(self.orientation)

    def matrix(self) -> np.ndarray:
        """Return the 4x4 homogeneous transform."""
        m = np.eye(4)
        m[:3, :3] = rotation_matrix(self.orientation)
        m[:3, 3] = self.position
        return m

    # Neither pinocchio nor scipy here (bench/dependencies.py, one pose per call, the common
    # case): pinocchio's SE3 product takes 0.6 us, but converting our checked Pose to an SE3 and
    # back makes `@` 8.8-9.1 us against 12.0-12.4 us here (inverse 7.7 vs 11.8-11.9 us), a
    # saving of 1.6-2.2 % of a 4-set table setting, while importing pinocchio into the core
    # (costmaps, logic, this module) costs 64-67 ms more; scipy's Rotation is slower than this
    # code in every case (`@` with the conversion: 59-60 us). The formulas below on Python
    # floats instead of 3x3 arrays gain more than pinocchio: `@` 7.0 us, inverse 6.0-6.1 us.
    def inverse(self) -> Pose:
        """Return the inverse transform."""
        q_inv = quaternion_conjugate(self.orientation)
        p = -rotation_matrix(q_inv) @ np.asarray(self.position)
        return Pose(tuple(p), q_inv)

    def __matmul__(self, other: Pose) -> Pose:
        """Compose: ``a_in_world @ b_in_a`` gives ``b_in_world``."""
        p = rotation_matrix(self.orientation) @ np.asarray(other.position) + self.position
        return Pose(tuple(p), quaternion_multiply(self.orientation, other.orientation))

    def transform_point(self, point: Sequence[float] | np.ndarray) -> np.ndarray:
        """Map a point ``(x, y, z)`` (m) given in this pose's frame to the parent frame.

        Returns:
            The point in the parent frame, shape ``(3,)``, m.
        """
        p = np.asarray(_finite_tuple(point, 3, "point"))
        return rotation_matrix(self.orientation) @ p + np.asarray(self.position)

    def distance_to(self, other: Pose) -> float:
        """Euclidean distance between the positions, m."""
        return math.dist(self.position, other.position)

    def angle_to(self, other: Pose) -> float:
        """Rotation angle between the orientations, radians in [0, pi]."""
        dot = abs(sum(a * b for a, b in zip(self.orientation, other.orientation, strict=True)))
        return 2.0 * math.acos(min(1.0, dot))

    def is_close(
        self, other: Pose, position_tol_m: float = 1e-6, angle_tol_rad: float = 1e-6
    ) -> bool:
        """Whether both poses agree within the tolerances."""
        return self.distance_to(other) <= position_tol_m and self.angle_to(other) <= angle_tol_rad

    def to_dict(self) -> dict[str, list[float]]:
        """JSON-friendly form: ``{"position": [x, y, z], "orientation": [qx, qy, qz, qw]}``."""
        return {"position": list(self.position), "orientation": list(self.orientation)}
