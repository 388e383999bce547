"""Unification and substitution over terms.

* :func:`unify` is structural and iterative (no Python recursion, any nesting depth). There is
  **no occurs check**, as in CRAM: ``unify(?x, (f ?x))`` succeeds and makes a cyclic binding.
* :func:`substitute` replaces every bound variable, deeply. On a cyclic binding it does not loop:
  the inner occurrence of the variable that leads back into its own value is left as that
  variable, so ``?x = (f ?x)`` substitutes to ``(f ?x)``.
* Atoms unify when they are equal *and of the same kind*: ``1`` and ``1.0`` do not unify, nor do
  ``1`` and ``True``, nor the symbol ``a`` and the string ``"a"``. Opaque objects unify when
  they are the same object or compare equal with ``==`` (a comparison that raises counts as
  different, except one that reaches Python's recursion limit: that raises
  :class:`~.errors.TermDepthError`).
"""

from __future__ import annotations

from typing import Any

from .compare import leaf_equal
from .substitution import Substitution, deref, walk
from .terms import FreshVar, Symbol, Term, Var

__all__ = ["atoms_equal", "is_ground", "substitute", "unify", "walk"]

_TERM_ATOMS = frozenset({Symbol, int, float, str, bool})
_STRUCTURED = frozenset({tuple, Var, FreshVar})  # item types substitute must look into


def atoms_equal(a: Term, b: Term) -> bool:
    """Return whether two non-variable, non-list terms are the same atom (see module doc)."""
    ta = type(a)
    if ta is Symbol:
        return type(b) is Symbol and a.name == b.name
    if ta is int or ta is float or ta is str:
        return type(b) is ta and a == b
    if a is b:
        return True
    if type(b) in _TERM_ATOMS:
        return ta is bool and type(b) is bool and a == b
    return leaf_equal(a, b)


def _bind_vars(a: Term, b: Term, s: Substitution) -> Substitution:
    """Unify two walked terms of which at least one is a variable."""
    if isinstance(a, Var):
        if a.anonymous or (isinstance(b, Var) and (b.anonymous or a == b)):
            return s
        return s.bind(a, b)
    if b.anonymous:
        return s
    return s.bind(b, a)


def unify(a: Term, b: Term, subst: Substitution) -> Substitution | None:
    """Return ``subst`` extended so that ``a`` and ``b`` become equal, or ``None``.

    Variables are bound left to right; when both sides are unbound variables the left one is
    bound to the right one. The anonymous variable ``?_`` matches anything and is never bound.
    """
    s = subst
    if isinstance(a, Var):
        a = walk(a, s)
    if isinstance(b, Var):
        b = walk(b, s)
    if a is b:
        return s
    if isinstance(a, Var) or isinstance(b, Var):
        return _bind_vars(a, b, s)
    if type(a) is not tuple:
        return s if type(b) is not tuple and atoms_equal(a, b) else None
    if type(b) is not tuple or len(a) != len(b):
        return None
    pending = list(zip(reversed(a), reversed(b), strict=True))
    while pending:
        x, y = pending.pop()
        if isinstance(x, Var):
            x = walk(x, s)
        if isinstance(y, Var):
            y = walk(y, s)
        if x is y:
            continue
        if isinstance(x, Var) or isinstance(y, Var):
            s = _bind_vars(x, y, s)
            continue
        if type(x) is tuple:
            if type(y) is not tuple or len(x) != len(y):
                return None
            pending.extend(zip(reversed(x), reversed(y), strict=True))
        elif type(y) is tuple or not atoms_equal(x, y):
            return None
    return s


def substitute(term: Term, subst: Substitution) -> Term:
    """Return ``term`` with every bound variable replaced by its value, deeply.

    Unbound variables stay. Subterms that contain no bound variable are returned as the same
    objects. Iterative: any depth works; cyclic bindings are cut as the module doc says.
    """
    value, via = deref(term, subst)
    if type(value) is not tuple or _STRUCTURED.isdisjoint(map(type, value)):
        return value
    active: set[Var] = set() if via is None else {via}
    # Each frame: [items, next index, outputs (None while unchanged), variable expanded].
    stack: list[list[Any]] = [[value, 0, None, via]]
    while True:
        frame = stack[-1]
        items, i, out, _ = frame
        if i == len(items):
            stack.pop()
            if frame[3] is not None:
                active.discard(frame[3])
            result = items if out is None else tuple(out)
            if not stack:
                return result
            parent = stack[-1]
            original = parent[0][parent[1] - 1]
            if parent[2] is not None:
                parent[2].append(result)
            elif result is not original:
                parent[2] = [*parent[0][: parent[1] - 1], result]
            continue
        frame[1] = i + 1
        x = items[i]
        new = x
        if isinstance(x, Var):
            new, v = deref(x, subst)
            if v is not None and type(new) is tuple and new:
                if v in active:
                    new = v  # cyclic: leave the variable
                else:
                    active.add(v)
                    stack.append([new, 0, None, v])
                    if out is None:
                        frame[2] = list(items[:i])
                    continue
        elif type(x) is tuple and x:
            stack.append([x, 0, None, None])
            continue
        if out is not None:
            out.append(new)
        elif new is not x:
            frame[2] = [*items[:i], new]


def is_ground(term: Term, subst: Substitution) -> bool:
    """Return whether ``term`` contains no unbound variable (``?_`` counts as unbound)."""
    seen: set[Var] = set()
    stack = [term]
    while stack:
        t, via = deref(stack.pop(), subst)
        if isinstance(t, Var):
            return False
        if type(t) is tuple:
            if via is not None:
                if via in seen:
                    continue
                seen.add(via)
            stack.extend(t)
    return True
