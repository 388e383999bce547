"""Reasoner plug-ins: a user plug-in installs like the robot one; the defaults; no import loop."""

from __future__ import annotations

import subprocess
import sys

import pytest

from spatial_designators import DesignatorResolutionError, SpatialReasoner
from spatial_designators.designators import Verdict
from spatial_designators.errors import InvalidInputError
from spatial_designators.plugins import (
    DEFAULT_PLUGINS,
    PluginContext,
    PluginEntry,
    ReasonerPlugin,
    default_plugins,
)
from spatial_designators.world import load_scene


class KeepClearOfTheSink:
    """The README's user plug-in: rejects placements within ``clearance_m`` of a point."""

    name = "keep-clear"

    def __init__(self, x: float, y: float, clearance_m: float) -> None:
        self.point = (x, y)
        self.clearance_m = clearance_m
        self.calls = 0

    def install(self, ctx: PluginContext) -> None:
        def validate(designator, pose):
            self.calls += 1
            dx, dy = pose.x - self.point[0], pose.y - self.point[1]
            return Verdict.REJECT if dx * dx + dy * dy < self.clearance_m**2 else Verdict.UNKNOWN

        ctx.resolver.register_validator(self.name, validate, priority=3)


@pytest.fixture(scope="module")
def world():
    w = load_scene(
        {
            "environment": "kitchen",
            "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
        }
    )
    yield w
    w.close()


def test_a_user_plugin_is_installed_and_its_validator_runs(world):
    """A plug-in given with the defaults gets a context and its validator rejects candidates."""
    clear = KeepClearOfTheSink(-1.0, 1.5, 0.2)
    reasoner = SpatialReasoner(world, plugins=[*default_plugins(), clear])
    assert isinstance(clear, ReasonerPlugin)
    assert list(reasoner.plugins) == ["robot", "keep-clear"]
    poses = [
        p.pose_in_world for p in reasoner.resolve("((near plate-1) (for fork-1))", n=20).solutions
    ]
    assert clear.calls > 0
    assert all((p.x + 1.0) ** 2 + (p.y - 1.5) ** 2 >= 0.2**2 for p in poses)


def test_a_plugin_that_rejects_everything_makes_resolution_fail(world):
    everywhere = KeepClearOfTheSink(-1.0, 1.5, 100.0)
    reasoner = SpatialReasoner(world, plugins=[everywhere])
    with pytest.raises(DesignatorResolutionError, match="keep-clear"):
        reasoner.resolve("((near plate-1) (for fork-1))")


def test_the_default_plugin_is_the_robot_and_an_empty_list_installs_none(world):
    assert [e.name for e in DEFAULT_PLUGINS] == ["robot"]
    assert type(SpatialReasoner(world).robot).__name__ == "RobotReasoning"
    bare = SpatialReasoner(world, plugins=[])
    assert bare.robot is None and dict(bare.plugins) == {}


def test_bad_plugins_are_refused(world):
    with pytest.raises(InvalidInputError, match="install"):
        SpatialReasoner(world, plugins=[object()])
    with pytest.raises(InvalidInputError, match="two plug-ins"):
        SpatialReasoner(world, plugins=[KeepClearOfTheSink(0, 0, 1), KeepClearOfTheSink(0, 0, 1)])
    with pytest.raises(InvalidInputError, match="module:attribute"):
        PluginEntry("x", "no_colon").load()
    with pytest.raises(InvalidInputError, match="already"):
        robot = default_plugins()[0]
        SpatialReasoner(world, plugins=[robot])
        SpatialReasoner(world, plugins=[robot])


def test_the_reasoner_imports_no_robot_module():
    """Importing the reasoner (and plugins) loads nothing of ``spatial_designators.robot``."""
    code = (
        "import sys, spatial_designators.reasoner, spatial_designators.plugins\n"
        "print(sorted(m for m in sys.modules if m.startswith('spatial_designators.robot')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
