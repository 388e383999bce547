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
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import ModelLoadError, UnknownNameError
from ..pose import Pose, normalize_angle, quaternion_from_yaw, rotation_matrix
from ..typing import SurfaceShape, vector3
from .geometry import (
    Aabb,
    OrientedBox,
    box_points,
    cylinder_points,
    sphere_points,
    transform_points,
)
from .regions import (
    SURFACE_BAND_M,
    SurfaceRegion,
    bounding_rectangle,
    element_top,
    link_region,
    rectangle_region,
)
from .urdf import Geometry, PackageMap, UrdfModel, read_urdf

SURFACE_SUFFIX = "_surface"
"""Links whose name ends with this are support surfaces unless the caller lists them."""


@dataclass(frozen=True)
class Surface:
    """A horizontal support surface in the world frame: a 2-D region at a height.

    The region (:mod:`.regions`) is the top of the link's collision geometry: a rectangle for
    one box, a disc for a cylinder, a union (L-shapes, gaps) or a mesh's upward faces; it may
    have holes. The rectangle fields are the region's frame: for a box its own rectangle, for
    any other shape its minimum-area bounding rectangle (x axis nearest the link's), which
    gives the "long axis" of the closest-edge rule and the table-setting rows.

    Attributes:
        name: The link's name.
        center_xy_in_world: Rectangle centre (x, y), m.
        yaw_rad: Rotation of the rectangle's own frame about world z, radians in (-pi, pi].
        size_xy_m: Extents along the rectangle's own x and y axes, m.
        top_z_m: Height of the top face in the world, m.
        environment: Name of the environment the link belongs to.
        support_region: The support region (:attr:`region`); default: the rectangle itself.
        level: 0 for the lowest surface under the same footprint, 1 for the next (a shelf's
            boards 0, 1, 2 from the bottom).
        parent_link: The link the surface link hangs from (the furniture body whose top it
            annotates), or None.
    """

    name: str
    center_xy_in_world: tuple[float, float]
    yaw_rad: float
    size_xy_m: tuple[float, float]
    top_z_m: float
    environment: str = ""
    support_region: SurfaceRegion | None = field(default=None, compare=False, repr=False)
    level: int = 0
    parent_link: str | None = None

    def __post_init__(self) -> None:
        if self.support_region is None:
            rectangle = rectangle_region(
                self.center_xy_in_world, self.yaw_rad, self.size_xy_m, self.top_z_m
            )
            object.__setattr__(self, "support_region", rectangle)

    @property
    def region(self) -> SurfaceRegion:
        """The support region (the rectangle unless the link's geometry says otherwise)."""
        assert self.support_region is not None  # set by __post_init__
        return self.support_region

    @property
    def shape(self) -> SurfaceShape:
        """The region's kind: ``"box"``, ``"disc"``, ``"union"`` or ``"mesh"``."""
        return self.region.kind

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
        """Whether world (x, y) lies inside the region, at least ``margin_m`` inside its edges."""
        if self.region.kind != "box":
            return self.region.contains_xy(x, y, margin_m)
        u, v = self.to_surface_xy(x, y)
        return (
            abs(u) <= 0.5 * self.size_xy_m[0] - margin_m
            and abs(v) <= 0.5 * self.size_xy_m[1] - margin_m
        )

    def corners_xy_in_world(self) -> np.ndarray:
        """Return the rectangle's 4 corners (x, y) in the world, counter-clockwise, ``(4, 2)``."""
        hx, hy = 0.5 * self.size_xy_m[0], 0.5 * self.size_xy_m[1]
        local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(self.center_xy_in_world)

    def to_dict(self) -> dict[str, object]:
        """JSON form: the rectangle frame and the region.

        ``{"name", "center": [x, y], "yaw", "size": [sx, sy], "top_z", "shape", "vertex_count",
        "area" (m^2), "height" (m, = top_z), "level", "outline": [ring, ...],
        "holes": [ring, ...]}``, rings as ``[[x, y], ...]`` in the world, m.
        """
        return {
            "name": self.name,
            "center": list(self.center_xy_in_world),
            "yaw": self.yaw_rad,
            "size": list(self.size_xy_m),
            "top_z": self.top_z_m,
            "shape": self.shape,
            "vertex_count": self.region.vertex_count,
            "area": self.region.area_m2,
            "height": self.top_z_m,
            "level": self.level,
            **self.region.to_json(),
        }


@dataclass(frozen=True)
class EnvironmentLink:
    """A link of an environment: its frame in the world and its collision geometry."""

    name: str
    pose_in_world: Pose
    collisions: tuple[Geometry, ...]


def geometry_points(geometry: Geometry, *, hull: bool = True) -> np.ndarray:
    """Points bounding a collision geometry in its own (collision origin) frame, ``(N, 3)``.

    ``hull=False``: for extents only, a mesh may give all its vertices (the same extremes in
    every direction; an STL file is then read without trimesh: :func:`.meshes.mesh_extreme_points`).

    Raises:
        ModelLoadError: a mesh file cannot be read.
    """
    if geometry.kind == "box":
        return box_points(geometry.size_m)
    if geometry.kind == "cylinder":
        return cylinder_points(0.5 * geometry.size_m[0], geometry.size_m[2])
    if geometry.kind == "sphere":
        return sphere_points(0.5 * geometry.size_m[0])
    from .meshes import mesh_extreme_points, mesh_hull_points  # trimesh only when needed

    if geometry.mesh_path is None:
        raise ModelLoadError("mesh geometry without a file")
    if not hull:
        return mesh_extreme_points(geometry.mesh_path, geometry.size_m)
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


def _surface(name: str, link: EnvironmentLink, environment: str, parent: str | None) -> Surface:
    """The surface of a link: its region, and the rectangle frame of that region."""
    region = link_region(link.pose_in_world, link.collisions)
    if region is None:
        raise ModelLoadError(
            f"surface link '{name}' of {environment} has no upward face (a sphere, a box or"
            " cylinder tilted more than 10 deg): nothing can rest on it"
        )
    if region.kind == "box" and region.flat:  # its own rectangle, not the link's other parts
        (top_box,) = [
            g
            for g in link.collisions
            if g.kind == "box"
            and (t := element_top(g, link.pose_in_world @ g.origin_in_link)) is not None
            and t.top_z_m >= region.top_z_m - SURFACE_BAND_M
        ]
        rectangle = _rectangle(name, replace(link, collisions=(top_box,)), environment)
        return replace(rectangle, support_region=region, parent_link=parent)
    centre, yaw, size = bounding_rectangle(region, link.pose_in_world.yaw)
    yaw = normalize_angle(yaw)
    if yaw <= -math.pi + 1e-9:
        yaw = math.pi
    return Surface(name, centre, yaw, size, region.top_z_m, environment, region, 0, parent)


SUPPORT_OVERLAP = 0.25
"""The share of an object's footprint a surface must cover to support it."""

#: Surfaces sharing less than this area (m^2) do not stand under one another (touching edges).
LEVEL_OVERLAP_M2 = 1e-4


def with_levels(surfaces: Iterable[Surface]) -> list[Surface]:
    """The surfaces with their :attr:`Surface.level`: how many lower surfaces they overlap.

    Surfaces overlap when their regions share at least :data:`LEVEL_OVERLAP_M2` of area; a
    lower one is at least 1 mm lower. A shelf's boards get 0, 1, 2 from the bottom; a table
    beside a counter 0.
    """
    items = list(surfaces)
    out = []
    for s in items:
        below = {
            round(t.top_z_m, 3)
            for t in items
            if t.top_z_m < s.top_z_m - 1e-3
            and s.region.overlaps_area_m2(t.region) >= LEVEL_OVERLAP_M2
        }
        out.append(replace(s, level=len(below)))
    return out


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
        parents = {j.child: j.parent for j in model.joints}
        surfaces = [_surface(n, self.links[n], self.name, parents.get(n)) for n in chosen]
        self.surfaces: Mapping[str, Surface] = MappingProxyType(
            {s.name: s for s in with_levels(surfaces)}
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
                local = Aabb.of_points(geometry_points(g, hull=False))
                half = vector3(0.5 * s for s in local.size_m)
                box_in_geometry = OrientedBox(Pose(local.center_m), half)
                boxes.append(box_in_geometry.transformed(link.pose_in_world @ g.origin_in_link))
            self._boxes[link_name] = tuple(boxes)
        return self._boxes[link_name]

    def surface_under(self, footprint_xy: Any, below_z_m: float = math.inf) -> Surface | None:
        """The highest surface under a footprint (a shapely polygon in the world), m.

        The surface's top is at most ``below_z_m`` and its region covers at least
        :data:`SUPPORT_OVERLAP` of the footprint's area: a plate bridging a counter's gap, or
        centred over a sink cut-out, still stands on the counter.
        """
        area = float(footprint_xy.area)
        best: Surface | None = None
        for s in self.surfaces.values():
            if s.top_z_m > below_z_m or (best is not None and s.top_z_m <= best.top_z_m):
                continue
            if area <= 0.0:
                covered = s.region.contains_shape(footprint_xy)
            else:
                covered = s.region.overlap_area_m2(footprint_xy) >= SUPPORT_OVERLAP * area
            if covered:
                best = s
        return best

    def surface_below(self, x: float, y: float, below_z_m: float = math.inf) -> Surface | None:
        """Return the highest surface holding (x, y) with its top at most ``below_z_m``, m.

        The support of an object whose bottom is at ``below_z_m`` (a shelf's lower board,
        not the ones above it), or None.
        """
        best: Surface | None = None
        for s in self.surfaces.values():
            if (
                s.top_z_m <= below_z_m
                and s.contains_xy(x, y)
                and (best is None or s.top_z_m > best.top_z_m)
            ):
                best = s
        return best
