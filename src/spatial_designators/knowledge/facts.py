"""The knowledge base in the rule engine: three costmap facts and one host predicate.

Rules see the knowledge base in two ways, and only these:

* **Facts**, only those some rule reads: the costmap extent that ``(costmap ?cm)`` builds new
  costmaps from (:mod:`spatial_designators.designators.costmap_rules`)::

      (costmap-size 7.0 7.0)          ; width (x), height (y), m
      (costmap-origin -3.5 -3.5)      ; minimum corner (x, y), m
      (costmap-resolution 0.01)       ; m per cell

  :func:`knowledge_facts` returns them (numbers print as the shortest text that reads back to
  the same float); a reasoner whose costmaps cover the world passes the world's extent.

* **The host predicate** ``(knowledge KEY ?value)``, backed by the :class:`Knowledge` object:
  ``KEY`` is the path of a value in the knowledge document (:meth:`Knowledge.to_dict`, the
  layout of ``default.toml``), as a list of symbols::

      (knowledge (settings costmap_padding_m) ?p)                   ; 0.38
      (knowledge (types plate shape) ?s)                            ; circle
      (knowledge (types plate nominal_extents_m) ?e)                ; (0.26 0.26 0.02)
      (knowledge (types ?t orientation_matters) true)               ; ?t = fork, knife
      (knowledge (table_setting supports kitchen_island_surface preferred_side) ?side)
      (knowledge (table_setting placed plate max_slot_size_m) ?m)   ; 0.8

  Names become symbols, lists become lists, booleans the symbols ``true`` and ``false``; an
  optional value that is absent has no entry (the predicate fails). A key with variables
  enumerates the matching entries in document order, the ``default`` entries included (they
  are entries named ``default``). Numbers are in the document's units (the names say: ``_m``
  metres, ``_rad`` radians).

:func:`install_knowledge` writes the facts and defines the predicate in a rule base; the
:class:`~spatial_designators.SpatialReasoner` calls it.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from ..errors import InvalidInputError
from ..logic import RuleBase, Substitution, Symbol, Term, is_ground, substitute, to_term, unify
from .base import Knowledge

MODULE = "knowledge"
"""The rule-base module of the knowledge facts."""

PREDICATE = "knowledge"
"""The name of the host predicate ``(knowledge KEY ?value)``."""

FACT_PREDICATES = ("costmap-size", "costmap-origin", "costmap-resolution")
"""The predicates of the facts written into the rule base (the ones a rule reads)."""

_DOCUMENT_TABLES = ("settings", "types", "table_setting")
"""The top-level tables of the knowledge document the predicate exposes."""


def _text(value: float) -> str:
    """Format a fact argument: ints as ints, floats by repr (round-trips)."""
    return repr(value) if isinstance(value, float) else str(value)


def _pair(value: tuple[float, float] | None, default: tuple[float, float], what: str) -> str:
    pair = default if value is None else value
    try:
        x, y = (float(v) for v in pair)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{what} must be two numbers (m), got {value!r}") from e
    return f"{_text(x)} {_text(y)}"


def knowledge_facts(
    knowledge: Knowledge,
    *,
    costmap_size_m: tuple[float, float] | None = None,
    costmap_origin_m: tuple[float, float] | None = None,
) -> list[str]:
    """Return the facts rules read, as s-expression texts (see the module docstring).

    Args:
        knowledge: The knowledge base (its resolution, and its size and origin by default).
        costmap_size_m: The costmap extent ``(width, height)``, m, instead of the knowledge
            base's ``costmap_size_m``.
        costmap_origin_m: The costmap's minimum corner ``(x, y)``, m, instead of the knowledge
            base's ``costmap_origin_m``.

    Returns:
        A fresh list ``[(costmap-size W H), (costmap-origin X Y), (costmap-resolution R)]``;
        equal inputs give equal lists.

    Raises:
        InvalidInputError: a size or origin is not two numbers.
    """
    s = knowledge.settings
    return [
        f"(costmap-size {_pair(costmap_size_m, s.costmap_size_m, 'costmap_size_m')})",
        f"(costmap-origin {_pair(costmap_origin_m, s.costmap_origin_m, 'costmap_origin_m')})",
        f"(costmap-resolution {_text(s.costmap_resolution_m)})",
    ]


def _value_term(value: Any) -> Term:
    if isinstance(value, bool):
        return Symbol("true" if value else "false")
    if isinstance(value, (list, tuple)):
        return tuple(_value_term(v) for v in value)
    return to_term(value)


def knowledge_entries(knowledge: Knowledge) -> dict[tuple[Symbol, ...], Term]:
    """The ``(knowledge KEY ?value)`` table: document path (symbols) -> value term.

    In document order (:meth:`Knowledge.to_dict`): settings, types, table-setting supports
    and placed types; only leaves (numbers, names, flags, lists), not tables.
    """
    out: dict[tuple[Symbol, ...], Term] = {}
    document = knowledge.to_dict()
    stack: list[tuple[tuple[Symbol, ...], Any]] = [
        ((Symbol(name),), document[name]) for name in reversed(_DOCUMENT_TABLES)
    ]
    while stack:
        path, value = stack.pop()
        if isinstance(value, Mapping):
            stack.extend(((*path, Symbol(str(k))), v) for k, v in reversed(list(value.items())))
        elif value is not None:
            out[path] = _value_term(value)
    return out


class KnowledgePredicate:
    """The host predicate ``(knowledge KEY ?value)`` over one knowledge base.

    Args:
        knowledge: The knowledge base it answers from (immutable, so the table is built once).
    """

    def __init__(self, knowledge: Knowledge) -> None:
        if not isinstance(knowledge, Knowledge):
            raise InvalidInputError(
                f"knowledge must be a Knowledge, got {type(knowledge).__name__}"
            )
        self.knowledge = knowledge
        self._entries = knowledge_entries(knowledge)

    def __call__(
        self, rb: RuleBase, args: tuple[Term, ...], subst: Substitution
    ) -> Iterator[Substitution]:
        """Solve ``(knowledge KEY VALUE)``: one lookup for a ground key, else a scan."""
        key_term, value_term = args
        if is_ground(key_term, subst):
            key = substitute(key_term, subst)
            value = self._entries.get(key) if isinstance(key, tuple) else None
            if value is not None:
                s = unify(value_term, value, subst)
                if s is not None:
                    yield s
            return
        for key, value in self._entries.items():
            s = unify(key_term, key, subst)
            if s is not None:
                s = unify(value_term, value, s)
                if s is not None:
                    yield s


def install_knowledge(
    rule_base: RuleBase,
    knowledge: Knowledge,
    *,
    costmap_size_m: tuple[float, float] | None = None,
    costmap_origin_m: tuple[float, float] | None = None,
) -> KnowledgePredicate:
    """Make ``knowledge`` what the rules of ``rule_base`` see; return the host predicate.

    Replaces the resolver's default costmap extent (module ``costmap-defaults``) and any
    earlier knowledge facts by :func:`knowledge_facts` (module :data:`MODULE`) and (re)defines
    ``(knowledge KEY ?value)``. ``costmap_size_m`` and ``costmap_origin_m`` are as in
    :func:`knowledge_facts`.
    """
    facts = knowledge_facts(
        knowledge, costmap_size_m=costmap_size_m, costmap_origin_m=costmap_origin_m
    )
    predicate = KnowledgePredicate(knowledge)
    rule_base.remove_module("costmap-defaults")
    rule_base.remove_module(MODULE)
    rule_base.add("\n".join(facts), module=MODULE)
    rule_base.define(PREDICATE, predicate, arity=2)
    return predicate
