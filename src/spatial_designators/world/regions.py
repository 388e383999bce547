"""Support regions: the top of a link's collision geometry as a 2-D region at a height.

A :class:`SurfaceRegion` is a polygon (or several, possibly with holes) in the world's (x, y)
plane, metres, built with shapely (GEOS) from the upward faces of a link's collision elements:

* a **box** at any yaw and collision origin: its upward face (the face whose normal is within
  :data:`MAX_TILT_RAD` of world +z), a rectangle;
* a **cylinder** standing up: its top disc, as a polygon of :data:`DISC_SEGMENTS` vertices on
  the rim (inscribed: the region never claims area the disc lacks, it misses 0.16 % of it);
* a **mesh**: the union of its upward-facing triangles in the top height band (trimesh);
* several elements in one link: the union of those whose top lies within
  :data:`SURFACE_BAND_M` of the highest (an L-shaped counter from two boxes, a counter with a
  gap; a table's legs, lower than its top, are not part of it).

Spheres, tilted boxes and lying cylinders have no upward face. Regions may have holes (a ring
of boxes around a sink cut-out). The kind is ``"box"`` for one box, ``"disc"`` for one
cylinder, ``"mesh"`` when a mesh contributes, ``"union"`` otherwise.

Also here: where a footprint's frame may go so that the footprint stays inside a region
(:func:`allowed_region`, an exact erosion by the footprint's convex hull), and the edge a viewer
stands at (:func:`inward_yaw_rad`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from ..errors import ModelLoadError
from ..pose import Pose, rotation_matrix
from ..typing import SurfaceShape
from .geometry import box_points, transform_points
from .urdf import Geometry

SURFACE_BAND_M = 0.01
"""Collision elements (and mesh faces) whose top lies this close to a link's highest top form
its surface, m. Lower ones (a table's legs, a shelf's frame) do not."""
MAX_TILT_RAD = math.radians(10.0)
"""A face whose normal is within this angle of world +z faces up, radians."""
DISC_SEGMENTS = 64
"""Vertices on a disc's rim (a multiple of 4: the +-x and +-y extremes are exact)."""
SIMPLIFY_M = 1e-4
"""Tolerance with which a region's outline is simplified (collinear vertices merged), m."""
LEVEL_M = 1e-4
"""A face whose height varies by at most this is level, m (round-off of its pose)."""
WELD_M = 1e-5
"""Elements of one link closer than twice this are welded into one polygon, m (boxes that
share an edge meet only up to the round-off of their origins)."""
CONTAINS_TOLERANCE_M = 5e-4
"""A footprint counts as inside its region when it is within this of it, m (round-off of the
costmap's cell arithmetic)."""

_UP_COS = math.cos(MAX_TILT_RAD)


@dataclass(frozen=True)
class SurfaceRegion:
    """A support region: polygons in the world (x, y) plane (m) at the height ``top_z_m``.

    Attributes:
        geometry: A shapely ``Polygon`` or ``MultiPolygon``, exterior rings counter-clockwise.
        kind: ``"box"``, ``"disc"``, ``"union"`` or ``"mesh"`` (see the module docstring).
        top_z_m: Height of the region in the world (its highest part), m.
        flat: Whether the whole region lies at ``top_z_m`` (0.1 mm): one box or disc, boxes
            with equal tops; not a mesh top, not a union of tops at several heights.

    Immutable and safe to share between threads (shapely geometries are read-only).
    """

    geometry: Any
    kind: SurfaceShape
    top_z_m: float
    flat: bool = True
    _tolerant: Any = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        geometry = _polygonal(self.geometry)
        object.__setattr__(self, "geometry", geometry)
        tolerant = geometry.buffer(CONTAINS_TOLERANCE_M, join_style="mitre")
        shapely.prepare(tolerant)
        object.__setattr__(self, "_tolerant", tolerant)

    @property
    def polygons(self) -> list[Any]:
        """The region's polygons (one for a connected region)."""
        g = self.geometry
        return list(g.geoms) if isinstance(g, MultiPolygon) else [g]

    @property
    def area_m2(self) -> float:
        """The region's area, m^2 (holes excluded)."""
        return float(self.geometry.area)

    def exteriors_xy(self) -> list[np.ndarray]:
        """Each polygon's outer ring ``(N, 2)``, counter-clockwise, without the closing vertex."""
        return [np.asarray(p.exterior.coords)[:-1] for p in self.polygons]

    def holes_xy(self) -> list[np.ndarray]:
        """Each hole's ring ``(N, 2)``, without the closing vertex, m."""
        return [np.asarray(r.coords)[:-1] for p in self.polygons for r in p.interiors]

    def rings_xy(self) -> list[np.ndarray]:
        """Every ring (outlines and holes): what an even-odd rasteriser needs, m."""
        return self.exteriors_xy() + self.holes_xy()

    @property
    def vertex_count(self) -> int:
        """Vertices of all rings (outlines and holes)."""
        return sum(len(r) for r in self.rings_xy())

    def contains_xy(self, x: float, y: float, margin_m: float = 0.0) -> bool:
        """Whether world (x, y) lies inside the region, at least ``margin_m`` from its boundary."""
        point = shapely.Point(float(x), float(y))
        if margin_m <= 0.0:
            return bool(self._tolerant.covers(point))
        return bool(self.geometry.covers(point)) and (
            float(self.geometry.boundary.distance(point)) >= margin_m
        )

    def contains_shape(self, shape: Any) -> bool:
        """Whether a shapely shape (a footprint in the world) lies inside the region (0.5 mm)."""
        return bool(self._tolerant.covers(shape))

    def overlaps_area_m2(self, other: SurfaceRegion) -> float:
        """The area (m^2) the two regions share in (x, y)."""
        return self.overlap_area_m2(other.geometry)

    def overlap_area_m2(self, shape: Any) -> float:
        """The area (m^2) the region shares with a shapely shape in the world."""
        return float(self.geometry.intersection(shape).area)

    def to_json(self) -> dict[str, Any]:
        """``{"outline": [ring, ...], "holes": [ring, ...]}``, rings as ``[[x, y], ...]`` (m)."""
        return {
            "outline": [r.tolist() for r in self.exteriors_xy()],
            "holes": [r.tolist() for r in self.holes_xy()],
        }


def _polygonal(geometry: Any) -> Any:
    """The polygonal part of a shapely geometry, cleaned, exterior rings counter-clockwise."""
    if geometry.is_empty:
        return Polygon()
    if not geometry.is_valid:
        geometry = shapely.make_valid(geometry)
    parts = [g for g in getattr(geometry, "geoms", [geometry]) if isinstance(g, Polygon)]
    parts += [
        p for g in getattr(geometry, "geoms", []) if isinstance(g, MultiPolygon) for p in g.geoms
    ]
    parts = [orient(p, 1.0) for p in parts if p.area > 0.0]
    if not parts:
        return Polygon()
    return parts[0] if len(parts) == 1 else MultiPolygon(parts)


# --- elements ----------------------------------------------------------------------------------


def _box_top(size_m: Sequence[float], pose_in_world: Pose) -> ElementTop | None:
    """The upward face of a box (full ``size_m``) at ``pose_in_world``, with its height."""
    r = rotation_matrix(pose_in_world.orientation)
    axis = int(np.argmax(np.abs(r[2])))
    if abs(r[2, axis]) < _UP_COS:
        return None
    sign = 1.0 if r[2, axis] > 0 else -1.0
    corners = box_points(size_m)
    face = corners[np.isclose(corners[:, axis], sign * 0.5 * float(size_m[axis]))]
    world = transform_points(pose_in_world, face)
    polygon = shapely.MultiPoint(world[:, :2]).convex_hull
    z = world[:, 2]
    return ElementTop(polygon, float(z.max()), float(z.max() - z.min()))


def _cylinder_top(radius_m: float, length_m: float, pose_in_world: Pose) -> ElementTop | None:
    """The top disc of an upright cylinder, as an inscribed polygon, with its height."""
    r = rotation_matrix(pose_in_world.orientation)
    if abs(r[2, 2]) < _UP_COS:
        return None
    sign = 1.0 if r[2, 2] > 0 else -1.0
    centre = np.asarray(pose_in_world.position) + sign * 0.5 * length_m * r[:, 2]
    angles = np.arange(DISC_SEGMENTS) * (2.0 * math.pi / DISC_SEGMENTS)
    rim = np.column_stack([np.cos(angles), np.sin(angles)]) * radius_m
    rim = np.round(rim, 15) + centre[:2]
    spread = 2.0 * radius_m * math.sqrt(max(0.0, 1.0 - r[2, 2] ** 2))  # a tilted disc's rim
    return ElementTop(Polygon(rim), float(centre[2]) + 0.5 * spread, spread)


def _mesh_top(path: Any, scale: Sequence[float], pose_in_world: Pose) -> ElementTop | None:
    """The union of a mesh's upward triangles in its top band, with the band's height."""
    from .meshes import mesh_triangles  # trimesh only when a mesh is used

    triangles = mesh_triangles(path, scale)  # (T, 3, 3) in the mesh frame
    world = transform_points(pose_in_world, triangles.reshape(-1, 3)).reshape(-1, 3, 3)
    normals = np.cross(world[:, 1] - world[:, 0], world[:, 2] - world[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        up = normals[:, 2] / lengths
    faces = world[(lengths > 1e-12) & (up >= _UP_COS)]
    if len(faces) == 0:
        return None
    top = float(faces[:, :, 2].max())
    in_band = faces[faces[:, :, 2].min(axis=1) >= top - SURFACE_BAND_M]
    band, band_z = in_band[:, :, :2], in_band[:, :, 2]
    union = _triangles_area(band)
    if union.is_empty:
        return None
    spread = top - float(band_z.min())
    return ElementTop(union.simplify(SIMPLIFY_M), top, spread)


def _triangles_area(triangles_xy: np.ndarray) -> Any:
    """The area ``(T, 3, 2)`` triangles cover, m.

    A mesh top is a patch of triangles sharing edges: its outline (and its holes' outlines)
    are the edges only one triangle has, and ``build_area`` turns them into polygons with
    holes in linear time (a 300,000-triangle top: 3.4 s as a union of triangles). When the
    triangles overlap (two layers in the band) the patch's area disagrees with the sum of the
    triangles' and the union is taken instead.
    """
    a, b, c = triangles_xy[:, 0], triangles_xy[:, 1], triangles_xy[:, 2]
    areas = 0.5 * np.abs(
        (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    )
    tris = triangles_xy[areas > 0.0]
    total = float(areas.sum())
    if len(tris) == 0:
        return Polygon()
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])  # (3T, 2, 2)
    edges = np.round(edges, 9)
    flip = (edges[:, 0, 0] > edges[:, 1, 0]) | (
        (edges[:, 0, 0] == edges[:, 1, 0]) & (edges[:, 0, 1] > edges[:, 1, 1])
    )
    edges[flip] = edges[flip][:, ::-1]
    unique, counts = np.unique(edges.reshape(-1, 4), axis=0, return_counts=True)
    outline = unique[counts == 1].reshape(-1, 2, 2)
    patch = shapely.build_area(shapely.multilinestrings(outline)) if len(outline) else Polygon()
    if abs(float(patch.area) - total) <= 1e-6 + 1e-3 * total:
        return patch
    return shapely.union_all(shapely.polygons(tris))


class ElementTop(NamedTuple):
    """The upward face of one collision element.

    Attributes:
        region: Its outline in the world's x-y (shapely), m.
        top_z_m: Its highest point, m.
        spread_m: Its highest minus its lowest point (0 for a level face), m.
    """

    region: Any
    top_z_m: float
    spread_m: float


def element_top(geometry: Geometry, pose_in_world: Pose) -> ElementTop | None:
    """The upward region (shapely, world x-y, m) of one collision element and its height (m).

    ``pose_in_world`` is the element's frame (link frame times collision origin). None when
    the element has no upward face (a sphere, a tilted box, a lying cylinder).

    Raises:
        ModelLoadError: a mesh file cannot be read.
    """
    if geometry.kind == "box":
        return _box_top(geometry.size_m, pose_in_world)
    if geometry.kind == "cylinder":
        return _cylinder_top(0.5 * geometry.size_m[0], geometry.size_m[2], pose_in_world)
    if geometry.kind == "mesh":
        if geometry.mesh_path is None:
            raise ModelLoadError("mesh geometry without a file")
        return _mesh_top(geometry.mesh_path, geometry.size_m, pose_in_world)
    return None


def link_region(link_pose_in_world: Pose, collisions: Iterable[Geometry]) -> SurfaceRegion | None:
    """The support region of a link: its elements' upward faces in the top band (see above).

    None when no element faces up.
    """
    tops: list[tuple[Geometry, ElementTop]] = []
    for g in collisions:
        found = element_top(g, link_pose_in_world @ g.origin_in_link)
        if found is not None:
            tops.append((g, found))
    if not tops:
        return None
    top = max(t.top_z_m for _, t in tops)
    kept = [(g, t) for g, t in tops if t.top_z_m >= top - SURFACE_BAND_M]
    kinds = {g.kind for g, _ in kept}
    kind: SurfaceShape
    if len(kept) == 1 and kinds == {"box"}:
        kind = "box"
    elif len(kept) == 1 and kinds == {"cylinder"}:
        kind = "disc"
    elif "mesh" in kinds:
        kind = "mesh"
    else:
        kind = "union"
    if len(kept) == 1:
        geometry = kept[0][1].region
    else:  # closed by WELD_M: elements that touch (up to round-off) make one polygon
        grown = [t.region.buffer(WELD_M, join_style="mitre") for _, t in kept]
        geometry = shapely.union_all(grown).buffer(-WELD_M, join_style="mitre")
        geometry = geometry.simplify(SIMPLIFY_M)
    # level: every kept face level and at the top (not a mesh, a tilted box, a stepped union)
    flat = kind != "mesh" and all(
        t.spread_m <= LEVEL_M and t.top_z_m >= top - LEVEL_M for _, t in kept
    )
    region = SurfaceRegion(geometry, kind, top, flat)
    return None if region.geometry.is_empty else region


def rectangle_region(
    center_xy_in_world: Sequence[float], yaw_rad: float, size_xy_m: Sequence[float], top_z_m: float
) -> SurfaceRegion:
    """The ``"box"`` region of a rectangle (centre, yaw about +z, full extents), m."""
    hx, hy = 0.5 * float(size_xy_m[0]), 0.5 * float(size_xy_m[1])
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    local = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    world = local @ np.array([[c, s], [-s, c]]) + np.asarray(center_xy_in_world, dtype=float)
    return SurfaceRegion(Polygon(world), "box", float(top_z_m))


def bounding_rectangle(
    region: SurfaceRegion, preferred_yaw_rad: float
) -> tuple[tuple[float, float], float, tuple[float, float]]:
    """``(centre, yaw, size)`` of the region's minimum-area bounding rectangle, m and rad.

    Of the rectangle's four axis directions the one closest to ``preferred_yaw_rad`` (the
    link's yaw) is its x axis, so a surface's "back" keeps pointing where its link's x does.
    A disc's rectangle is the square aligned with the preferred yaw.
    """
    if region.kind == "disc":
        (x0, y0, x1, y1) = region.geometry.bounds
        centre = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
        side = max(x1 - x0, y1 - y0)
        return centre, float(preferred_yaw_rad), (side, side)
    box = np.asarray(shapely.oriented_envelope(region.geometry).exterior.coords)[:4]
    centre_xy = box.mean(axis=0)
    e0, e1 = box[1] - box[0], box[2] - box[1]
    best: tuple[float, float, tuple[float, float]] | None = None
    for k in range(4):
        along, across = (e0, e1) if k % 2 == 0 else (e1, e0)
        direction = along if k < 2 else -along
        yaw = math.atan2(direction[1], direction[0])
        gap = abs(math.remainder(yaw - preferred_yaw_rad, 2.0 * math.pi))
        size = (float(np.linalg.norm(along)), float(np.linalg.norm(across)))
        if best is None or gap < best[0] - 1e-9:
            best = (gap, yaw, size)
    assert best is not None
    return (float(centre_xy[0]), float(centre_xy[1])), best[1], best[2]


# --- footprints --------------------------------------------------------------------------------


def footprint_shape(points_xy_in_world: np.ndarray, radius_m: float = 0.0) -> Any:
    """A footprint in the world as a shapely shape: the hull of the points, grown by a radius.

    A round footprint is one centre point and its radius (a polygon of ``DISC_SEGMENTS``
    vertices, circumscribed so that it never under-states the disc).
    """
    pts = np.asarray(points_xy_in_world, dtype=float).reshape(-1, 2)
    hull = shapely.MultiPoint(pts).convex_hull
    if radius_m > 0.0:
        # circumscribed polygon: its edges' midpoints lie on the circle
        grow = radius_m / math.cos(math.pi / DISC_SEGMENTS)
        return hull.buffer(grow, quad_segs=DISC_SEGMENTS // 4)
    return hull


def allowed_region(region: SurfaceRegion, hull_xy_m: np.ndarray, radius_m: float = 0.0) -> Any:
    """Where a frame may go so that a footprint stays inside the region (world x-y, m).

    The footprint is the convex hull of ``hull_xy_m`` (offsets ``(N, 2)`` from the frame, in
    world axes, m) grown by ``radius_m``. For a round footprint (one offset and a radius) this
    is the region shrunk by the radius (``buffer(-r)``) and shifted back by the offset. For a
    polygon it is the exact erosion (Minkowski difference) by the convex hull H:
    ``{p : p + H inside R} = (R - h0) minus the union, over R's boundary edges [a, b], of
    hull(a - H, b - H)``, for any vertex ``h0`` of H.
    """
    offsets = np.asarray(hull_xy_m, dtype=float).reshape(-1, 2)
    geometry = region.geometry
    if radius_m > 0.0 and len(offsets) == 1:
        shrunk = geometry.buffer(-radius_m, quad_segs=DISC_SEGMENTS // 4)
        return shapely.affinity.translate(shrunk, -offsets[0, 0], -offsets[0, 1])
    if radius_m > 0.0:
        offsets = np.asarray(footprint_shape(offsets, radius_m).exterior.coords)[:-1]
    hull = shapely.MultiPoint(offsets).convex_hull
    if isinstance(hull, Polygon):
        offsets = np.asarray(hull.exterior.coords)[:-1]
    start = [np.asarray(r, dtype=float) for r in region.rings_xy()]
    segments = np.concatenate([np.stack([r, np.roll(r, -1, axis=0)], axis=1) for r in start])
    # points a - h and b - h of each segment: (M, 2K, 2)
    swept = (segments[:, :, None, :] - offsets[None, None, :, :]).reshape(len(segments), -1, 2)
    hulls = shapely.convex_hull(shapely.multipoints(swept))
    moved = shapely.affinity.translate(geometry, -offsets[0, 0], -offsets[0, 1])
    return _polygonal(moved.difference(shapely.union_all(hulls)))


# --- edges -------------------------------------------------------------------------------------


def inward_yaw_rad(
    region: SurfaceRegion, point_xy: Sequence[float], long_axis_yaw_rad: float, aspect: float
) -> float:
    """The world yaw of a viewer at the region's edge closest to a point, facing into it.

    The edges are the region's outline segments (collinear ones merged); as for a rectangle
    (cram-reference 5.1) the longer edges are preferred: the distance to a segment running
    along the short axis of the minimum-area bounding rectangle (within 45 deg of it) is
    multiplied by ``aspect`` (long over short side, >= 1). A disc's viewer faces its centre.
    The yaw is the segment's inward normal (radians).
    """
    px, py = float(point_xy[0]), float(point_xy[1])
    if region.kind == "disc":
        cx, cy = region.geometry.centroid.coords[0]
        if math.hypot(cx - px, cy - py) > 1e-9:
            return math.atan2(cy - py, cx - px)
        return float(long_axis_yaw_rad)
    best: tuple[float, float] | None = None
    ax, ay = math.cos(long_axis_yaw_rad), math.sin(long_axis_yaw_rad)
    for ring in region.exteriors_xy():
        a = ring
        b = np.roll(ring, -1, axis=0)
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        keep = length > 1e-9
        a, d, length = a[keep], d[keep], length[keep]
        t = np.clip(((px - a[:, 0]) * d[:, 0] + (py - a[:, 1]) * d[:, 1]) / length**2, 0.0, 1.0)
        dist = np.hypot(a[:, 0] + t * d[:, 0] - px, a[:, 1] + t * d[:, 1] - py)
        along_long = np.abs(d[:, 0] * ax + d[:, 1] * ay) / length >= math.sqrt(0.5)
        scaled = np.where(along_long, dist, dist * max(aspect, 1.0))
        k = int(np.argmin(scaled))
        if best is None or scaled[k] < best[0]:
            # counter-clockwise outline: the interior is on the left of each segment
            best = (float(scaled[k]), math.atan2(d[k, 0], -d[k, 1]))
    assert best is not None
    return best[1]
