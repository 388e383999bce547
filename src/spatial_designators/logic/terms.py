"""Terms of the logic engine.

A term is one of

* a :class:`Symbol` (``left-of``, ``:keyword``), compared by name;
* a :class:`Var` (``?x``); ``?_`` is the anonymous variable: it unifies with anything and is
  never bound, so every occurrence behaves like a fresh variable;
* an ``int`` or ``float`` (``bool`` is *not* a number term: ``True`` is an opaque atom);
* a ``str``, which is a string literal (``"text"``), not a symbol;
* a ``tuple`` of terms, which is a list (``(a (b c))`` is ``(Symbol("a"), (Symbol("b"), ...))``);
* any other Python object (a designator, a costmap, ``None``...), an *opaque atom* that unifies
  only with itself (identity, or ``==`` between objects of the same kind).

:func:`to_python` and :func:`to_term` convert between terms and plain Python values.
"""

from __future__ import annotations

import numbers
import re
from typing import Any, TypeAlias

from ..errors import InvalidInputError

Term: TypeAlias = Any
"""Any Python object is a term; see the module docstring for how each kind is read."""

VAR_NAME = re.compile(r'\?[^\s()";]*')
"""What a variable's name looks like: ``?`` followed by token characters."""


class Symbol:
    """A symbol such as ``left-of`` or ``:keyword``; equal to another symbol of the same name.

    Symbols are immutable and hashable. A symbol never equals a ``str``.
    """

    __slots__ = ("_hash", "name")
    name: str
    _hash: int

    def __init__(self, name: str) -> None:
        if type(name) is not str:
            raise InvalidInputError(f"a symbol's name must be a str, got {name!r}")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "_hash", hash(("Symbol", name)))

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError("Symbol is immutable")

    def __eq__(self, other: object) -> bool:
        return self is other or (type(other) is Symbol and other.name == self.name)

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return f"Symbol({self.name!r})"

    def __str__(self) -> str:
        return self.name

    def __reduce__(self) -> tuple[type, tuple[str]]:
        return (Symbol, (self.name,))


class Var:
    """A logic variable named ``?name``, equal to every other :class:`Var` of the same name.

    ``Var("?_")`` is anonymous (:attr:`anonymous` is true): unification never binds it.
    Variables that the engine creates when it renames a clause apart are :class:`FreshVar`
    instances, each equal only to itself.
    """

    __slots__ = ("_hash", "anonymous", "name")
    name: str
    anonymous: bool
    _hash: int

    def __init__(self, name: str) -> None:
        if type(name) is not str or VAR_NAME.fullmatch(name) is None:
            raise InvalidInputError(
                f"a variable's name must be '?' followed by characters other than whitespace, "
                f"parentheses, '\"' and ';', got {name!r}"
            )
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "anonymous", name == "?_")
        object.__setattr__(self, "_hash", hash(("Var", name)))

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError("Var is immutable")

    def __eq__(self, other: object) -> bool:
        return self is other or (type(other) is Var and other.name == self.name)

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return f"Var({self.name!r})"

    def __str__(self) -> str:
        return self.name

    def __reduce__(self) -> tuple[type, tuple[object, ...]]:
        return (Var, (self.name,))


class FreshVar(Var):
    """A variable made by the engine when it renames a clause apart; equal only to itself.

    ``serial`` only serves to print it: ``?x_12`` (which reads back as an ordinary ``Var``).
    """

    __slots__ = ("serial",)
    serial: int
    anonymous = False  # shadows the slot: a fresh variable always binds

    def __init__(self, name: str, serial: int = 0) -> None:
        _VAR_NAME_SLOT.__set__(self, name)
        _SERIAL_SLOT.__set__(self, serial)

    __eq__ = object.__eq__
    __hash__ = object.__hash__

    def __repr__(self) -> str:
        return f"FreshVar({self.name!r}, {self.serial})"

    def __str__(self) -> str:
        return f"{self.name}_{self.serial}"

    def __reduce__(self) -> tuple[type, tuple[str, int]]:
        return (FreshVar, (self.name, self.serial))


_VAR_NAME_SLOT = Var.__dict__["name"]
_SERIAL_SLOT = FreshVar.__dict__["serial"]


def is_number(term: Term) -> bool:
    """Return whether ``term`` is a number term: an ``int`` or ``float`` but not a ``bool``."""
    t = type(term)
    return t is int or t is float


def fresh_var(name: str = "?G", serial: int = 0) -> FreshVar:
    """Return a new variable equal only to itself (for host predicates building goals)."""
    if type(name) is not str or VAR_NAME.fullmatch(name) is None:
        raise InvalidInputError(f"a variable's name must start with '?', got {name!r}")
    return FreshVar(name, serial)


def term_variables(term: Term) -> list[Var]:
    """Return the distinct variables of ``term``, in order of first occurrence (depth first).

    The anonymous variable ``?_`` is not listed. Bindings are not followed: this looks at the
    term as written.
    """
    seen: set[Var] = set()
    out: list[Var] = []
    stack = [term]
    while stack:
        t = stack.pop()
        if type(t) is tuple:
            stack.extend(reversed(t))
        elif isinstance(t, Var) and not t.anonymous and t not in seen:
            seen.add(t)
            out.append(t)
    return out


def _map_leaves(
    term: Term, leaf: Any, sequences: tuple[type, ...], changing: frozenset[type] | None = None
) -> Term:
    """Rebuild the tree ``term`` with ``leaf(x)`` for every leaf ``x``, iteratively.

    Nodes are objects whose type is one of ``sequences``; they are rebuilt as tuples. When
    ``changing`` is given, a tuple none of whose items has a type in it is returned as it is
    (``leaf`` must be the identity on other types): a C-speed check that spares large lists of
    numbers the Python loop.
    """
    if type(term) not in sequences:
        return leaf(term)
    if changing is not None and type(term) is tuple and changing.isdisjoint(map(type, term)):
        return term
    # Each frame: [source items, next index, collected outputs].
    stack: list[list[Any]] = [[term, 0, []]]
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
        if type(x) in sequences:
            stack.append([x, 0, []])
        else:
            out.append(leaf(x))


def _python_leaf(x: Term) -> Any:
    return x.name if type(x) is Symbol else x


def _term_leaf(x: Any) -> Term:
    t = type(x)
    if t is str:
        return Symbol(x)
    if t is int or t is float or t is bool or t is Symbol or isinstance(x, Var):
        return x
    if isinstance(x, numbers.Integral):  # numpy integers and friends
        return int(x)
    if isinstance(x, numbers.Real):
        return float(x)
    return x


_PYTHON_CHANGING = frozenset({tuple, Symbol})


def to_python(term: Term) -> Any:
    """Convert a (substituted) term to plain Python values.

    Symbols become their names (``str``), lists stay tuples (converted recursively), string
    literals stay ``str``, numbers and opaque objects are returned unchanged, and variables stay
    :class:`Var` objects. Apply :func:`~spatial_designators.logic.unify.substitute` first to
    resolve bindings.
    """
    return _map_leaves(term, _python_leaf, (tuple,), _PYTHON_CHANGING)


def to_term(value: Any) -> Term:
    """Convert a Python value to a term.

    ``str`` becomes a :class:`Symbol`, lists and tuples become tuples (recursively), numbers
    that are not ``int``/``float`` (numpy scalars, ``fractions.Fraction``...) become ``int`` or
    ``float``, terms (symbols, variables) and every other object are returned unchanged (other
    objects are opaque atoms). Use :class:`Symbol` and literal ``str`` inside a tuple already
    built of terms if you need a string literal: ``to_term`` turns every ``str`` into a symbol.
    """
    return _map_leaves(value, _term_leaf, (tuple, list))
