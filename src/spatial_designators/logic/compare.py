"""Iterative equality of terms (for ``equal`` and ``setof``) and duplicate removal.

Python's ``==`` on nested tuples recurses in C and raises ``RecursionError`` past about a
thousand levels; these functions walk the terms with an explicit stack, so two identical terms
nested 100,000 deep compare equal. Equality follows Python's ``==`` on the leaves (``1`` equals
``1.0`` here, unlike in unification); a leaf comparison that raises (a numpy array compared
element-wise, a broken ``__eq__``) counts as different, except ``RecursionError``, which is
raised as :class:`~.errors.TermDepthError` instead of a silently wrong "different".
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from typing import Any

from .errors import TermDepthError
from .terms import FreshVar, Symbol, Term, Var

__all__ = ["leaf_equal", "terms_equal", "unique_terms"]

_KEYED_ATOMS = frozenset({Symbol, int, float, str, bool, Var, FreshVar})
"""Atom types whose ``==`` agrees with their ``hash`` and that equal no list."""

KEY_NODES = 32
"""How many nodes (depth first) of a term :func:`unique_terms` hashes to bucket it."""


def leaf_equal(a: Any, b: Any) -> bool:
    """Return ``a == b`` as a plain bool; a comparison that raises means different.

    Raises:
        TermDepthError: the comparison reached Python's recursion limit.
    """
    try:
        result = a == b
        if result is True or result is False:
            return result
        if result is NotImplemented:
            return False
        return bool(result)
    except RecursionError as e:
        raise TermDepthError(
            f"comparing {type(a).__name__} with {type(b).__name__} reached Python's recursion "
            "limit",
            sys.getrecursionlimit(),
        ) from e
    except Exception:  # an array compared element-wise, a broken __eq__: different
        return False


def terms_equal(a: Term, b: Term) -> bool:
    """Return whether ``a == b`` for two (substituted) terms, at any nesting depth.

    Lists are equal when they have the same length and equal items; other pairs compare with
    Python's ``==`` (after an identity check, as Python's containers do). Bindings are not
    followed: substitute first.

    Raises:
        TermDepthError: an opaque atom's own ``==`` reached Python's recursion limit.
    """
    pending = [(a, b)]
    while pending:
        x, y = pending.pop()
        if x is y:
            continue
        if type(x) is tuple and type(y) is tuple:
            if len(x) != len(y):
                return False
            pending.extend(zip(x, y, strict=True))
        elif not leaf_equal(x, y):
            return False
    return True


def _bucket_key(term: Term) -> tuple | None:
    """A hashable key of the first :data:`KEY_NODES` nodes, or None if an opaque atom is met.

    Terms that :func:`terms_equal` calls equal and that have no opaque atom among those nodes
    get the same key.
    """
    out: list[Any] = []
    stack = [term]
    while stack and len(out) < KEY_NODES:
        x = stack.pop()
        t = type(x)
        if t is tuple:
            out.append((len(x),))  # a list marker; never equal to an atom
            stack.extend(reversed(x))
        elif t in _KEYED_ATOMS:
            out.append(x)
        else:
            return None
    return tuple(out)


def unique_terms(terms: Iterable[Term]) -> list[Term]:
    """Return ``terms`` without the items equal (:func:`terms_equal`) to an earlier one.

    Order is kept (the first of equal items stays). Items are bucketed by a hash of their first
    nodes, so ``n`` distinct terms cost about ``n`` comparisons, not ``n**2``; terms with an
    opaque atom (which may equal anything) are compared with every kept item.
    """
    kept: list[Term] = []
    buckets: dict[tuple, list[Term]] = {}
    opaque: list[Term] = []
    for x in terms:
        key = _bucket_key(x)
        if key is None:
            if any(terms_equal(x, y) for y in kept):
                continue
            opaque.append(x)
        else:
            bucket = buckets.setdefault(key, [])
            if any(terms_equal(x, y) for y in bucket) or any(terms_equal(x, y) for y in opaque):
                continue
            bucket.append(x)
        kept.append(x)
    return kept
