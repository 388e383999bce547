"""Issue 11, designators: empty descriptions, single-valued keys, size and nesting limits.

Bounded work is asserted by counts (properties read, unifications), never by wall time.
"""

from __future__ import annotations

import itertools

import pytest

from spatial_designators.designators import (
    MAX_NESTING,
    MAX_PROPERTIES,
    ConflictingValuesError,
    DescriptionLimitError,
    EmptyDescriptionError,
    Resolver,
)
from spatial_designators.designators import rules as designator_rules
from spatial_designators.errors import (
    DesignatorResolutionError,
    InvalidInputError,
    SExpressionSyntaxError,
)


def accepting(*keys: str) -> Resolver:
    """A resolver knowing ``keys`` whose one generator yields ``"ok"``."""
    resolver = Resolver()
    resolver.register_keys("location", keys)
    resolver.register_generator("one", lambda d: ["ok"], priority=50)
    return resolver


# --- empty descriptions -------------------------------------------------------------------


@pytest.mark.parametrize("empty", ["", "  ", "()", " ( ) ; nothing", [], ()])
def test_an_empty_spatial_description_is_bad_input(empty):
    """With ``refuse_empty`` (a spatial reasoner's resolver) "" and () are InvalidInputError."""
    resolver = Resolver(refuse_empty=True)
    resolver.register_generator("one", lambda d: ["ok"], priority=50)
    designator = resolver.location(empty)
    with pytest.raises(EmptyDescriptionError, match="empty location designator") as e:
        designator.reference()
    assert isinstance(e.value, InvalidInputError)
    assert not isinstance(e.value, DesignatorResolutionError)  # exit 2, not exit 3
    assert "pose" in e.value.known and "pose" in str(e.value)  # the message lists the keys
    with pytest.raises(EmptyDescriptionError):
        resolver.check_keys(designator)  # what SpatialReasoner.costmap calls


def test_an_empty_designator_with_generators_of_ones_own_still_works():
    """The README's first designator: an empty description and a custom generator."""
    resolver = Resolver()
    assert resolver.refuse_empty is False
    resolver.register_generator("grid", lambda d: ((x, 0.0) for x in range(10)), priority=20)
    resolver.register_validator("even", lambda d, s: s[0] % 2 == 0, priority=5)
    d = resolver.location()
    assert (d.reference(), d.next_solution().reference()) == ((0, 0.0), (2, 0.0))


def test_refuse_empty_is_a_checked_switch():
    resolver = Resolver()
    resolver.refuse_empty = True
    with pytest.raises(EmptyDescriptionError):
        resolver.location("()").reference()
    with pytest.raises(InvalidInputError, match="refuse_empty"):
        Resolver(refuse_empty="yes")


# --- single-valued keys -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("description", "key"),
    [
        ("((near plate-1) (for fork-1) (for plate-2))", "for"),
        ("((on table) (on counter))", "on"),
        ("((sampler random) (sampler priority))", "sampler"),
        ("((pose (1 2 0)) (pose (3 4 0)))", "pose"),
        ([("near", "plate-1"), ("viewpoint", (0, 0)), ("viewpoint", (1, 1))], "viewpoint"),
    ],
)
def test_a_single_valued_key_with_two_values_is_refused(description, key):
    """Never the first value only: the designator is refused, naming the key and values."""
    resolver = accepting("near", "for", "on", "viewpoint")
    with pytest.raises(ConflictingValuesError, match=f"the key '{key}' 2 different values") as e:
        resolver.location(description).reference()
    assert e.value.key == key and len(e.value.values) == 2
    assert isinstance(e.value, InvalidInputError)


def test_repeating_one_value_is_one_value():
    resolver = accepting("near", "for", "viewpoint")
    d = resolver.location(
        "((near plate-1) (for fork-1) (for fork-1) (viewpoint (0 0)) (viewpoint (0 0)))"
    )
    assert d.reference() == "ok"
    assert d.get_all("for") == ["fork-1", "fork-1"]


def test_multi_valued_keys_keep_every_value():
    """``near``, ``far-from``, the directions and ``to`` may repeat with different values."""
    resolver = accepting("near", "far-from", "left-of", "to")
    d = resolver.location(
        "((near a) (near b) (far-from c) (far-from d) (left-of a) (left-of b) (to see) (to reach))"
    )
    assert d.reference() == "ok"
    for key in ("near", "far-from", "left-of", "to"):
        assert key not in resolver.single_valued_keys()


def test_the_table_lists_the_keys_the_library_reads():
    single = Resolver().single_valued_keys("location")
    for key in ("for", "on", "context", "object-count", "sampler", "viewpoint", "type", "pose"):
        assert key in single
    for key in ("of", "obj", "arm", "reachable-by", "name"):
        assert key in single
    assert "at" in Resolver().single_valued_keys("object")


def test_rule_modules_declare_more_single_valued_keys():
    resolver = accepting()
    resolver.register_keys("location", ["colour"], single_valued=True)
    assert "colour" in resolver.single_valued_keys()
    assert resolver.location("((colour red) (colour red))").reference() == "ok"
    with pytest.raises(ConflictingValuesError, match="'colour'"):
        resolver.location("((colour red) (colour blue))").reference()


def test_a_nested_object_designator_is_checked_too():
    """``(of OBJ)`` grounds through the object's ``(at ...)``: two of them are refused."""
    resolver = Resolver()
    obj = resolver.object("((at (1 2 0)) (at (3 4 0)))")
    with pytest.raises(ConflictingValuesError, match="'at'"):
        resolver.location([("of", obj)]).reference()


# --- the size of a description ------------------------------------------------------------


def test_at_most_max_properties():
    """1,000 ``(near plate-1)`` took 13 s; past 256 properties a description is refused."""
    assert MAX_PROPERTIES == 256
    resolver = accepting("near")
    assert resolver.location([("near", "plate-1")] * MAX_PROPERTIES).reference() == "ok"
    for n in (MAX_PROPERTIES + 1, 1000, 2000):
        with pytest.raises(DescriptionLimitError, match="at most 256 properties") as e:
            resolver.location("(" + "(near plate-1) " * n + ")")
        assert e.value.limit == MAX_PROPERTIES and e.value.limit_name == "properties"


def test_an_endless_python_description_is_refused_without_reading_it_all():
    counted = itertools.count()
    endless = (("near", f"plate-{next(counted)}") for _ in itertools.repeat(None))
    with pytest.raises(DescriptionLimitError):
        Resolver().location(endless)
    assert next(counted) == MAX_PROPERTIES + 1


def test_desig_prop_reads_only_the_named_key(monkeypatch):
    """``(desig-prop ?d (on ?s))`` unifies with the ``on`` properties only (was: all of them)."""
    resolver = Resolver()
    d = resolver.location([("near", f"plate-{i}") for i in range(200)] + [("on", "table")])
    calls = []
    original = designator_rules.unify

    def counting(a, b, s):
        calls.append(b)
        return original(a, b, s)

    monkeypatch.setattr(designator_rules, "unify", counting)
    rb = resolver.rule_base
    assert rb.first("(desig-prop ?d (on ?s))", {"?d": d}) == {"?d": d, "?s": "table"}
    assert len(calls) == 1
    calls.clear()
    assert len(list(rb.query("(desig-prop ?d (?k ?v))", {"?d": d}))) == 201
    assert len(calls) == 201
    calls.clear()
    assert rb.first("(desig-prop ?d (far-from ?s))", {"?d": d}) is None
    assert calls == []


# --- nesting ------------------------------------------------------------------------------


def nested_value(levels: int) -> object:
    """A value of ``levels`` nested lists: ``[[...[1]...]]``."""
    value: object = 1
    for _ in range(levels):
        value = [value]
    return value


def test_python_nesting_is_refused_like_text_nesting():
    """The Python path refuses at the reader's 500 levels, with a typed error, not RecursionError.

    The description's own list is level 1, a property level 2, so a value may nest 498 lists.
    """
    assert MAX_NESTING == 500
    resolver = accepting("near")
    ok, deep = MAX_NESTING - 2, MAX_NESTING - 1
    text_ok = "((near " + "(" * ok + "1" + ")" * ok + "))"
    text_deep = "((near " + "(" * deep + "1" + ")" * deep + "))"
    assert resolver.location(text_ok).reference() == "ok"
    assert resolver.location([("near", nested_value(ok))]).reference() == "ok"
    with pytest.raises(SExpressionSyntaxError, match="deeper than 500"):
        resolver.location(text_deep)
    for levels in (deep, 5_000, 100_000):
        with pytest.raises(DescriptionLimitError, match="deeper than 500") as e:
            resolver.location([("near", nested_value(levels))])
        assert isinstance(e.value, InvalidInputError)
        assert e.value.limit_name == "nesting levels"


def test_a_deep_value_prints():
    """The description of a 498-deep value prints (printing is iterative)."""
    d = accepting("near").location([("near", nested_value(MAX_NESTING - 2))])
    assert d.description_text().count("(") == MAX_NESTING
