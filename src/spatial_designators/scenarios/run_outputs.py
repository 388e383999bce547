"""The output folder of a table-setting run: stage pictures, final views, report.json.

Stage costmaps are written while the run goes (by :class:`~.table_setting.TableSetting`);
:func:`write_outputs` adds the final top view and 3D view, then report.json, which lists every
picture (``files``). Every file is atomic (see :mod:`spatial_designators.outputs`). When the
run or the writing is interrupted (KeyboardInterrupt) after the first picture, report.json is
written marked ``"interrupted": true`` beside exactly the pictures it lists, and the
interrupt goes on; before the first picture the folder is left as it was.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING

from ..outputs import OutputFolder, deferred_interrupts

if TYPE_CHECKING:
    from .report import TableSettingReport
    from .table_setting import TableSetting

REPORT_NAME = "report.json"
TOP_VIEW_NAME = "table_top_view.png"
VIEW_3D_NAME = "table_3d.png"


def output_folder(target: str | Path | OutputFolder | None) -> OutputFolder | None:
    """The folder a run writes to.

    An :class:`OutputFolder` is used as it is (it decides whether foreign files are refused);
    a plain path is opened with ``force`` (files the library did not write are kept, files of
    the same names replaced, the library's own earlier files removed).
    """
    if target is None or isinstance(target, OutputFolder):
        return target
    return OutputFolder(target, force=True)


def picture_name(index: int, object_name: str) -> str:
    """``costmap_NN_<object>.png``, with characters unfit for a file name replaced by ``_``."""
    return f"costmap_{index:02d}_{re.sub(r'[^A-Za-z0-9._-]', '_', object_name)}.png"


def write_report(folder: OutputFolder, report: TableSettingReport) -> Path:
    """Write report.json listing the pictures written to ``folder`` so far (``files``)."""
    with deferred_interrupts():
        report.files = [name for name in folder.files if name != REPORT_NAME]
        return folder.write_json(REPORT_NAME, report.to_json())


def write_interrupted(folder: OutputFolder | None, report: TableSettingReport) -> Path | None:
    """Mark ``report`` interrupted; write it if the folder holds pictures of this run."""
    with deferred_interrupts():
        report.interrupted = True
        if folder is None or not folder.started:
            return None
        return write_report(folder, report)


def write_outputs(
    table_setting: TableSetting,
    report: TableSettingReport,
    out_dir: str | Path | OutputFolder | None = None,
) -> list[Path]:
    """Write the final top view, a 3D view and then report.json; return the files of the run.

    Args:
        table_setting: The run (its world as it ended).
        report: Its report (``files`` is filled in).
        out_dir: The folder; default (or the same folder): the run's ``pictures_dir``, beside
            the stage costmaps. Another folder gets the final views and report.json only.

    Raises:
        InvalidInputError: no folder given and the run has none.
        OutputConflictError: the folder holds files the library did not write (only for an
            :class:`OutputFolder` without ``force``).
    """
    from ..errors import InvalidInputError
    from .pictures import render_3d_image, surface_bounds, table_camera, top_view_image

    folder = table_setting.output
    if out_dir is not None and (
        folder is None or Path(_path_of(out_dir)).resolve() != folder.path.resolve()
    ):
        folder = output_folder(out_dir)
    if folder is None:
        raise InvalidInputError("write_outputs needs an output folder (out_dir or pictures_dir)")
    try:
        world = table_setting.world
        table = world.surface(table_setting.config.table)
        bounds = surface_bounds(table)
        grid = table_setting.reasoner.costmap(f"((on {table.name}))").grid
        placed = report.placements
        caption = (
            f"((on {table.name})): the final table, {len(placed)} objects placed "
            "(markers: the chosen poses, numbered in the order placed)"
        )
        poses = [p.placement.pose_in_world for p in placed]
        image = top_view_image(world, grid, bounds=bounds, caption=caption, poses=poses)
        folder.write_image(TOP_VIEW_NAME, image)
        view = table_camera(world, table)  # the whole table, from beyond it seen from the robot
        image = render_3d_image(
            world,
            target_in_world=view.target_in_world,
            distance_m=view.distance_m,
            yaw_deg=view.yaw_deg,
            pitch_deg=view.pitch_deg,
        )
        folder.write_image(VIEW_3D_NAME, image)
        write_report(folder, report)
    except KeyboardInterrupt:
        write_interrupted(folder, report)
        raise
    return [folder.path / REPORT_NAME, *(folder.path / name for name in report.files)]


def _path_of(target: str | Path | OutputFolder) -> Path:
    return target.path if isinstance(target, OutputFolder) else Path(target)
