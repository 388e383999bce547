"""Locating robot model files shipped by installed distributions (never hard-coded paths)."""

from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

from ..errors import ModelLoadError

_ERD = "example-robot-data"
_PR2_URDF_SUFFIX = "pr2_description/urdf/pr2.urdf"


@cache
def distribution_robots_dir(distribution: str, urdf_suffix: str) -> Path:
    """Return the ``robots`` folder of ``distribution`` that holds ``robots/<urdf_suffix>``.

    Raises:
        ModelLoadError: the distribution is not installed or does not ship that file.
    """
    try:
        dist = importlib.metadata.distribution(distribution)
    except importlib.metadata.PackageNotFoundError as e:
        raise ModelLoadError(
            f"the '{distribution}' distribution is not installed; pip install {distribution}"
        ) from e
    wanted = "robots/" + urdf_suffix
    for f in dist.files or ():
        if str(f).replace("\\", "/").endswith(wanted):
            urdf = Path(str(dist.locate_file(f)))
            if urdf.is_file():
                # .../robots/<suffix> -> .../robots
                return urdf.parents[len(Path(urdf_suffix).parts) - 1]
    raise ModelLoadError(f"'{distribution}' is installed but ships no {wanted}")


def example_robot_data_robots_dir() -> Path:
    """Return the ``robots`` folder of the installed example-robot-data distribution.

    Raises:
        ModelLoadError: the distribution is not installed or ships no PR2 URDF.
    """
    return distribution_robots_dir(_ERD, _PR2_URDF_SUFFIX)


def pr2_urdf_path() -> Path:
    """Return the path of the PR2 URDF of the installed example-robot-data distribution."""
    return example_robot_data_robots_dir() / _PR2_URDF_SUFFIX


def pr2_package_dirs() -> list[Path]:
    """Folders to resolve the PR2 URDF's ``package://example-robot-data/robots/...`` meshes.

    Each returned folder contains an ``example-robot-data`` folder (the ROS package the URDF's
    mesh paths name), as Pinocchio's ``package_dirs`` expects.
    """
    return [example_robot_data_robots_dir().parents[1]]
