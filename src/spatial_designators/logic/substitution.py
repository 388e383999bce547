"""Immutable substitutions (variable bindings) and :func:`walk`.

A :class:`Substitution` maps variables to terms. It is never changed in place:
:meth:`Substitution.bind` returns a new substitution and leaves the old one valid, which is what
lets the solver keep one per choice point and backtrack for free. Failure of an operation is
always ``None``, never an empty substitution; a substitution is truthy even when empty, so a
stray ``if subst:`` cannot confuse "no bindings" with "failed".

Storage: the newest bindings live in a small dict that is copied on each bind (fast while few);
once it holds :data:`YOUNG_LIMIT` bindings it is frozen into a layer, and layers of equal size
are merged like the digits of a binary counter. A bind therefore costs amortised
``O(log n)`` and a lookup at most ``O(log n)`` dict probes, so a 10,000-step recursion does not
turn quadratic.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from typing import Any

from ..errors import InvalidInputError, LogicError
from .terms import Term, Var

YOUNG_LIMIT = 32
"""Bindings kept in the copied-on-bind dict before it is frozen into a layer."""

_UNBOUND: Any = object()


def _push_layer(layers: tuple[dict[Var, Term], ...], layer: dict[Var, Term]) -> tuple:
    """Add ``layer`` (newest) in front of ``layers``, merging equal-or-smaller older layers."""
    while layers and len(layers[0]) <= len(layer):
        merged = dict(layers[0])
        merged.update(layer)
        layer = merged
        layers = layers[1:]
    return (layer, *layers)


class Substitution(Mapping[Var, Term]):
    """An immutable mapping from variables to the terms they are bound to.

    ``Substitution()`` is the empty substitution; ``Substitution({Var("?x"): 1})`` starts with
    bindings. Values are stored as bound (not dereferenced): use :func:`walk` or
    :func:`~spatial_designators.logic.unify.substitute` to read a variable's value. A variable
    bound to ``0``, ``()``, ``""``, ``False`` or ``None`` is bound like any other.
    """

    __slots__ = ("_layers", "_young")
    _young: dict[Var, Term]
    _layers: tuple[dict[Var, Term], ...]

    def __init__(
        self, bindings: Mapping[Var, Term] | Iterable[tuple[Var, Term]] | None = None
    ) -> None:
        young: dict[Var, Term] = dict(bindings) if bindings is not None else {}
        for key in young:
            if not isinstance(key, Var):
                raise InvalidInputError(f"substitution keys must be Var objects, got {key!r}")
        self._young = young
        self._layers = ()
        if len(young) >= YOUNG_LIMIT:
            self._young, self._layers = {}, (young,)

    def bind(self, var: Var, value: Term) -> Substitution:
        """Return a new substitution that also binds ``var`` to ``value``.

        The variable is not checked: binding an already bound variable replaces its value in
        the new substitution, and binding a variable to a term that leads back to it makes a
        cyclic chain that :func:`walk` reports. :func:`~.unify.unify` never does either.
        """
        young = self._young.copy()
        young[var] = value
        new = object.__new__(Substitution)
        if len(young) >= YOUNG_LIMIT:
            new._young = {}
            new._layers = _push_layer(self._layers, young)
        else:
            new._young = young
            new._layers = self._layers
        return new

    def lookup(self, var: Var, default: Any = None) -> Any:
        """Return the term ``var`` is directly bound to, or ``default`` when it is unbound."""
        value = self._young.get(var, _UNBOUND)
        if value is _UNBOUND:
            for layer in self._layers:
                value = layer.get(var, _UNBOUND)
                if value is not _UNBOUND:
                    return value
            return default
        return value

    def _merged(self) -> dict[Var, Term]:
        merged: dict[Var, Term] = {}
        for layer in reversed(self._layers):
            merged.update(layer)
        merged.update(self._young)
        return merged

    def __getitem__(self, var: Var) -> Term:
        value = self.lookup(var, _UNBOUND)
        if value is _UNBOUND:
            raise KeyError(var)
        return value

    def __contains__(self, var: object) -> bool:
        return isinstance(var, Var) and self.lookup(var, _UNBOUND) is not _UNBOUND

    def get(self, var: Var, default: Any = None) -> Any:
        """Return the term ``var`` is directly bound to, or ``default``."""
        return self.lookup(var, default)

    def __iter__(self) -> Iterator[Var]:
        return iter(self._merged())

    def __len__(self) -> int:
        if not self._layers:
            return len(self._young)
        return len(self._merged())

    def __bool__(self) -> bool:
        return True  # failure is None, never an empty substitution

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}: {v!r}" for k, v in self._merged().items())
        return f"Substitution({{{inner}}})"


def walk(term: Term, subst: Substitution) -> Term:
    """Follow variable bindings from ``term`` until a non-variable or an unbound variable.

    Only the top of the term is dereferenced (see :func:`~.unify.substitute` for a deep
    version). Raises :class:`LogicError` on a cyclic chain of variable-to-variable bindings,
    which only a hand-made substitution can contain.
    """
    steps = 0
    while isinstance(term, Var):
        value = subst._young.get(term, _UNBOUND)
        if value is _UNBOUND:
            for layer in subst._layers:
                value = layer.get(term, _UNBOUND)
                if value is not _UNBOUND:
                    break
            else:
                return term
        term = value
        steps += 1
        if steps >= 64:
            _check_chain(term, subst, steps)
    return term


def _check_chain(term: Term, subst: Substitution, steps: int) -> None:
    """Raise on a cyclic variable chain; called every 64 steps of a long chain."""
    if steps % 64 == 0 and steps > len(subst):
        raise LogicError(f"cyclic chain of variable bindings through {term}")


def deref(term: Term, subst: Substitution) -> tuple[Term, Var | None]:
    """Return ``(walk(term, subst), v)`` where ``v`` is the last bound variable on the way.

    ``v`` is ``None`` when ``term`` is not a bound variable. Used to detect cyclic terms.
    """
    via: Var | None = None
    steps = 0
    while isinstance(term, Var):
        value = subst.lookup(term, _UNBOUND)
        if value is _UNBOUND:
            return term, via
        via = term
        term = value
        steps += 1
        if steps >= 64:
            _check_chain(term, subst, steps)
    return term, via
