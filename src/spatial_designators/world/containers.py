"""Container interiors: where an object rests inside a tray, a drawer or a sink basin.

A container is an object whose type has an interior (the built-in ``tray``) or an environment
link the scene names as one (``"containers": ["drawer_link", "sink_area_sink"]``). Its
interior is computed from its collision geometry, world x-y plane, metres:

1. **the floor**: the upward faces (:mod:`.regions`: a box's top face, an upright cylinder's top
   disc, a mesh's upward triangles) of its lowest band: within :data:`FLOOR_BAND_M` of the
   lowest upward face (a drawer's bottom board, a basin's bottom, the tray's bottom box);
2. **minus the walls' footprints**: every element (for a link's mesh every triangle) that
   reaches more than :data:`ABOVE_M` above the floor is cut out (the tray's rim walls standing on
   its bottom, a drawer's front panel);
3. **walled**: only the parts of what is left whose outline lies, for at least
   :data:`WALLED_SHARE` of its length, within :data:`WALL_GAP_M` of geometry rising at least
   :data:`MIN_WALL_HEIGHT_M` above the floor. A solid (a plate, the built-in bowl: one cylinder)
   has a top but nothing around it, so no interior.

A floor in steps within the band is taken at its highest step (the IAI kitchen's drawer
bottoms have one of 2.8 mm: an object over the lower step rests that much above it). When the
lowest band is not walled the next band up is tried (at most :data:`MAX_BANDS`). An
object's meshes count as solid convex hulls, since pybullet collides with a movable body's mesh
as its hull (a scanned bowl has no interior); an environment link's meshes are static triangle
meshes in pybullet, so each triangle counts (the IAI kitchen's ``sink_area_sink`` basin: its
bottom at z = 0.6713 m, 0.389 x 0.287 m).

A world's container links are declared with :func:`declare_container_links` (the scene file's
``containers`` key); each must have an interior. Computing one costs a shapely shape per
mesh triangle (the IAI basin's 428 triangles: 30 ms), once per declaration.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely
import shapely.affinity

from ..errors import InvalidInputError, UnknownNameError
from ..pose import Pose, rotation_matrix
from ..typing import SurfaceShape
from .geometry import box_points, cylinder_points, sphere_points, transform_points
from .regions import MAX_TILT_RAD, SurfaceRegion, bounding_rectangle, element_top
from .urdf import Geometry

if TYPE_CHECKING:
    from .object_types import ObjectShape
    from .semantic_map import SemanticMap
    from .world import World

FLOOR_BAND_M = 0.005
"""Upward faces this close above the lowest one form the floor, m."""
ABOVE_M = 0.001
"""Geometry reaching more than this above the floor's top is cut out of it, m."""
MIN_WALL_HEIGHT_M = 0.01
"""A wall rises at least this far above the floor, m."""
WALL_GAP_M = 0.002
"""An interior's outline within this of a wall is walled there, m."""
WALLED_SHARE = 0.75
"""The share of an interior's outline that must be walled (a tray open on one long side is
not a container; a drawer, a basin, a tray are walled all round)."""
MIN_AREA_M2 = 1e-4
"""Interior parts smaller than this (1 cm^2) are dropped, m^2."""
SLIVER_M = 5e-4
"""Parts of an interior thinner than twice this are dropped (gaps between wall triangles), m;
floor faces closer than twice this are welded into one (a drawer's bottom in two patches)."""
MAX_BANDS = 8
"""How many floor bands (from the lowest up) are tried."""

_UP_COS = math.cos(MAX_TILT_RAD)
#: The world attribute holding the declared container links (name -> Interior).
_DECLARED = "_container_interiors"


class NoInteriorError(InvalidInputError):
    """A container names an object or link whose geometry has no interior.

    Attributes:
        container: The object or link name.
        reason: Why (its type, what its geometry lacks).
    """

    def __init__(self, container: str, reason: str) -> None:
        self.container = container
        self.reason = reason
        super().__init__(f"'{container}' has no interior: {reason}")


@dataclass(frozen=True)
class Interior:
    """A container's interior: where an object may rest inside it.

    Attributes:
        container: The container's name (an object or an environment link).
        region: The floor inside the walls, world x-y (or the object frame's for a type), at
            ``region.top_z_m`` = :attr:`bottom_z_m`; kind ``"mesh"`` when a mesh gave it.
        bottom_z_m: The height of its floor (the highest point of the floor's faces), m.
        wall_top_z_m: The highest top of the walls around it (the rim), m.
        yaw_rad: The x axis of its minimum-area bounding rectangle (the one nearest the
            container's own yaw), radians.
        size_xy_m: That rectangle's extents along its x and y, m.
    """

    container: str
    region: SurfaceRegion
    bottom_z_m: float
    wall_top_z_m: float
    yaw_rad: float
    size_xy_m: tuple[float, float]

    @property
    def depth_m(self) -> float:
        """How far the rim rises above the floor, m."""
        return self.wall_top_z_m - self.bottom_z_m

    def placed_at(self, pose_in_world: Pose, container: str | None = None) -> Interior:
        """The interior of an upright object at a pose, this being its type's (object frame).

        The region is turned by the pose's yaw and moved by its position; the heights move by
        its z. Only for a pose whose z axis is the world's (:func:`object_interior` handles
        the others).
        """
        yaw = pose_in_world.yaw
        geometry = shapely.affinity.rotate(
            self.region.geometry, yaw, origin=(0.0, 0.0), use_radians=True
        )
        geometry = shapely.affinity.translate(geometry, pose_in_world.x, pose_in_world.y)
        z = pose_in_world.z
        region = SurfaceRegion(
            geometry, self.region.kind, self.region.top_z_m + z, self.region.flat
        )
        return Interior(
            container or self.container,
            region,
            self.bottom_z_m + z,
            self.wall_top_z_m + z,
            math.remainder(self.yaw_rad + yaw, 2.0 * math.pi),
            self.size_xy_m,
        )


@dataclass(frozen=True)
class _Solid:
    """The x-y footprint of one piece of geometry (shapely) and its z range, m."""

    footprint: Any
    low_z_m: float
    high_z_m: float


@dataclass(frozen=True)
class _Face:
    """An upward face: its x-y outline (shapely) and its highest point, m."""

    outline: Any
    top_z_m: float


def _hull(points_xyz: np.ndarray) -> _Solid:
    pts = np.asarray(points_xyz, dtype=float).reshape(-1, 3)
    footprint = shapely.MultiPoint(pts[:, :2]).convex_hull
    return _Solid(footprint, float(pts[:, 2].min()), float(pts[:, 2].max()))


def _element(
    geometry: Geometry, pose_in_frame: Pose, concave_meshes: bool
) -> tuple[list[_Solid], list[_Face]]:
    """The solids and upward faces of one collision element posed in the frame."""
    if geometry.kind == "box":
        solids = [_hull(transform_points(pose_in_frame, box_points(geometry.size_m)))]
    elif geometry.kind == "cylinder":
        points = cylinder_points(0.5 * geometry.size_m[0], geometry.size_m[2])
        solids = [_hull(transform_points(pose_in_frame, points))]
    elif geometry.kind == "sphere":
        solids = [_hull(transform_points(pose_in_frame, sphere_points(0.5 * geometry.size_m[0])))]
        return solids, []
    elif concave_meshes:
        return _mesh_triangles(geometry, pose_in_frame)
    else:  # a movable body's mesh: its convex hull, and the hull's top as its face
        from .meshes import mesh_hull_points

        if geometry.mesh_path is None:
            return [], []
        points = mesh_hull_points(geometry.mesh_path, geometry.size_m)
        solid = _hull(transform_points(pose_in_frame, points))
        return [solid], [_Face(solid.footprint, solid.high_z_m)]
    top = element_top(geometry, pose_in_frame)
    faces = [] if top is None else [_Face(top[0], float(top[1]))]
    return solids, faces


def _mesh_triangles(geometry: Geometry, pose_in_frame: Pose) -> tuple[list[_Solid], list[_Face]]:
    """A static mesh: every triangle is a solid (a wall), the upward ones are faces too."""
    from .meshes import mesh_triangles

    if geometry.mesh_path is None:
        return [], []
    local = mesh_triangles(geometry.mesh_path, geometry.size_m)
    tris = transform_points(pose_in_frame, local.reshape(-1, 3)).reshape(-1, 3, 3)
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        up = normals[:, 2] / lengths
    outlines = shapely.convex_hull(shapely.multipoints(tris[:, :, :2]))
    low, high = tris[:, :, 2].min(axis=1), tris[:, :, 2].max(axis=1)
    solids = [_Solid(o, float(a), float(b)) for o, a, b in zip(outlines, low, high, strict=True)]
    upward = (lengths > 1e-12) & (up >= _UP_COS)
    faces = [_Face(outlines[i], float(high[i])) for i in np.flatnonzero(upward)]
    return solids, faces


def interior_of(
    name: str,
    elements: Iterable[tuple[Geometry, Pose]],
    *,
    concave_meshes: bool,
    preferred_yaw_rad: float = 0.0,
) -> Interior | None:
    """The interior of collision elements (geometry and its pose in the frame), or None.

    See the module docstring for the rule. ``concave_meshes``: a mesh counts triangle by
    triangle (an environment link) instead of as its convex hull (an object).
    ``preferred_yaw_rad`` picks the axis of :attr:`Interior.yaw_rad`.

    Raises:
        ModelLoadError: a mesh file cannot be read.
    """
    solids: list[_Solid] = []
    faces: list[_Face] = []
    kinds = set()
    for geometry, pose in elements:
        s, f = _element(geometry, pose, concave_meshes)
        solids += s
        faces += f
        kinds.add(geometry.kind)
    heights = sorted({round(f.top_z_m, 6) for f in faces})
    tried = 0
    start = -math.inf
    for height in heights:
        if height < start + FLOOR_BAND_M or tried >= MAX_BANDS:
            continue
        start, tried = height, tried + 1
        band = [f for f in faces if height - 1e-6 <= f.top_z_m <= height + FLOOR_BAND_M]
        found = _walled_floor(solids, band)
        if found is not None:
            geometry, bottom_z, wall_top_z = found
            kind: SurfaceShape = "mesh" if "mesh" in kinds else "union"
            region = SurfaceRegion(geometry, kind, bottom_z, kind != "mesh")
            _, yaw, size = bounding_rectangle(region, preferred_yaw_rad)
            return Interior(name, region, bottom_z, wall_top_z, yaw, size)
    return None


def _walled_floor(solids: list[_Solid], band: list[_Face]) -> tuple[Any, float, float] | None:
    """The walled part of one floor band: (geometry, bottom z, rim top), or None."""
    if not band:
        return None
    grown = [f.outline.buffer(SLIVER_M, join_style="mitre") for f in band if f.outline.area > 0]
    floor = shapely.union_all(grown).buffer(-SLIVER_M, join_style="mitre") if grown else None
    if floor is None or floor.is_empty:
        return None
    bottom_z = max(f.top_z_m for f in band)
    x0, y0, x1, y1 = floor.bounds
    box = shapely.box(x0 - WALL_GAP_M, y0 - WALL_GAP_M, x1 + WALL_GAP_M, y1 + WALL_GAP_M)
    near = [s for s in solids if s.high_z_m > bottom_z + ABOVE_M and s.footprint.intersects(box)]
    if not near:
        return None
    above = shapely.union_all([s.footprint for s in near if s.footprint.area > 0.0])
    inside = floor.difference(above) if not above.is_empty else floor
    inside = inside.buffer(-SLIVER_M, join_style="mitre").buffer(SLIVER_M, join_style="mitre")
    walls = [s for s in near if s.high_z_m >= bottom_z + MIN_WALL_HEIGHT_M]
    if not walls:
        return None
    wall_zone = shapely.union_all([s.footprint for s in walls]).buffer(WALL_GAP_M)
    kept = []
    for part in getattr(inside, "geoms", [inside]):
        if not isinstance(part, shapely.Polygon) or part.area < MIN_AREA_M2:
            continue
        outline = part.boundary
        walled = outline.intersection(wall_zone).length
        if walled >= WALLED_SHARE * outline.length:
            kept.append(part)
    if not kept:
        return None
    zone = shapely.union_all(kept).buffer(WALL_GAP_M)
    tops = [s.high_z_m for s in walls if s.footprint.intersects(zone)]
    return shapely.union_all(kept), bottom_z, max(tops) if tops else bottom_z


def type_interior(name: str, shape: ObjectShape) -> Interior | None:
    """The interior of an object type in its own frame, or None.

    From the collision elements of its URDF (meshes as convex hulls); a mesh type (collided
    with as one convex hull) has none.
    """
    if shape.urdf is None:
        return None
    elements = [
        (g, link.pose_in_root @ g.origin_in_link)
        for link in shape.urdf.links.values()
        for g in link.collisions
    ]
    return interior_of(name, elements, concave_meshes=False)


def object_interior(
    name: str, type_interior_in_object: Interior | None, shape: ObjectShape, pose_in_world: Pose
) -> Interior | None:
    """The interior of an object at ``pose_in_world``, from its type's interior, or None.

    An upright object (its z axis the world's, 1e-9) moves its type's interior; a tilted one
    is computed again from its geometry in the world (a tray tilted more than 10 deg has no
    floor facing up, so none).
    """
    if type_interior_in_object is None:
        return None
    r = rotation_matrix(pose_in_world.orientation)
    if r[2, 2] >= 1.0 - 1e-9:
        return type_interior_in_object.placed_at(pose_in_world, name)
    if shape.urdf is None:
        return None
    elements = [
        (g, pose_in_world @ link.pose_in_root @ g.origin_in_link)
        for link in shape.urdf.links.values()
        for g in link.collisions
    ]
    return interior_of(name, elements, concave_meshes=False, preferred_yaw_rad=pose_in_world.yaw)


def link_interior(semantic_map: SemanticMap, link_name: str) -> Interior | None:
    """The interior of an environment link in the world (its meshes triangle by triangle).

    Raises:
        UnknownNameError: the map has no such link.
        ModelLoadError: a mesh file cannot be read.
    """
    link = semantic_map.links.get(link_name)
    if link is None:
        raise UnknownNameError(f"link of {semantic_map.name}", link_name, semantic_map.links)
    elements = [(g, link.pose_in_world @ g.origin_in_link) for g in link.collisions]
    return interior_of(
        link_name, elements, concave_meshes=True, preferred_yaw_rad=link.pose_in_world.yaw
    )


# --- a world's container links -----------------------------------------------------------------


def declare_container_links(world: World, links: Iterable[str]) -> tuple[str, ...]:
    """Declare environment links of ``world`` as containers; return all declared ones.

    Each link's interior is computed now and kept with the world (:func:`container_links`).
    Declaring a link again is a no-op. A copy of the world (``World.copy``) does not keep the
    declarations.

    Raises:
        InvalidInputError: a name is not a non-empty string.
        UnknownNameError: no environment of the world has such a link (the message lists the
            links with collision geometry).
        NoInteriorError: the link's geometry has no walled floor.
    """
    declared = dict(_declared(world))
    for name in links:
        if not isinstance(name, str) or not name:
            raise InvalidInputError(f"a container link must be a non-empty string, got {name!r}")
        if name in declared:
            continue
        semantic_map = _map_with_link(world, name)
        if not semantic_map.links[name].collisions:
            raise NoInteriorError(name, f"link of {semantic_map.name} without collision geometry")
        interior = link_interior(semantic_map, name)
        if interior is None:
            raise NoInteriorError(name, no_interior_reason(f"link of {semantic_map.name}"))
        declared[name] = interior
    setattr(world, _DECLARED, MappingProxyType(declared))
    return tuple(declared)


def container_links(world: World) -> Mapping[str, Interior]:
    """The declared container links of ``world`` and their interiors (world frame), by name.

    The declarations live on the world object (an attribute this module owns) until the
    world gives them a home of their own.
    """
    return _declared(world)


def _declared(world: World) -> Mapping[str, Interior]:
    found = getattr(world, _DECLARED, None)
    return found if isinstance(found, Mapping) else MappingProxyType({})


def _map_with_link(world: World, name: str) -> SemanticMap:
    known: list[str] = []
    for env_name in world.environments:
        semantic_map = world.environment(env_name)
        if name in semantic_map.links:
            return semantic_map
        known += [n for n, link in semantic_map.links.items() if link.collisions]
    raise UnknownNameError("environment link", name, known)


def no_interior_reason(what: str) -> str:
    """Why an object type or link has no interior (for messages), ``what`` naming it."""
    return (
        f"{what}: no upward floor is walled on {100 * WALLED_SHARE:.0f} % of its outline by"
        f" geometry rising {100 * MIN_WALL_HEIGHT_M:.0f} cm above it"
    )
