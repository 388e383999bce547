"""Issue 11, logic engine: resource limits bound time and memory; deep terms compare right.

Each test bounds work by counts (steps, list items, comparisons), never by wall time: the
memory-eating queries end at once with a typed error instead of growing.
"""

from __future__ import annotations

import pytest

from spatial_designators.errors import InvalidInputError, LogicError
from spatial_designators.logic import (
    DEFAULT_MAX_LIST_LENGTH,
    DEFAULT_MAX_STEPS,
    ListLengthError,
    ResourceLimitError,
    RuleBase,
    StepLimitError,
    Symbol,
    TermDepthError,
    compare,
    terms_equal,
    unique_terms,
)

NAT_LEFT = "(nat 0) (<- (nat ?n) (nat ?m) (py-fun + ?m 1 ?n))"
"""Natural numbers by left recursion: solution k costs k steps, so the search never ends."""
NAT_RIGHT = (
    "(<- (nat ?n) (from 0 ?n)) (from ?i ?i) (<- (from ?i ?n) (py-fun + ?i 1 ?j) (from ?j ?n))"
)
"""Natural numbers by right recursion: endless solutions, a few steps each."""


def nested(depth: int, leaf: object = 1) -> object:
    """``(f (f ... (f leaf)))`` nested ``depth`` lists deep, built without the reader."""
    term = leaf
    for _ in range(depth):
        term = (Symbol("f"), term)
    return term


# --- memory: lists the engine builds ------------------------------------------------------


def test_length_of_a_huge_unbound_list_is_refused_at_once():
    """``(length ?l 100000000)`` would allocate 1.5 GB: it raises before allocating."""
    rb = RuleBase()
    with pytest.raises(ListLengthError, match="100000000 items") as e:
        rb.first("(length ?l 100000000)")
    assert e.value.limit == DEFAULT_MAX_LIST_LENGTH == rb.max_list_length
    assert e.value.length == 100_000_000
    assert e.value.limit_name == "max_list_length"
    assert isinstance(e.value, ResourceLimitError) and isinstance(e.value, LogicError)


def test_length_up_to_the_limit_still_works():
    """The limit is inclusive: a list of exactly ``max_list_length`` items is built."""
    rb = RuleBase(max_list_length=50)
    assert len(rb.first("(length ?l 50)")["?l"]) == 50
    assert rb.first("(length (1 2 3) ?n)") == {"?n": 3}
    with pytest.raises(ListLengthError):
        rb.first("(length ?l 51)")


def test_findall_over_endless_solutions_stops_at_the_list_limit():
    """A goal with endless solutions cannot grow a findall, bagof or setof without end."""
    rb = RuleBase(max_list_length=1000)
    rb.add(NAT_RIGHT)
    for collector in ("findall", "bagof", "setof"):
        with pytest.raises(ListLengthError) as e:
            rb.first(f"({collector} ?n (nat ?n) ?l)")
        assert e.value.limit == 1000 and e.value.length == 1001


def test_findall_within_the_limit_collects_everything():
    rb = RuleBase(max_list_length=3)
    assert rb.first("(findall ?x (member ?x (a b c)) ?l)")["?l"] == ("a", "b", "c")


def test_append_cannot_double_a_list_without_bound():
    """Repeated ``append`` of a list to itself doubles it: it stops at the list limit."""
    rb = RuleBase(max_list_length=1000)
    rb.add("(<- (double ?l ?out) (append ?l ?l ?l2) (double ?l2 ?out))")
    with pytest.raises(ListLengthError) as e:
        rb.first("(double (1) ?out)")
    assert e.value.length == 1024


# --- time: a step budget per query ---------------------------------------------------------


def test_findall_over_left_recursion_ends_with_a_step_error():
    """``(findall ?n (nat ?n) ?l)`` on left-recursive nat: quadratic steps, ended by the budget."""
    rb = RuleBase(max_steps=20_000)
    rb.add(NAT_LEFT)
    with pytest.raises(StepLimitError, match="20000 steps") as e:
        rb.first("(findall ?n (nat ?n) ?l)")
    assert e.value.limit == 20_000 and e.value.limit_name == "max_steps"
    assert e.value.goal is not None


def test_the_step_budget_counts_every_solution_of_one_query():
    """Enumerating solutions lazily draws on one budget; a new query gets a fresh one."""
    rb = RuleBase(max_steps=2_000)
    rb.add(NAT_LEFT)
    solutions = rb.query("(nat ?n)")
    got = []
    with pytest.raises(StepLimitError):
        for solution in solutions:
            got.append(solution["?n"])
    assert 10 < len(got) < 2_000
    assert got == list(range(len(got)))
    assert rb.first("(nat ?n)") == {"?n": 0}  # a fresh budget


def test_a_query_can_have_its_own_budget():
    rb = RuleBase()
    rb.add("(<- (count 0)) (<- (count ?n) (> ?n 0) (py-fun - ?n 1 ?m) (count ?m))")
    assert rb.max_steps == DEFAULT_MAX_STEPS
    assert rb.first("(count 100)", max_steps=1_000) == {}
    with pytest.raises(StepLimitError) as e:
        rb.first("(count 100)", max_steps=100)
    assert e.value.limit == 100
    with pytest.raises(StepLimitError):
        list(rb.solve("(count 100)", max_steps=100))
    assert rb.first("(count 100)") == {}  # the rule base's own budget is unchanged


def test_default_limits_bound_the_query_of_the_issue():
    """With the defaults, the issue's queries end with a typed error (list limit first)."""
    rb = RuleBase()
    rb.add(NAT_RIGHT)
    assert DEFAULT_MAX_STEPS >= 1_000_000 and DEFAULT_MAX_LIST_LENGTH >= 100_000
    with pytest.raises(ListLengthError):
        rb.first("(length ?l 100000000)")


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "10", None])
def test_limits_must_be_positive_ints(bad):
    for name in ("max_steps", "max_list_length", "max_depth"):
        with pytest.raises(InvalidInputError, match=name):
            RuleBase(**{name: bad})
    if bad is not None:
        with pytest.raises(InvalidInputError, match="max_steps"):
            RuleBase().first("(true)", max_steps=bad)


# --- deep terms: equality is iterative -----------------------------------------------------


@pytest.mark.parametrize("depth", [2_000, 20_000])
def test_identical_deep_terms_are_equal(depth):
    """Two equal (not identical) ground terms nested deeper than Python recurses are equal."""
    rb = RuleBase()
    a, b = nested(depth), nested(depth)
    assert a is not b
    assert rb.first("(equal ?a ?b)", {"?a": a, "?b": b}) is not None
    assert rb.first("(equal ?a ?b)", {"?a": a, "?b": nested(depth, 2)}) is None
    assert rb.first("(equal ?a ?b)", {"?a": a, "?b": nested(depth - 1)}) is None


@pytest.mark.parametrize("depth", [2_000, 20_000])
def test_setof_drops_deep_duplicates(depth):
    rb = RuleBase()
    a, b, c = nested(depth), nested(depth), nested(depth, 2)
    solution = rb.first("(setof ?x (member ?x (?a ?b ?c ?a)) ?l)", {"?a": a, "?b": b, "?c": c})
    assert len(solution["?l"]) == 2


def test_equal_keeps_python_number_equality():
    """``equal`` (unlike unification) takes 1 and 1.0 as equal, at any depth."""
    assert terms_equal(nested(3000, 1), nested(3000, 1.0))
    assert not terms_equal((1, 2), (1, 2, 3))
    assert not terms_equal(Symbol("a"), "a")


def test_an_opaque_atom_whose_equality_recurses_is_an_error_not_different():
    """A comparison that cannot finish raises TermDepthError, never a quiet "different"."""

    class Deep:
        def __eq__(self, other):
            return self == other  # recurses until Python's limit

        __hash__ = object.__hash__

    rb = RuleBase()
    with pytest.raises(TermDepthError):
        rb.first("(equal ?a ?b)", {"?a": Deep(), "?b": Deep()})
    with pytest.raises(TermDepthError):
        rb.first("(== ?a ?b)", {"?a": Deep(), "?b": Deep()})


def test_setof_of_many_distinct_terms_compares_few_pairs(monkeypatch):
    """Duplicates are found by hashing: n distinct terms cost far fewer than n**2 comparisons."""
    calls = []
    original = compare.terms_equal

    def counting(a, b):
        calls.append(1)
        return original(a, b)

    monkeypatch.setattr(compare, "terms_equal", counting)
    terms = [(Symbol("p"), i, (i, str(i))) for i in range(3000)]
    assert unique_terms(terms + terms) == terms
    assert len(calls) <= 3 * len(terms)


def test_unique_terms_keeps_order_and_opaque_atoms():
    class Thing:
        def __init__(self, v):
            self.v = v

        def __eq__(self, other):
            return isinstance(other, Thing) and other.v == self.v

        __hash__ = None

    items = [Thing(1), 1, 1.0, (Thing(1),), Thing(1), (Thing(2),), Symbol("a"), "a"]
    kept = unique_terms(items)
    assert kept == [items[0], 1, items[3], items[5], Symbol("a"), "a"]
