"""Install every relation rule module, the relation validators and the automatic sampler.

Automatic sampler choice (the thesis's future work, automated), used by the resolver's
``"auto"`` sampler policy: a designator without a ``(sampler random|priority)`` property is
sampled

* by **priority** (best cell first, each cell once) when it has a directional relation
  (``left-of``, ``right-of``, ``in-front-of``, ``behind``) or a ``(context table-setting)``:
  the thesis switched priority sampling on for exactly these, where the best cell is the
  intended placement and random draws waste time on the map's tails;
* at **random** (weighted, with replacement) otherwise (plain ``(on SURFACE)``, ``near`` or
  ``far-from`` alone), where any cell of the region is as good and variety is wanted.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..typing import SamplerName
from . import (
    rules_directional,
    rules_distance,
    rules_floor,
    rules_on,
    rules_placed,
    rules_table_setting,
    validators,
)
from .context import RelationContext

if TYPE_CHECKING:
    from ..designators import Designator, Resolver

RELATION_KEYS = ("left-of", "right-of", "in-front-of", "behind", "near", "far-from")
PRIORITY_KEYS = frozenset(rules_directional.DIRECTIONS)
#: Keys that make the location a costmap sample.
PLACEMENT_KEYS = (*RELATION_KEYS, "on", "side", "context", "object-count")


def choose_sampler(designator: Designator) -> SamplerName:
    """The automatic sampler of a designator (see the module docstring)."""
    keys = set(designator.property_keys())
    if keys & PRIORITY_KEYS or designator.get("context") == "table-setting":
        return "priority"
    return "random"


def install_relation_rules(resolver: Resolver, ctx: RelationContext) -> None:
    """Install the relation modules, validators and automatic sampler choice into ``resolver``."""
    rb = resolver.rule_base
    rb.add("\n".join(f"(relation-key {k})" for k in RELATION_KEYS), module="relations")
    for module in (
        rules_on,
        rules_floor,
        rules_directional,
        rules_distance,
        rules_table_setting,
        rules_placed,
    ):
        module.install(resolver, ctx)
    validators.install(resolver, ctx)
    resolver.costmaps.set_auto_sampler(choose_sampler)
