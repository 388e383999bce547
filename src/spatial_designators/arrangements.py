"""Arrangements: several objects placed jointly, by backtracking over designator chains.

:func:`arrange` (also :meth:`SpatialReasoner.arrange
<spatial_designators.reasoner.SpatialReasoner.arrange>`) takes one location designator per
object name. A designator may refer to objects of the same arrangement that do not exist yet
(``fork-1`` left of ``plate-1``, both new): an object is placed after every arrangement object it
refers to. Its type is ``(type T)``, else the world object's type when the name exists (the
object is then moved), else read from the name (``fork-1`` -> ``fork``), as
:meth:`RelationContext.placed <spatial_designators.relations.context.RelationContext.placed>`
does; ``(for NAME)`` is added when the designator has none.

The search (:mod:`.arrangement_search`) is backtracking over each designator's solution chain
(:meth:`LocationDesignator.next_solution
<spatial_designators.designators.LocationDesignator.next_solution>`), most-constrained object
first (the fewest non-zero cells in its merged costmap), with forward checking (a placed object
is put into the world at once, so the others' collision and relation checks see it; every object
that is ready then must still have a valid solution, else the search backtracks at once: to the
last placed object, or, when the failing designator's costmap vanished, to the last of the
objects it refers to) and bounds on the total candidates and on the alternatives per object.
The world is unchanged until :meth:`Arrangement.apply` (or :meth:`World.apply
<spatial_designators.world.World.apply>`) commits the result.
"""

from __future__ import annotations

import time
import weakref
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from . import rounding
from .designators import Designator, LocationDesignator
from .designators.description import DescriptionLike, Property
from .errors import FieldError, InvalidInputError, UnknownNameError
from .interrupts import deferred_interrupts, restoring
from .relations.context import type_from_name
from .relations.properties import single

if TYPE_CHECKING:
    from pathlib import Path

    from .reasoner import Placement, SpatialReasoner
    from .world import World

#: The default bound on the candidates one :func:`arrange` call may judge.
DEFAULT_MAX_CANDIDATES = 10_000
#: The default number of alternatives tried for one object before the search backtracks past it.
DEFAULT_MAX_ALTERNATIVES = 30
#: Keys whose values name the placed object itself, not a reference.
_OWN_KEYS = frozenset({"for", "type"})


class CircularReferenceError(InvalidInputError):
    """Objects of an arrangement refer to each other in a circle, so none can go first.

    Attributes:
        cycle: The names along the circle, the first repeated at the end.
    """

    def __init__(self, cycle: tuple[str, ...]) -> None:
        self.cycle = cycle
        super().__init__(
            "objects of the arrangement refer to each other in a circle: "
            f"{' -> '.join(cycle)}; each object is placed after the ones it refers to"
        )


class TypeClashError(InvalidInputError):
    """An arrangement names an existing object but gives it another type.

    Attributes:
        name: The object's name.
        world_type: Its type in the world.
        given_type: The type the arrangement gives it.
    """

    def __init__(self, name: str, world_type: str, given_type: str) -> None:
        self.name = name
        self.world_type = world_type
        self.given_type = given_type
        super().__init__(
            f"'{name}' is a {world_type} in the world, but the arrangement makes it a "
            f"{given_type}; use another name, or (type {world_type})"
        )


class ArrangementFileError(FieldError):
    """An arrangement file is malformed; ``field`` is the JSON path, e.g. ``objects.fork-1``."""


class Failure(NamedTuple):
    """Why an object could not be placed: its name and the message of its designator's failure."""

    object: str
    message: str


@dataclass(frozen=True)
class Arrangement:
    """The result of :func:`arrange`: every pose, or a diagnosis.

    Attributes:
        success: Whether every object was placed.
        placements: Per object name (the input's order), its pose and support; empty when the
            search failed. Read-only.
        candidates: Candidates judged by the objects' validators, over the whole search (a
            designator that produced none counts as one).
        backtracks: Alternatives tried after a failure (each undoes one placement).
        seconds: Wall time of the search, s.
        failures: When the search failed: the objects that could not be placed, the most
            frequent first, each with the message of its designator's last failure (which names
            contradicting relations and the validators' rejection reasons); first, when the
            candidate bound stopped the search, an entry saying so.
        types: Per object name, the type it is placed as (for :meth:`apply`). Read-only.
        reason: Why the search failed, or None.
    """

    success: bool
    placements: Mapping[str, Placement]
    candidates: int
    backtracks: int
    seconds: float
    failures: tuple[Failure, ...] = ()
    types: Mapping[str, str] = field(default_factory=dict)
    reason: str | None = None
    # the world arranged in, weakly (for _repr_png_'s top view); None: drawn without one
    _world: weakref.ref[World] | None = field(default=None, kw_only=True, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "placements", MappingProxyType(dict(self.placements)))
        object.__setattr__(self, "types", MappingProxyType(dict(self.types)))
        object.__setattr__(self, "failures", tuple(Failure(*f) for f in self.failures))

    def to_json(self) -> dict[str, Any]:
        """The JSON shape of ``spatial-designators arrange --json``."""
        return {
            "success": self.success,
            "placements": {
                name: {
                    "position": rounding.lengths(p.pose_in_world.position),
                    "orientation": rounding.quaternion(p.pose_in_world.orientation),
                    "yaw": rounding.radians(p.yaw),
                    "support": p.support,
                }
                for name, p in self.placements.items()
            },
            "candidates": self.candidates,
            "backtracks": self.backtracks,
            "seconds": rounding.seconds(self.seconds),
            "failures": [{"object": f.object, "message": f.message} for f in self.failures],
        }

    def __repr__(self) -> str:
        """Placed objects or the failure's reason (~80 chars), candidates, backtracks, time."""

        def short(text: str, limit: int = 80) -> str:
            return text if len(text) <= limit else f"{text[: limit - 4]} ..."

        if self.success:
            names = short(", ".join(self.placements))
            what = f"{len(self.placements)} placed ({names})"
        else:
            what = f"failed: {short(str(self.reason))!r}"
            if self.failures:
                unplaced = ", ".join(dict.fromkeys(f.object for f in self.failures))
                what += f", unplaced {short(unplaced)}"
        counts = [
            f"{n} {noun}{'' if n == 1 else 's'}"
            for n, noun in ((self.candidates, "candidate"), (self.backtracks, "backtrack"))
        ]
        return f"<Arrangement: {what}, {', '.join(counts)}, {self.seconds:.2f} s>"

    def _repr_png_(self) -> bytes | None:
        """A PNG figure for Jupyter; None when the world is closed or nothing was placed.

        The top view of the supports, every placed pose labelled by its object's name
        (:func:`~spatial_designators.scenarios.figures.figure`); the world is not changed.
        """
        from .scenarios import figures

        if not self.placements:
            return None
        names = list(self.placements)
        caption = "arrangement: " + ", ".join(f"{n} ({self.types.get(n, '?')})" for n in names)
        poses = [p.pose_in_world for p in self.placements.values()]
        return figures.display_png(
            self._world,
            lambda world: figures.figure(world, poses=poses, labels=names, caption=caption),
        )

    def apply(self, world: World) -> None:
        """Commit the arrangement: add the new objects at their poses, move the existing ones.

        All or nothing: if one step fails, the world is restored and the error re-raised;
        Ctrl-C waits until the world is consistent. Holds the world's lock.

        Raises:
            InvalidInputError: the arrangement failed (it has no poses).
            TypeClashError: an object of that name now exists with another type.
        """
        if not self.success:
            raise InvalidInputError(f"cannot apply an arrangement that failed: {self.reason}")
        with world.lock, deferred_interrupts():
            snapshot = world.snapshot()
            try:
                for name, placement in self.placements.items():
                    kind = self.types[name]
                    if name in world.object_names:
                        if world.object_type(name) != kind:
                            raise TypeClashError(name, world.object_type(name), kind)
                        world.move_object(name, placement.pose_in_world)
                    else:
                        world.add_object(name, kind, placement.pose_in_world)
            except BaseException:
                world.restore(snapshot)
                raise


@dataclass
class Item:
    """One object of an arrangement, as the search sees it.

    Attributes:
        name: The object's name.
        type: The type it is placed as.
        properties: Its designator's properties, with ``(for NAME)`` (and, for an existing
            object, ``(type T)``) added when missing.
        references: The other arrangement objects it refers to (placed before it).
        relations: How many relation properties it has (the second ordering key).
        index: Its position in the input (the last ordering key).
        in_world: Whether it exists in the world (it is moved).
        failures: How often it failed during the search (checked first when it did).
    """

    name: str
    type: str
    properties: tuple[Property, ...]
    references: frozenset[str]
    relations: int
    index: int
    in_world: bool
    failures: int = 0


def arrange(
    reasoner: SpatialReasoner,
    designators: Mapping[str, DescriptionLike | LocationDesignator],
    *,
    seed: int | None = None,
    max_candidates: int = DEFAULT_MAX_CANDIDATES,
    max_alternatives: int = DEFAULT_MAX_ALTERNATIVES,
) -> Arrangement:
    """Place several objects jointly; see the module docstring and :mod:`.arrangement_search`.

    Args:
        reasoner: The reasoner whose world, knowledge and relations are used.
        designators: Per object name, its location designator (text, pairs or a
            :class:`LocationDesignator`, whose properties are used; it is not resolved).
        seed: An integer >= 0: this call draws every random choice from its own generator
            seeded so (the reasoner's is untouched), as :meth:`SpatialReasoner.resolve` does;
            None: from the reasoner's generator.
        max_candidates: The bound on the candidates judged (>= 1); when reached, the result
            is a failure saying so.
        max_alternatives: The most alternative poses tried for one object, after failures of
            the objects placed after it, before the search backtracks past it (>= 0).

    Returns:
        An :class:`Arrangement`; the world is unchanged (it holds temporary objects during the
        search, under the world's lock, and is restored also on errors and Ctrl-C).

    Raises:
        InvalidInputError: an empty or non-mapping input, a name that is not a non-empty
            string, a designator that is not a location designator, ``(for OTHER)``, an
            object held by the robot, a bad ``seed`` or bound; UnknownNameError: an unknown
            key or type (without geometry); TypeClashError; CircularReferenceError; and the
            designators' own input errors (an unknown reference object ...).
    """
    from .arrangement_search import Search

    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise InvalidInputError(f"seed must be None or an integer >= 0, got {seed!r}")
    for label, value, low in (
        ("max_candidates", max_candidates, 1),
        ("max_alternatives", max_alternatives, 0),
    ):
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise InvalidInputError(f"{label} must be an integer >= {low}, got {value!r}")
    start = time.perf_counter()
    world = reasoner.world
    with world.lock:
        items = prepare_items(reasoner, designators)
        shared = reasoner.resolver.rng
        if seed is not None:
            reasoner.resolver.rng = np.random.default_rng(seed)
        try:
            snapshot = world.snapshot()
            with restoring(lambda: world.restore(snapshot)) as deferral:
                for item in items:
                    if item.in_world:
                        world.remove_object(item.name)
                search = Search(
                    reasoner,
                    items,
                    max_candidates=max_candidates,
                    max_alternatives=max_alternatives,
                    interrupted=lambda: deferral.interrupted,
                )
                success = search.run()
                placements = search.placements() if success else {}
        finally:
            reasoner.resolver.rng = shared
    return Arrangement(
        success=success,
        placements={i.name: placements[i.name] for i in items if i.name in placements},
        candidates=search.candidates,
        backtracks=search.backtracks,
        seconds=time.perf_counter() - start,
        failures=() if success else search.diagnosis(),
        types={i.name: i.type for i in items},
        reason=None if success else search.reason,
        _world=weakref.ref(world),
    )


# --- inputs ----------------------------------------------------------------------------------


def prepare_items(
    reasoner: SpatialReasoner, designators: Mapping[str, DescriptionLike | LocationDesignator]
) -> list[Item]:
    """Check an arrangement's input and return its objects in input order (see :func:`arrange`)."""
    if not isinstance(designators, Mapping):
        raise InvalidInputError(
            f"an arrangement maps object names to designators, got {type(designators).__name__}"
        )
    if not designators:
        raise InvalidInputError("an arrangement needs at least one object")
    names = list(designators)
    for name in names:
        if not isinstance(name, str) or not name:
            raise InvalidInputError(f"object names must be non-empty strings, got {name!r}")
    world = reasoner.world
    items = []
    for index, name in enumerate(names):
        properties = _properties(reasoner, name, designators[name])
        probe = reasoner.location(properties)
        reasoner.resolver.check_keys(probe)  # empty, unknown keys, conflicting values
        own = single(probe, "for")
        given = single(probe, "type")
        if own is not None and own != name:
            raise InvalidInputError(
                f"the designator of '{name}' is for '{own}'; drop the (for ...) or make it {name}"
            )
        in_world = name in world.object_names
        if in_world:
            kind = world.object_type(name)
            if given is not None and str(given) != kind:
                raise TypeClashError(name, kind, str(given))
            if name in world.attachments:
                raise InvalidInputError(
                    f"'{name}' is held by the robot ({world.attachments[name]}); detach it first"
                )
        else:
            kind = str(given) if given is not None else type_from_name(name)
        if kind not in world.object_types.names:
            raise UnknownNameError("object type with geometry", kind, world.object_types.names)
        reasoner.knowledge.object_type(kind)  # the relations need its knowledge too
        extra: list[Property] = []
        if own is None:
            extra.append(("for", name))
        if given is None and in_world:  # it leaves the world during the search
            extra.append(("type", kind))
        full = (*properties, *extra)
        references = frozenset(m for m in _mentions(properties) if m in designators)
        if name in references:
            raise CircularReferenceError((name, name))
        relations = sum(1 for key, _ in properties if key in reasoner.context.relations)
        items.append(Item(name, kind, full, references, relations, index, in_world))
    _check_order(items)
    return items


def _properties(
    reasoner: SpatialReasoner, name: str, designator: DescriptionLike | LocationDesignator
) -> tuple[Property, ...]:
    if isinstance(designator, Designator):
        if not isinstance(designator, LocationDesignator):
            raise InvalidInputError(
                f"the designator of '{name}' is {designator.kind} designator "
                f"{designator.description_text()}; an arrangement places location designators"
            )
        return designator.properties
    return reasoner.location(designator).properties


def _mentions(properties: tuple[Property, ...]) -> Iterator[str]:
    """Every string in the property values but ``for`` / ``type`` (nested designators too)."""
    stack: list[Any] = [v for k, v in reversed(properties) if k not in _OWN_KEYS]
    while stack:
        value = stack.pop()
        if isinstance(value, str):
            yield value
        elif isinstance(value, tuple):
            stack.extend(reversed(value))
        elif isinstance(value, Designator):
            stack.extend(v for k, v in reversed(value.properties) if k not in _OWN_KEYS)


def _check_order(items: list[Item]) -> None:
    """Refuse references in a circle (depth-first search, iterative)."""
    by_name = {i.name: i for i in items}
    done: set[str] = set()
    for root in items:
        if root.name in done:
            continue
        path: list[str] = [root.name]
        stack: list[Iterator[str]] = [iter(sorted(root.references))]
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                done.add(path.pop())
                stack.pop()
            elif nxt in path:
                raise CircularReferenceError((*path[path.index(nxt) :], nxt))
            elif nxt not in done:
                path.append(nxt)
                stack.append(iter(sorted(by_name[nxt].references)))


# --- files -----------------------------------------------------------------------------------

_FILE_KEYS = ("description", "objects")


def read_arrangement_file(path: Path) -> dict[str, str]:
    """The objects of an arrangement file: ``{"objects": {NAME: DESIGNATOR TEXT, ...}}``.

    Read as scene files are (:mod:`.world.scene_json`: UTF-8 or UTF-16/32 with a byte-order
    mark, nesting, duplicate keys, huge numbers); an optional ``"description"`` is free text.

    Raises:
        ArrangementFileError: unreadable or hostile JSON, an unknown key, ``objects`` missing,
            empty or not an object, or a designator that is not text.
    """
    from .world.scene_json import read_json_object

    data = read_json_object(path, error=ArrangementFileError, kind="arrangement", levels_needed=2)
    for key in data:
        if key not in _FILE_KEYS:
            known = ", ".join(_FILE_KEYS)
            raise ArrangementFileError(str(key), f"unknown key; an arrangement file has {known}")
    if not isinstance(data.get("description", ""), str):
        raise ArrangementFileError("description", "must be text")
    objects = data.get("objects")
    if not isinstance(objects, dict) or not objects:
        got = "nothing" if objects is None else repr(objects)[:80]
        raise ArrangementFileError(
            "objects",
            'must be a non-empty object {"NAME": "DESIGNATOR", ...}, got ' + got,
        )
    for name, text in objects.items():
        if not isinstance(text, str):
            raise ArrangementFileError(
                f"objects.{name}",
                'must be designator text such as "((on kitchen_island_surface))", '
                f"got {type(text).__name__}",
            )
    return dict(objects)
