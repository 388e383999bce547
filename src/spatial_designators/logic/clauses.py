"""Clauses compiled for fast renaming, and predicates with first-argument indexing.

A clause ``(<- (name arg...) goal...)`` is compiled once, when it is added: each of its
variables becomes a numbered :class:`Slot`, and every non-ground list becomes a :class:`Build`
node; ground subterms are kept as they are and shared by every use. Using the clause then only
allocates what holds variables. A variable whose first occurrence is a whole head argument is
not even created: it is aliased to the caller's argument.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .errors import InvalidClauseError
from .reader import to_text
from .substitution import Substitution, walk
from .terms import FreshVar, Symbol, Term, Var
from .unify import unify

MAX_CLAUSE_DEPTH = 256
"""Deepest list nesting a clause may have (using a clause is recursive over its structure)."""

UNSET: Any = object()
"""Marks a clause variable that has no value yet in an environment."""


class Slot:
    """The ``index``-th variable of a clause (``name`` kept for printing fresh copies)."""

    __slots__ = ("index", "name")

    def __init__(self, index: int, name: str) -> None:
        self.index = index
        self.name = name


class Build:
    """A list of a clause that contains variables: rebuilt at each use."""

    __slots__ = ("items",)

    def __init__(self, items: tuple[Any, ...]) -> None:
        self.items = items


def _compile(term: Term, slots: dict[Var, Slot], depth: int, clause: Term) -> Any:
    if isinstance(term, Var):
        if term.anonymous:
            return term
        slot = slots.get(term)
        if slot is None:
            slot = slots[term] = Slot(len(slots), term.name)
        return slot
    if type(term) is not tuple:
        return term
    if depth > MAX_CLAUSE_DEPTH:
        raise InvalidClauseError(
            f"clause nests lists deeper than {MAX_CLAUSE_DEPTH} levels", clause
        )
    items = tuple(_compile(x, slots, depth + 1, clause) for x in term)
    if any(type(x) is Slot or type(x) is Build for x in items):
        return Build(items)
    return term


def instantiate(code: Any, env: list[Any], counter: Any) -> Term:
    """Build the term ``code`` stands for, creating fresh variables for unset slots."""
    t = type(code)
    if t is Slot:
        value = env[code.index]
        if value is UNSET:
            value = env[code.index] = FreshVar(code.name, next(counter))
        return value
    if t is Build:
        return tuple([instantiate(x, env, counter) for x in code.items])
    return code


def unify_head(
    code: Any, term: Term, env: list[Any], s: Substitution, counter: Any
) -> Substitution | None:
    """Unify the compiled head argument ``code`` with the caller's ``term``."""
    t = type(code)
    if t is Slot:
        value = env[code.index]
        if value is UNSET:
            if isinstance(term, Var) and term.anonymous:
                env[code.index] = FreshVar(code.name, next(counter))
            else:
                env[code.index] = term  # alias: no variable, no binding
            return s
        return unify(value, term, s)
    if t is Build:
        term = walk(term, s)
        if type(term) is tuple:
            items = code.items
            if len(term) != len(items):
                return None
            for c, x in zip(items, term, strict=True):
                step = unify_head(c, x, env, s, counter)
                if step is None:
                    return None
                s = step
            return s
        if isinstance(term, Var):
            if term.anonymous:
                return s
            return s.bind(term, instantiate(code, env, counter))
        return None
    return unify(code, term, s)


def index_key(term: Term) -> Any:
    """Return the first-argument index key of a (walked) term, or ``None`` for "any"."""
    t = type(term)
    if t is Symbol or t is int or t is float or t is str:
        return term
    return None


def goal_shape(goal: Term) -> tuple[str, int] | None:
    """Return ``(name, arity)`` of a callable goal (``(name arg...)`` or a symbol), else None."""
    if type(goal) is Symbol:
        return goal.name, 0
    if type(goal) is tuple and goal and type(goal[0]) is Symbol:
        return goal[0].name, len(goal) - 1
    return None


class Clause:
    """One compiled clause: head arguments, body goals, the module that added it."""

    __slots__ = ("args", "body", "key", "module", "name", "nvars", "source")

    def __init__(self, term: Term, module: str | None) -> None:
        head: Term
        body: Sequence[Term]
        if type(term) is tuple and term and type(term[0]) is Symbol and term[0].name == "<-":
            if len(term) < 2:
                raise InvalidClauseError(f"clause {to_text(term)} has no head", term)
            head, body = term[1], term[2:]
        else:
            head, body = term, ()
        if type(head) is Symbol:
            head = (head,)
        if goal_shape(head) is None:
            raise InvalidClauseError(
                f"clause head must be (name arg...) or a symbol, got {to_text(head)}", term
            )
        for goal in body:
            if goal_shape(goal) is None and not isinstance(goal, Var):
                raise InvalidClauseError(
                    f"body goal {to_text(goal)} of {to_text(term)[:200]} is not callable", term
                )
        slots: dict[Var, Slot] = {}
        self.name: str = head[0].name
        self.args = tuple(_compile(a, slots, 1, term) for a in head[1:])
        self.body = tuple(_compile((g,) if type(g) is Symbol else g, slots, 1, term) for g in body)
        self.nvars = len(slots)
        self.key = index_key(head[1]) if len(head) > 1 else None
        self.module = module
        self.source = term


class Predicate:
    """The clauses of one ``name/arity``, in insertion order, indexed on the first argument."""

    __slots__ = ("_index", "arity", "clauses", "name")

    def __init__(self, name: str, arity: int) -> None:
        self.name = name
        self.arity = arity
        self.clauses: list[Clause] = []
        self._index: dict[Any, tuple[Clause, ...]] | None = None

    def add(self, clause: Clause) -> None:
        """Append ``clause``."""
        self.clauses.append(clause)
        self._index = None

    def remove_module(self, module: str | None) -> int:
        """Drop the clauses of ``module``; return how many there were."""
        kept = [c for c in self.clauses if c.module != module]
        removed = len(self.clauses) - len(kept)
        if removed:
            self.clauses = kept
            self._index = None
        return removed

    def candidates(self, key: Any) -> tuple[Clause, ...]:
        """Return the clauses whose first argument may match a first argument with ``key``.

        ``key`` comes from :func:`index_key`; ``None`` (an unbound or compound argument) gets
        every clause.
        """
        index = self._index
        if index is None:
            index = self._index = self._build_index()
        if key is None:
            return index[None]
        found = index.get((type(key), key))
        return found if found is not None else index[_VARIABLE_FIRST]

    def _build_index(self) -> dict[Any, tuple[Clause, ...]]:
        index: dict[Any, tuple[Clause, ...]] = {
            None: tuple(self.clauses),
            _VARIABLE_FIRST: tuple(c for c in self.clauses if c.key is None),
        }
        for k in {(type(c.key), c.key) for c in self.clauses if c.key is not None}:
            index[k] = tuple(c for c in self.clauses if c.key is None or (type(c.key), c.key) == k)
        return index


_VARIABLE_FIRST = ("first argument", "not a constant")
