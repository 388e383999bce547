"""Rendering: PNG bytes, +y up / +x right, backgrounds, files."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from spatial_designators.costmaps import Grid, LocationCostmap, MatrixCost, render_png
from spatial_designators.errors import InvalidInputError


def corner_costmap() -> LocationCostmap:
    """All mass in the cell of minimum x and maximum y (row 3, column 0)."""
    grid = Grid((0.0, 0.0), 1.0, (4, 6))
    m = np.zeros(grid.shape)
    m[3, 0] = 1.0
    cm = LocationCostmap(grid)
    cm.add_function(MatrixCost(m, grid, name="corner"))
    return cm


def test_png_shows_plus_y_up_and_plus_x_right() -> None:
    """The hot cell (min x, max y) is drawn in the picture's top-left corner."""
    png = render_png(corner_costmap(), scale=10)
    assert png.startswith(b"\x89PNG")
    img = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    assert img.shape == (40, 60, 3)
    bright = img.sum(axis=2)
    assert bright[5, 5] > 300 and bright[35, 55] == 0 and bright[35, 5] == 0


def test_background_shows_where_the_costmap_is_zero(tmp_path: Path) -> None:
    """Zero cells show the background; the PNG is also written to the path."""
    bg = np.full((8, 12, 3), 200, np.uint8)
    out = tmp_path / "cm.png"
    png = render_png(corner_costmap(), out, background=bg, scale=10)
    assert out.read_bytes() == png
    img = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    assert img[35, 55].tolist() == [200, 200, 200]
    assert img[5, 5].tolist() != [200, 200, 200]


def test_render_validates_arguments() -> None:
    """Bad background, scale or alpha raise InvalidInputError."""
    cm = corner_costmap()
    with pytest.raises(InvalidInputError):
        render_png(cm, background=np.zeros((4, 4), np.uint8))
    with pytest.raises(InvalidInputError):
        render_png(cm, scale=0.0)
    with pytest.raises(InvalidInputError):
        render_png(cm, alpha=2.0)


def test_automatic_scale_makes_small_maps_visible() -> None:
    """A 4 x 6 map is drawn at about 512 px on its longer side."""
    img = cv2.imdecode(np.frombuffer(render_png(corner_costmap()), np.uint8), cv2.IMREAD_COLOR)
    assert max(img.shape[:2]) >= 500
