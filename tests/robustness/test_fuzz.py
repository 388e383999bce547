"""Fuzzing: random text never breaks the reader; random designators over the built-in kitchen
raise nothing but SpatialDesignatorError, and every pose they give is right.

The suite runs a few hundred random designators (``FAST_CASES``); ``SD_SLOW=1 python -m pytest
-m slow tests/robustness`` runs thousands more (``SLOW_CASES``, env ``SD_FUZZ_CASES``).
A failure names its seed: ``designator_gen.random_case(seed)`` rebuilds the case.
"""

from __future__ import annotations

import collections
import os

import pytest
from designator_gen import Case, check_case, random_case
from hypothesis import given, settings
from hypothesis import strategies as st

from spatial_designators.costmaps import (
    GaussianCost,
    Grid,
    LocationCostmap,
    OrientedBoxCost,
    RangeCost,
    merge,
)
from spatial_designators.designators import LocationDesignator
from spatial_designators.errors import (
    InvalidDistributionError,
    SExpressionSyntaxError,
    SpatialDesignatorError,
)
from spatial_designators.logic import read, to_text
from spatial_designators.world import load_scene

FAST_CASES = 400
SLOW_CASES = int(os.environ.get("SD_FUZZ_CASES", "5000"))
SLOW = os.environ.get("SD_SLOW") == "1"
FAST = settings(max_examples=200, deadline=None)

# --- the reader and descriptions on random text ----------------------------------------------

designator_alphabet = st.sampled_from(
    [*'()()()  "\\?;.-+e0123456789', "left-of", "plate-1", "for", "on", "nan", "inf"]
)
designator_text = st.lists(designator_alphabet, max_size=40).map("".join)


@FAST
@given(st.one_of(st.text(max_size=60), designator_text))
def test_what_the_reader_accepts_round_trips(text):
    """Text that reads prints as text that reads back as the same term."""
    try:
        term = read(text)
    except SExpressionSyntaxError:
        return
    assert read(to_text(term)) == term


@FAST
@given(st.one_of(st.text(max_size=60), designator_text))
def test_random_descriptions_raise_only_input_errors(text):
    """A designator built from any text is either built or refused with an input error."""
    try:
        LocationDesignator(text)
    except SpatialDesignatorError as e:
        assert isinstance(e, ValueError)  # InvalidInputError and its subclasses


# --- costmap algebra laws not covered by tests/properties ------------------------------------

GRID = Grid.from_size(2.0, 2.0, 0.05, (-1.0, -1.0))
coord = st.floats(-1.0, 1.0)


@st.composite
def named_costmaps(draw: st.DrawFn) -> LocationCostmap:
    cm = LocationCostmap(GRID)
    for i in range(draw(st.integers(1, 2))):
        x, y = draw(coord), draw(coord)
        kind = draw(st.sampled_from(["gaussian", "range", "box"]))
        name = f"{kind}-{draw(st.integers(0, 3))}-{i}"
        if kind == "gaussian":
            fn = GaussianCost.isotropic((x, y), draw(st.floats(0.1, 1.0)), name=name)
        elif kind == "range":
            fn = RangeCost((x, y), draw(st.floats(0.1, 1.5)), name=name)
        else:
            fn = OrientedBoxCost((x, y), draw(st.floats(-3.0, 3.0)), (0.5, 0.4), name=name)
        cm.add_function(fn)
    return cm


def matrix(cm: LocationCostmap):
    try:
        return cm.matrix
    except InvalidDistributionError:
        return None


def same(a, b) -> bool:
    return (a is None and b is None) or (a is not None and b is not None and (a == b).all())


@settings(max_examples=60, deadline=None)
@given(named_costmaps(), named_costmaps(), named_costmaps())
def test_merging_is_associative(a, b, c):
    assert same(matrix(merge(merge(a, b), c)), matrix(merge(a, merge(b, c))))


@settings(max_examples=60, deadline=None)
@given(named_costmaps())
def test_merging_with_itself_changes_nothing(a):
    """Functions are kept once per name: a map merged with itself is the same map."""
    assert same(matrix(merge(a, a)), matrix(merge(a)))


# --- random designators over the built-in kitchen --------------------------------------------


def run_cases(seeds: range) -> collections.Counter:
    outcomes: collections.Counter = collections.Counter()
    failures: list[str] = []
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as kitchen:
        for seed in seeds:
            case = random_case(seed, kitchen)
            outcome, problems = check_case(kitchen, case)
            outcomes[outcome] += 1
            failures += [f"seed {seed} {case.description}: {p}" for p in problems]
            assert kitchen.object_names == ()
    assert not failures, "\n".join(failures[:20])
    return outcomes


def test_an_off_centre_object_is_placed_by_its_centre():
    """A mug's frame is 1.45 cm off its bounding-box centre, which the relations measure: at
    the far-from annulus's inner edge the centre must be inside too (fuzz seed 19)."""
    case = Case(
        seed=19,
        objects=({"name": "cup-3", "type": "cup", "position": [-0.801, 2.558]},),
        description="((far-from cup-3) (for mug-9))",
        placed="mug-9",
        placed_type="mug",
        relations=(("far-from", "cup-3"),),
        n=5,
    )
    with load_scene({"environment": "kitchen"}, visual_shapes=False) as kitchen:
        assert check_case(kitchen, case) == ("resolved", [])


def test_random_designators():
    outcomes = run_cases(range(FAST_CASES))
    assert "crash" not in outcomes
    # The generator is useful only if it resolves many cases and exercises the errors too.
    assert outcomes["resolved"] > FAST_CASES // 3
    assert outcomes["DesignatorResolutionError"] > 0 and outcomes["UnknownNameError"] > 0


@pytest.mark.slow
@pytest.mark.skipif(not SLOW, reason="set SD_SLOW=1 to run the long fuzz run")
def test_random_designators_long_run():
    outcomes = run_cases(range(10_000, 10_000 + SLOW_CASES))
    assert outcomes["resolved"] > SLOW_CASES // 3
