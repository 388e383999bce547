"""A pytest plugin for scenario suites: a world, a reasoner and a relation assertion.

Installed with the package (entry point ``pytest11``), so every test run has:

* the fixture ``sd_world``: a :class:`~spatial_designators.world.World` loaded with
  :func:`~spatial_designators.world.load_scene` (without visual shapes), closed after the test.
  Its scene is, in this order, the argument of the test's ``@pytest.mark.sd_scene(scene)``
  marker (a dict, or the path of a scene JSON file), the value of a fixture ``sd_scene`` the
  suite defines (it overrides the built-in one), or the built-in kitchen
  ``{"environment": "kitchen"}``. Relative paths (of the scene file, and those inside a dict
  scene) are relative to the test file's folder;
* the fixture ``sd_reasoner``: a :class:`~spatial_designators.SpatialReasoner` of ``sd_world``
  with seed 0, or the marker's ``seed=`` keyword (``@pytest.mark.sd_scene(seed=3)`` keeps the
  scene of the fixture);
* :func:`assert_relations`: that relations hold between two objects, as
  :func:`~spatial_designators.describe` sees them, with a readable failure message.

Importing this module imports neither pybullet nor the world: pytest loads every installed
plugin in every test run, so the heavy layers are imported by the fixtures when a test uses them.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from .reasoner import SpatialReasoner
    from .relations.describe import Described
    from .world import World

__all__ = ["DEFAULT_SCENE", "MARKER", "assert_relations"]

#: The name of the marker that chooses a test's scene and seed.
MARKER = "sd_scene"

#: The scene of ``sd_world`` when neither the marker nor a fixture ``sd_scene`` gives one.
DEFAULT_SCENE: Mapping[str, Any] = {"environment": "kitchen"}

_MARKER_KEYWORDS = ("seed",)

SceneSource = str | os.PathLike[str] | Mapping[str, Any]


def pytest_configure(config: pytest.Config) -> None:
    """Register the ``sd_scene`` marker (so ``--strict-markers`` accepts it)."""
    config.addinivalue_line(
        "markers",
        f"{MARKER}(scene=None, *, seed=0): the scene of the sd_world fixture (a dict, or a scene "
        "JSON file relative to the test file) and the seed of sd_reasoner",
    )


def _markers(request: pytest.FixtureRequest) -> list[pytest.Mark]:
    """The test's ``sd_scene`` markers, closest first (method, class, module), checked."""
    marks = list(request.node.iter_markers(MARKER))
    for mark in marks:
        if len(mark.args) > 1:
            raise TypeError(
                f"@pytest.mark.{MARKER} takes one scene (a dict or a path), got {len(mark.args)}"
            )
        unknown = sorted(set(mark.kwargs) - set(_MARKER_KEYWORDS))
        if unknown:
            raise TypeError(
                f"@pytest.mark.{MARKER}: unknown keyword(s) {', '.join(unknown)}; "
                f"known: {', '.join(_MARKER_KEYWORDS)}"
            )
    return marks


def _marked_scene(request: pytest.FixtureRequest) -> object | None:
    """The scene of the closest marker that gives one (a seed-only marker keeps the outer's)."""
    return next((m.args[0] for m in _markers(request) if m.args), None)


def _marked_seed(request: pytest.FixtureRequest) -> Any:
    """The seed of the closest marker that gives one, else 0."""
    return next((m.kwargs["seed"] for m in _markers(request) if "seed" in m.kwargs), 0)


def _test_dir(request: pytest.FixtureRequest) -> Path:
    """The folder of the requesting test's file."""
    return Path(request.node.path).resolve().parent


def _scene_source(value: object, base: Path, where: str) -> SceneSource:
    """``value`` checked to be a scene (a mapping, or a path made absolute against ``base``)."""
    if isinstance(value, Mapping):
        return value
    if isinstance(value, str | os.PathLike):
        path = Path(value)
        return path if path.is_absolute() else base / path
    raise TypeError(
        f"{where}: expected a scene dict or the path of a scene JSON file, "
        f"got {type(value).__name__}"
    )


@pytest.fixture
def sd_scene() -> SceneSource:
    """The scene of ``sd_world`` without a marker: the kitchen; define ``sd_scene`` to override."""
    return DEFAULT_SCENE


@pytest.fixture
def sd_world(request: pytest.FixtureRequest, sd_scene: object) -> Iterator[World]:
    """A world loaded from the test's scene (marker, ``sd_scene`` fixture or kitchen).

    Loaded without visual shapes (faster; no camera images) and closed after the test.
    """
    from .world import load_scene

    marked = _marked_scene(request)
    base = _test_dir(request)
    if marked is not None:
        source = _scene_source(marked, base, f"@pytest.mark.{MARKER}")
    else:
        source = _scene_source(sd_scene, base, "the sd_scene fixture")
    # a dict's relative paths (environment URDFs, meshes) are the test file's, as a file's own
    base_dir = base if isinstance(source, Mapping) else None
    world = load_scene(source, base_dir, visual_shapes=False)
    try:
        yield world
    finally:
        world.close()


@pytest.fixture
def sd_reasoner(request: pytest.FixtureRequest, sd_world: World) -> SpatialReasoner:
    """A reasoner of ``sd_world``, seed 0 or the ``seed=`` of the test's ``sd_scene`` marker."""
    from .reasoner import SpatialReasoner

    return SpatialReasoner(sd_world, seed=_marked_seed(request))


def _relation_key(name: object) -> str:
    """A relation name as its key: ``"left-of"`` and ``"(left-of)"`` are ``"left-of"``."""
    if not isinstance(name, str):
        raise TypeError(f"assert_relations: relation names are strings, got {name!r}")
    key = name.strip()
    if key.startswith("(") and key.endswith(")"):
        key = key[1:-1].strip()
    if not key or any(c.isspace() or c in "()" for c in key):
        raise ValueError(
            f"assert_relations: {name!r} is not a relation name; give the key alone, "
            "e.g. 'left-of' (the references are the obj and ref arguments)"
        )
    return key


def _references(ref: object) -> tuple[Any, ...]:
    """``ref`` as describe's references: one name or point, or several names (``between``)."""
    if isinstance(ref, str):
        return (ref,)
    if isinstance(ref, tuple | list):
        items = tuple(ref)
        if len(items) == 2 and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in items
        ):
            return (tuple(float(v) for v in items),)  # a point (x, y), for (facing (x y))
        if items and all(isinstance(v, str) for v in items):
            return items
    raise TypeError(
        "assert_relations: ref must be an object name, a point (x, y) or a list of object "
        f"names, got {ref!r}"
    )


def _where(world: World, name: Any) -> str:
    """Where ``name`` is (an object's or the robot's position, or the point), for messages."""
    if isinstance(name, tuple):
        position: Iterable[float] = name
    elif name == "robot":
        position = world.robot_base_pose.position
    else:
        position = world.object(name).pose_in_world.position
    return "(" + ", ".join(f"{float(v):.3f}" for v in position) + ")"


def assert_relations(
    world: World,
    obj: str,
    ref: str | tuple[float, float] | Iterable[str],
    relations: str | Iterable[str],
    *,
    reasoner: SpatialReasoner | None = None,
    viewpoint: object = None,
) -> Described:
    """Assert that every relation in ``relations`` holds for ``obj`` relative to ``ref``.

    The objects are taken where they stand in ``world``; the relations that hold are those of
    :func:`~spatial_designators.describe` (or of ``reasoner.describe``, with the reasoner's own
    relations and knowledge, when ``reasoner`` is given).

    Args:
        world: The world the objects are in.
        obj: The object described (``"fork-1"``).
        ref: The reference object (``"plate-1"``), ``"robot"``, a point ``(x, y)`` (for
            ``facing``), or a list of object names for relations of higher arity
            (``["plate-1", "plate-2"]`` for ``between``).
        relations: Relation keys, with or without parentheses: ``["left-of", "(near)"]``
            (a single string is one key).
        reasoner: A reasoner of ``world`` whose relations to use (custom ones too).
        viewpoint: Optional viewer for the directional relations, as in ``(viewpoint V)``.

    Returns:
        Every relation that holds (a :class:`~.relations.describe.Described`).

    Raises:
        AssertionError: a relation does not hold; the message lists the relations that hold,
            the missing ones and both objects' positions.
        UnknownNameError: a relation name is not a relation of the registry (a typo never
            passes silently).
        ValueError: no relations are given, a relation takes another number of references,
            or the reasoner is another world's.
    """
    __tracebackhide__ = True
    from .errors import UnknownNameError

    names = [relations] if isinstance(relations, str) else list(relations)
    keys = list(dict.fromkeys(_relation_key(n) for n in names))
    if not keys:
        raise ValueError("assert_relations: no relations given")
    refs = _references(ref)
    if reasoner is not None:
        if reasoner.world is not world:
            raise ValueError("assert_relations: the reasoner is not a reasoner of this world")
        registry = reasoner.context.relations
    else:
        from .relations.builtin import default_relations
        from .relations.contract import RelationRegistry

        registry = RelationRegistry(default_relations())
    for key in keys:
        if key not in registry:
            raise UnknownNameError("relation", key, registry.keys())
        arities = sorted({r.arity for r in registry if r.key == key})
        if len(refs) not in arities:
            takes = " or ".join(str(a) for a in arities)
            raise ValueError(
                f"assert_relations: '{key}' takes {takes} reference(s), got {len(refs)}: {ref!r}"
            )
    if reasoner is not None:
        held = reasoner.describe(obj, *refs, viewpoint=viewpoint)
    else:
        from .relations.describe import describe

        held = describe(world, obj, *refs, viewpoint=viewpoint, relations=registry)
    missing = [k for k in keys if k not in held]
    if missing:
        ref_text = ", ".join(str(r) for r in refs)
        lines = [
            f"{obj} relative to {ref_text}: missing {missing}",
            f"  expected: {keys}",
            f"  holds:    {list(held)}",
            f"  {obj} at {_where(world, obj)}",
            *(f"  {r} at {_where(world, r)}" for r in refs),
        ]
        if viewpoint is not None:
            lines.append(f"  seen from {viewpoint!r}")
        raise AssertionError("\n".join(lines))
    return held
