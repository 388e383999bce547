"""Exceptions of the logic engine that :mod:`spatial_designators.errors` does not define.

All of them derive from :class:`~spatial_designators.errors.LogicError`.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..errors import LogicError, UnknownNameError
from .reader import to_text
from .terms import Symbol


class InvalidClauseError(LogicError):
    """A clause or goal has the wrong shape.

    Raised for heads that are not ``(name arg...)`` or a symbol, for body goals that are not
    callable (numbers, strings, opaque objects), for clauses deeper than the compiler allows and
    for clauses added to a name that is implemented in Python.

    Attributes:
        term: The offending clause or goal.
    """

    def __init__(self, message: str, term: object = None) -> None:
        self.term = term
        super().__init__(message)


class BuiltinArgumentError(LogicError):
    """A built-in predicate was called with arguments it cannot work with.

    Examples: ``(< ?x 1)`` with ``?x`` unbound or bound to a symbol, ``(member ?x ?l)`` with
    ``?l`` unbound, ``(length ?l -1)``.

    Attributes:
        predicate: The built-in's name, e.g. ``"<"``.
        arguments: The goal's arguments with the bindings of the moment substituted.
        expected: What the built-in needs, e.g. ``"two numbers"``.
    """

    def __init__(self, predicate: str, arguments: tuple[object, ...], expected: str) -> None:
        self.predicate = predicate
        self.arguments = arguments
        self.expected = expected
        goal = to_text((Symbol(predicate), *arguments))
        super().__init__(f"bad arguments in {goal}: {predicate} expects {expected}")


class SolveDepthError(LogicError):
    """A proof got deeper than the rule base's ``max_depth`` (usually an endless recursion).

    Also raised, with ``python_stack`` true, when host predicates that call the solver again
    nest so deeply that Python's own recursion limit is reached.

    Attributes:
        max_depth: The limit of the rule base.
        goal: The goal that would have gone past it.
        python_stack: Whether Python's recursion limit, not ``max_depth``, was hit.
    """

    def __init__(self, max_depth: int, goal: object = None, *, python_stack: bool = False) -> None:
        self.max_depth = max_depth
        self.goal = goal
        self.python_stack = python_stack
        where = f" while calling {to_text(goal)[:200]}" if goal is not None else ""
        if python_stack:
            message = (
                f"Python's recursion limit was reached{where}: host predicates that call the "
                "solver again nest too deeply"
            )
        else:
            message = (
                f"maximum solving depth {max_depth} exceeded{where}; is a rule recursing "
                "without end? (RuleBase(max_depth=...) raises the limit)"
            )
        super().__init__(message)


class ResourceLimitError(LogicError):
    """A query went past one of the rule base's resource limits.

    The limits bound the work and memory of one query (see :class:`~.rulebase.RuleBase`);
    raising one is never a quiet failure of the query.

    Attributes:
        limit_name: The limit's keyword, e.g. ``"max_steps"`` or ``"max_list_length"``.
        limit: Its value.
        goal: The goal being proved when it was reached (``None`` if unknown).
    """

    def __init__(
        self, limit_name: str, limit: int, message: str, goal: object = None, hint: str = ""
    ) -> None:
        self.limit_name = limit_name
        self.limit = limit
        self.goal = goal
        where = f" while proving {to_text(goal)[:200]}" if goal is not None else ""
        hint = hint or f"RuleBase({limit_name}=...) changes the limit"
        super().__init__(f"{message}{where}; {hint}")


class StepLimitError(ResourceLimitError):
    """A query took more inference steps than its budget (``max_steps``).

    One step is one goal taken from the continuation (a clause call, a built-in, a control
    construct); left recursion such as ``(<- (nat ?n) (nat ?m) ...)`` ends here.
    """

    def __init__(self, max_steps: int, goal: object = None) -> None:
        super().__init__(
            "max_steps",
            max_steps,
            f"query exceeded its budget of {max_steps} steps",
            goal,
            hint="RuleBase(max_steps=...) or query(..., max_steps=...) changes the budget",
        )


class ListLengthError(ResourceLimitError):
    """A built-in would build a list longer than ``max_list_length`` items.

    Raised by ``length`` with an unbound list and a larger length, and by ``findall``,
    ``bagof`` and ``setof`` when their goal has more solutions than that.

    Attributes:
        length: The length asked for, or the count reached.
    """

    def __init__(self, max_list_length: int, length: int, goal: object = None) -> None:
        self.length = length
        super().__init__(
            "max_list_length",
            max_list_length,
            f"a list of {length} items is longer than the limit of {max_list_length}",
            goal,
        )


class TermDepthError(ResourceLimitError):
    """Comparing terms reached Python's recursion limit (an opaque atom's ``==`` recursed).

    The engine's own comparison, unification and copying of terms are iterative and accept any
    nesting depth; this is raised instead of answering "different" when a comparison cannot be
    completed.
    """

    def __init__(self, message: str, limit: int, goal: object = None) -> None:
        super().__init__(
            "recursion_limit", limit, message, goal, hint="the term is too deep to compare"
        )


class UnknownFunctionError(LogicError, UnknownNameError):
    """``py-fun`` or ``py-pred`` names a callable that was never registered."""

    def __init__(self, name: str, known: Iterable[str] = ()) -> None:
        UnknownNameError.__init__(self, "host function", name, known)
