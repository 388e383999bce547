"""Semantic maps: an environment URDF's links, their collision boxes and its support surfaces.

Everything here comes from the URDF (forward kinematics at zero joint values), not from a
simulator, so it works for any number of joints (pybullet 3.2.7 fails ``getLinkState`` on
bodies with 128 or more joints). The environment's root frame is the world frame.

A :class:`Surface` is the TRUE rectangle of a support link's collision geometry, collision
origin offset included: the IAI kitchen's ``sink_area_surface`` link sits at (1.535, 0.29) but
its box, offset by (0, -0.225) in the link frame yawed 180 deg, is centred at (1.535, 0.515).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..errors import ModelLoadError, UnknownNameError
from ..pose import Pose, normalize_angle, quaternion_from_yaw, rotation_matrix
from ..typing import vector3
from .geometry import (
    Aabb,
    OrientedBox,
    box_points,
    cylinder_points,
    sphere_points,
    transform_points,
)
from .urdf import Geometry, PackageMap, UrdfModel, read_urdf

SURFACE_SUFFIX = "_surface"
"""Links whose name ends with this are support surfaces unless the caller lists them."""


@dataclass(frozen=True)
class Surface:
    """A horizontal support rectangle in the world frame.

    Attributes:
        name: The link's name.
        center_xy_in_world: Rectangle centre (x, y), m.
        yaw_rad: Rotation of the rectangle's own frame about world z, radians in (-pi, pi].
        size_xy_m: Extents along the rectangle's own x and y axes, m.
        top_z_m: Height of the top face in the world, m.
        environment: Name of the environment the link belongs to.
    """

    name: str
    center_xy_in_world: tuple[float, float]
    yaw_rad: float
    size_xy_m: tuple[float, float]
    top_z_m: float
    environment: str = ""

    @property
    def pose_in_world(self) -> Pose:
        """The rectangle frame: centre of the top face, z up, x along ``size_xy_m[0]``."""
        x, y = self.center_xy_in_world
        return Pose((x, y, self.top_z_m), quaternion_from_yaw(self.yaw_rad))

    def to_surface_xy(self, x: float, y: float) -> tuple[float, float]:
        """World point (x, y), m, expressed in the rectangle frame (origin at its centre)."""
        dx, dy = x - self.center_xy_in_world[0], y - self.center_xy_in_world[1]
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return (c * dx + s * dy, -s * dx + c * dy)

    def contains_xy(self, x: float, y: float, margin_m: float = 0.0) -> bool:
        """Whether world (x, y) lies inside the rectangle shrunk by ``margin_m`` on every side."""
        u, v = self.to_surface_xy(x, y)
        return (
            abs(u) <= 0.5 * self.size_xy_m[0] - margin_m
            and abs(v) <= 0.5 * self.size_xy_m[1] - margin_m
        )

    def corners_xy_in_world(self) -> np.ndarray:
        """Return the 4 corners (x, y) in the world, counter-clockwise, shape ``(4, 2)``."""
        hx, hy = 0.5 * self.size_xy_m[0], 0.5 * self.size_xy_m[1]
        local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(self.center_xy_in_world)

    def to_dict(self) -> dict[str, object]:
        """JSON form ``{"name", "center": [x, y], "yaw", "size": [sx, sy], "top_z"}``."""
        return {
            "name": self.name,
            "center": list(self.center_xy_in_world),
            "yaw": self.yaw_rad,
            "size": list(self.size_xy_m),
            "top_z": self.top_z_m,
        }


@dataclass(frozen=True)
class EnvironmentLink:
    """A link of an environment: its frame in the world and its collision geometry."""

    name: str
    pose_in_world: Pose
    collisions: tuple[Geometry, ...]


def geometry_points(geometry: Geometry) -> np.ndarray:
    """Points bounding a collision geometry in its own (collision origin) frame, ``(N, 3)``.

    Raises:
        ModelLoadError: a mesh file cannot be read.
    """
    if geometry.kind == "box":
        return box_points(geometry.size_m)
    if geometry.kind == "cylinder":
        return cylinder_points(0.5 * geometry.size_m[0], geometry.size_m[2])
    if geometry.kind == "sphere":
        return sphere_points(0.5 * geometry.size_m[0])
    from .meshes import mesh_hull_points  # trimesh only when a mesh is used

    if geometry.mesh_path is None:
        raise ModelLoadError("mesh geometry without a file")
    return mesh_hull_points(geometry.mesh_path, geometry.size_m)


def _rectangle(name: str, link: EnvironmentLink, environment: str) -> Surface:
    geometries = link.collisions
    if len(geometries) == 1 and geometries[0].kind == "box":
        box_in_world = link.pose_in_world @ geometries[0].origin_in_link
        r = rotation_matrix(box_in_world.orientation)
        up = int(np.argmax(np.abs(r[2])))
        i, j = (up + 1) % 3, (up + 2) % 3
        half = np.asarray(geometries[0].size_m) * 0.5
        yaw = math.atan2(r[1, i], r[0, i])
        center = box_in_world.position
        top = center[2] + float(np.abs(r[2]) @ half)
        size = (float(2 * half[i]), float(2 * half[j]))
    else:
        yaw = link.pose_in_world.yaw
        frame = Pose((0.0, 0.0, 0.0), quaternion_from_yaw(yaw))
        points = np.vstack(
            [
                transform_points(link.pose_in_world @ g.origin_in_link, geometry_points(g))
                for g in geometries
            ]
        )
        local = Aabb.of_points(transform_points(frame.inverse(), points))
        center = tuple(frame.transform_point(local.center_m))
        size = (local.size_m[0], local.size_m[1])
        top = float(points[:, 2].max())
    yaw = normalize_angle(yaw)
    if yaw <= -math.pi + 1e-9:  # a half turn reads as +pi, whatever the rounding
        yaw = math.pi
    return Surface(name, (float(center[0]), float(center[1])), yaw, size, top, environment)


class SemanticMap:
    """An environment read from a URDF: links with world poses, boxes, support surfaces."""

    def __init__(
        self,
        model: UrdfModel,
        *,
        name: str | None = None,
        surface_links: Iterable[str] | None = None,
    ) -> None:
        """Build the map of ``model`` placed at the world origin.

        Args:
            model: The parsed environment URDF.
            name: The environment's name (default: the URDF's robot name).
            surface_links: The links to treat as support surfaces; default: every link whose
                name ends with ``"_surface"`` and that has collision geometry.

        Raises:
            UnknownNameError: a listed surface link does not exist.
            ModelLoadError: a listed surface link has no collision geometry.
        """
        self.model = model
        self.name = name or model.name
        self.links: Mapping[str, EnvironmentLink] = MappingProxyType(
            {
                n: EnvironmentLink(n, link.pose_in_root, link.collisions)
                for n, link in model.links.items()
            }
        )
        if surface_links is None:
            chosen = [
                n
                for n, link in self.links.items()
                if n.endswith(SURFACE_SUFFIX) and link.collisions
            ]
        else:
            chosen = list(surface_links)
            for n in chosen:
                if not model.link(n).collisions:
                    raise ModelLoadError(f"surface link '{n}' of {self.name} has no collision")
        self.surfaces: Mapping[str, Surface] = MappingProxyType(
            {n: _rectangle(n, self.links[n], self.name) for n in chosen}
        )
        self._boxes: dict[str, tuple[OrientedBox, ...]] = {}

    @classmethod
    def from_urdf(
        cls,
        path: str | os.PathLike[str],
        packages: PackageMap | None = None,
        *,
        name: str | None = None,
        surface_links: Iterable[str] | None = None,
    ) -> SemanticMap:
        """Read ``path`` (resolving ``package://`` through ``packages``) and build its map."""
        return cls(read_urdf(Path(path), packages), name=name, surface_links=surface_links)

    def surface(self, name: str) -> Surface:
        """Return the surface called ``name``; :class:`UnknownNameError` lists the known ones."""
        try:
            return self.surfaces[name]
        except KeyError:
            raise UnknownNameError("surface", name, self.surfaces) from None

    def link_boxes(self, link_name: str) -> tuple[OrientedBox, ...]:
        """Boxes in the world bounding each collision geometry of a link (memoised).

        A primitive's box is exact; a mesh gets the box of its vertices in the mesh frame.
        """
        if link_name not in self._boxes:
            link = self.links.get(link_name)
            if link is None:
                raise UnknownNameError(f"link of {self.name}", link_name, self.links)
            boxes = []
            for g in link.collisions:
                local = Aabb.of_points(geometry_points(g))
                half = vector3(0.5 * s for s in local.size_m)
                box_in_geometry = OrientedBox(Pose(local.center_m), half)
                boxes.append(box_in_geometry.transformed(link.pose_in_world @ g.origin_in_link))
            self._boxes[link_name] = tuple(boxes)
        return self._boxes[link_name]

    def surface_below(self, x: float, y: float, below_z_m: float = math.inf) -> Surface | None:
        """Return the highest surface containing (x, y) whose top is below ``below_z_m``."""
        best: Surface | None = None
        for s in self.surfaces.values():
            if (
                s.top_z_m < below_z_m
                and s.contains_xy(x, y)
                and (best is None or s.top_z_m > best.top_z_m)
            ):
                best = s
        return best
