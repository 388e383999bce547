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
from typing import TYPE_CHECKING

import numpy as np

from ..costmaps import Grid
from ..world.topview import top_view

if TYPE_CHECKING:
    from ..costmaps import LocationCostmap
    from ..world import Surface, World

Bounds = tuple[float, float, float, float]


def surface_bounds(surface: Surface, margin_m: float = 0.15) -> Bounds:
    """The world rectangle ``(xmin, ymin, xmax, ymax)`` (m) around a surface, plus a margin."""
    corners = np.asarray(surface.corners_xy_in_world(), dtype=float)
    lo, hi = corners.min(axis=0) - margin_m, corners.max(axis=0) + margin_m
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _crop(grid: Grid, bounds: Bounds | None) -> tuple[int, int, int, int]:
    rows, cols = grid.shape
    if bounds is None:
        return 0, rows, 0, cols
    ox, oy = grid.origin_xy_m
    res = grid.resolution_m
    c0 = max(0, math.floor((bounds[0] - ox) / res))
    r0 = max(0, math.floor((bounds[1] - oy) / res))
    c1 = min(cols, math.ceil((bounds[2] - ox) / res))
    r1 = min(rows, math.ceil((bounds[3] - oy) / res))
    return r0, max(r0 + 1, r1), c0, max(c0 + 1, c1)


def _values_in(costmap: LocationCostmap, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
    """The normalised values of the grid cells ``[r0:r1, c0:c1]`` (zero outside the window)."""
    out = np.zeros((r1 - r0, c1 - c0), dtype=np.float64)
    m = costmap.window_matrix
    wr, wc = costmap.window_offset
    a0, a1 = max(r0, wr), min(r1, wr + m.shape[0])
    b0, b1 = max(c0, wc), min(c1, wc + m.shape[1])
    if a0 < a1 and b0 < b1:
        out[a0 - r0 : a1 - r0, b0 - c0 : b1 - c0] = m[a0 - wr : a1 - wr, b0 - wc : b1 - wc]
    return out


def _write(path: str | Path, image: np.ndarray) -> Path:
    """Write ``image`` atomically in the format of the extension, creating the folder."""
    from ..outputs import encode_image, write_atomic

    path = Path(path)
    data = encode_image(image, path.suffix)
    path.parent.mkdir(parents=True, exist_ok=True)
    return write_atomic(path, data)


def _caption(image: np.ndarray, text: str) -> np.ndarray:
    import cv2

    if not text:
        return image
    per_line = max(10, (image.shape[1] - 8) // 7)
    lines, line = [], ""
    for word in text.split(" "):
        if line and len(line) + 1 + len(word) > per_line:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}" if line else word
    lines.append(line)
    band = np.full((8 + 16 * len(lines), image.shape[1], 3), 255, dtype=np.uint8)
    for i, row in enumerate(lines):
        cv2.putText(band, row, (4, 16 + 16 * i), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 1)
    return np.vstack([band, image])


def costmap_picture(
    costmap: LocationCostmap,
    world: World,
    path: str | Path,
    *,
    bounds: Bounds | None = None,
    scale: int = 3,
    caption: str = "",
) -> Path:
    """Write :func:`costmap_image` to ``path`` (``.png`` or ``.jpg``); return the path."""
    return _write(path, costmap_image(costmap, world, bounds=bounds, scale=scale, caption=caption))


def costmap_image(
    costmap: LocationCostmap,
    world: World,
    *,
    bounds: Bounds | None = None,
    scale: int = 3,
    caption: str = "",
) -> np.ndarray:
    """Draw a costmap's values (INFERNO colours) over the scene's top view.

    Args:
        costmap: The (merged) costmap; its matrix is computed if needed.
        world: The scene drawn underneath.
        bounds: World rectangle to show, m (default: the whole grid).
        scale: Pixels per costmap cell.
        caption: Text above the picture (e.g. the designator).

    Returns:
        An ``(H, W, 3)`` uint8 BGR image, +y up.
    """
    import cv2

    grid = costmap.grid
    r0, r1, c0, c1 = _crop(grid, bounds)
    # only the shown cells: the top view of the crop and the window's values in it (the whole
    # 7 m x 7 m grid at 1 cm took 4 of a picture's 8 ms)
    background = top_view(world, grid.subgrid(r0, r1, c0, c1))[::-1]  # rows from min y
    values = _values_in(costmap, r0, r1, c0, c1)
    peak = float(costmap.max_value) or 1.0
    level = np.clip(np.round(255.0 * values / peak), 0, 255).astype(np.uint8)
    heat = cv2.applyColorMap(level, cv2.COLORMAP_INFERNO)
    mask = values > 0.0
    image = background.copy()
    image[mask] = (0.35 * background[mask] + 0.65 * heat[mask]).astype(np.uint8)
    image = np.ascontiguousarray(image[::-1])  # +y up
    image = cv2.resize(
        image, (image.shape[1] * scale, image.shape[0] * scale), interpolation=cv2.INTER_NEAREST
    )
    return _caption(image, caption)


def top_view_picture(
    world: World, path: str | Path, grid: Grid, *, bounds: Bounds | None = None, scale: int = 3
) -> Path:
    """Write :func:`top_view_image` to ``path`` (``.png`` or ``.jpg``); return the path."""
    return _write(path, top_view_image(world, grid, bounds=bounds, scale=scale))


def top_view_image(
    world: World, grid: Grid, *, bounds: Bounds | None = None, scale: int = 3
) -> np.ndarray:
    """The schematic top view of ``world`` over ``grid``, cropped to ``bounds`` (m), +y up."""
    import cv2

    r0, r1, c0, c1 = _crop(grid, bounds)
    image = top_view(world, grid.subgrid(r0, r1, c0, c1))
    image = cv2.resize(
        image, (image.shape[1] * scale, image.shape[0] * scale), interpolation=cv2.INTER_NEAREST
    )
    return image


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
        55.0, width / height, 0.05, 20.0, physicsClientId=cid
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
