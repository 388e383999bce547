"""Locating robot model files shipped by installed distributions (never hard-coded paths)."""

from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

from ..errors import ModelLoadError

_ERD = "example-robot-data"
_PR2_URDF_SUFFIX = "robots/pr2_description/urdf/pr2.urdf"


@cache
def example_robot_data_robots_dir() -> Path:
    """Return the ``robots`` folder of the installed example-robot-data distribution.

    Raises:
        ModelLoadError: the distribution is not installed or ships no PR2 URDF.
    """
    try:
        dist = importlib.metadata.distribution(_ERD)
    except importlib.metadata.PackageNotFoundError as e:
        raise ModelLoadError(
            f"the '{_ERD}' distribution is not installed; pip install {_ERD}"
        ) from e
    for f in dist.files or ():
        if str(f).replace("\\", "/").endswith(_PR2_URDF_SUFFIX):
            urdf = Path(str(dist.locate_file(f)))
            if urdf.is_file():
                # .../robots/pr2_description/urdf/pr2.urdf -> .../robots
                return urdf.parents[2]
    raise ModelLoadError(f"'{_ERD}' is installed but ships no {_PR2_URDF_SUFFIX}")


def pr2_urdf_path() -> Path:
    """Return the path of the PR2 URDF of the installed example-robot-data distribution."""
    return example_robot_data_robots_dir() / "pr2_description" / "urdf" / "pr2.urdf"


def pr2_package_dirs() -> list[Path]:
    """Folders to resolve the PR2 URDF's ``package://example-robot-data/robots/...`` meshes.

    Each returned folder contains an ``example-robot-data`` folder (the ROS package the URDF's
    mesh paths name), as Pinocchio's ``package_dirs`` expects.
    """
    return [example_robot_data_robots_dir().parents[1]]
