"""Reading single-valued designator keys: every value is honoured, or the designator is refused.

Keys such as ``left-of`` or ``near`` may repeat (each property adds its costmap, so all are
honoured). Others name one thing (the table in :mod:`spatial_designators.designators.keys`):
``(for OBJ)``, ``(type T)``, ``(viewpoint V)``, ``(context C)``, ``(object-count N)``,
``(on SURFACE)``, and the robot's ``(obj NAME)``, ``(pose P)``, ``(arm A)``, ``(reachable-by R)``.
Giving such a key twice with the same value is harmless; with different values the designator
is refused with :class:`ConflictingValuesError`, never resolved with the first value only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..designators import keys
from ..designators.keys import ConflictingValuesError as ConflictingValuesError

if TYPE_CHECKING:
    from ..designators import Designator


def distinct_values(designator: Designator, key: str) -> tuple[Any, ...]:
    """The distinct values of ``key`` in the designator, in description order."""
    return keys.distinct_values(designator.get_all(key))


def single(designator: Designator, key: str, default: Any = None) -> Any:
    """The one value of ``key`` (repeats of the same value allowed), or ``default``.

    Raises:
        ConflictingValuesError: ``key`` has several different values.
    """
    values = distinct_values(designator, key)
    if not values:
        return default
    if len(values) > 1:
        raise ConflictingValuesError(key, values, designator.description_text())
    return values[0]
