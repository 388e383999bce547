"""Heat-map pictures of costmaps (opencv, imported lazily): arrays, PNG bytes, image files."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError

if TYPE_CHECKING:
    from .costmap import LocationCostmap

_AUTO_SIDE_PX = 512  # automatic scale: aim the longer side at about this many pixels


def _cv2() -> Any:
    try:
        import cv2
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "rendering costmaps needs opencv: pip install opencv-python-headless"
        ) from e
    return cv2


def render_image(
    costmap: LocationCostmap,
    *,
    background: np.ndarray | None = None,
    scale: float | None = None,
    alpha: float = 0.6,
) -> np.ndarray:
    """Draw the costmap's normalised values as a heat map: an ``(H, W, 3)`` uint8 BGR image.

    The picture has +x to the right and +y up (row 0 of the matrix, the minimum y, is the
    bottom row). Colours: opencv's INFERNO map of ``value / max_value``; zero cells are
    black, or show the background.

    Args:
        costmap: The costmap (its matrix is computed if needed).
        background: Optional ``(H, W, 3)`` uint8 BGR image covering the costmap's grid extent
            (a top view, +y up like the output); resized to the output size.
        scale: Pixels per cell (> 0); by default chosen so the longer side is about 512 px
            (at least 1 pixel per cell).
        alpha: Opacity of the heat over the background on non-zero cells, in [0, 1].
    """
    cv2 = _cv2()
    m = costmap.matrix
    rows, cols = m.shape
    if rows == 0 or cols == 0:
        raise InvalidInputError("cannot render an empty grid")
    if scale is None:
        scale = max(1.0, _AUTO_SIDE_PX / max(rows, cols))
    if not (np.isfinite(scale) and scale > 0.0):
        raise InvalidInputError(f"scale must be a positive number, got {scale!r}")
    if not 0.0 <= alpha <= 1.0:
        raise InvalidInputError(f"alpha must be in [0, 1], got {alpha!r}")
    peak = float(m.max())
    level = (
        np.zeros(m.shape, dtype=np.uint8)
        if peak <= 0.0
        else np.round(m * (255.0 / peak)).astype(np.uint8)
    )
    heat = cv2.applyColorMap(level[::-1], cv2.COLORMAP_INFERNO)  # flip: +y up
    size = (max(1, round(cols * scale)), max(1, round(rows * scale)))  # (width, height)
    heat = cv2.resize(heat, size, interpolation=cv2.INTER_NEAREST)
    live = cv2.resize((m[::-1] > 0).astype(np.uint8), size, interpolation=cv2.INTER_NEAREST) > 0
    if background is not None:
        bg = np.asarray(background)
        if bg.ndim != 3 or bg.shape[2] != 3 or bg.dtype != np.uint8:
            raise InvalidInputError(
                f"background must be an (H, W, 3) uint8 image, got {bg.shape} {bg.dtype}"
            )
        img = cv2.resize(bg, size, interpolation=cv2.INTER_AREA)
        blend = cv2.addWeighted(heat, alpha, img, 1.0 - alpha, 0.0)
        img[live] = blend[live]
    else:
        img = heat
        img[~live] = 0
    return img


def render_png(
    costmap: LocationCostmap,
    path: str | Path | None = None,
    *,
    background: np.ndarray | None = None,
    scale: float | None = None,
    alpha: float = 0.6,
) -> bytes:
    """Draw the costmap as :func:`render_image` does and return the PNG bytes.

    Args:
        costmap: The costmap (its matrix is computed if needed).
        path: If given, the picture is also written there (atomically, replacing a file
            there), in the format of its extension: ``.png``, ``.jpg`` or ``.jpeg``.
        background: See :func:`render_image`.
        scale: See :func:`render_image`.
        alpha: See :func:`render_image`.

    Returns:
        The PNG file contents.

    Raises:
        InvalidInputError: bad arguments, or ``path`` has another extension.
    """
    from ..outputs import encode_image, image_suffix, write_atomic

    suffix = None if path is None else image_suffix(Path(path).suffix)
    img = render_image(costmap, background=background, scale=scale, alpha=alpha)
    data = encode_image(img, ".png")
    if path is not None:
        write_atomic(path, data if suffix == ".png" else encode_image(img, str(suffix)))
    return data
