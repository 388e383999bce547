"""Shared fixtures of the test suite."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED_TESTDATA = REPO_ROOT / ".." / "shared" / "testdata"


@pytest.fixture(scope="session")
def shared_testdata() -> Path:
    """``../shared/testdata`` beside the repository checkout; skips the test when absent."""
    path = SHARED_TESTDATA.resolve()
    if not (path / "PROVENANCE.md").is_file():
        pytest.skip(f"shared test data not found at {path}")
    return path


@pytest.fixture(scope="session", autouse=True)
def private_disk_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """The library's disk caches (reachability maps) go to a folder of this test session.

    The suite never writes into the user's cache folder, and two runs at once (two CI clones on
    one machine) share nothing. Subprocesses the tests start inherit it.
    """
    import os

    from spatial_designators.robot.reach_map import CACHE_ENV

    folder = tmp_path_factory.mktemp("disk-cache")
    before = os.environ.get(CACHE_ENV)
    os.environ[CACHE_ENV] = str(folder)
    yield folder
    if before is None:
        os.environ.pop(CACHE_ENV, None)
    else:
        os.environ[CACHE_ENV] = before
