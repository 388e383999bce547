"""The property keys a resolver knows, and how many values each may have.

Every key a designator uses must be declared by a rule module
(:meth:`~.resolver.Resolver.register_keys`). Most keys name one thing: a location is *for* one
object, *on* one surface, seen from one *viewpoint*. Such a key is **single-valued**: giving it
twice with the same value is harmless (the repeat is one value), with different values the
designator is refused with :class:`ConflictingValuesError` naming the key, before any
resolution starts; it is never resolved with the first value only. Keys whose every value is
honoured (``near``, ``far-from``, ``left-of`` ...: each adds its costmap; ``to``: each goal is
validated) stay multi-valued. :data:`SINGLE_VALUED_KEYS` is the default table; rule modules
declare more with ``register_keys(kind, keys, single_valued=True)``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError, UnknownNameError
from ..logic import terms_equal

if TYPE_CHECKING:
    from .designator import Designator

SINGLE_VALUED_KEYS: dict[str, tuple[str, ...]] = {
    "location": (
        "for",  # the placed object (relations)
        "type",  # its type (relations)
        "on",  # the supporting surface (relations, table setting)
        "context",  # table setting
        "object-count",  # table setting
        "viewpoint",  # directional relations
        "sampler",  # the costmap sampler
        "pose",  # grounding; the robot's target pose
        "of",  # grounding: the object whose location this is
        "location",  # grounding: another location designator
        "name",
        "obj",  # the robot's target object
        "arm",  # the robot's arm
        "reachable-by",  # the robot that must reach the pose
    ),
    "object": ("at",),  # the (of OBJ) grounding reads the object's location
    "action": (),
}
"""The keys that take one value, per designator kind (the library's own rule modules)."""


def _text(value: Any) -> str:
    describe = getattr(value, "description_text", None)
    if callable(describe):
        return str(describe())
    if isinstance(value, tuple):
        from .description import format_value

        return format_value(value)
    return str(value)


class ConflictingValuesError(InvalidInputError):
    """A single-valued designator key is given several different values.

    Attributes:
        key: The key, e.g. ``"for"``.
        values: Its distinct values, in description order.
        description: The designator's description as text.
    """

    def __init__(self, key: str, values: tuple[Any, ...], description: str) -> None:
        self.key = key
        self.values = values
        self.description = description
        listed = ", ".join(f"({key} {_text(v)})" for v in values)
        super().__init__(
            f"designator {description} gives the key '{key}' {len(values)} different values "
            f"({listed}); it takes one"
        )


class EmptyDescriptionError(InvalidInputError):
    """A designator that must describe something has no properties (``""``, ``()``, ``[]``).

    Attributes:
        kind: The designator kind, e.g. ``"location"``.
        known: The keys a description of that kind may use.
    """

    def __init__(self, kind: str, known: Iterable[str]) -> None:
        self.kind = kind
        self.known = tuple(sorted(known))
        listed = ", ".join(self.known[:40]) + (", ..." if len(self.known) > 40 else "")
        super().__init__(
            f"empty {kind} designator: a description needs at least one (key value) property, "
            f"e.g. ((on SURFACE) (for OBJECT)); known keys: {listed or 'none'}"
        )


def distinct_values(values: Iterable[Any]) -> tuple[Any, ...]:
    """The values without repeats (equal by ``==``, at any nesting depth), in order."""
    out: list[Any] = []
    for value in values:
        if not any(terms_equal(value, v) for v in out):
            out.append(value)
    return tuple(out)


class ConflictingKeysError(InvalidInputError):
    """A designator combines keys that no rule can honour together (one would be ignored).

    Attributes:
        keys: The offending keys, as given (one of each group).
        reason: Why they cannot be combined.
        description: The designator's description as text.
    """

    def __init__(self, keys: tuple[str, ...], reason: str, description: str) -> None:
        self.keys = keys
        self.reason = reason
        self.description = description
        listed = " and ".join(f"'{k}'" for k in keys)
        super().__init__(f"designator {description} combines {listed}: {reason}")


class KeyTable:
    """Known and single-valued property keys per designator kind, and the check using them.

    Args:
        kinds: The designator kinds (``location``, ``object``, ``action``).
    """

    def __init__(self, kinds: Iterable[str]) -> None:
        self._known: dict[str, set[str]] = {kind: set() for kind in kinds}
        self._single: dict[str, set[str]] = {kind: set() for kind in self._known}
        self._exclusive: dict[str, list[tuple[frozenset[str], frozenset[str], str]]] = {
            kind: [] for kind in self._known
        }
        for kind, keys in SINGLE_VALUED_KEYS.items():
            if kind in self._single:
                self._single[kind].update(keys)

    def _kind(self, kind: str) -> str:
        if kind not in self._known:
            raise UnknownNameError("designator kind", kind, self._known)
        return kind

    def declare(self, kind: str, keys: Iterable[str], *, single_valued: bool = False) -> None:
        """Declare ``keys`` for designators of ``kind`` (``single_valued``: one value each)."""
        keys = tuple(keys)
        for key in keys:
            if not isinstance(key, str) or not key:
                raise InvalidInputError(f"a designator key must be a non-empty str, got {key!r}")
        self._known[self._kind(kind)].update(keys)
        if single_valued:
            self._single[kind].update(keys)

    def declare_exclusive(
        self, kind: str, first: Iterable[str], second: Iterable[str], reason: str
    ) -> None:
        """Refuse designators of ``kind`` that use a key of ``first`` and one of ``second``.

        For combinations no rule honours together, so that neither is silently dropped
        (e.g. a fixed ``(pose P)`` with a relation that would sample elsewhere).
        """
        group = (frozenset(first), frozenset(second), str(reason))
        self._exclusive[self._kind(kind)].append(group)

    def known(self, kind: str) -> frozenset[str]:
        """The keys declared for ``kind`` (none for an unknown kind)."""
        return frozenset(self._known.get(kind, ()))

    def single_valued(self, kind: str) -> frozenset[str]:
        """The keys of ``kind`` that take one value."""
        return frozenset(self._single.get(kind, ()))

    def check(self, designator: Designator, *, refuse_empty: bool = False) -> None:
        """Check a designator's keys and the number of values of each.

        Raises:
            EmptyDescriptionError: ``refuse_empty`` and the designator has no properties.
            UnknownNameError: a key no rule module declared for the designator's kind.
            ConflictingValuesError: a single-valued key with different values, in the
                designator or in a designator nested in its values.
        """
        known = self._known.get(designator.kind, set())
        if refuse_empty and not designator.properties:
            raise EmptyDescriptionError(designator.kind, known)
        for key in designator.property_keys():
            if key not in known:
                raise UnknownNameError(f"{designator.kind} designator key", key, known)
        for d in _with_nested(designator):
            self.check_values(d)
            self.check_combinations(d)

    def check_combinations(self, designator: Designator) -> None:
        """Raise :class:`ConflictingKeysError` for keys declared exclusive of each other."""
        keys = designator.property_keys()
        for first, second, reason in self._exclusive.get(designator.kind, ()):
            a = next((k for k in keys if k in first), None)
            b = next((k for k in keys if k in second), None)
            if a is not None and b is not None:
                raise ConflictingKeysError((a, b), reason, designator.description_text())

    def check_values(self, designator: Designator) -> None:
        """Raise :class:`ConflictingValuesError` for a single-valued key with two values."""
        single = self._single.get(designator.kind, set())
        repeated = _repeated_keys(designator.property_keys())
        for key in repeated:
            if key in single:
                values = distinct_values(designator.get_all(key))
                if len(values) > 1:
                    raise ConflictingValuesError(key, values, designator.description_text())


def _repeated_keys(keys: list[str]) -> list[str]:
    """The keys that occur more than once, in order of their first occurrence."""
    seen: dict[str, int] = {}
    for key in keys:
        seen[key] = seen.get(key, 0) + 1
    return [key for key, count in seen.items() if count > 1]


def _with_nested(designator: Designator) -> Iterator[Designator]:
    """The designator and every designator among its values, depth first, each once."""
    from .designator import Designator

    seen: set[int] = set()
    stack = [designator]
    while stack:
        d = stack.pop()
        if id(d) in seen:
            continue
        seen.add(id(d))
        yield d
        stack.extend(v for _, v in reversed(d.properties) if isinstance(v, Designator))
