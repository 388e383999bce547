"""The pytest plugin: the sd_world / sd_reasoner fixtures, the sd_scene marker, assert_relations."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from importlib.metadata import entry_points

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.errors import UnknownNameError
from spatial_designators.pytest_plugin import assert_relations
from spatial_designators.world import load_scene

pytest_plugins = ["pytester"]

ISLAND = "kitchen_island_surface"
PLATE_SCENE = {
    "environment": "kitchen",
    "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5], "surface": ISLAND}],
}
FORK = "((left-of plate-1) (near plate-1) (for fork-1))"

PLUGIN = "spatial_designators.pytest_plugin"


def _plugin_args() -> list[str]:
    """``-p spatial_designators.pytest_plugin`` unless the entry point loads it already.

    Naming it as well would register the module twice (pytest refuses that).
    """
    autoload = not os.environ.get("PYTEST_DISABLE_PLUGIN_AUTOLOAD")
    installed = any(ep.name == PLUGIN for ep in entry_points(group="pytest11"))
    return [] if autoload and installed else ["-p", "spatial_designators.pytest_plugin"]


def _run(pytester: pytest.Pytester, source: str, *args: str) -> pytest.RunResult:
    """Run one test file in an in-process inner session with the plugin loaded."""
    pytester.makepyfile(test_scenario=textwrap.dedent(source))
    return pytester.runpytest_inprocess(*_plugin_args(), *args)


@pytest.fixture(scope="module")
def plate_and_fork():
    """The plate on the island and a fork resolved left of and near it."""
    world = load_scene(PLATE_SCENE, visual_shapes=False)
    reasoner = SpatialReasoner(world, seed=0)
    fork = reasoner.resolve(FORK).solutions[0]
    world.add_object("fork-1", "fork", fork.pose_in_world)
    yield world, reasoner
    world.close()


# --- assert_relations -------------------------------------------------------------------------


def test_assert_relations_holds(plate_and_fork):
    world, reasoner = plate_and_fork
    held = assert_relations(world, "fork-1", "plate-1", ["left-of", "near"])
    assert {"left-of", "near"} <= held
    assert_relations(world, "fork-1", "plate-1", ["(left-of)", " (near) "], reasoner=reasoner)
    assert_relations(world, "fork-1", "plate-1", "left-of")


def test_assert_relations_fails_with_a_readable_message(plate_and_fork):
    world, _ = plate_and_fork
    with pytest.raises(AssertionError) as info:
        assert_relations(world, "fork-1", "plate-1", ["right-of"])
    message = str(info.value)
    assert "missing ['right-of']" in message
    assert "expected: ['right-of']" in message
    assert "'left-of'" in message and "'near'" in message  # what holds instead
    fork = world.object("fork-1").pose_in_world.position
    assert f"fork-1 at ({fork[0]:.3f}, {fork[1]:.3f}, {fork[2]:.3f})" in message
    assert "plate-1 at (-1.000, 1.500, " in message
    with pytest.raises(AssertionError, match=r"missing \['far-from'\]"):
        assert_relations(world, "fork-1", "plate-1", ["left-of", "far-from"])


def test_assert_relations_rejects_unknown_and_malformed_names(plate_and_fork):
    world, reasoner = plate_and_fork
    with pytest.raises(UnknownNameError, match=r"left-off.*did you mean 'left-of'"):
        assert_relations(world, "fork-1", "plate-1", ["left-off"])
    with pytest.raises(UnknownNameError):
        assert_relations(world, "fork-1", "plate-1", ["left-off"], reasoner=reasoner)
    with pytest.raises(ValueError, match="not a relation name"):
        assert_relations(world, "fork-1", "plate-1", ["(left-of plate-1)"])
    with pytest.raises(ValueError, match="no relations"):
        assert_relations(world, "fork-1", "plate-1", [])
    with pytest.raises(ValueError, match="'between' takes 2 reference"):
        assert_relations(world, "fork-1", "plate-1", ["between"])
    with pytest.raises(TypeError, match="ref must be"):
        assert_relations(world, "fork-1", 3, ["near"])


def test_assert_relations_with_two_references():
    objects = [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.55], "surface": ISLAND},
        {"name": "plate-2", "type": "plate", "position": [-1.0, 0.95], "surface": ISLAND},
        {"name": "fork-1", "type": "fork", "position": [-1.0, 1.25], "surface": ISLAND},
    ]
    with load_scene({"environment": "kitchen", "objects": objects}, visual_shapes=False) as world:
        assert "between" in assert_relations(world, "fork-1", ["plate-1", "plate-2"], ["between"])
        with pytest.raises(ValueError, match="'left-of' takes 1 reference"):
            assert_relations(world, "fork-1", ("plate-1", "plate-2"), ["left-of"])
        with pytest.raises(AssertionError, match=r"missing \['between'\]"):
            assert_relations(world, "plate-1", ["fork-1", "plate-2"], ["between"])


def test_assert_relations_rejects_another_worlds_reasoner(plate_and_fork):
    world, _ = plate_and_fork
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as other:
        reasoner = SpatialReasoner(other)
        with pytest.raises(ValueError, match="not a reasoner of this world"):
            assert_relations(world, "fork-1", "plate-1", ["near"], reasoner=reasoner)


# --- registration -----------------------------------------------------------------------------


def test_entry_point_is_registered():
    names = {ep.name: ep.value for ep in entry_points(group="pytest11")}
    # named as the module: `-p spatial_designators.pytest_plugin` or pytest_plugins = [...]
    # then find it loaded already (another name made pytest refuse it as registered twice)
    assert names.get(PLUGIN) == PLUGIN


def test_importing_the_plugin_imports_no_world():
    code = (
        "import sys, spatial_designators.pytest_plugin\n"
        "heavy = [m for m in sys.modules if m.startswith(('pybullet', 'spatial_designators.world',"
        " 'spatial_designators.reasoner', 'spatial_designators.relations'))]\n"
        "assert not heavy, heavy\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_marker_is_registered_for_strict_markers(pytester):
    result = _run(
        pytester,
        """
        import pytest

        @pytest.mark.sd_scene(seed=1)
        def test_marked():
            pass
        """,
        "--strict-markers",
    )
    result.assert_outcomes(passed=1)


# --- the fixtures in an inner session ---------------------------------------------------------


def test_passing_scenario_with_a_dict_scene(pytester):
    result = _run(
        pytester,
        f"""
        import pytest
        from spatial_designators.pytest_plugin import assert_relations

        SCENE = {PLATE_SCENE!r}

        @pytest.mark.sd_scene(SCENE)
        def test_fork_left_of_plate(sd_world, sd_reasoner):
            assert sd_world.object_names == ("plate-1",)
            fork = sd_reasoner.resolve({FORK!r}).solutions[0]
            sd_world.add_object("fork-1", "fork", fork.pose_in_world)
            assert_relations(sd_world, "fork-1", "plate-1", ["left-of", "near"])
        """,
    )
    result.assert_outcomes(passed=1)


def test_failing_scenario_names_the_missing_relation(pytester):
    result = _run(
        pytester,
        f"""
        import pytest
        from spatial_designators.pytest_plugin import assert_relations

        @pytest.mark.sd_scene({PLATE_SCENE!r})
        def test_fork_right_of_plate(sd_world, sd_reasoner):
            fork = sd_reasoner.resolve({FORK!r}).solutions[0]
            sd_world.add_object("fork-1", "fork", fork.pose_in_world)
            assert_relations(sd_world, "fork-1", "plate-1", ["near", "right-of"])
        """,
    )
    result.assert_outcomes(failed=1)
    out = result.stdout.str()
    assert "AssertionError: fork-1 relative to plate-1: missing ['right-of']" in out
    assert "expected: ['near', 'right-of']" in out
    assert "plate-1 at (-1.000, 1.500, " in out
    result.stdout.re_match_lines([r".*holds: +\[.*'left-of'.*\]"])


def test_scene_file_by_relative_path(pytester):
    scenes = pytester.mkdir("scenes")
    (scenes / "plate.json").write_text(json.dumps(PLATE_SCENE))
    result = _run(
        pytester,
        """
        import pytest

        @pytest.mark.sd_scene("scenes/plate.json")
        def test_from_file(sd_world):
            assert sd_world.object_names == ("plate-1",)
        """,
        "--rootdir",
        str(pytester.path),
    )
    result.assert_outcomes(passed=1)


def test_scene_file_relative_to_the_test_file_not_the_working_directory(pytester):
    sub = pytester.mkpydir("suite")
    (sub / "plate.json").write_text(json.dumps(PLATE_SCENE))
    (sub / "test_in_sub.py").write_text(
        textwrap.dedent(
            """
            import pytest

            @pytest.mark.sd_scene("plate.json")
            def test_from_file(sd_world):
                assert "plate-1" in sd_world.object_names
            """
        )
    )
    result = pytester.runpytest_inprocess(*_plugin_args(), "suite")
    result.assert_outcomes(passed=1)


def test_missing_scene_file_is_a_setup_error(pytester):
    result = _run(
        pytester,
        """
        import pytest

        @pytest.mark.sd_scene("nowhere.json")
        def test_missing(sd_world):
            pass
        """,
    )
    result.assert_outcomes(errors=1)


def test_default_kitchen_and_seed_zero(pytester):
    result = _run(
        pytester,
        """
        def test_kitchen(sd_world, sd_reasoner):
            assert sd_world.object_names == ()
            assert "kitchen_island_surface" in sd_world.surfaces
            assert sd_reasoner.world is sd_world
            assert not sd_world.visual_shapes
        """,
    )
    result.assert_outcomes(passed=1)


def test_sd_scene_fixture_overrides_the_kitchen_and_the_marker_overrides_it(pytester):
    result = _run(
        pytester,
        f"""
        import pytest

        @pytest.fixture
        def sd_scene():
            return {PLATE_SCENE!r}

        def test_from_fixture(sd_world):
            assert sd_world.object_names == ("plate-1",)

        @pytest.mark.sd_scene({{"environment": "kitchen"}})
        def test_marker_wins(sd_world):
            assert sd_world.object_names == ()
        """,
    )
    result.assert_outcomes(passed=2)


def test_a_parametrized_sd_scene_fixture_runs_each_scene(pytester):
    (pytester.path / "plate.json").write_text(json.dumps(PLATE_SCENE))
    result = _run(
        pytester,
        """
        import pytest

        @pytest.fixture(params=["plate.json", {"environment": "kitchen"}])
        def sd_scene(request):
            return request.param

        def test_each(sd_world):
            assert sd_world.object_names in (("plate-1",), ())
        """,
    )
    result.assert_outcomes(passed=2)


def test_seed_keyword(pytester):
    """Same seed, same first solution; the marker's seed is the reasoner's."""
    result = _run(
        pytester,
        f"""
        import pytest
        from spatial_designators import SpatialReasoner

        SCENE = {PLATE_SCENE!r}

        def first(reasoner):
            return reasoner.resolve({FORK!r}).solutions[0].pose_in_world.position

        @pytest.mark.sd_scene(SCENE, seed=7)
        def test_seed_seven(sd_world, sd_reasoner):
            assert first(sd_reasoner) == first(SpatialReasoner(sd_world, seed=7))

        @pytest.mark.sd_scene(SCENE)
        def test_seed_zero(sd_world, sd_reasoner):
            assert first(sd_reasoner) == first(SpatialReasoner(sd_world, seed=0))

        @pytest.mark.sd_scene(SCENE, seeds=7)
        def test_typo(sd_reasoner):
            pass
        """,
    )
    result.assert_outcomes(passed=2, errors=1)
    result.stdout.fnmatch_lines(["*unknown keyword(s) seeds; known: seed*"])


def test_world_is_closed_after_the_test(pytester):
    result = _run(
        pytester,
        """
        WORLDS = []

        def test_uses_a_world(sd_world):
            WORLDS.append(sd_world)
            assert not sd_world.closed

        def test_it_was_closed():
            assert len(WORLDS) == 1 and WORLDS[0].closed

        def test_fails_with_a_world(sd_world):
            WORLDS.append(sd_world)
            assert False

        def test_closed_after_a_failure_too():
            assert len(WORLDS) == 2 and WORLDS[1].closed
        """,
        "-p",
        "no:randomly",
    )
    result.assert_outcomes(passed=3, failed=1)


def test_explicit_loading_next_to_the_entry_point_works(pytester):
    """``pytest_plugins = [...]`` in a conftest (the usual explicit form) is not refused."""
    pytester.makeconftest('pytest_plugins = ["spatial_designators.pytest_plugin"]')
    pytester.makepyfile(
        """
        def test_kitchen(sd_world):
            assert "kitchen_island_surface" in sd_world.surfaces
        """
    )
    result = pytester.runpytest_inprocess(*_plugin_args())
    result.assert_outcomes(passed=1)


def test_a_seed_only_method_marker_keeps_the_class_scene(pytester, tmp_path):
    pytester.makepyfile(
        """
        import pytest

        @pytest.mark.sd_scene("does-not-exist.json")
        class TestScene:
            @pytest.mark.sd_scene(seed=3)
            def test_it(self, sd_world):
                pass
        """
    )
    result = pytester.runpytest_inprocess(*_plugin_args())
    result.assert_outcomes(errors=1)  # the class's scene file is looked for, not the kitchen
    result.stdout.fnmatch_lines(["*does-not-exist.json*"])
