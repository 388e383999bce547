"""The cram-designators tests (cram-reference 13.3) and the chain semantics of 10.3."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from spatial_designators import DesignatorResolutionError, Pose
from spatial_designators.designators import (
    LocationDesignator,
    ObjectDesignator,
    Resolver,
    Verdict,
)
from spatial_designators.errors import (
    DesignatorError,
    InvalidInputError,
    SExpressionSyntaxError,
    UnknownNameError,
)


def g1(d):
    return ["foo"]


def g2(d):
    return ["bar"]


def g3(d):
    return ["foo"] * 51


def v1(d, s):
    return Verdict.ACCEPT if s in ("foo", "bar") else None


def v2(d, s):
    return Verdict.ACCEPT if s == "foo" else None


def v3(d, s):
    return Verdict.ACCEPT if s == "bar" else None


@pytest.fixture
def resolver() -> Resolver:
    return Resolver()


def test_register_location_generator(resolver):
    """Generators are snapshotted at the first reference of a designator."""
    d = resolver.location()
    with pytest.raises(DesignatorResolutionError):
        d.reference()
    resolver.register_generator("g1", g1, priority=1)
    d = resolver.location()
    assert d.reference() == "foo"
    assert d.next_solution() is None
    resolver.register_generator("g2", g2, priority=2)
    assert d.reference() == "foo"
    assert d.next_solution() is None
    fresh = resolver.location()
    assert fresh.reference() == "foo"
    nxt = fresh.next_solution()
    assert nxt is not None and nxt.reference() == "bar"
    assert nxt.next_solution() is None


def test_register_location_validation_function(resolver):
    resolver.register_generator("g1", g1, priority=1)
    resolver.register_generator("g2", g2, priority=2)
    resolver.register_validator("v2", v2, priority=2)
    d = resolver.location()
    assert d.reference() == "foo"
    assert d.next_solution() is None
    resolver.register_validator("v1", v1, priority=1)
    d2 = resolver.location()
    assert d2.reference() == "foo"
    assert d2.next_solution() is None
    resolver.remove("v2")
    d3 = resolver.location()
    assert d3.reference() == "foo"
    assert d3.next_solution().reference() == "bar"
    assert d3.next_solution().next_solution() is None
    assert d.reference() == "foo" and d.next_solution() is None
    resolver.remove("v1")
    resolver.register_validator("v2", v2, priority=2)
    resolver.register_validator("v3", v3, priority=3)
    with pytest.raises(DesignatorResolutionError) as info:
        resolver.location().reference()
    assert info.value.candidates == 2
    assert info.value.rejections == {"v3": 1, "v2": 1}


def test_location_generator_max_retries(resolver):
    resolver.register_generator("g3", g3, priority=3)
    resolver.register_validator("v3", v3, priority=3)
    with pytest.raises(DesignatorResolutionError) as info:
        resolver.location().reference()
    assert info.value.rejections == {"v3": 51}


def test_consecutive_rejection_limit_is_exact():
    """With limit N, N rejections in a row are tolerated and the (N+1)-th ends the stream."""

    def endless(d):
        i = 0
        while True:
            yield i
            i += 1

    for limit, good in ((5, 5), (5, 6)):
        r = Resolver(max_consecutive_rejections=limit)
        r.register_generator("n", endless, priority=1)
        r.register_validator("only", lambda d, s, g=good: s == g, priority=1)
        d = r.location()
        if good <= limit:
            assert d.reference() == good
        else:
            with pytest.raises(DesignatorResolutionError) as info:
                d.reference()
            assert info.value.candidates == limit + 1
            assert "consecutive" in str(info.value)


def test_default_limit_is_200_and_message_has_counts():
    r = Resolver()
    assert r.max_consecutive_rejections == 200
    r.register_generator("ints", lambda d: iter(range(10**9)), priority=1)
    r.register_validator("never", lambda d, s: Verdict.REJECT, priority=1)
    with pytest.raises(DesignatorResolutionError) as info:
        r.location().reference()
    assert info.value.candidates == 201
    assert "201 candidate(s)" in str(info.value)
    assert "never: 201" in str(info.value)


def test_synchronized_reference():
    """Two threads referencing one designator get the same solution."""
    rng = np.random.default_rng(1)
    r = Resolver()

    def slow(d):
        time.sleep(0.2)
        yield float(rng.random())

    r.register_generator("slow", slow, priority=1)
    d = r.location()
    results = []
    t1 = threading.Thread(target=lambda: results.append(d.reference()))
    t2 = threading.Thread(target=lambda: results.append(d.reference()))
    t1.start()
    time.sleep(0.1)
    t2.start()
    t1.join()
    t2.join()
    assert len(results) == 2 and results[0] == results[1]


def test_default_location_generators(resolver):
    d = resolver.location("((pose (1 2 3)))")
    assert d.reference() == Pose((1, 2, 3))
    that_location = resolver.location([("pose", (1, 2, 3))])
    obj = ObjectDesignator([("at", that_location)], resolver=resolver)
    of = resolver.location([("of", obj)])
    assert of.reference().position == (1.0, 2.0, 3.0)


def test_pose_with_orientation(resolver):
    d = resolver.location("((pose ((1 2 3) (0 0 1 0))))")
    assert d.reference().orientation == (0.0, 0.0, 1.0, 0.0)


def test_bad_pose_is_typed_error(resolver):
    with pytest.raises(InvalidInputError, match="not a pose"):
        resolver.location("((pose (1 2)))").reference()


def test_chain_semantics(resolver):
    resolver.register_generator("abc", lambda d: ["a", "b", "c"], priority=1)
    d = resolver.location()
    assert not d.is_resolved and d.timestamp is None
    assert d.reference() == "a"
    assert d.timestamp is not None and d.effective
    d2 = d.next_solution()
    assert d.next_solution() is d2  # the same successor twice
    d3 = d2.next_solution()
    assert d3.reference() == "c"
    assert d3.next_solution() is None
    assert d2.parent is d and d.successor is d2
    assert d3.first() is d and d.current() is d3
    assert d.equal(d3) and d3.equal(d)
    assert not d.equal(resolver.location())
    assert list(resolver.location().solutions()) == ["a", "b", "c"]
    with pytest.raises(DesignatorError):
        from spatial_designators.designators import equate

        equate(d, d3)


def test_equate_splices_chains():
    from spatial_designators.designators import equate

    a, b, c = LocationDesignator(), LocationDesignator(), LocationDesignator()
    equate(b, c)
    equate(a, b)
    assert a.current() is c and c.first() is a


def test_maybe_reject_combination(resolver):
    resolver.register_generator("abc", lambda d: ["a", "b"], priority=1)
    resolver.register_validator("maybe", lambda d, s: Verdict.MAYBE_REJECT, priority=1)
    resolver.register_validator(
        "rescue", lambda d, s: Verdict.ACCEPT if s == "b" else Verdict.UNKNOWN, priority=2
    )
    assert resolver.location().reference() == "b"
    resolver.disable("rescue")
    with pytest.raises(DesignatorResolutionError) as info:
        resolver.location().reference()
    assert info.value.rejections == {"maybe": 2}
    resolver.enable("rescue")
    assert resolver.validators()[:2] == ["maybe", "rescue"]


def test_unknown_verdicts_accept(resolver):
    resolver.register_generator("x", lambda d: ["x"], priority=1)
    resolver.register_validator("dunno", lambda d, s: Verdict.UNKNOWN, priority=1)
    assert resolver.location().reference() == "x"


def test_generator_bug_is_designator_error(resolver):
    def broken(d):
        raise ZeroDivisionError("oops")

    resolver.register_generator("broken", broken, priority=1)
    with pytest.raises(DesignatorError, match="generator 'broken' failed"):
        resolver.location().reference()


def test_descriptions_from_text_and_pairs():
    a = LocationDesignator("((left-of plate-1) (for fork-1))")
    b = LocationDesignator([("left-of", "plate-1"), ("for", "fork-1")])
    assert a.properties == b.properties == (("left-of", "plate-1"), ("for", "fork-1"))
    assert a.description_text() == "((left-of plate-1) (for fork-1))"
    assert a.get("for") == "fork-1" and a.get("near") is None
    with pytest.raises(SExpressionSyntaxError):
        LocationDesignator("((left-of plate-1)")
    with pytest.raises(InvalidInputError):
        LocationDesignator("(left-of plate-1)")
    with pytest.raises(InvalidInputError):
        LocationDesignator([("pose", (float("nan"), 0, 0))])


def test_with_properties_appends_to_a_new_designator(resolver):
    """The original keeps its properties; the new one has the same kind and resolver."""
    d = resolver.location("((pose (1 2 3)) (name here))")
    e = d.with_properties(("reachable-by", "pr2"), ("side", "left"))
    assert type(e) is LocationDesignator and e.resolver is resolver and e is not d
    assert d.description_text() == "((pose (1 2 3)) (name here))"
    assert e.description_text() == "((pose (1 2 3)) (name here) (reachable-by pr2) (side left))"
    assert e.properties[:2] == d.properties
    assert not e.is_resolved and not e.equal(d)
    assert d.with_properties().properties == d.properties
    o = ObjectDesignator("((type cup))").with_properties(("color", "red"))
    assert type(o) is ObjectDesignator and o.get("color") == "red"


def test_with_properties_checks_the_pairs(resolver):
    d = resolver.location("((pose (1 2 3)))")
    with pytest.raises(InvalidInputError):
        d.with_properties(("reachable-by",))
    with pytest.raises(InvalidInputError):
        d.with_properties(("side", float("nan")))


def test_unknown_key_suggests(resolver):
    with pytest.raises(UnknownNameError, match="did you mean 'pose'"):
        resolver.location("((poze (1 2 3)))").reference()


def test_unknown_name_in_registry(resolver):
    with pytest.raises(UnknownNameError):
        resolver.disable("nope")
    with pytest.raises(DesignatorError, match="no resolver"):
        LocationDesignator().reference()
