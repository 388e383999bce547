"""Built-in host predicates: comparison, lists, type tests, calling Python.

Every built-in follows the host-predicate protocol of :meth:`.RuleBase.define`: it gets the rule
base, the goal's arguments (as written, to be read through the substitution) and the current
substitution. Deterministic ones return a substitution or ``None``; the others are generators.

Argument rules: where a built-in cannot proceed with an unbound argument (``<``, ``member``'s
list, ``length`` with neither argument bound...) or with one of the wrong kind (``<`` on a
symbol), it raises :class:`~.errors.BuiltinArgumentError` rather than failing quietly. A list
argument bound to a non-list makes ``member``, ``length`` and ``append`` fail.

Size rule: ``length`` and ``append`` never build a list longer than the rule base's
``max_list_length`` (:class:`~.errors.ListLengthError`); ``equal`` compares at any depth.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

from ..errors import HostCallError, SpatialDesignatorError
from .compare import terms_equal
from .errors import BuiltinArgumentError, ListLengthError
from .substitution import Substitution, walk
from .terms import Symbol, Term, Var, to_python, to_term
from .unify import is_ground, substitute, unify

if TYPE_CHECKING:
    from .rulebase import RuleBase

Args = tuple[Term, ...]


def _unify(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    return unify(args[0], args[1], s)


def _not_unifiable(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    return s if unify(args[0], args[1], s) is None else None


def _equal(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    a, b = substitute(args[0], s), substitute(args[1], s)
    if is_ground(a, s) and is_ground(b, s):
        # Python equality (1 equals 1.0 here, unlike in unification), at any depth.
        return s if terms_equal(a, b) else None
    return unify(a, b, s)


def _numbers(name: str, args: Args, s: Substitution) -> tuple[Any, Any]:
    a, b = walk(args[0], s), walk(args[1], s)
    if type(a) not in (int, float) or type(b) not in (int, float):
        unbound = isinstance(a, Var) or isinstance(b, Var)
        expected = "two numbers, not an unbound variable" if unbound else "two numbers"
        raise BuiltinArgumentError(name, (substitute(a, s), substitute(b, s)), expected)
    return a, b


def _less(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    a, b = _numbers("<", args, s)
    return s if a < b else None


def _greater(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    a, b = _numbers(">", args, s)
    return s if a > b else None


def _less_equal(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    a, b = _numbers("<=", args, s)
    return s if a <= b else None


def _greater_equal(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    a, b = _numbers(">=", args, s)
    return s if a >= b else None


def _bound(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    return None if isinstance(walk(args[0], s), Var) else s


def _ground(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    return s if is_ground(args[0], s) else None


def _member(rb: RuleBase, args: Args, s: Substitution) -> Iterator[Substitution | None]:
    items = walk(args[1], s)
    if isinstance(items, Var):
        raise BuiltinArgumentError("member", (substitute(args[0], s), items), "a bound list")
    if type(items) is tuple:
        x = args[0]
        for item in items:
            yield unify(x, item, s)


def _length(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    items, n = walk(args[0], s), walk(args[1], s)
    if type(items) is tuple:
        return unify(n, len(items), s)
    if not isinstance(items, Var):
        return None
    if type(n) is int and n >= 0:
        if n > rb.max_list_length:
            raise ListLengthError(rb.max_list_length, n, (Symbol("length"), items, n))
        return s.bind(items, tuple(rb.fresh_var("?E") for _ in range(n)))
    raise BuiltinArgumentError(
        "length", (items, substitute(n, s)), "a bound list or a non-negative int length"
    )


def _append(rb: RuleBase, args: Args, s: Substitution) -> Iterator[Substitution | None]:
    a, b, c = (walk(x, s) for x in args)
    if type(a) is tuple and type(b) is tuple:
        if len(a) + len(b) > rb.max_list_length:  # repeated doubling would eat memory
            goal = (Symbol("append"), *args)  # as written: printing the lists would be slow
            raise ListLengthError(rb.max_list_length, len(a) + len(b), goal)
        yield unify(c, a + b, s)
    elif type(c) is tuple:
        if type(a) is tuple or type(b) is tuple:
            k = len(a) if type(a) is tuple else len(c) - len(b)
            if 0 <= k <= len(c):
                s2 = unify(a, c[:k], s)
                yield None if s2 is None else unify(b, c[k:], s2)
        elif isinstance(a, Var) and isinstance(b, Var):
            for k in range(len(c) + 1):
                s2 = unify(a, c[:k], s)
                yield None if s2 is None else unify(b, c[k:], s2)
    elif isinstance(c, Var) and (isinstance(a, Var) or isinstance(b, Var)):
        shown = tuple(substitute(x, s) for x in (a, b, c))
        raise BuiltinArgumentError("append", shown, "two bound lists or a bound third list")


def _host_callable(rb: RuleBase, builtin: str, f: Term, s: Substitution) -> tuple[str, Callable]:
    f = walk(f, s)
    if type(f) is Symbol:
        return f.name, rb.function(f.name)
    if isinstance(f, Var):
        raise BuiltinArgumentError(builtin, (f,), "a registered function name or a callable")
    if callable(f):
        return getattr(f, "__name__", repr(f)), f
    raise BuiltinArgumentError(builtin, (f,), "a registered function name or a callable")


def _call_host(name: str, fn: Callable, values: list[Any]) -> Any:
    try:
        return fn(*values)
    except SpatialDesignatorError:
        raise
    except Exception as e:
        shown = ", ".join(repr(v) for v in values)
        message = f"host function '{name}' raised {type(e).__name__}: {e} ({shown})"
        raise HostCallError(message, function=name, arguments=tuple(values)) from e


def _py_fun(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    if len(args) < 2:
        raise BuiltinArgumentError("py-fun", args, "a function, its arguments and a result")
    name, fn = _host_callable(rb, "py-fun", args[0], s)
    values = [to_python(substitute(a, s)) for a in args[1:-1]]
    return unify(args[-1], to_term(_call_host(name, fn, values)), s)


def _py_pred(rb: RuleBase, args: Args, s: Substitution) -> Substitution | None:
    if not args:
        raise BuiltinArgumentError("py-pred", args, "a predicate and its arguments")
    name, fn = _host_callable(rb, "py-pred", args[0], s)
    values = [to_python(substitute(a, s)) for a in args[1:]]
    result = _call_host(name, fn, values)
    return s if _call_host(f"bool() of {name}'s result", bool, [result]) else None


BUILTINS: tuple[tuple[str, Callable[..., Any], int | None, bool], ...] = (
    # name, handler, arity (None: any), deterministic
    ("==", _unify, 2, True),
    ("\\=", _not_unifiable, 2, True),
    ("equal", _equal, 2, True),
    ("<", _less, 2, True),
    (">", _greater, 2, True),
    ("<=", _less_equal, 2, True),
    (">=", _greater_equal, 2, True),
    ("bound", _bound, 1, True),
    ("ground", _ground, 1, True),
    ("member", _member, 2, False),
    ("length", _length, 2, True),
    ("append", _append, 3, False),
    ("py-fun", _py_fun, None, True),
    ("py-pred", _py_pred, None, True),
)
"""The host predicates every :class:`.RuleBase` starts with."""


def _minus(first: Any, *rest: Any) -> Any:
    return first - sum(rest) if rest else -first


def _times(*values: Any) -> Any:
    product: Any = 1
    for v in values:
        product = product * v
    return product


DEFAULT_FUNCTIONS: tuple[tuple[str, Callable[..., Any]], ...] = (
    ("+", lambda *values: sum(values)),
    ("-", _minus),
    ("*", _times),
    ("/", lambda a, b: a / b),
    ("abs", abs),
    ("min", min),
    ("max", max),
)
"""The callables every :class:`.RuleBase` has registered for ``py-fun``: arithmetic."""
