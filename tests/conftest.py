"""Shared fixtures of the test suite."""

from __future__ import annotations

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
