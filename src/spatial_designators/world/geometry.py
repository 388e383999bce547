"""Boxes and point sets for collision geometry (metres, frames named by the caller).

An :class:`OrientedBox` is a box with its own centre pose; an :class:`Aabb` is an axis-aligned
box in the frame the caller names (usually the world). Shapes are summarised by the points of
their convex hull (``points_in_*`` arrays of shape ``(N, 3)``): the lowest point after a rotation
gives the resting height, the extreme points give bounding boxes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from ..pose import Pose, Vector3, rotation_matrix
from ..typing import vector3

MAX_MODEL_LENGTH_M = 1.0e3
"""The largest coordinate magnitude or size (m) accepted from a model or scene file: URDF
origins and geometry sizes, mesh vertices and scales, scene positions. A kilometre is far beyond
any household scene, and pybullet's single-precision floats still resolve 0.1 mm there."""

# Points on a cylinder's rim per circle. A multiple of 4, so that the +-x and +-y extremes are
# exact; a tilted cylinder's extent is under-estimated by at most r * (1 - cos(pi / 32)) = 0.5 %.
CYLINDER_RIM_POINTS = 32


@dataclass(frozen=True)
class Aabb:
    """An axis-aligned box, ``min_m`` and ``max_m`` corners in metres, in the caller's frame."""

    min_m: Vector3
    max_m: Vector3

    @property
    def center_m(self) -> Vector3:
        """The centre point, m."""
        return vector3(0.5 * (a + b) for a, b in zip(self.min_m, self.max_m, strict=True))

    @property
    def size_m(self) -> Vector3:
        """The extents along x, y, z, m."""
        return vector3(b - a for a, b in zip(self.min_m, self.max_m, strict=True))

    def contains_xy(self, x: float, y: float, margin_m: float = 0.0) -> bool:
        """Whether the point ``(x, y)`` lies in the box's x-y footprint grown by ``margin_m``."""
        return (
            self.min_m[0] - margin_m <= x <= self.max_m[0] + margin_m
            and self.min_m[1] - margin_m <= y <= self.max_m[1] + margin_m
        )

    def to_list(self) -> list[list[float]]:
        """JSON form ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]``."""
        return [list(self.min_m), list(self.max_m)]

    @classmethod
    def of_points(cls, points: np.ndarray) -> Aabb:
        """Return the smallest box holding ``points`` (shape ``(N, 3)``, N >= 1)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        if len(pts) == 0:
            raise InvalidInputError("cannot bound an empty point set")
        (x0, y0, z0), (x1, y1, z1) = pts.min(axis=0).tolist(), pts.max(axis=0).tolist()
        return cls((x0, y0, z0), (x1, y1, z1))


@dataclass(frozen=True)
class OrientedBox:
    """A box given by its centre pose and half extents along the centre frame's axes.

    ``center`` is expressed in the frame the holder names: for an object's own box it is the
    offset of the box centre from the object frame (``box_in_object``); for a link's collision
    box it is the box in the world (``box_in_world``).
    """

    center: Pose
    half_extents_m: Vector3

    @property
    def size_m(self) -> Vector3:
        """Full extents along the box's own x, y, z, m."""
        return vector3(2.0 * h for h in self.half_extents_m)

    def corners(self) -> np.ndarray:
        """Return the 8 corners, shape ``(8, 3)``, in the frame ``center`` is expressed in."""
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        local = signs * np.asarray(self.half_extents_m)
        return transform_points(self.center, local)

    def transformed(self, frame: Pose) -> OrientedBox:
        """Return the same box expressed in the parent of ``frame`` (``frame @ center``)."""
        return OrientedBox(frame @ self.center, self.half_extents_m)

    def aabb(self) -> Aabb:
        """Return the axis-aligned box holding this box, in the frame of ``center``."""
        return Aabb.of_points(self.corners())


def transform_points(pose: Pose, points: np.ndarray) -> np.ndarray:
    """Map points (shape ``(N, 3)``, m) from ``pose``'s frame to its parent frame."""
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    return pts @ rotation_matrix(pose.orientation).T + np.asarray(pose.position)


def box_points(size_m: Sequence[float]) -> np.ndarray:
    """Return the 8 corners of a box of full ``size_m`` centred at the origin, ``(8, 3)``."""
    return OrientedBox(Pose(), vector3(0.5 * float(s) for s in size_m)).corners()


def cylinder_points(radius_m: float, length_m: float) -> np.ndarray:
    """Rim points of a z-axis cylinder centred at the origin, shape ``(2 * 32, 3)``."""
    angles = np.arange(CYLINDER_RIM_POINTS) * (2.0 * math.pi / CYLINDER_RIM_POINTS)
    ring = np.stack([radius_m * np.cos(angles), radius_m * np.sin(angles)], axis=1)
    ring = np.round(ring, 15)  # exact zeros at the axes
    half = 0.5 * length_m
    top = np.column_stack([ring, np.full(len(ring), half)])
    bottom = np.column_stack([ring, np.full(len(ring), -half)])
    return np.vstack([top, bottom])


def sphere_points(radius_m: float) -> np.ndarray:
    """Points bounding a sphere centred at the origin: its 6 poles and 3 great circles."""
    circle = cylinder_points(radius_m, 0.0)[:CYLINDER_RIM_POINTS, :2]
    zeros = np.zeros((len(circle), 1))
    xy = np.hstack([circle, zeros])
    xz = np.hstack([circle[:, :1], zeros, circle[:, 1:]])
    yz = np.hstack([zeros, circle])
    return np.vstack([xy, xz, yz])


def box_of_points(points: np.ndarray) -> OrientedBox:
    """Return the box aligned with the points' frame that holds them (centre + half extents)."""
    aabb = Aabb.of_points(points)
    half = vector3(0.5 * s for s in aabb.size_m)
    return OrientedBox(Pose(aabb.center_m), half)


def lowest_z(points: np.ndarray, orientation: Sequence[float]) -> float:
    """Return the lowest z (m) of ``points`` ``(N, 3)`` after rotating them by ``orientation``."""
    r = rotation_matrix(orientation)
    return float((np.asarray(points) @ r[2]).min())


def read_only(array: np.ndarray) -> np.ndarray:
    """Return ``array`` as a float64 array that cannot be written to."""
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out
