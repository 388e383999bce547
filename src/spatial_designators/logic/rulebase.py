"""The rule base: clauses grouped by module, host predicates, registered callables, queries."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator, Mapping
from typing import Any

from ..errors import InvalidInputError
from .builtins import BUILTINS, DEFAULT_FUNCTIONS
from .clauses import Clause, Predicate
from .control import CLAUSES, CONTROL, CONTROL_ARITY, DET, NONDET
from .errors import InvalidClauseError, UnknownFunctionError
from .reader import read, read_all
from .solver import Machine
from .substitution import Substitution
from .terms import FreshVar, Symbol, Term, Var, term_variables, to_python, to_term
from .unify import substitute

DEFAULT_MAX_DEPTH = 100_000
"""Default proof depth limit (clause bodies nested in calls); a 10,000-step recursion fits."""

DEFAULT_MAX_STEPS = 1_000_000
"""Default inference budget of one query (goals taken, over all its solutions): a few
seconds of solving; resolving a whole table setting takes a few thousand per query."""

DEFAULT_MAX_LIST_LENGTH = 1_000_000
"""Default longest list ``length``, ``append``, ``findall``, ``bagof`` and ``setof`` build
(about 100 MB of fresh variables for ``length``)."""

GOAL_CACHE_SIZE = 512
"""How many query texts a rule base keeps read (queries repeat during resolution)."""

HostPredicate = Callable[..., Iterable[Substitution | None] | Substitution | None]
"""``handler(rb, args, subst)``: see :meth:`RuleBase.define`."""


class RuleBase:
    """Clauses, host predicates and Python callables, and the queries that use them.

    ``RuleBase()`` starts with the control constructs (``and``, ``or``, ``not``, ``cut``,
    ``->``, ``*->``, ``once``, ``call``, ``findall``, ``bagof``, ``setof``, ``forall``,
    ``true``, ``fail``), the built-in predicates of :mod:`.builtins` and the arithmetic callables
    ``+ - * / abs min max`` for ``py-fun``. Nothing is shared between rule bases.

    Args:
        max_depth: Proof depth past which solving raises
            :class:`~.errors.SolveDepthError` (an endless recursion ends there).
        max_steps: Inference steps one query may take, over all its solutions (one step is
            one goal proved or tried), past which it raises :class:`~.errors.StepLimitError`;
            :meth:`solve` and :meth:`query` can give a query its own budget. Bounds time where
            the depth does not (left recursion, endless backtracking).
        max_list_length: Longest list the built-ins build (``length`` with an unbound list,
            ``append``, the results of ``findall``/``bagof``/``setof``), past which they raise
            :class:`~.errors.ListLengthError`. Bounds memory.
    """

    def __init__(
        self,
        *,
        max_depth: int = DEFAULT_MAX_DEPTH,
        max_steps: int = DEFAULT_MAX_STEPS,
        max_list_length: int = DEFAULT_MAX_LIST_LENGTH,
    ) -> None:
        for name, value in (
            ("max_depth", max_depth),
            ("max_steps", max_steps),
            ("max_list_length", max_list_length),
        ):
            _check_limit(name, value)
        self._entries: dict[str, tuple] = {
            name: (CONTROL, spec, None) for name, spec in CONTROL_ARITY.items()
        }
        self._functions: dict[str, Callable[..., Any]] = {}
        self._goal_cache: dict[str, Term] = {}  # query text -> term (terms are immutable)
        self._counter = itertools.count(1)
        #: Grows with every change of the rules (clauses added or removed, predicates or
        #: functions defined): caches of derived data key on it.
        self.revision = 0
        self._symbols: tuple[int, frozenset[str]] | None = None  # (revision, names in clauses)
        self._machine = Machine(
            self,
            self._entries,
            max_depth,
            self._counter,
            max_steps=max_steps,
            max_list_length=max_list_length,
        )
        for name, handler, arity, deterministic in BUILTINS:
            self.define(name, handler, arity=arity, deterministic=deterministic)
        for name, fn in DEFAULT_FUNCTIONS:
            self.register(name, fn)

    @property
    def max_depth(self) -> int:
        """The proof depth limit."""
        return self._machine.max_depth

    @property
    def max_steps(self) -> int:
        """The default inference budget of one query (steps)."""
        return self._machine.max_steps

    @property
    def max_list_length(self) -> int:
        """The longest list the built-ins build (items)."""
        return self._machine.max_list_length

    # --- clauses ---------------------------------------------------------------------------

    def add(self, clauses: str | Term, module: str | None = None) -> int:
        """Add clauses; return how many were added.

        ``clauses`` is s-expression text holding any number of clauses, or one clause term.
        A clause is ``(<- head goal...)`` or a bare head (a fact); a head is ``(name arg...)`` or
        a symbol. Clauses are kept in the order they are added, whichever module adds them, so
        several modules can extend one predicate (``name/arity``). All clauses of the text are
        checked before any is added.

        Raises:
            SExpressionSyntaxError: ``clauses`` is text that does not read.
            InvalidClauseError: a clause is malformed, or its name belongs to a host predicate
                or control construct.
        """
        terms = read_all(clauses) if isinstance(clauses, str) else [clauses]
        compiled = [Clause(term, module) for term in terms]
        for clause in compiled:
            entry = self._entries.get(clause.name)
            if entry is not None and entry[0] != CLAUSES:
                raise InvalidClauseError(
                    f"cannot add clauses to '{clause.name}': it is a built-in or host predicate",
                    clause.source,
                )
        for clause in compiled:
            entry = self._entries.setdefault(clause.name, (CLAUSES, {}, None))
            pred = entry[1].get(len(clause.args))
            if pred is None:
                pred = entry[1][len(clause.args)] = Predicate(clause.name, len(clause.args))
            pred.add(clause)
        self.revision += 1
        return len(compiled)

    def mentions(self, name: str) -> bool:
        """Whether some clause names the symbol (or string) ``name`` literally.

        Caches keyed on a placed object's type rather than its name (plans) ask this first: a
        rule matching ``(for cup-7)`` itself makes that name matter. Cached per revision.

        Thread safety: safe to call while no thread changes the rules.
        """
        known = self._symbols
        if known is None or known[0] != self.revision:
            revision = self.revision
            names: set[str] = set()
            for entry in list(self._entries.values()):
                if entry[0] != CLAUSES:
                    continue
                for pred in list(entry[1].values()):
                    for clause in pred.clauses:
                        _collect_names(clause.source, names)
            known = self._symbols = (revision, frozenset(names))
        return name in known[1]

    def remove_module(self, module: str | None) -> int:
        """Remove every clause ``module`` added; return how many. Unknown modules remove 0.

        A predicate left without clauses is forgotten: calling it raises
        :class:`~spatial_designators.errors.UnknownPredicateError` again.
        """
        removed = 0
        for name, entry in list(self._entries.items()):
            if entry[0] != CLAUSES:
                continue
            for arity, pred in list(entry[1].items()):
                removed += pred.remove_module(module)
                if not pred.clauses:
                    del entry[1][arity]
            if not entry[1]:
                del self._entries[name]
        self.revision += 1
        return removed

    def modules(self) -> list[str | None]:
        """Return the modules that have clauses, in order of their first clause."""
        seen: dict[str | None, None] = {}
        for pred in self._predicates():
            for clause in pred.clauses:
                seen.setdefault(clause.module)
        return list(seen)

    def clauses(self, name: str, arity: int) -> list[Term]:
        """Return the clause terms of ``name/arity`` as they were added, in order."""
        entry = self._entries.get(name)
        pred = entry[1].get(arity) if entry is not None and entry[0] == CLAUSES else None
        return [] if pred is None else [c.source for c in pred.clauses]

    def predicates(self) -> list[str]:
        """Return ``name/arity`` of every clause predicate and the names of host predicates."""
        out = [f"{p.name}/{p.arity}" for p in self._predicates()]
        out.extend(n for n, e in self._entries.items() if e[0] != CLAUSES)
        return sorted(out)

    def _predicates(self) -> Iterator[Predicate]:
        for entry in self._entries.values():
            if entry[0] == CLAUSES:
                yield from entry[1].values()

    # --- host code -------------------------------------------------------------------------

    def register(self, name: str, fn: Callable[..., Any]) -> None:
        """Make ``fn`` callable as ``(py-fun name arg... ?result)`` and ``(py-pred name arg...)``.

        ``fn`` receives the arguments converted by :func:`~.terms.to_python` (symbols as
        ``str``, lists as tuples) and its result is converted by :func:`~.terms.to_term`.
        Registering a name again replaces the callable.
        """
        if not isinstance(name, str) or not name:
            raise InvalidInputError(f"a function name must be a non-empty str, got {name!r}")
        if not callable(fn):
            raise InvalidInputError(f"cannot register {fn!r} as '{name}': it is not callable")
        self._functions[name] = fn
        self.revision += 1

    def function(self, name: str) -> Callable[..., Any]:
        """Return the callable registered as ``name`` (raise ``UnknownFunctionError``)."""
        fn = self._functions.get(name)
        if fn is None:
            raise UnknownFunctionError(name, self._functions)
        return fn

    def define(
        self,
        name: str,
        handler: HostPredicate,
        *,
        arity: int | None = None,
        deterministic: bool = False,
    ) -> None:
        """Implement the predicate ``name`` in Python.

        ``handler(rb, args, subst)`` is called with this rule base, the goal's arguments as a
        tuple of terms *as written in the goal* (read them through ``subst`` with
        :func:`~.unify.walk` or :func:`~.unify.substitute`) and the current
        :class:`~.substitution.Substitution`. It returns an iterable (a generator is best: it
        is advanced lazily, one solution per backtrack) of substitutions extending ``subst``,
        usually made with :func:`~.unify.unify` or :meth:`Substitution.bind`; ``None`` items
        are skipped, so ``yield unify(a, b, subst)`` is fine. With ``deterministic=True`` the
        handler instead returns one substitution or ``None`` (faster; no choice point).

        A handler may call :meth:`solve` (use :meth:`fresh_var` for variables of goals it
        builds). Exceptions deriving from ``SpatialDesignatorError`` pass through; any other
        is wrapped in ``HostCallError``. ``arity`` (``None``: any) is checked at each call.
        Defining a name again replaces its handler; names with clauses or control constructs
        cannot be defined.
        """
        if not isinstance(name, str) or not name:
            raise InvalidInputError(f"a predicate name must be a non-empty str, got {name!r}")
        if not callable(handler):
            raise InvalidInputError(f"handler for '{name}' is not callable: {handler!r}")
        if arity is not None and (type(arity) is not int or arity < 0):
            raise InvalidInputError(f"arity must be None or an int >= 0, got {arity!r}")
        entry = self._entries.get(name)
        if entry is not None and entry[0] in (CONTROL, CLAUSES):
            what = "a control construct" if entry[0] == CONTROL else "defined by clauses"
            raise InvalidClauseError(f"cannot define '{name}' in Python: it is {what}")
        self._entries[name] = (DET if deterministic else NONDET, handler, arity)
        self.revision += 1

    def fresh_var(self, name: str = "?G") -> FreshVar:
        """Return a new variable, distinct from every other, for goals built by host code."""
        if not isinstance(name, str) or not name.startswith("?"):
            raise InvalidInputError(f"a variable's name must start with '?', got {name!r}")
        return FreshVar(name, next(self._counter))

    # --- solving ---------------------------------------------------------------------------

    def solve(
        self,
        goal: str | Term,
        subst: Substitution | None = None,
        *,
        max_steps: int | None = None,
    ) -> Iterator[Substitution]:
        """Return a lazy iterator over the substitutions that prove ``goal``.

        ``goal`` is a term or text; ``subst`` (default: empty) is what the goal starts from.
        Each solution extends it. A cut in ``goal`` cuts only within this call. ``max_steps``
        (default: the rule base's) is this query's inference budget.
        """
        term = self._goal(goal)
        start = Substitution() if subst is None else subst
        if not isinstance(start, Substitution):
            raise InvalidInputError(f"subst must be a Substitution, got {type(start).__name__}")
        if max_steps is not None:
            _check_limit("max_steps", max_steps)
        return self._machine.run(term, start, max_steps)

    def query(
        self,
        goal: str | Term,
        bindings: Mapping[str, object] | None = None,
        *,
        max_steps: int | None = None,
    ) -> Iterator[dict[str, object]]:
        """Return a lazy iterator of solutions of ``goal`` as dicts of Python values.

        Each dict maps the name of each variable of ``goal`` (``"?x"``; not ``?_``), in order
        of first occurrence, to its value converted by :func:`~.terms.to_python` (symbols as
        ``str``, lists as tuples, opaque objects as themselves, unbound variables as
        :class:`~.terms.Var`). ``bindings`` pre-binds variables by name, e.g.
        ``{"?d": designator}``; values are converted by :func:`~.terms.to_term` (``str`` becomes
        a symbol). The goal is read and checked now; solving starts at the first ``next()``.
        ``max_steps`` (default: the rule base's) is this query's inference budget.
        """
        if max_steps is not None:
            _check_limit("max_steps", max_steps)
        term = self._goal(goal)
        start = Substitution()
        for key, value in (bindings or {}).items():
            if not isinstance(key, str) or not key.startswith("?") or key == "?_":
                raise InvalidInputError(f"binding names must look like '?x', got {key!r}")
            start = start.bind(Var(key), to_term(value))
        variables = term_variables(term)
        return self._answers(term, start, variables, max_steps)

    def _goal(self, goal: str | Term) -> Term:
        """Read goal text (remembering the last :data:`GOAL_CACHE_SIZE` texts) or pass a term."""
        if not isinstance(goal, str):
            return goal
        term = self._goal_cache.get(goal)
        if term is None:
            term = read(goal)
            if len(self._goal_cache) >= GOAL_CACHE_SIZE:
                self._goal_cache.clear()
            self._goal_cache[goal] = term
        return term

    def _answers(
        self, term: Term, start: Substitution, variables: list[Var], max_steps: int | None
    ) -> Iterator[dict[str, object]]:
        for s in self._machine.run(term, start, max_steps):
            yield {v.name: to_python(substitute(v, s)) for v in variables}

    def first(
        self,
        goal: str | Term,
        bindings: Mapping[str, object] | None = None,
        *,
        max_steps: int | None = None,
    ) -> dict[str, object] | None:
        """Return the first solution of :meth:`query`, or ``None`` when there is none."""
        return next(self.query(goal, bindings, max_steps=max_steps), None)


def _check_limit(name: str, value: object) -> None:
    if type(value) is not int or value < 1:
        raise InvalidInputError(f"{name} must be a positive int, got {value!r}")


def _collect_names(term: object, names: set[str]) -> None:
    """Add the names of the symbols and the strings in ``term`` to ``names`` (no recursion)."""
    stack = [term]
    while stack:
        t = stack.pop()
        if type(t) is tuple:
            stack.extend(t)
        elif type(t) is Symbol:
            names.add(t.name)
        elif type(t) is str:
            names.add(t)
