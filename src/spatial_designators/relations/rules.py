"""Install the relation rules, the relations (:mod:`.contract`), validators and the sampler.

Every relation is a :class:`~.contract.Relation` object in the context's registry
(:attr:`RelationContext.relations`); one generic clause asks the relation of each relation
property for its contributions (:func:`install_relation`), so a new relation is one object.

Automatic sampler choice (the thesis's future work, automated), used by the resolver's
``"auto"`` sampler policy: a designator without a ``(sampler random|priority)`` property is
sampled

* by **priority** (best cell first, each cell once) when one of its relations hints so (the
  directional ``left-of``, ``right-of``, ``in-front-of``, ``behind``, and ``between``) or it
  has a ``(context table-setting)``: the thesis switched priority sampling on for exactly
  these, where the best cell is the intended placement and random draws waste time on the
  map's tails;
* at **random** (weighted, with replacement) otherwise (plain ``(on SURFACE)``, ``near`` or
  ``far-from`` alone), where any cell of the region is as good and variety is wanted.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import TYPE_CHECKING, Any

from ..costmaps import LocationCostmap
from ..errors import InvalidDistributionError, InvalidInputError, SpatialDesignatorError
from ..logic import RuleBase, Substitution, Symbol, to_python, walk
from ..typing import SamplerName
from . import rules_floor, rules_on, rules_placed, rules_table_setting, validators
from .builtin import BUILTIN_KEYS, default_relations
from .context import RelationContext
from .contract import Relation

if TYPE_CHECKING:
    from ..designators import Designator, Resolver

MODULE = "relations"
#: The built-in relations' keys (custom ones join the context's registry).
RELATION_KEYS = BUILTIN_KEYS
#: Keys that make the location a costmap sample.
PLACEMENT_KEYS = tuple(dict.fromkeys((*RELATION_KEYS, "on", "side", "context", "object-count")))

RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (?key ?arg))
    (relation-key ?key)
    (relation-applies ?key ?arg)
    (costmap ?cm)
    (relation-contribute ?key ?arg ?d ?cm))
"""


def choose_sampler(ctx: RelationContext, designator: Designator) -> SamplerName:
    """The automatic sampler of a designator (see the module docstring)."""
    if designator.get("context") == "table-setting":
        return "priority"
    for key, value in designator.properties:
        relation = ctx.relations.for_value(ctx, key, value)
        if relation is not None and relation.sampler == "priority":
            return "priority"
    return "random"


def install_relation(resolver: Resolver, ctx: RelationContext, relation: Relation) -> None:
    """Add one relation to the context's registry and declare its key to the resolver.

    Raises:
        InvalidInputError: not a :class:`~.contract.Relation`, or one without a key.
        DuplicateRelationError: the same relation is registered already.
    """
    if not isinstance(relation, Relation):
        raise InvalidInputError(f"not a Relation: {relation!r}")
    new_key = getattr(relation, "key", None) not in ctx.relations
    ctx.relations.add(relation)
    if new_key:
        resolver.rule_base.add(f"(relation-key {relation.key})", module=MODULE)
        resolver.register_keys("location", (relation.key,))
    if relation.locating:
        resolver.rule_base.add(f"(support-relation {relation.key})", module=MODULE)


def _key_and_value(args: tuple[Any, ...], s: Substitution) -> tuple[str, Any]:
    key = walk(args[0], s)
    if not isinstance(key, Symbol):
        raise InvalidInputError(f"relation key must be a symbol, got {key!r}")
    return key.name, to_python(walk(args[1], s))


def _vanishes(cm: LocationCostmap, functions: list[Any]) -> bool:
    """Whether the product of ``functions`` over ``cm``'s grid is zero everywhere."""
    probe = LocationCostmap(cm.grid)
    for fn in functions:
        probe.add_function(fn)
    try:
        probe.window_matrix  # noqa: B018 - computing it tells whether the product vanishes
    except InvalidDistributionError:
        return True
    return False


def explain_vanished(
    ctx: RelationContext, designator: Designator, cm: LocationCostmap
) -> str | None:
    """Name the relations whose product vanished, or None.

    One with no room on its own (with the support and the other non-relation factors), else
    the first pair that contradicts.

    Only runs when a designator's costmap is already zero everywhere (a few products).
    """
    parts: list[tuple[str, list[Any]]] = []
    for key, value in designator.properties:
        relation = ctx.relations.for_value(ctx, key, value)
        if relation is None:
            continue
        try:
            fns = list(relation.functions(ctx, relation.references(value), designator, cm))
        except SpatialDesignatorError:
            return None
        text = f"({key} {' '.join(map(str, relation.references(value)))})"
        parts.append((text, fns))
    if not parts:
        return None
    own = {fn.name for _, fns in parts for fn in fns}
    base = [fn for fn in cm.functions if fn.name not in own]
    for text, fns in parts:
        if _vanishes(cm, base + fns):
            others = ", ".join(fn.name for fn in base) or "nothing else"
            return f"{text} leaves no room with {others} (its product with them is zero)"
    for i, (text_a, fns_a) in enumerate(parts):
        for text_b, fns_b in parts[i + 1 :]:
            if _vanishes(cm, base + fns_a + fns_b):
                return f"{text_a} and {text_b} contradict: their product is zero everywhere"
    return None


def install_relation_rules(resolver: Resolver, ctx: RelationContext) -> None:
    """Install the relation modules, validators and automatic sampler choice into ``resolver``."""
    rb = resolver.rule_base

    def applies(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Substitution | None:
        key, value = _key_and_value(args, s)
        return s if ctx.relations.for_value(ctx, key, value) is not None else None

    def contribute(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Substitution | None:
        key, value = _key_and_value(args, s)
        designator, costmap = walk(args[2], s), walk(args[3], s)
        relation = ctx.relations.for_value(ctx, key, value)
        if relation is None or not isinstance(costmap, LocationCostmap):
            return None
        refs = relation.references(value)
        for fn in relation.functions(ctx, refs, designator, costmap):
            costmap.add_function(fn)
        orientation = relation.orientation(ctx, refs, designator)
        if orientation is not None:
            costmap.add_orientation_generator(orientation)
        height = relation.height(ctx, refs, designator)
        if height is not None:
            costmap.add_height_generator(height)
        return s

    rb.define("relation-applies", applies, arity=2, deterministic=True)
    rb.define("relation-contribute", contribute, arity=4, deterministic=True)
    rules_on.install(resolver, ctx)
    rules_floor.install(resolver, ctx)
    rb.add(RULES, module=MODULE)
    resolver.register_keys("location", ("viewpoint",))
    for relation in default_relations():
        install_relation(resolver, ctx, relation)
    rules_table_setting.install(resolver, ctx)
    rules_placed.install(resolver, ctx)
    validators.install(resolver, ctx)
    resolver.costmaps.set_auto_sampler(lambda d: choose_sampler(ctx, d))
    resolver.costmaps.set_explainer(lambda d, cm: explain_vanished(ctx, d, cm))
    resolver.costmaps.set_plan_key(lambda d: plan_key(ctx, rb, d))


def _typed(value: Any) -> Hashable | None:
    """A property value as key data, its type included, or None when it is not plain data.

    ``2`` and ``2.0`` differ (rules check types), as do ``0.0`` and ``-0.0``; a nested
    designator or any other object is not plain data.
    """
    kind = type(value)
    if kind is str or kind is int or kind is bool:
        return (kind.__name__, value)
    if kind is float:
        return ("float", repr(value))  # -0.0 and 0.0 differ
    if kind is tuple:
        parts = tuple(_typed(v) for v in value)
        return None if any(p is None for p in parts) else ("tuple", parts)
    return None


def plan_key(ctx: RelationContext, rb: RuleBase, designator: Designator) -> Hashable | None:
    """The key under which designators share one derivation of their merged costmap.

    Issue 16's plans (see :meth:`..designators.costmap_rules.CostmapSupport.set_plan_key`). The
    rules read the world (where a reference stands, what is a surface, the robot), the
    rule base and the knowledge; the library's cost functions read the placed object's type,
    never the name of an object that is not in the world yet. So the key is the properties
    (typed), with such a new name replaced by its type unless a clause of the rule base names
    it, and the world, its and its object types' revisions, the rule base's revision, the
    knowledge and the relations in use; None (derive anew) for values that are not plain data
    (a nested designator). Python extensions (relations, host predicates, functions) that
    derive costmaps from a new object's name must turn plans off
    (``resolver.costmaps.set_plan_key(None)``).
    """
    world = ctx.world
    properties = []
    for key, value in designator.properties:
        typed = _typed(value)
        if typed is None:
            return None
        if (
            key == "for"
            and isinstance(value, str)
            and value not in world.object_names
            and not rb.mentions(value)
        ):
            typed = ("a new", ctx.placed(designator).type)
        properties.append((key, typed))
    return (
        designator.kind,
        tuple(properties),
        _Same(world),
        world.revision,
        world.object_types.revision,
        rb.revision,
        _Same(ctx.knowledge),
        _Same(ctx.relations),
        ctx.relations.revision,
    )


class _Same:
    """A key part equal only to a part holding the same object (identity, not value).

    It keeps the object alive while the key is stored: an ``id()`` alone could be reused by a
    later object once the first is gone.
    """

    __slots__ = ("thing",)

    def __init__(self, thing: object) -> None:
        self.thing = thing

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Same) and other.thing is self.thing

    def __hash__(self) -> int:
        return id(self.thing)
