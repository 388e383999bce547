"""The solving machine: lazy depth-first SLD resolution with an explicit stack.

A run keeps two structures instead of Python recursion:

* the *continuation*, a linked list of frames ``(goal, depth, barrier, next)``: the goals still
  to prove, each with its proof depth and its *cut barrier*;
* the *choice-point stack*, the alternatives to come back to on failure. Each entry keeps the
  substitution of its moment (substitutions are immutable, so backtracking restores nothing).

Proving a goal either rewrites the continuation (``and`` pushes its goals, a clause pushes its
body) or fails, which pops the newest choice point and asks it for its next alternative. A
solution is yielded when the continuation is empty; the next one is searched only when it is
asked for. Alternatives are produced one at a time (the next clause, the next ``or`` branch,
``next()`` on a host generator), so nothing is computed before it is needed.

Cut: the barrier of a clause's body goals is the height of the choice-point stack when the
clause's predicate was called; ``cut`` truncates the stack to it, dropping the remaining clauses
and every alternative made since, including those of ``or`` branches and of ``and``-ed goals
(``and`` and ``or`` pass their barrier on: they are transparent). At the top of a query the
barrier is 0. Conditions of ``->``, ``*->``, ``not``, ``once``, ``findall`` and friends, and
goals run through ``call`` or a variable, get a barrier of their own: a cut there stays local.

Depth: each clause body is one level deeper than its call; past ``max_depth`` a
:class:`~.errors.SolveDepthError` is raised. Python's stack is used only by host predicates
that call the solver again.

Budget: a run takes at most ``max_steps`` goals from the continuation (past it a
:class:`~.errors.StepLimitError`), and a ``findall``/``bagof``/``setof`` collects at most
``max_list_length`` solutions (:class:`~.errors.ListLengthError`): time and memory are bounded
even where the depth is not (left recursion, a goal with endless solutions).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

from ..errors import HostCallError, SpatialDesignatorError, UnknownPredicateError
from .clauses import UNSET, Build, Predicate, Slot, index_key, instantiate, unify_head
from .compare import unique_terms
from .control import (
    AND,
    CALL,
    CLAUSES,
    CP_BRANCH,
    CP_CLAUSES,
    CP_COLLECT,
    CP_ITER,
    CP_RESUME,
    CP_SOFT,
    CUT,
    DET,
    FAIL,
    FINDALL,
    FORALL,
    ITE,
    NONDET,
    NOT,
    ONCE,
    OR,
    SETOF,
    SOFT,
    TRUE,
)
from .errors import (
    BuiltinArgumentError,
    InvalidClauseError,
    ListLengthError,
    SolveDepthError,
    StepLimitError,
)
from .reader import to_text
from .substitution import Substitution, walk
from .terms import Symbol, Term, Var
from .unify import substitute, unify

# Internal frames: (marker, data...) tuples whose head is not a Symbol.
_COMMIT, _DISABLE, _COLLECT = object(), object(), object()
_FAIL_GOAL = (Symbol("fail"),)
_S_NOT, _S_AND = Symbol("not"), Symbol("and")


class Machine:
    """Runs goals against a predicate table. One machine per rule base; runs are independent."""

    def __init__(
        self,
        owner: Any,
        entries: dict[str, tuple],
        max_depth: int,
        counter: Any,
        *,
        max_steps: int,
        max_list_length: int,
    ):
        self.owner = owner
        self.entries = entries
        self.max_depth = max_depth
        self.counter = counter
        self.max_steps = max_steps
        self.max_list_length = max_list_length

    def host_error(self, kind: str, name: str, args: tuple, error: Exception) -> Exception:
        """Wrap an exception raised by host code (a registered callable, a host predicate)."""
        if isinstance(error, RecursionError):
            return SolveDepthError(self.max_depth, (Symbol(name), *args), python_stack=True)
        shown = " ".join(to_text(a)[:200] for a in args)
        message = f"{kind} '{name}' raised {type(error).__name__}: {error} (arguments: {shown})"
        return HostCallError(message, function=name, arguments=args)

    def unknown(self, name: str, arity: int) -> UnknownPredicateError:
        """Return the error for calling ``name/arity``, listing the known predicates."""
        known: list[str] = []
        for key, entry in self.entries.items():
            if entry[0] == CLAUSES:
                known.extend(f"{key}/{a}" for a in entry[1])
            else:
                known.append(key)
        return UnknownPredicateError(name, arity, known)

    def resolve(
        self, goal: tuple, s: Substitution, cands: tuple, i: int, depth: int, cont: Any, cps: list
    ) -> tuple[Substitution, Any] | None:
        """Try clauses ``cands[i:]`` for ``goal``; push a choice point if more remain."""
        if depth >= self.max_depth:
            raise SolveDepthError(self.max_depth, goal)
        counter = self.counter
        n = len(cands)
        while i < n:
            clause = cands[i]
            i += 1
            env = [UNSET] * clause.nvars
            s2 = s
            j = 0
            for code in clause.args:
                j += 1
                arg = goal[j]
                if (
                    type(code) is Slot
                    and env[code.index] is UNSET
                    and not (isinstance(arg, Var) and arg.anonymous)
                ):
                    env[code.index] = arg  # first occurrence: alias the caller's argument
                    continue
                if type(code) is Slot or type(code) is Build:
                    step = unify_head(code, arg, env, s2, counter)
                else:  # a ground argument
                    step = unify(code, arg, s2)
                if step is None:
                    break  # this clause fails: try the next
                s2 = step
            else:  # every head argument unified
                height = len(cps)
                if i < n:
                    cps.append((CP_CLAUSES, goal, s, cands, i, depth, cont))
                d = depth + 1
                for code in reversed(clause.body):
                    cont = (instantiate(code, env, counter), d, height, cont)
                return s2, cont
        return None

    def call_goal(self, goal: Term, s: Substitution) -> tuple:
        """Return the callable tuple a goal variable (or ``call``'s first argument) stands for."""
        g = walk(goal, s)
        if type(g) is Symbol:
            return (g,)
        if type(g) is tuple and g and type(g[0]) is Symbol:
            return g
        if isinstance(g, Var):
            raise BuiltinArgumentError("call", (g,), "a goal, not an unbound variable")
        raise InvalidClauseError(f"goal {to_text(substitute(g, s))} is not callable", g)

    def run(
        self, goal: Term, subst: Substitution, max_steps: int | None = None
    ) -> Iterator[Substitution]:
        """Yield the solutions of ``goal`` under ``subst``, lazily, depth first.

        At most ``max_steps`` goals (default: the machine's) are taken from the continuation
        over the whole run, every solution included; one more raises
        :class:`~.errors.StepLimitError`.
        """
        entries = self.entries
        owner = self.owner
        cps: list[tuple] = []
        cont: Any = (goal, 0, 0, None)
        s = subst
        budget = self.max_steps if max_steps is None else max_steps
        steps = 0
        while True:
            ok = True
            if cont is None:
                yield s
                ok = False
            else:
                goal, depth, barrier, cont = cont
                steps += 1
                if steps > budget:
                    raise StepLimitError(budget, goal)
                if type(goal) is not tuple:
                    if type(goal) is Symbol:
                        goal = (goal,)
                    elif isinstance(goal, Var):
                        goal, barrier, depth = self.call_goal(goal, s), len(cps), depth + 1
                    else:
                        raise InvalidClauseError(f"goal {to_text(goal)} is not callable", goal)
                head = goal[0] if goal else None
                if type(head) is Symbol:
                    name = head.name
                    entry = entries.get(name)
                    if entry is None:
                        raise self.unknown(name, len(goal) - 1)
                    kind = entry[0]
                    if kind == CLAUSES:
                        pred: Predicate | None = entry[1].get(len(goal) - 1)
                        if pred is None:
                            raise self.unknown(name, len(goal) - 1)
                        key = index_key(walk(goal[1], s)) if len(goal) > 1 else None
                        found = self.resolve(goal, s, pred.candidates(key), 0, depth, cont, cps)
                        if found is None:
                            ok = False
                        else:
                            s, cont = found
                    elif kind == DET:
                        if entry[2] is not None and entry[2] != len(goal) - 1:
                            raise self.unknown(name, len(goal) - 1)
                        try:
                            s2 = entry[1](owner, goal[1:], s)
                        except SpatialDesignatorError:
                            raise
                        except Exception as e:
                            raise self.host_error("host predicate", name, goal[1:], e) from e
                        if s2 is None:
                            ok = False
                        else:
                            s = s2
                    elif kind == NONDET:
                        if entry[2] is not None and entry[2] != len(goal) - 1:
                            raise self.unknown(name, len(goal) - 1)
                        it = self.start(entry[1], name, goal, s)
                        s2 = self.advance(it, name, goal)
                        if s2 is None:
                            ok = False
                        else:
                            cps.append((CP_ITER, it, cont, name, goal))
                            s = s2
                    else:
                        code, lo, hi = entry[1]
                        if not lo <= len(goal) - 1 <= hi:
                            raise self.unknown(name, len(goal) - 1)
                        if code == AND:
                            for g in reversed(goal[1:]):
                                cont = (g, depth, barrier, cont)
                        elif code == OR:
                            if len(goal) == 1:
                                ok = False
                            else:
                                if len(goal) > 2:
                                    cps.append((CP_BRANCH, s, goal, 2, depth, barrier, cont))
                                cont = (goal[1], depth, barrier, cont)
                        elif code == TRUE:
                            pass
                        elif code == FAIL:
                            ok = False
                        elif code == CUT:
                            del cps[barrier:]
                        else:
                            cont = self.control(code, goal, s, depth, barrier, cont, cps)
                elif head is _COMMIT:
                    del cps[goal[1] :]
                elif head is _DISABLE:
                    goal[1][0] = False
                elif head is _COLLECT:
                    acc = goal[1]
                    if len(acc) >= self.max_list_length:
                        raise ListLengthError(self.max_list_length, len(acc) + 1, goal[3])
                    acc.append(substitute(goal[2], s))
                    ok = False
                else:
                    raise InvalidClauseError(f"goal {to_text(goal)} is not callable", goal)
            if ok:
                continue
            # Backtrack: find the newest choice point that still has an alternative.
            while True:
                if not cps:
                    return
                cp = cps[-1]
                k = cp[0]
                if k == CP_ITER:
                    s2 = self.advance(cp[1], cp[3], cp[4])
                    if s2 is not None:
                        s, cont = s2, cp[2]
                        break
                    cps.pop()
                    continue
                cps.pop()
                if k == CP_CLAUSES:
                    _, g, s0, cands, i, depth, c0 = cp
                    found = self.resolve(g, s0, cands, i, depth, c0, cps)
                    if found is not None:
                        s, cont = found
                        break
                elif k == CP_BRANCH:
                    _, s0, g, i, depth, barrier, c0 = cp
                    if i + 1 < len(g):
                        cps.append((CP_BRANCH, s0, g, i + 1, depth, barrier, c0))
                    s, cont = s0, (g[i], depth, barrier, c0)
                    break
                elif k == CP_RESUME:
                    s, cont = cp[1], cp[2]
                    break
                elif k == CP_SOFT:
                    if cp[1][0]:
                        s, cont = cp[2], cp[3]
                        break
                else:  # CP_COLLECT
                    found = self.collected(cp)
                    if found is not None:
                        s, cont = found
                        break

    def control(
        self,
        code: int,
        goal: tuple,
        s: Substitution,
        depth: int,
        barrier: int,
        cont: Any,
        cps: list,
    ) -> Any:
        """Set up the less frequent control constructs; return the new continuation."""
        height = len(cps)
        if code == NOT:
            cps.append((CP_RESUME, s, cont))
            after = ((_COMMIT, height), depth, barrier, (_FAIL_GOAL, depth, barrier, None))
            return (goal[1], depth, height + 1, after)
        if code == ONCE:
            return (goal[1], depth, height, ((_COMMIT, height), depth, barrier, cont))
        if code in (ITE, SOFT):
            then = (goal[2], depth, barrier, cont)
            if len(goal) == 3:  # no else: nothing to come back to
                if code == SOFT:
                    return (goal[1], depth, height, then)
                return (goal[1], depth, height, ((_COMMIT, height), depth, barrier, then))
            if code == ITE:
                cps.append((CP_RESUME, s, (goal[3], depth, barrier, cont)))
                marker: tuple[object, object] = (_COMMIT, height)
            else:
                cell = [True]
                cps.append((CP_SOFT, cell, s, (goal[3], depth, barrier, cont)))
                marker = (_DISABLE, cell)
            return (goal[1], depth, height + 1, (marker, depth, barrier, then))
        if code == CALL:
            if depth >= self.max_depth:
                raise SolveDepthError(self.max_depth, goal)
            target = self.call_goal(goal[1], s) + goal[2:]
            return (target, depth + 1, height, cont)
        if code == FORALL:
            test = (_S_NOT, (_S_AND, goal[1], (_S_NOT, goal[2])))
            return (test, depth, barrier, cont)
        # FINDALL, BAGOF, SETOF
        acc: list[Term] = []
        cps.append((CP_COLLECT, acc, goal, s, cont, code))
        collect = (_COLLECT, acc, goal[1], goal)
        return (goal[2], depth, height + 1, (collect, depth, height + 1, None))

    def collected(self, cp: tuple) -> tuple[Substitution, Any] | None:
        """Finish a ``findall``/``bagof``/``setof`` once its goal has no more solutions."""
        _, acc, goal, s0, c0, code = cp
        if code != FINDALL and not acc:
            return None
        if code == SETOF:
            acc = unique_terms(acc)
        s2 = unify(goal[3], tuple(acc), s0)
        return None if s2 is None else (s2, c0)

    def start(self, handler: Callable, name: str, goal: tuple, s: Substitution) -> Iterator:
        """Call a nondeterministic host predicate; return its iterator of substitutions."""
        try:
            result = handler(self.owner, goal[1:], s)
            if result is None:
                raise TypeError("the handler returned None instead of an iterable")
            return iter(result)
        except SpatialDesignatorError:
            raise
        except Exception as e:
            raise self.host_error("host predicate", name, goal[1:], e) from e

    def advance(self, it: Iterator, name: str, goal: tuple) -> Substitution | None:
        """Return the next substitution of a host iterator (skipping ``None``), or ``None``."""
        try:
            for s in it:
                if s is not None:
                    return s
        except SpatialDesignatorError:
            raise
        except Exception as e:
            raise self.host_error("host predicate", name, goal[1:], e) from e
        return None
