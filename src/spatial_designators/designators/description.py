"""Designator descriptions: ordered ``(key value)`` properties, from text or Python pairs."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError, SExpressionSyntaxError
from ..logic import read, to_python, to_term, to_text

if TYPE_CHECKING:
    from .designator import Designator

#: A property value: a symbol or string (``str``), a number, a nested tuple, a :class:`Pose`,
#: or another designator.
PropertyValue = Any
Property = tuple[str, PropertyValue]
DescriptionLike = str | Iterable[Sequence[Any]]


def _check_value(key: str, value: PropertyValue) -> PropertyValue:
    if isinstance(value, bool):
        raise InvalidInputError(f"property ({key} ...): booleans are not valid values")
    if isinstance(value, float) and not math.isfinite(value):
        raise InvalidInputError(f"property ({key} {value}): numbers must be finite")
    if isinstance(value, (list, tuple)):
        return tuple(_check_value(key, v) for v in value)
    return value


def parse_description(description: DescriptionLike) -> tuple[Property, ...]:
    """Turn a description into a tuple of ``(key, value)`` properties.

    Accepts s-expression text such as ``"((left-of plate-1) (for fork-1))"`` or Python pairs
    such as ``[("left-of", "plate-1"), ("for", "fork-1")]``. A property with several values,
    ``(pose 1 2 3)``, keeps them as a tuple. Keys are strings; symbols become ``str``.

    Raises:
        SExpressionSyntaxError: the text does not read.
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
        if isinstance(item, str) or not isinstance(item, Sequence) or len(item) < 2:
            raise InvalidInputError(
                f"property {index} of the description must be (key value), got {item!r}"
            )
        key = item[0]
        if not isinstance(key, str) or not key or key.startswith("?"):
            raise InvalidInputError(f"property {index}: the key must be a symbol, got {key!r}")
        value = item[1] if len(item) == 2 else tuple(item[1:])
        properties.append((key, _check_value(key, value)))
    return tuple(properties)


def format_value(value: PropertyValue) -> str:
    """Print a property value as s-expression text (nested designators by description)."""
    from .designator import Designator  # local: designator imports this module

    if isinstance(value, Designator):
        return f"(a {value.kind} {format_description(value.properties)})"
    if isinstance(value, tuple):
        return "(" + " ".join(format_value(v) for v in value) + ")"
    if hasattr(value, "position") and hasattr(value, "orientation"):
        return format_value((tuple(value.position), tuple(value.orientation)))
    try:
        return to_text(to_term(value))
    except SExpressionSyntaxError:  # pragma: no cover - printer is total on readable terms
        return repr(value)
    except Exception:
        return repr(value)


def format_description(properties: Iterable[Property]) -> str:
    """Print properties as ``((key value) ...)``."""
    return "(" + " ".join(f"({k} {format_value(v)})" for k, v in properties) + ")"


def designator_values(properties: Iterable[Property]) -> list[Designator]:
    """The nested designators among the properties' values (top level only)."""
    from .designator import Designator

    return [v for _, v in properties if isinstance(v, Designator)]
