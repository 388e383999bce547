"""Fixtures of the robustness tests: a kitchen with a plate and a cup, checked for changes."""

from __future__ import annotations

import pytest
from designator_gen import world_state

from spatial_designators import SpatialReasoner
from spatial_designators.world import load_scene

SCENE = {
    "environment": "kitchen",
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.2]},
    ],
}


@pytest.fixture(scope="module")
def world():
    w = load_scene(SCENE)
    yield w
    w.close()


@pytest.fixture(scope="module")
def reasoner(world):
    return SpatialReasoner(world, seed=0)


@pytest.fixture
def unchanged(world):
    """Assert after the test that the module's world is exactly as before it."""
    before = world_state(world)
    yield
    assert world_state(world) == before
