"""Designator descriptions: ordered ``(key value)`` properties, from text or Python pairs."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError
from ..logic import MAX_DEPTH, read, to_python, to_term, to_text
from ..logic.reader import nested_text

if TYPE_CHECKING:
    from .designator import Designator

#: A property value: a symbol or string (``str``), a number, a nested tuple, a :class:`Pose`,
#: or another designator.
PropertyValue = Any
Property = tuple[str, PropertyValue]
DescriptionLike = str | Iterable[Sequence[Any]]


class DescriptionLimitError(InvalidInputError):
    """A description is too large: too many properties, or lists nested too deep.

    Attributes:
        limit_name: ``"properties"`` or ``"nesting levels"``.
        limit: The most allowed (:data:`MAX_PROPERTIES`, :data:`MAX_NESTING`).
    """

    def __init__(self, limit_name: str, limit: int, message: str) -> None:
        self.limit_name = limit_name
        self.limit = limit
        super().__init__(message)


MAX_PROPERTIES = 256
"""The most properties a description may have (resolving reads each several times)."""

MAX_NESTING = MAX_DEPTH
"""The deepest list nesting of a description, counting its own list (the reader's limit, 500).

Python descriptions are held to the same limit as text: ``[("near", [[...]])]`` is refused
where ``((near ((...))))`` is, with :class:`DescriptionLimitError` instead of a
``RecursionError``."""


def _check_value(key: str, value: PropertyValue, depth: int) -> PropertyValue:
    """Check a value and turn its lists into tuples, iteratively; ``depth`` is its level."""
    if not isinstance(value, (list, tuple)):
        return _check_atom(key, value)
    # Each frame: [items, next index, checked items].
    stack: list[list[Any]] = [[value, 0, []]]
    while True:
        frame = stack[-1]
        items, i, out = frame
        if i == len(items):
            stack.pop()
            built = tuple(out)
            if not stack:
                return built
            stack[-1][2].append(built)
            continue
        frame[1] = i + 1
        x = items[i]
        if isinstance(x, (list, tuple)):
            if depth + len(stack) >= MAX_NESTING:
                raise DescriptionLimitError(
                    "nesting levels",
                    MAX_NESTING,
                    f"property ({key} ...): lists nested deeper than {MAX_NESTING} levels "
                    f"(at most {MAX_NESTING} levels of nesting)",
                )
            stack.append([x, 0, []])
        else:
            out.append(_check_atom(key, x))


def _check_atom(key: str, value: PropertyValue) -> PropertyValue:
    if isinstance(value, bool):
        raise InvalidInputError(f"property ({key} ...): booleans are not valid values")
    if isinstance(value, float) and not math.isfinite(value):
        raise InvalidInputError(f"property ({key} {value}): numbers must be finite")
    return value


def parse_description(description: DescriptionLike) -> tuple[Property, ...]:
    """Turn a description into a tuple of ``(key, value)`` properties.

    Accepts s-expression text such as ``"((left-of plate-1) (for fork-1))"`` or Python pairs
    such as ``[("left-of", "plate-1"), ("for", "fork-1")]``. A property with several values,
    ``(pose 1 2 3)``, keeps them as a tuple. Keys are strings; symbols become ``str``. An empty
    description (``""``, ``"()"``, ``[]``) parses to no properties; the resolver decides
    whether that is allowed (:attr:`Resolver.refuse_empty`).

    Raises:
        SExpressionSyntaxError: the text does not read (lists nested deeper than 500 levels
            included).
        DescriptionLimitError: more than :data:`MAX_PROPERTIES` (256) properties, or Python
            lists nested deeper than :data:`MAX_NESTING` (500) levels.
        InvalidInputError: the description is not a list of ``(key value)`` properties, or
            holds a non-finite number.
    """
    if isinstance(description, str):
        term = read(description) if description.strip() else ()
        if not isinstance(term, tuple):
            raise InvalidInputError(
                f"a designator description is a list of (key value) properties, got {description!r}"
            )
        items: Iterable[Any] = to_python(term)
    else:
        items = description
    properties: list[Property] = []
    try:
        iterator = iter(items)
    except TypeError as e:
        raise InvalidInputError(f"a designator description must be a list, got {items!r}") from e
    for index, item in enumerate(iterator):
        if index >= MAX_PROPERTIES:
            raise DescriptionLimitError(
                "properties",
                MAX_PROPERTIES,
                f"a designator description may have at most {MAX_PROPERTIES} properties; "
                "this one has more",
            )
        if isinstance(item, str) or not isinstance(item, Sequence) or len(item) < 2:
            raise InvalidInputError(
                f"property {index} of the description must be (key value), got {item!r}"
            )
        key = item[0]
        if not isinstance(key, str) or not key or key.startswith("?"):
            raise InvalidInputError(f"property {index}: the key must be a symbol, got {key!r}")
        value = item[1] if len(item) == 2 else tuple(item[1:])
        properties.append((key, _check_value(key, value, 2 if len(item) == 2 else 1)))
    return tuple(properties)


def format_value(value: PropertyValue) -> str:
    """Print a property value as s-expression text (nested designators by description).

    Iterative over lists: any nesting depth prints.
    """
    return nested_text(value, _format_leaf)


def _format_leaf(value: PropertyValue) -> str:
    from .designator import Designator  # local: designator imports this module

    if isinstance(value, Designator):
        return f"(a {value.kind} {format_description(value.properties)})"
    if hasattr(value, "position") and hasattr(value, "orientation"):
        return format_value((tuple(value.position), tuple(value.orientation)))
    try:
        return to_text(to_term(value))
    except Exception:  # printing is for people: an odd value prints as its repr
        return repr(value)


def format_description(properties: Iterable[Property]) -> str:
    """Print properties as ``((key value) ...)``."""
    return "(" + " ".join(f"({k} {format_value(v)})" for k, v in properties) + ")"


def designator_values(properties: Iterable[Property]) -> list[Designator]:
    """The nested designators among the properties' values (top level only)."""
    from .designator import Designator

    return [v for _, v in properties if isinstance(v, Designator)]
