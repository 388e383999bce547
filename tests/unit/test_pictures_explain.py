"""Every picture explains itself: caption, axes in metres, colour bar, legend, poses (issue 17)."""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
import pybullet
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.cli import main
from spatial_designators.costmaps import Grid
from spatial_designators.scenarios import figures
from spatial_designators.scenarios.pictures import (
    FOV_DEG,
    costmap_image,
    surface_bounds,
    table_camera,
    top_view_image,
)
from spatial_designators.world import World, load_scene
from spatial_designators.world.topview import CLUTTER, ROBOT, STYLES, top_view

ISLAND = "kitchen_island_surface"
ROBOT_BASE = (-1.0, 3.7, -math.pi / 2)  # beyond the island's +y end, facing it
SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": list(ROBOT_BASE)},
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-0.75, 1.8]},
        {"name": "fork-1", "type": "fork", "position": [-1.3, 1.0]},
        {"name": "knife-1", "type": "knife", "position": [-0.7, 1.0]},
        {"name": "cereal-1", "type": "cereal", "position": [-1.2, 2.3]},
    ],
}
FORK = "((left-of plate-1) (near plate-1) (for fork-1) (on kitchen_island_surface))"


@pytest.fixture(scope="module")
def world() -> Iterator[World]:
    w = load_scene(SCENE, visual_shapes=False)
    yield w
    w.close()


@pytest.fixture(scope="module")
def reasoner(world: World) -> SpatialReasoner:
    return SpatialReasoner(world, seed=0)


def colour_mask(image: np.ndarray, colour: tuple[int, int, int], tol: int = 0) -> np.ndarray:
    return np.abs(image.astype(int) - np.array(colour)).max(axis=2) <= tol


def ink_rows(image: np.ndarray, rows: slice, cols: slice) -> int:
    """How many pixels of the region are clearly not white (text, lines, swatches)."""
    grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)[rows, cols]
    return int((grey < 160).sum())


def legend_rows(image: np.ndarray, n_rows: int) -> np.ndarray:
    return image[image.shape[0] - n_rows * figures.LEGEND_ROW_PX :]


# --- step 1: objects by type, the legend --------------------------------------------------------


def test_fork_and_knife_have_different_colours_and_shapes(world: World) -> None:
    """Top view at 2 mm a pixel: each drawn in its own colour; their footprint masks differ."""
    fork, knife = STYLES["fork"], STYLES["knife"]
    assert fork.colour != knife.colour and fork.shape != knife.shape
    res = 0.002
    grid = Grid((-1.6, 0.85), res, (150, 600))  # x -1.6..-0.4, y 0.85..1.15
    image = top_view(world, grid)
    masks = []
    for style, name in ((fork, "fork-1"), (knife, "knife-1")):
        mask = colour_mask(image, style.colour)
        assert mask.sum() > 50, name
        # only near the object's own centre (by the documented mapping, +y up)
        x, y = world.object_pose(name).position[:2]
        col, row = (x - grid.origin_xy_m[0]) / res, grid.shape[0] - (y - grid.origin_xy_m[1]) / res
        rows, cols = np.nonzero(mask)
        assert abs(rows.mean() - row) < 40 and abs(cols.mean() - col) < 60, name
        crop = mask[rows.min() : rows.max() + 1, cols.min() : cols.max() + 1]
        masks.append(crop)
    fork_mask, knife_mask = masks
    # same orientation (both along their long side): compare the masks cropped to a common size
    h = min(fork_mask.shape[0], knife_mask.shape[0])
    w = min(fork_mask.shape[1], knife_mask.shape[1])
    a, b = fork_mask[:h, :w], knife_mask[:h, :w]
    iou = (a & b).sum() / max(1, (a | b).sum())
    assert iou < 0.7
    # across the fork's forked end there are gaps between tines: several runs of drawn pixels,
    # across the knife's blade one
    along = 1 if fork_mask.shape[1] >= fork_mask.shape[0] else 0

    def most_runs(mask: np.ndarray) -> int:
        lines = mask.T if along == 1 else mask
        return max(int((np.diff(line.astype(int)) == 1).sum() + line[0]) for line in lines)

    assert most_runs(fork_mask) >= 2
    assert most_runs(knife_mask) == 1


def test_clutter_is_a_grey_outline_and_the_robot_a_green_one(world: World) -> None:
    grid = Grid((-1.5, 2.1), 0.005, (80, 120))  # around cereal-1 at (-1.2, 2.3)
    image = top_view(world, grid)
    grey = colour_mask(image, CLUTTER.colour)
    assert grey.sum() > 20
    rows, cols = np.nonzero(grey)
    centre = image[(rows.min() + rows.max()) // 2, (cols.min() + cols.max()) // 2]
    assert not colour_mask(centre[None, None], CLUTTER.colour)[0, 0]  # an outline, not filled
    robot = top_view(world, Grid((-2.0, 2.3), 0.01, (200, 200)))
    assert colour_mask(robot, ROBOT.colour).sum() > 100


def test_legend_lists_the_types_shown_with_distinct_swatches(world: World) -> None:
    image = figures.figure(world, bounds=surface_bounds(world.surface(ISLAND)))
    shown = [STYLES["plate"], STYLES["cup"], STYLES["fork"], STYLES["knife"], CLUTTER]
    band = figures.legend_band(image.shape[1], shown)
    assert np.array_equal(image[image.shape[0] - band.shape[0] :], band)  # last: the legend
    assert band.shape[0] % figures.LEGEND_ROW_PX == 0
    for style in shown:
        assert colour_mask(band, style.colour, tol=8).sum() >= 4, style.label
    fork_cols = np.nonzero(colour_mask(band, STYLES["fork"].colour, tol=8))[1]
    knife_cols = np.nonzero(colour_mask(band, STYLES["knife"].colour, tol=8))[1]
    assert abs(fork_cols.mean() - knife_cols.mean()) > 20  # two entries, side by side or not
    # the names are written beside their swatches: ink right of each swatch
    fork_only = figures.legend_band(400, [STYLES["fork"]])
    knife_only = figures.legend_band(400, [STYLES["knife"]])
    text = slice(figures.MARGIN_LEFT_PX + 30, 400)
    assert ink_rows(fork_only, slice(None), text) > 10
    assert ink_rows(knife_only, slice(None), text) > 10
    assert not np.array_equal(fork_only, knife_only)
    # the robot stands outside the island's rectangle: not in this legend; in a wider one
    whole = figures.figure(world, bounds=(-2.0, 0.3, 0.0, 4.0))
    robot_band = legend_rows(whole, 2)
    assert colour_mask(robot_band, ROBOT.colour, tol=8).sum() > 4
    assert colour_mask(band, ROBOT.colour, tol=8).sum() == 0


# --- step 2: every picture is a figure -----------------------------------------------------------


def check_explained(image: np.ndarray, *, plot_w: int, plot_h: int, costmap: bool) -> int:
    """Caption above, tick labels below, a colour bar right (costmaps); return the caption px."""
    right = figures.COLOUR_BAR_PX if costmap else figures.MARGIN_RIGHT_PX
    assert image.shape[1] == figures.MARGIN_LEFT_PX + plot_w + right
    extra = image.shape[0] - (figures.MARGIN_TOP_PX + plot_h + figures.MARGIN_BOTTOM_PX)
    # below: one to three legend rows; above: the caption band, 8 px and 18 px a line
    caption = next(
        c
        for rows in (1, 2, 3)
        if (c := extra - rows * figures.LEGEND_ROW_PX) > 0 and (c - 8) % 18 == 0
    )
    assert caption > 0
    assert ink_rows(image, slice(0, caption), slice(None)) > 30  # the caption is written
    top = caption + figures.MARGIN_TOP_PX
    below = slice(top + plot_h + 6, top + plot_h + figures.MARGIN_BOTTOM_PX)
    xs = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)[below, figures.MARGIN_LEFT_PX :].min(axis=0)
    inked = np.flatnonzero(xs < 160)
    assert len(inked) > 10 and np.ptp(inked) > plot_w // 2  # tick labels along the bottom
    if costmap:
        bar = image[top + 2 : top + plot_h - 2, figures.MARGIN_LEFT_PX + plot_w + 14]
        grey = cv2.cvtColor(bar[:, None], cv2.COLOR_BGR2GRAY)[:, 0].astype(int)
        assert grey[0] - grey[-1] > 150  # INFERNO: bright on top, dark below
    return caption


def test_costmap_image_is_a_figure_with_the_placed_pose(
    world: World, reasoner: SpatialReasoner
) -> None:
    cm = reasoner.costmap(FORK)
    bounds = surface_bounds(world.surface(ISLAND))
    pose = reasoner.resolve(FORK).solutions[0].pose_in_world
    start = time.perf_counter()
    image = costmap_image(cm, world, bounds=bounds, caption=FORK, poses=[pose])
    _ = time.perf_counter() - start  # measured once: about 10 ms
    scale = 3 / cm.grid.resolution_m
    plot_w = round((bounds[2] - bounds[0]) * scale)
    plot_h = round((bounds[3] - bounds[1]) * scale)
    caption = check_explained(image, plot_w=plot_w, plot_h=plot_h, costmap=True)
    col = figures.MARGIN_LEFT_PX + (pose.x - bounds[0]) * scale
    row = caption + figures.MARGIN_TOP_PX + (bounds[3] - pose.y) * scale
    assert colour_mask(image[math.floor(row), math.floor(col)][None, None], figures.POSE_COLOUR, 12)
    plain = costmap_image(cm, world, bounds=bounds, caption=FORK)
    assert plain.shape == image.shape and not np.array_equal(plain, image)


def test_top_view_image_is_a_figure(world: World, reasoner: SpatialReasoner) -> None:
    grid = reasoner.costmap(f"((on {ISLAND}))").grid
    bounds = surface_bounds(world.surface(ISLAND))
    image = top_view_image(world, grid, bounds=bounds, caption="final", poses=[(-1.0, 1.5, 0.0)])
    scale = 3 / grid.resolution_m
    plot_w = round((bounds[2] - bounds[0]) * scale)
    plot_h = round((bounds[3] - bounds[1]) * scale)
    check_explained(image, plot_w=plot_w, plot_h=plot_h, costmap=False)
    assert colour_mask(image, figures.POSE_COLOUR, 12).sum() > 30


def test_cli_costmap_writes_a_figure(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({k: v for k, v in SCENE.items() if k != "robot"}))
    out = tmp_path / "x.png"
    assert main(["costmap", str(scene), FORK, "--out", str(out)]) == 0
    image = cv2.imread(str(out), cv2.IMREAD_COLOR)
    assert image is not None
    w = load_scene(json.loads(scene.read_text()), visual_shapes=False)
    try:  # the chosen pose is on the island: the figure shows the island plus 0.15 m
        xmin, ymin, xmax, ymax = surface_bounds(w.surface(ISLAND))
    finally:
        w.close()
    # the default scale: the longer side 640 px, the shorter at least 240 px where that fits
    scale = figures.AUTO_SIDE_PX / max(xmax - xmin, ymax - ymin)
    if min(xmax - xmin, ymax - ymin) * scale < 240:
        scale = min(240 / min(xmax - xmin, ymax - ymin), 2.5 * 640 / max(xmax - xmin, ymax - ymin))
    plot_w, plot_h = round((xmax - xmin) * scale), round((ymax - ymin) * scale)
    check_explained(image, plot_w=plot_w, plot_h=plot_h, costmap=True)
    assert image.shape[0] > plot_h + figures.MARGIN_TOP_PX + figures.MARGIN_BOTTOM_PX
    assert colour_mask(image, figures.POSE_COLOUR, 12).sum() > 30  # the chosen pose


# --- step 3: the 3D view frames the table from beyond it -----------------------------------------


def test_camera_looks_from_beyond_the_table_and_frames_it(world: World) -> None:
    table = world.surface(ISLAND)
    view = table_camera(world, table)
    cid = world.client_id
    matrix = pybullet.computeViewMatrixFromYawPitchRoll(
        list(view.target_in_world),
        view.distance_m,
        view.yaw_deg,
        view.pitch_deg,
        0.0,
        2,
        physicsClientId=cid,
    )
    v = np.array(matrix).reshape(4, 4).T  # pybullet's matrices are column-major
    eye = -v[:3, :3].T @ v[:3, 3]
    cx, cy = view.target_in_world[:2]
    rx, ry, _ = world.robot_base
    # the camera is on the far side of the table from the robot, farther away than the table
    assert (eye[0] - cx) * (cx - rx) + (eye[1] - cy) * (cy - ry) > 0
    assert math.hypot(eye[0] - rx, eye[1] - ry) > math.hypot(cx - rx, cy - ry)
    assert eye[2] > table.top_z_m
    width, height = 640, 480
    p = (
        np.array(pybullet.computeProjectionMatrixFOV(FOV_DEG, width / height, 0.05, 20.0))
        .reshape(4, 4)
        .T
    )
    z = table.top_z_m
    for x, y in np.asarray(table.corners_xy_in_world()):
        clip = p @ v @ np.array([x, y, z, 1.0])
        assert clip[3] > 0
        ndc = clip[:3] / clip[3]
        u, row = (ndc[0] + 1) / 2 * width, (1 - ndc[1]) / 2 * height
        assert 0 <= u < width and 0 <= row < height
    # the robot stands behind the table: farther from the camera than the table's centre
    assert np.linalg.norm(eye[:2] - [rx, ry]) > np.linalg.norm(eye[:2] - [cx, cy])


CABINET_URDF = """<?xml version="1.0"?>
<robot name="cabinet">
  <link name="cabinet">
    <collision><origin xyz="0 0 0.8"/><geometry><box size="0.8 0.2 1.6"/></geometry></collision>
    <visual><origin xyz="0 0 0.8"/><geometry><box size="0.8 0.2 1.6"/></geometry></visual>
  </link>
</robot>
"""


def eye_of(world: World, view) -> np.ndarray:
    matrix = pybullet.computeViewMatrixFromYawPitchRoll(
        list(view.target_in_world),
        view.distance_m,
        view.yaw_deg,
        view.pitch_deg,
        0.0,
        2,
        physicsClientId=world.client_id,
    )
    v = np.array(matrix).reshape(4, 4).T
    return -v[:3, :3].T @ v[:3, 3]


def test_camera_looks_over_a_cabinet_that_stands_in_its_way(tmp_path: Path) -> None:
    """walled_room.urdf: table top x [-0.5, 0.5] y [0.2, 0.8] m at 0.75 m; the PR2 south of
    it, so the camera is north; a 1.6 m cabinet stands north of the table, y [0.95, 1.15] m.
    Every ray from the camera to the table's corners (2 cm in) and centre must hit the top."""
    data = Path(__file__).resolve().parent.parent / "data" / "issue13"
    (tmp_path / "cabinet.urdf").write_text(CABINET_URDF)
    scene = {
        "environment": str(data / "walled_room.urdf"),
        "robot": {"type": "pr2", "base": [0.0, -0.5, math.pi / 2]},
        "object_types": {"cabinet": {"urdf": "cabinet.urdf"}},
        "objects": [{"name": "cabinet-1", "type": "cabinet", "position": [0.0, 1.05, 0.0]}],
    }
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    points = [(x, y, 0.745) for x in (-0.48, 0.48) for y in (0.22, 0.78)] + [(0.0, 0.5, 0.745)]
    with load_scene(tmp_path / "scene.json") as w:
        table = w.surface("room_table_surface")
        view = table_camera(w, table)
        eye = eye_of(w, view)
        assert eye[1] > 0.8  # still beyond the table, seen from the robot
        hits = pybullet.rayTestBatch(
            [eye.tolist()] * len(points), points, physicsClientId=w.client_id
        )
        env = [
            b
            for b in range(pybullet.getNumBodies(physicsClientId=w.client_id))
            if pybullet.getBodyInfo(b, physicsClientId=w.client_id)[1] == b"walled_room"
        ]
        for hit, point in zip(hits, points, strict=True):
            assert hit[0] == env[0], (point, hit)
            name = pybullet.getJointInfo(hit[0], hit[1], physicsClientId=w.client_id)[12]
            assert name == b"room_table_surface", (point, name)
        # without the cabinet the usual 40 degrees look down is clear: the cabinet made it steeper
        w.remove_object("cabinet-1")
        assert table_camera(w, table).pitch_deg == -40.0
        assert view.pitch_deg < -40.0


def test_stage_pictures_mark_where_the_object_was_put(tmp_path: Path) -> None:
    """A stage picture of the scenario marks the pose its object was placed at (cyan)."""
    import cv2
    import numpy as np

    from spatial_designators.outputs import OutputFolder
    from spatial_designators.scenarios.table_setting import TableSetting, TableSettingConfig
    from spatial_designators.world import load_scene

    with load_scene({"environment": "kitchen"}, visual_shapes=False) as kitchen:
        run = TableSetting(
            kitchen, TableSettingConfig(sets=1, seed=0), pictures_dir=OutputFolder(tmp_path / "o")
        )
        report = run.run()
    assert report.success
    image = cv2.imread(str(tmp_path / "o" / "costmap_01_plate-1.png"))
    cyan = np.all(image == np.array([255, 255, 0], dtype=np.uint8), axis=2)
    assert cyan.sum() >= 20  # the marker's dot (radius 5 px) and arrow
