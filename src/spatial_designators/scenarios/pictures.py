"""Pictures of a scenario: costmaps over the table (thesis Figure 10.11), top views, 3D views.

Each picture is an image (``*_image``: an ``(H, W, 3)`` uint8 BGR array) or a file written
atomically in the format of its extension (``*_picture``, :func:`render_3d`: ``.png``,
``.jpg``); +x points right and +y up in the top-down ones. The 3D view uses pybullet's CPU
renderer (TinyRenderer), so it needs no display or GPU.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..costmaps import Grid

if TYPE_CHECKING:
    from ..costmaps import LocationCostmap
    from ..world import Surface, World
    from .figures import PoseLike

Bounds = tuple[float, float, float, float]


def surface_bounds(surface: Surface, margin_m: float = 0.15) -> Bounds:
    """The world rectangle ``(xmin, ymin, xmax, ymax)`` (m) around a surface, plus a margin."""
    corners = np.asarray(surface.corners_xy_in_world(), dtype=float)
    lo, hi = corners.min(axis=0) - margin_m, corners.max(axis=0) + margin_m
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _write(path: str | Path, image: np.ndarray) -> Path:
    """Write ``image`` atomically in the format of the extension, creating the folder."""
    from ..outputs import encode_image, write_atomic

    path = Path(path)
    data = encode_image(image, path.suffix)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_atomic(path, data)


def costmap_picture(
    costmap: LocationCostmap,
    world: World,
    path: str | Path,
    *,
    bounds: Bounds | None = None,
    scale: int = 3,
    caption: str = "",
    poses: Sequence[PoseLike] = (),
) -> Path:
    """Write :func:`costmap_image` to ``path`` (``.png`` or ``.jpg``); return the path."""
    image = costmap_image(costmap, world, bounds=bounds, scale=scale, caption=caption, poses=poses)
    return _write(path, image)


def costmap_image(
    costmap: LocationCostmap,
    world: World,
    *,
    bounds: Bounds | None = None,
    scale: int = 3,
    caption: str = "",
    poses: Sequence[PoseLike] = (),
) -> np.ndarray:
    """Draw a costmap's values (INFERNO colours) over the scene's top view, as a figure.

    The figure (:func:`~.figures.figure`) has the caption above, axes in metres, the colour
    bar, the objects by type with their legend and the poses marked.

    Args:
        costmap: The (merged) costmap; its matrix is computed if needed.
        world: The scene drawn underneath.
        bounds: World rectangle to show, m (default: the whole grid).
        scale: Pixels per costmap cell.
        caption: Text above the picture (e.g. the designator).
        poses: Poses to mark (e.g. where the object was placed).

    Returns:
        An ``(H, W, 3)`` uint8 BGR image, +y up.
    """
    return top_view_image(
        world,
        costmap.grid,
        bounds=bounds,
        scale=scale,
        caption=caption,
        poses=poses,
        costmap=costmap,
    )


def top_view_picture(
    world: World, path: str | Path, grid: Grid, *, bounds: Bounds | None = None, scale: int = 3
) -> Path:
    """Write :func:`top_view_image` to ``path`` (``.png`` or ``.jpg``); return the path."""
    return _write(path, top_view_image(world, grid, bounds=bounds, scale=scale))


def top_view_image(
    world: World,
    grid: Grid,
    *,
    bounds: Bounds | None = None,
    scale: int = 3,
    caption: str = "",
    poses: Sequence[PoseLike] = (),
    labels: Sequence[str] | None = None,
    costmap: LocationCostmap | None = None,
) -> np.ndarray:
    """The top view of ``world`` over ``grid`` cropped to ``bounds`` (m) as a figure, +y up.

    The figure (:func:`~.figures.figure`) has axes in metres, the objects by type with their
    legend, ``caption`` above (if any) and ``poses`` marked (labelled by ``labels``), and
    ``costmap`` overlaid with its colour bar when given. ``scale`` is pixels per grid cell.
    """
    from .figures import figure

    return figure(
        world,
        bounds=grid.extent if bounds is None else bounds,
        costmap=costmap,
        poses=poses,
        labels=labels,
        caption=caption or None,
        scale_px_per_m=scale / grid.resolution_m,
    )


#: The vertical field of view of :func:`render_3d_image`, degrees.
FOV_DEG = 55.0


class CameraView(NamedTuple):
    """Where :func:`render_3d_image` looks from: its keyword arguments of the same names."""

    target_in_world: tuple[float, float, float]
    distance_m: float
    yaw_deg: float
    pitch_deg: float


def eye_in_world(view: CameraView) -> tuple[float, float, float]:
    """The camera position of a view (pybullet's yaw-pitch convention, +z up), m."""
    yaw, pitch = math.radians(view.yaw_deg), math.radians(view.pitch_deg)
    x, y, z = view.target_in_world
    horizontal = view.distance_m * math.cos(pitch)
    return (
        x + horizontal * math.sin(yaw),
        y - horizontal * math.cos(yaw),
        z - view.distance_m * math.sin(pitch),
    )


def project(
    view: CameraView, points: np.ndarray, size_px: tuple[int, int] = (640, 480)
) -> np.ndarray:
    """Pinhole image positions ``(u, v)`` (pixels, v down) of world points ``(N, 3)``.

    Points behind the camera get ``nan``.
    """
    eye = np.array(eye_in_world(view))
    forward = np.array(view.target_in_world) - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    rel = np.asarray(points, dtype=float) - eye
    depth = rel @ forward
    focal = size_px[1] / 2.0 / math.tan(math.radians(FOV_DEG) / 2.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = size_px[0] / 2.0 + focal * (rel @ right) / depth
        v = size_px[1] / 2.0 - focal * (rel @ up) / depth
    out = np.stack([u, v], axis=1)
    out[depth <= 0.05] = np.nan
    return out


def table_camera(
    world: World,
    table: Surface,
    *,
    pitch_deg: float = -40.0,
    size_px: tuple[int, int] = (640, 480),
    margin: float = 0.08,
) -> CameraView:
    """A view of the whole ``table`` from the side opposite the robot's base, unobstructed.

    The camera looks at the table's centre from beyond it, as seen from the robot (without a
    robot: from -y), down at ``pitch_deg``, just far enough that the four corners of the
    table's rectangle are in the picture, ``margin`` of its width and height inside the edges.
    So the robot is behind the table, never between the camera and it. When anything else
    stands between the camera and the table top (a wall, a cabinet, a lamp: a ray from the
    camera to a 5 x 5 lattice over the top hits something outside the table's footprint or
    more than 0.3 m above it, see :func:`blocked_rays`), the camera looks down more steeply,
    10 degrees at a time up to -85; if no pitch is clear, the one with the fewest blocked rays.
    """
    corners_xy = np.asarray(table.corners_xy_in_world(), dtype=float)
    lo, hi = corners_xy.min(axis=0), corners_xy.max(axis=0)
    cx, cy = (float(v) for v in (lo + hi) / 2.0)
    z = float(table.top_z_m)
    away = np.array([0.0, -1.0])
    if world.robot is not None:
        rx, ry, _ = world.robot_base
        d = np.array([cx - rx, cy - ry])
        if float(np.hypot(*d)) > 1e-6:
            away = d / float(np.hypot(*d))
    yaw_deg = math.degrees(math.atan2(float(away[0]), float(-away[1])))
    best: tuple[int, CameraView] | None = None
    pitch = min(float(pitch_deg), -5.0)
    while True:
        view = _framing(table, (cx, cy, z), yaw_deg, pitch, size_px, margin)
        blocked = blocked_rays(world, table, view)
        if best is None or blocked < best[0]:
            best = (blocked, view)
        if blocked == 0 or pitch <= -85.0:
            return best[1]
        pitch = max(pitch - 10.0, -85.0)


def _framing(
    table: Surface,
    target: tuple[float, float, float],
    yaw_deg: float,
    pitch_deg: float,
    size_px: tuple[int, int],
    margin: float,
) -> CameraView:
    """The nearest view at this yaw and pitch with the table's corners ``margin`` inside."""
    corners_xy = np.asarray(table.corners_xy_in_world(), dtype=float)
    z = target[2]
    box = np.column_stack([corners_xy, np.full(len(corners_xy), z)])
    width, height = size_px
    distance = 0.3
    while True:
        view = CameraView(target, distance, yaw_deg, pitch_deg)
        uv = project(view, box, size_px)
        inside = (
            np.isfinite(uv).all()
            and bool((uv[:, 0] >= margin * width).all())
            and bool((uv[:, 0] <= (1.0 - margin) * width).all())
            and bool((uv[:, 1] >= margin * height).all())
            and bool((uv[:, 1] <= (1.0 - margin) * height).all())
        )
        if inside or distance > 50.0:
            return view
        distance *= 1.05


#: What may stand on a table in front of its top without hiding it (cups, bottles), m.
TABLE_CLUTTER_HEIGHT_M = 0.3


def blocked_rays(world: World, table: Surface, view: CameraView) -> int:
    """How many rays from the camera to a 5 x 5 lattice over the table top are blocked.

    A ray is blocked when the first thing it hits lies outside the table's footprint (2 cm
    slack) or more than :data:`TABLE_CLUTTER_HEIGHT_M` above its top: a wall, a cabinet or the
    robot, not the tableware on the table. Uses pybullet's ray test on the collision shapes.
    """
    import pybullet

    corners = np.asarray(table.corners_xy_in_world(), dtype=float)
    # the lattice over the table's rectangle, 5 % inside its corners (on the top itself)
    s = np.linspace(0.05, 0.95, 5)
    a, b = np.meshgrid(s, s)
    origin, e1, e2 = corners[0], corners[1] - corners[0], corners[3] - corners[0]
    xy = origin + a.reshape(-1, 1) * e1 + b.reshape(-1, 1) * e2
    z = float(table.top_z_m)
    # on the top itself (a round table's bounding rectangle has corners off the table)
    targets = [(float(x), float(y), z - 0.005) for x, y in xy if table.contains_xy(x, y)]
    if not targets:
        return 0
    eye = eye_in_world(view)
    with world.lock:
        hits = pybullet.rayTestBatch([eye] * len(targets), targets, physicsClientId=world.client_id)
    blocked = 0
    for hit in hits:
        if hit[0] < 0:
            continue
        hx, hy, hz = (float(v) for v in hit[3])
        if not _over_table(table, hx, hy) or hz > z + TABLE_CLUTTER_HEIGHT_M:
            blocked += 1
    return blocked


def _over_table(table: Surface, x: float, y: float, slack_m: float = 0.02) -> bool:
    """Whether (x, y) lies on the table's region or within ``slack_m`` of it (any shape)."""
    if table.contains_xy(x, y):
        return True
    import shapely

    return bool(table.region.geometry.distance(shapely.Point(x, y)) <= slack_m)


def render_3d(
    world: World,
    path: str | Path,
    *,
    target_in_world: Sequence[float],
    distance_m: float = 2.2,
    yaw_deg: float = 90.0,
    pitch_deg: float = -45.0,
    size_px: tuple[int, int] = (640, 480),
) -> Path:
    """Write :func:`render_3d_image` to ``path`` (``.png`` or ``.jpg``); return the path."""
    image = render_3d_image(
        world,
        target_in_world=target_in_world,
        distance_m=distance_m,
        yaw_deg=yaw_deg,
        pitch_deg=pitch_deg,
        size_px=size_px,
    )
    return _write(path, image)


def render_3d_image(
    world: World,
    *,
    target_in_world: Sequence[float],
    distance_m: float = 2.2,
    yaw_deg: float = 90.0,
    pitch_deg: float = -45.0,
    size_px: tuple[int, int] = (640, 480),
) -> np.ndarray:
    """Render the scene with pybullet's CPU renderer: an ``(H, W, 3)`` uint8 BGR image.

    Args:
        world: The scene (it must have been built with visual shapes, the default).
        target_in_world: The point the camera looks at, m.
        distance_m: Camera distance from the target, m.
        yaw_deg: Camera yaw about world z, degrees (pybullet's convention).
        pitch_deg: Camera pitch, degrees (negative looks down).
        size_px: Image width and height, pixels.
    """
    import cv2
    import pybullet

    width, height = size_px
    cid = world.client_id
    view = pybullet.computeViewMatrixFromYawPitchRoll(
        list(target_in_world), distance_m, yaw_deg, pitch_deg, 0.0, 2, physicsClientId=cid
    )
    projection = pybullet.computeProjectionMatrixFOV(
        FOV_DEG, width / height, 0.05, 20.0, physicsClientId=cid
    )
    _, _, rgba, _, _ = pybullet.getCameraImage(
        width,
        height,
        view,
        projection,
        renderer=pybullet.ER_TINY_RENDERER,
        lightDirection=[1.0, 1.0, 2.0],
        physicsClientId=cid,
    )
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
