"""The knowledge base in the rule engine: only the facts rules read, and one host predicate."""

from __future__ import annotations

import math

import pytest

from spatial_designators.designators import Resolver
from spatial_designators.errors import InvalidInputError
from spatial_designators.knowledge import (
    Knowledge,
    install_knowledge,
    knowledge_entries,
    knowledge_facts,
)
from spatial_designators.logic import RuleBase, read


@pytest.fixture(scope="module")
def rb() -> RuleBase:
    rule_base = RuleBase()
    install_knowledge(rule_base, Knowledge.default())
    return rule_base


def test_only_the_costmap_facts_are_written():
    """The three facts (costmap ?cm) reads, in a fixed order, and nothing else."""
    assert knowledge_facts(Knowledge.default()) == [
        "(costmap-size 7.0 7.0)",
        "(costmap-origin -3.5 -3.5)",
        "(costmap-resolution 0.01)",
    ]


def test_facts_take_another_extent_and_are_fresh():
    kb = Knowledge.default()
    facts = knowledge_facts(kb, costmap_size_m=(8.5, 4.25), costmap_origin_m=(-1.0, 0.1))
    assert facts[:2] == ["(costmap-size 8.5 4.25)", "(costmap-origin -1.0 0.1)"]
    assert [read(f)[1:] for f in facts[:2]] == [(8.5, 4.25), (-1.0, 0.1)]
    assert knowledge_facts(kb) == knowledge_facts(kb)
    assert knowledge_facts(kb) is not knowledge_facts(kb)


def test_a_bad_extent_is_a_typed_error():
    with pytest.raises(InvalidInputError, match="costmap_size_m"):
        knowledge_facts(Knowledge.default(), costmap_size_m=(1.0,))


def test_the_rule_base_holds_only_those_facts(rb):
    """No fact of another predicate is written; the knowledge predicate is a host predicate."""
    names = {p.split("/")[0] for p in rb.predicates()}
    written = {p for p in names if p.startswith("costmap")}
    assert written == {"costmap-size", "costmap-origin", "costmap-resolution"}
    assert "knowledge" in names
    assert not {"object-shape", "known-object-type", "max-slot-size"} & names


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("(settings costmap_resolution_m)", 0.01),
        ("(settings costmap_size_m)", (7.0, 7.0)),
        ("(settings max_consecutive_rejections)", 200),
        ("(types plate shape)", "circle"),
        ("(types plate padding_m)", 0.005),
        ("(types plate relation_threshold)", 0.8),
        ("(types mug handle_size_m)", 0.04),
        ("(types plate rotationally_symmetric)", "true"),
        ("(types spoon orientation_matters)", "false"),
        ("(types plate nominal_extents_m)", (0.26, 0.26, 0.02)),
        ("(table_setting supports kitchen_island_surface paddings_m x_plus)", 0.03),
        ("(table_setting supports kitchen_island_surface preferred_side)", "+"),
        ("(table_setting placed plate min_slot_size_m)", 0.35),
        ("(table_setting placed default max_slot_size_m)", 0.8),
    ],
)
def test_the_predicate_answers_document_paths(rb, key, value):
    assert rb.first(f"(knowledge {key} ?v)") == {"?v": value}


def test_a_key_with_variables_enumerates_in_document_order(rb):
    """Exactly fork and knife have orientation_matters true."""
    found = [s["?t"] for s in rb.query("(knowledge (types ?t orientation_matters) true)")]
    assert found == ["fork", "knife"]


def test_absent_and_unknown_entries_fail(rb):
    assert rb.first("(knowledge (types pot nominal_extents_m) ?v)") is None
    assert rb.first("(knowledge (types no-such-type shape) ?v)") is None
    assert rb.first("(knowledge (settings) ?v)") is None  # tables are not values
    assert rb.first("(knowledge settings ?v)") is None


def test_step_reads_back_exactly(rb):
    step = rb.first("(knowledge (settings relation_orientation_step_rad) ?v)")
    assert step == {"?v": math.pi / 18}


def test_the_predicate_follows_overrides():
    kb = Knowledge.default().with_type("spoon", orientation_matters=True)
    rule_base = RuleBase()
    install_knowledge(rule_base, kb)
    found = [s["?t"] for s in rule_base.query("(knowledge (types ?t orientation_matters) true)")]
    assert "spoon" in found


def test_entries_are_deterministic():
    a = knowledge_entries(Knowledge.default())
    assert list(a.items()) == list(knowledge_entries(Knowledge.default()).items())


def test_installing_replaces_the_resolver_defaults():
    """A resolver's (costmap ?cm) uses the installed extent; installing twice keeps one set."""
    resolver = Resolver()
    kb = Knowledge.default()
    install_knowledge(resolver.rule_base, kb, costmap_size_m=(2.0, 1.0), costmap_origin_m=(0, 0))
    install_knowledge(resolver.rule_base, kb, costmap_size_m=(2.0, 1.0), costmap_origin_m=(0, 0))
    assert len(list(resolver.rule_base.query("(costmap-size ?w ?h)"))) == 1
    solution = resolver.rule_base.first("(costmap ?cm)")
    assert solution is not None
    grid = solution["?cm"].grid
    assert grid.shape == (100, 200) and grid.origin_xy_m == (0.0, 0.0)
