"""Designator objects and their solution chains (cram-reference section 10.3).

A designator is a description (ordered ``(key value)`` properties) plus, once referenced, one
solution. It is resolved lazily on the first :meth:`Designator.reference` and immutable
afterwards. :meth:`Designator.next_solution` returns a new designator with the same description
and the next solution of the same candidate stream; the two are *equated*: they form a chain
(``parent`` / ``successor``) whose members are :meth:`Designator.equal` to each other.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any, ClassVar, TypeVar

from ..errors import DesignatorError
from ..logic import Symbol, Term, to_term
from .description import DescriptionLike, Property, format_description, parse_description

if TYPE_CHECKING:
    from .resolver import Resolver, SolutionStream

_UNSET: Any = object()

_D = TypeVar("_D", bound="Designator")


class Designator:
    """Base class of location, object and action designators.

    Args:
        description: Text such as ``"((left-of plate-1) (for fork-1))"`` or Python pairs.
        resolver: The :class:`~spatial_designators.designators.Resolver` that grounds it. A
            designator without one can be built and inspected, not referenced.

    Equality: ``==`` is identity (designators are mutable handles and hashable);
    :meth:`equal` is chain equality, CRAM's ``desig-equal``.
    """

    kind: ClassVar[str] = "designator"

    def __init__(self, description: DescriptionLike = (), *, resolver: Resolver | None = None):
        self._properties: tuple[Property, ...] = parse_description(description)
        self._terms: dict[str | None, tuple[tuple[Symbol, Term], ...]] | None = None
        self._resolver = resolver
        self._lock = threading.RLock()
        self._solution: Any = _UNSET
        self._stream: SolutionStream | None = None
        self._timestamp: float | None = None
        self.parent: Designator | None = None
        self.successor: Designator | None = None

    # --- description -------------------------------------------------------------------------

    @property
    def properties(self) -> tuple[Property, ...]:
        """The ``(key, value)`` properties in description order."""
        return self._properties

    @property
    def resolver(self) -> Resolver | None:
        """The resolver that grounds this designator, if any."""
        return self._resolver

    def get(self, key: str, default: Any = None) -> Any:
        """The value of the first property ``key``, or ``default``."""
        for k, v in self._properties:
            if k == key:
                return v
        return default

    def get_all(self, key: str) -> list[Any]:
        """The values of every property ``key``, in order."""
        return [v for k, v in self._properties if k == key]

    def property_terms(self, key: str | None = None) -> tuple[tuple[Symbol, Term], ...]:
        """The properties ``key`` (every property for None) as ``(key value)`` logic terms.

        Built once per designator and indexed by key, so the ``desig-prop`` of a rule that
        names its key costs the properties of that key, not all of them.
        """
        terms = self._terms
        if terms is None:
            index: dict[str | None, list[tuple[Symbol, Term]]] = {None: []}
            for k, v in self._properties:
                term = (Symbol(k), to_term(v))
                index[None].append(term)
                index.setdefault(k, []).append(term)
            terms = self._terms = {k: tuple(v) for k, v in index.items()}
        return terms.get(key, ())

    def property_keys(self) -> list[str]:
        """The property keys, in order (repeated keys repeated)."""
        return [k for k, _ in self._properties]

    def with_properties(self: _D, *pairs: Sequence[Any]) -> _D:
        """A new, unresolved designator of the same kind and resolver, with ``pairs`` appended.

        Each pair is ``(key, value)`` (``(key, v1, v2, ...)`` for several values), checked as
        in a description; ``d.with_properties(("reachable-by", "pr2"))`` is the designator
        ``((... d's properties ...) (reachable-by pr2))``. ``self`` is unchanged, and the new
        designator is not in its chain.

        Raises:
            InvalidInputError: a pair is not ``(key value)``, or the total exceeds
                :data:`~.description.MAX_PROPERTIES`.
        """
        return type(self)((*self._properties, *pairs), resolver=self._resolver)

    def description_text(self) -> str:
        """The description as s-expression text."""
        return format_description(self._properties)

    def __repr__(self) -> str:
        """Class (and kind, unless the class name says it), description (~80 chars), state.

        ``<LocationDesignator: '((left-of plate-1) (for fork-1))', unresolved>``.
        """
        name = type(self).__name__
        label = name if name.lower() == f"{self.kind}designator" else f"{name} ({self.kind})"
        text = self.description_text()
        if len(text) > 80:
            text = f"{text[:76]} ..."
        state = "resolved" if self._solution is not _UNSET else "unresolved"
        return f"<{label}: {text!r}, {state}>"

    # --- resolution --------------------------------------------------------------------------

    @property
    def is_resolved(self) -> bool:
        """Whether the designator has a solution (was referenced, or came from a chain)."""
        return self._solution is not _UNSET

    @property
    def effective(self) -> bool:
        """CRAM's name for :attr:`is_resolved`."""
        return self.is_resolved

    @property
    def timestamp(self) -> float | None:
        """Wall-clock time (``time.time()``, s) of the first reference, or None."""
        return self._timestamp

    @property
    def stream(self) -> SolutionStream | None:
        """The candidate stream shared by the chain, with its diagnostics (after a reference)."""
        return self._stream

    def reference(self) -> Any:
        """Resolve on first call and return the solution; later calls return the same one.

        Thread-safe: concurrent first references resolve once and all get that solution.

        Raises:
            DesignatorError: the designator has no resolver.
            DesignatorResolutionError: no candidate passed the validators.
        """
        if self._solution is not _UNSET:
            return self._solution
        with self._lock:
            if self._solution is _UNSET:
                if self._resolver is None:
                    raise DesignatorError(
                        f"{self.kind} designator {self.description_text()} has no resolver"
                    )
                stream = self._resolver.stream(self)
                solution = stream.next_solution()  # raises with diagnostics when empty
                self._stream = stream
                self._timestamp = time.time()
                self._solution = solution
        return self._solution

    def next_solution(self) -> Designator | None:
        """Return the successor designator holding the next solution, or None at the end.

        References this designator first if needed. Calling it twice returns the same
        successor. The successor shares this designator's candidate stream.
        """
        self.reference()
        with self._lock:
            if self.successor is not None:
                return self.successor
            assert self._stream is not None  # set by reference()
            solution = self._stream.next_solution_or_none()
            if solution is _STREAM_END:
                return None
            successor = type(self)(self._properties, resolver=self._resolver)
            successor._stream = self._stream
            successor._solution = solution
            successor._timestamp = time.time()
            equate(self, successor)
            return successor

    def solutions(self) -> Iterator[Any]:
        """Lazily iterate the solutions of this designator and its successors."""
        designator: Designator | None = self
        while designator is not None:
            yield designator.reference()
            designator = designator.next_solution()

    # --- chains ------------------------------------------------------------------------------

    def first(self) -> Designator:
        """The oldest designator of the chain (follows parents)."""
        d = self
        while d.parent is not None:
            d = d.parent
        return d

    def current(self) -> Designator:
        """The youngest designator of the chain (follows successors)."""
        d = self
        while d.successor is not None:
            d = d.successor
        return d

    def equal(self, other: object) -> bool:
        """Chain equality (CRAM ``desig-equal``): both have the same first designator."""
        return isinstance(other, Designator) and self.first() is other.first()


def equate(parent: Designator, successor: Designator) -> None:
    """Append ``successor``'s chain after the youngest designator of ``parent``'s chain.

    Raises:
        DesignatorError: the two are already in one chain.
    """
    if parent.equal(successor):
        raise DesignatorError("designators are already equated")
    youngest = parent.current()
    head = successor.first()
    youngest.successor = head
    head.parent = youngest


class LocationDesignator(Designator):
    """A designator of a location; its solutions are poses (usually :class:`Pose`)."""

    kind: ClassVar[str] = "location"


class ObjectDesignator(Designator):
    """A designator of an object; its solutions name or describe world objects."""

    kind: ClassVar[str] = "object"


class ActionDesignator(Designator):
    """A designator of an action; its solutions are action groundings."""

    kind: ClassVar[str] = "action"


DESIGNATOR_CLASSES: dict[str, type[Designator]] = {
    c.kind: c for c in (LocationDesignator, ObjectDesignator, ActionDesignator)
}

# Sentinel for "the stream has ended"; lives here so both modules share one object.
_STREAM_END: Any = object()
