"""Knowledge as fact texts for the rule engine: expected entries, determinism, readability."""

from __future__ import annotations

import math
import re

import pytest

from spatial_designators.knowledge import Knowledge, knowledge_facts


@pytest.fixture(scope="module")
def facts() -> list[str]:
    return knowledge_facts(Knowledge.default())


@pytest.mark.parametrize(
    "fact",
    [
        "(object-shape plate circle)",
        "(object-padding plate 0.005)",
        "(object-costmap-threshold plate 0.8)",
        "(object-costmap-threshold pot 0.85)",
        "(object-costmap-threshold bowl 0.9)",
        "(object-shape mug complex)",
        "(object-handle-size mug 0.04)",
        "(object-handle-size pot 0.12)",
        "(orientation-matters fork)",
        "(orientation-matters knife)",
        "(rotationally-symmetric plate)",
        "(object-nominal-extents plate 0.26 0.26 0.02)",
        "(known-object-type spoon)",
        "(costmap-resolution 0.01)",
        "(costmap-size 7.0 7.0)",
        "(costmap-origin -3.5 -3.5)",
        "(costmap-valid-solution-threshold 0.2)",
        "(potential-field-threshold 0.0)",
        "(max-consecutive-rejections 200)",
        "(relation-orientation-samples 4)",
        "(robot-orientation-samples 5)",
        "(costmap-width-in-obj-size-percentage-near 1.0)",
        "(costmap-width-in-obj-size-percentage-far 0.5)",
        "(near-costmap-gauss-std 1.0)",
        "(collision-costmap-padding-in-meters 0.01)",
        "(default-placed-object-size 0.1)",
        "(default-placed-object-padding 0.1)",
        "(table-setting-paddings kitchen_island_surface 0.03 0.03 0.03 0.03)",
        "(preferred-supporting-object-side kitchen_island_surface +)",
        "(max-slot-size plate 0.8)",
        "(min-slot-size plate 0.35)",
        "(position-deviation-threshold plate 0.03)",
        "(max-slot-size bowl 0.6)",
        "(min-slot-size bowl 0.2)",
        "(default-table-setting-paddings 0.0 0.0 0.0 0.0)",
        "(default-preferred-supporting-object-side +)",
        "(default-object-shape rectangle)",
        "(default-max-slot-size 0.8)",
    ],
)
def test_expected_facts(facts, fact):
    assert fact in facts


def test_absent_facts(facts):
    """Only fork and knife have orientation-matters; no pseudo-type 'default' appears."""
    assert [f for f in facts if f.startswith("(orientation-matters")] == [
        "(orientation-matters fork)",
        "(orientation-matters knife)",
    ]
    assert not any(" default " in f or f.endswith(" default)") for f in facts)
    assert "(object-handle-size plate 0.0)" not in facts
    assert not any(f.startswith("(object-nominal-extents pot") for f in facts)


def test_step_reads_back_exactly(facts):
    (step,) = [f for f in facts if f.startswith("(relation-orientation-sample-step ")]
    assert float(step.split()[1].rstrip(")")) == math.pi / 18


def test_facts_are_deterministic_and_fresh():
    a = knowledge_facts(Knowledge.default())
    b = knowledge_facts(Knowledge.default())
    assert a == b and a is not b
    assert len(a) == len(set(a))


def test_facts_follow_overrides():
    kb = Knowledge.default().with_type("spoon", orientation_matters=True)
    assert "(orientation-matters spoon)" in knowledge_facts(kb)


def test_facts_are_well_formed(facts):
    """Balanced, one ground term each, no variables."""
    token = re.compile(r"^\([a-z][a-z0-9-]*( [^\s()?]+)*\)$")
    for f in facts:
        assert token.match(f), f


def test_facts_read_with_the_logic_reader(facts):
    """The texts parse with the project's s-expression reader (numbers as numbers)."""
    reader = pytest.importorskip("spatial_designators.logic.reader")
    terms = {str(t[0]): t for t in (reader.read(f) for f in facts)}
    assert list(terms["costmap-size"][1:]) == [7.0, 7.0]
    assert list(terms["costmap-origin"][1:]) == [-3.5, -3.5]
