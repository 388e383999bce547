"""Resources: memory stays flat over many resolutions, worlds release their pybullet clients
and temporary files. The short versions of ``bench/soak.py`` (10,000 resolutions, 1,000
worlds)."""

from __future__ import annotations

import gc
import itertools
import tempfile
from pathlib import Path

import pytest
from designator_gen import ISLAND, connected_clients

from spatial_designators import SpatialDesignatorError, SpatialReasoner
from spatial_designators.world import World, load_scene

SCENE = {
    "environment": "kitchen",
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.2]},
    ],
}
DESIGNATORS = [
    f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))",
    f"((right-of plate-1) (behind plate-1) (near plate-1) (for mug-1) (on {ISLAND}))",
    f"((on {ISLAND}) (for cup-2))",
    "((far-from plate-1) (for plate-2))",
    "((on table_surface) (context table-setting) (object-count 4) (for plate-3))",
    "((left-of plate-1) (right-of plate-1) (for fork-2))",  # fails
]


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise AssertionError("no VmRSS")


def test_memory_is_flat_over_many_resolutions():
    with load_scene(SCENE) as world:
        reasoner = SpatialReasoner(world, seed=0)
        snapshot = world.snapshot()
        cycle = itertools.cycle(DESIGNATORS)
        start = 0.0
        for k in range(1_000):
            if k == 200:
                gc.collect()
                start = rss_mb()
            try:
                result = reasoner.resolve(next(cycle), n=2)
            except SpatialDesignatorError:
                continue
            world.add_object("placed", "cup", result.solutions[0].pose_in_world)
            world.remove_object("placed")
            if k % 200 == 0:
                world.restore(snapshot)
                reasoner = SpatialReasoner(world, seed=k)
        gc.collect()
        assert rss_mb() - start < 10.0


def test_worlds_release_their_clients():
    gc.collect()
    before = connected_clients()
    for k in range(100):
        world = load_scene(SCENE, visual_shapes=False) if k % 10 == 0 else World()
        world.add_object("bowl-1", "bowl", (0.0, 0.0))
        if k % 4 == 0:
            del world  # never closed: garbage collection disconnects it
            gc.collect()
        else:
            with world:
                pass
    gc.collect()
    assert connected_clients() == before


PLAT = {"type": "plat", "position": [0.0, 0.0]}


def test_failed_scene_loads_release_their_clients():
    before = connected_clients()
    for k in range(20):
        with pytest.raises(SpatialDesignatorError, match="plat"):
            load_scene({"environment": "kitchen", "objects": [{**PLAT, "name": f"p{k}"}]})
    assert connected_clients() == before


def test_closing_removes_the_temporary_urdf_copies(tmp_path, monkeypatch):
    """A URDF with mesh paths is loaded from a resolved copy; closing deletes the copy.

    The copies go to a private temporary folder: other processes on the machine (a second CI
    run, a benchmark) make their own in the shared one at any time.
    """
    private = tmp_path / "tmp"
    private.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(private))
    mesh = tmp_path / "top.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
    urdf = tmp_path / "env.urdf"
    urdf.write_text(
        "<robot name='env'><link name='a_surface'><collision><geometry>"
        "<mesh filename='package://kit/top.obj'/></geometry></collision></link></robot>"
    )
    prefix = "spatial_designators-"
    tmp = Path(tempfile.gettempdir())
    assert tmp == private
    for _ in range(5):
        world = load_scene({"environment": str(urdf), "packages": {"kit": str(tmp_path)}})
        assert "a_surface" in world.surfaces
        assert [p.name.startswith(prefix) for p in tmp.iterdir()] == [True]  # the copy
        world.close()
    assert list(tmp.iterdir()) == []


def test_snapshots_are_released():
    with load_scene(SCENE) as world:
        for _ in range(50):
            world.snapshot()  # dropped at once
        gc.collect()
        start = rss_mb()
        for _ in range(500):
            snap = world.snapshot()
            world.add_object("placed", "cup", (-1.0, 2.0))
            world.restore(snap)
        del snap
        gc.collect()
        assert rss_mb() - start < 10.0
        assert world.object_names == ("plate-1", "cup-1")
