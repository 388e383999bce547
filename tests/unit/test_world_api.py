"""The curated public API of spatial_designators.world imports, name by name."""

from __future__ import annotations

import importlib

import spatial_designators.world as world_package


def test_every_name_in_all_imports():
    module = importlib.import_module("spatial_designators.world")
    for name in world_package.__all__:
        assert getattr(module, name) is not None, name
    assert sorted(world_package.__all__) == sorted(set(world_package.__all__))


def test_importing_the_package_starts_no_client():
    import subprocess
    import sys

    code = (
        "import pybullet, spatial_designators.world; "
        "print(pybullet.getConnectionInfo(physicsClientId=0)['isConnected'])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "0"
