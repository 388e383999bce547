"""Figures for Jupyter: _repr_png_ of World, Resolution, Arrangement and LocationCostmap."""

from __future__ import annotations

import math
from collections.abc import Iterator

import cv2
import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.errors import InvalidInputError
from spatial_designators.reasoner import Resolution
from spatial_designators.scenarios import figures
from spatial_designators.world import World, load_scene

ISLAND = "kitchen_island_surface"
SCENE = {
    "environment": "kitchen",
    "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
}
FORK = "((left-of plate-1) (near plate-1) (for fork-1))"
# the documented layout: the world point (x, y) is at column MARGIN_LEFT_PX + (x - xmin) * scale
# and row caption + MARGIN_TOP_PX + (ymax - y) * scale
BOUNDS = (-1.5, 0.4, -0.5, 1.4)
SCALE = 300.0


@pytest.fixture(scope="module")
def world() -> Iterator[World]:
    w = load_scene(SCENE, visual_shapes=False)
    yield w
    w.close()


@pytest.fixture(scope="module")
def reasoner(world: World) -> SpatialReasoner:
    return SpatialReasoner(world, seed=0)


def decode(png: bytes | None) -> np.ndarray:
    assert png is not None and png.startswith(b"\x89PNG")
    image = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    assert image is not None
    return image


def expected_pixel(x: float, y: float, top: int = 0) -> tuple[int, int]:
    """(row, col) of a world point by the documented mapping, computed here."""
    col = figures.MARGIN_LEFT_PX + (x - BOUNDS[0]) * SCALE
    row = top + figures.MARGIN_TOP_PX + (BOUNDS[3] - y) * SCALE
    return math.floor(row), math.floor(col)


def is_marker(pixel: np.ndarray) -> bool:
    return bool(np.abs(pixel.astype(int) - np.array(figures.POSE_COLOUR)).max() <= 12)


def object_poses(world: World) -> dict[str, tuple[float, ...]]:
    return {
        n: (*world.object_pose(n).position, *world.object_pose(n).orientation)
        for n in world.object_names
    }


def test_every_object_renders_a_png(world: World, reasoner: SpatialReasoner) -> None:
    result = reasoner.resolve(FORK, n=3)
    arrangement = reasoner.arrange({"cup-1": f"((on {ISLAND}) (near plate-1))"}, seed=0)
    assert arrangement.success
    costmap = reasoner.costmap(FORK)
    for thing in (world, result, arrangement, costmap):
        image = decode(thing._repr_png_())
        assert image.shape[1] >= 300 and image.shape[0] >= 300, type(thing).__name__
    # a resolution made by hand knows no world: the costmap and the poses, no top view
    bare = Resolution(result.designator, result.solutions, result.candidates)
    assert decode(bare._repr_png_()).shape[1] >= 300


def test_marker_sits_at_the_documented_pixel_with_its_yaw(world: World) -> None:
    x, y = -1.2, 0.8
    image = figures.figure(world, bounds=BOUNDS, poses=[(x, y, 0.0)], scale_px_per_m=SCALE)
    assert image.dtype == np.uint8 and image.ndim == 3
    width = round((BOUNDS[2] - BOUNDS[0]) * SCALE)
    height = round((BOUNDS[3] - BOUNDS[1]) * SCALE)
    assert image.shape[0] == figures.MARGIN_TOP_PX + height + figures.MARGIN_BOTTOM_PX
    assert image.shape[1] == figures.MARGIN_LEFT_PX + width + figures.MARGIN_RIGHT_PX
    row, col = expected_pixel(x, y)
    near = image[row - 2 : row + 3, col - 2 : col + 3].reshape(-1, 3)
    assert all(is_marker(p) for p in near)
    assert is_marker(image[row, col + 14])  # yaw 0: the arrow points to +x (right)
    assert not is_marker(image[row - 14, col])
    # yaw pi/2 points to +y: up in the picture; a caption shifts everything down by its band
    up = figures.figure(
        world, bounds=BOUNDS, poses=[(x, y, math.pi / 2)], scale_px_per_m=SCALE, caption="up"
    )
    band = up.shape[0] - image.shape[0]
    assert band > 0
    row, col = expected_pixel(x, y, top=band)
    assert is_marker(up[row, col]) and is_marker(up[row - 14, col])
    assert not is_marker(up[row, col + 14])


def test_default_bounds_are_the_support_of_the_pose(world: World) -> None:
    """A pose on the island: the island plus 0.15 m is shown."""
    island = world.surface(ISLAND)
    corners = np.asarray(island.corners_xy_in_world())
    span_x = corners[:, 0].max() - corners[:, 0].min() + 0.3
    image = figures.figure(world, poses=[(-1.2, 0.8, 0.0)], scale_px_per_m=SCALE)
    plot_width = image.shape[1] - figures.MARGIN_LEFT_PX - figures.MARGIN_RIGHT_PX
    assert abs(plot_width - span_x * SCALE) <= 1


def test_ticks_every_fifth_of_a_metre(world: World) -> None:
    """1 m at 300 px/m: 0.1 m ticks would be 30 px apart, so every 0.2 m (5 ticks)."""
    image = figures.figure(world, bounds=BOUNDS, scale_px_per_m=SCALE)
    height = round((BOUNDS[3] - BOUNDS[1]) * SCALE)
    below = figures.MARGIN_TOP_PX + height + 2  # the tick marks under the plot's bottom edge
    left = figures.MARGIN_LEFT_PX
    row = image[below, left : left + round(SCALE)].astype(int).sum(axis=1)
    ticks = np.flatnonzero(row < 400)
    assert 4 <= len(ticks) <= 10
    assert np.allclose(np.diff(ticks), 0.2 * SCALE, atol=1)
    assert ticks[0] == round((-1.4 - BOUNDS[0]) * SCALE)


def test_costmap_is_overlaid_with_a_colour_bar(world: World, reasoner: SpatialReasoner) -> None:
    costmap = reasoner.costmap(FORK)
    plain = figures.figure(world, bounds=BOUNDS, scale_px_per_m=SCALE)
    image = figures.figure(world, bounds=BOUNDS, costmap=costmap, scale_px_per_m=SCALE)
    width = round((BOUNDS[2] - BOUNDS[0]) * SCALE)
    height = round((BOUNDS[3] - BOUNDS[1]) * SCALE)
    assert image.shape[1] > plain.shape[1]  # room for the colour bar
    # the hottest cell is drawn in colour where the plain figure shows the surface
    r, c = np.unravel_index(int(np.argmax(costmap.matrix)), costmap.matrix.shape)
    x, y = (float(v) for v in costmap.grid.cell_to_world(r, c))
    row, col = expected_pixel(x, y)
    assert image[row, col].tolist() != plain[row, col].tolist()
    # a column right of the plot whose colours rise monotonically from bottom to top
    grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY).astype(int)
    top = figures.MARGIN_TOP_PX
    first = figures.MARGIN_LEFT_PX + width + 2

    def is_bar(column: int) -> bool:
        values = grey[top + 2 : top + height - 2, column]
        return bool(np.all(np.diff(values) <= 0) and values[0] - values[-1] > 150)

    assert any(is_bar(c) for c in range(first, image.shape[1]))
    plain_grey = cv2.cvtColor(plain, cv2.COLOR_BGR2GRAY).astype(int)
    assert not any(
        np.all(np.diff(plain_grey[top + 2 : top + height - 2, c]) <= 0)
        and plain_grey[top + 2, c] - plain_grey[top + height - 3, c] > 150
        for c in range(first, plain.shape[1])
    )


def test_costmap_figure_crops_to_its_window(reasoner: SpatialReasoner) -> None:
    costmap = reasoner.costmap(FORK)
    xmin, ymin, xmax, ymax = costmap.window.extent
    image = figures.figure(None, costmap=costmap, scale_px_per_m=SCALE)
    plot_width = image.shape[1] - figures.MARGIN_LEFT_PX - figures.COLOUR_BAR_PX
    margin = 0.1 * max(xmax - xmin, ymax - ymin)
    assert abs(plot_width - (xmax - xmin + 2 * margin) * SCALE) <= 1
    assert decode(costmap._repr_png_()).shape[1] < 1000


def test_repr_png_does_not_change_the_world(world: World, reasoner: SpatialReasoner) -> None:
    result = reasoner.resolve(FORK, n=2)
    arrangement = reasoner.arrange({"fork-1": FORK}, seed=0)
    before, revision = object_poses(world), world.revision
    for thing in (world, result, arrangement):
        assert thing._repr_png_() is not None
    figures.figure(world, costmap=reasoner.costmap(FORK), poses=[result.solutions[0].pose_in_world])
    assert object_poses(world) == before
    assert world.revision == revision
    assert "fork-1" not in world.object_names


def test_closed_world_draws_nothing() -> None:
    w = load_scene(SCENE, visual_shapes=False)
    r = SpatialReasoner(w, seed=0)
    result = r.resolve(FORK)
    arrangement = r.arrange({"cup-1": f"((on {ISLAND}))"}, seed=0)
    w.close()
    assert w._repr_png_() is None
    assert result._repr_png_() is None
    assert arrangement._repr_png_() is None


def test_nothing_to_draw_and_bad_arguments(world: World) -> None:
    empty = World(visual_shapes=False)
    try:
        assert empty._repr_png_() is None  # no surface, object nor robot
    finally:
        empty.close()
    with pytest.raises(InvalidInputError):
        figures.figure(world, bounds=(0.0, 0.0, -1.0, 1.0))
    with pytest.raises(InvalidInputError):
        figures.figure(world, bounds=BOUNDS, scale_px_per_m=0.0)
    with pytest.raises(InvalidInputError):
        figures.figure(world, poses=[(0.0, 0.0, 0.0)], labels=["a", "b"])
    with pytest.raises(InvalidInputError):
        figures.figure(world, bounds=(-100.0, -100.0, 100.0, 100.0), scale_px_per_m=100.0)
    with pytest.raises(InvalidInputError):
        figures.figure(None)
    with pytest.raises(InvalidInputError):
        figures.png_bytes(np.zeros((4, 4), np.uint8))


def test_long_captions_wrap_to_the_width(world: World) -> None:
    short = figures.figure(world, bounds=BOUNDS, scale_px_per_m=SCALE, caption="x")
    long = figures.figure(world, bounds=BOUNDS, scale_px_per_m=SCALE, caption="word " * 200)
    assert long.shape[1] == short.shape[1]
    assert long.shape[0] > short.shape[0] + 3 * 18


def test_a_placement_draws_its_pose_on_its_support_and_not_after_close() -> None:
    import cv2
    import numpy as np

    from spatial_designators import SpatialReasoner
    from spatial_designators.world import load_scene

    scene = {
        "environment": "kitchen",
        "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        placement = (
            SpatialReasoner(world, seed=0)
            .resolve("((left-of plate-1) (near plate-1) (for fork-1))")
            .solutions[0]
        )
        before = world.object_pose("plate-1")
        png = placement._repr_png_()
        assert world.object_pose("plate-1") == before
    assert png is not None and png.startswith(b"\x89PNG")
    image = cv2.imdecode(np.frombuffer(png, np.uint8), cv2.IMREAD_COLOR)
    assert image.shape[1] >= 300
    assert np.all(image == np.array([255, 255, 0], np.uint8), axis=2).sum() >= 20  # the marker
    assert placement._repr_png_() is None  # its world is closed
