"""Built-in predicates, py-fun / py-pred and host predicates (CRAM's library test cases)."""

from __future__ import annotations

import pytest

from spatial_designators.errors import (
    CostmapError,
    HostCallError,
    InvalidInputError,
    UnknownNameError,
)
from spatial_designators.logic import (
    BuiltinArgumentError,
    RuleBase,
    Substitution,
    Symbol,
    UnknownFunctionError,
    Var,
    substitute,
    unify,
    walk,
)


@pytest.fixture
def rb() -> RuleBase:
    rb = RuleBase()
    rb.register("append", lambda a, b: a + b)
    rb.register("symbolp", lambda x: isinstance(x, str))
    rb.register("atom", lambda x: not isinstance(x, tuple))
    rb.register("typep", lambda x, t: {"integer": int, "symbol": str}[t] is type(x))
    return rb


def q(rb: RuleBase, goal: str, **bindings) -> list[dict]:
    sols = rb.query(goal, {f"?{k}": v for k, v in bindings.items()})
    return [{k: v for k, v in s.items() if not isinstance(v, Var)} for s in sols]


# --- py-fun / py-pred -----------------------------------------------------------------------


def test_py_fun_append(rb):
    """(py-fun append (a b) (c) ?x) gives (a b c), also when ?x is pre-bound to it."""
    assert q(rb, "(py-fun append (a b) (c) ?x)") == [{"?x": ("a", "b", "c")}]
    assert q(rb, "(py-fun append (a b) (c) ?x)", x=("a", "b", "c")) == [{"?x": ("a", "b", "c")}]
    assert q(rb, "(py-fun append (a b) (c) ?x)", x=("a",)) == []


def test_py_fun_plus(rb):
    """(py-fun + 1 2 ?x) gives 3; the default arithmetic callables are registered."""
    assert q(rb, "(py-fun + 1 2 ?x)") == [{"?x": 3}]
    assert q(rb, "(py-fun - 5 2 ?x)") == [{"?x": 3}]
    assert q(rb, "(py-fun * 2 2.5 ?x)") == [{"?x": 5.0}]
    assert q(rb, "(py-fun max (3 9 4) ?x)") == [{"?x": 9}]


def test_py_fun_arguments_are_substituted_and_converted(rb):
    """Arguments reach Python substituted, symbols as str; the result comes back as a term."""
    seen = []
    rb.register("spy", lambda *args: seen.append(args) or ["ok", 1])
    assert q(rb, "(and (== ?y (b ?z)) (== ?z 2) (py-fun spy a ?y ?r))") == [
        {"?y": ("b", 2), "?z": 2, "?r": ("ok", 1)}
    ]
    assert seen == [("a", ("b", 2))]


def test_py_fun_accepts_a_callable_object(rb):
    """A Python callable bound to the function argument is called directly."""
    assert q(rb, "(py-fun ?f -3 ?x)", f=abs) == [{"?f": abs, "?x": 3}]


def test_py_pred(rb):
    """(py-pred symbolp a) succeeds; (py-pred atom (a b)) fails."""
    assert q(rb, "(py-pred symbolp a)") == [{}]
    assert q(rb, "(py-pred atom (a b))") == []
    assert q(rb, "(py-pred atom a)") == [{}]


def test_unregistered_function(rb):
    """An unregistered py-fun name raises UnknownFunctionError with the closest names."""
    with pytest.raises(UnknownFunctionError, match="did you mean 'append'") as info:
        list(rb.query("(py-fun apend (a) (b) ?x)"))
    assert isinstance(info.value, UnknownNameError)


def test_host_exceptions_are_wrapped(rb):
    """A plain exception in a callable becomes HostCallError naming the function, from e."""
    rb.register("boom", lambda x: 1 / 0)
    with pytest.raises(HostCallError, match="boom") as info:
        list(rb.query("(py-fun boom 7 ?x)"))
    assert isinstance(info.value.__cause__, ZeroDivisionError)
    assert "7" in str(info.value)


def test_library_errors_pass_through(rb):
    """A SpatialDesignatorError raised by host code propagates unchanged."""

    def fail(x):
        raise CostmapError("no costmap")

    rb.register("fail-costmap", fail)
    with pytest.raises(CostmapError, match="no costmap"):
        list(rb.query("(py-pred fail-costmap 1)"))


def test_register_checks_its_arguments(rb):
    """Only callables with non-empty names can be registered."""
    with pytest.raises(InvalidInputError):
        rb.register("x", 3)
    with pytest.raises(InvalidInputError):
        rb.register("", abs)


# --- bound / ground -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "n"),
    [
        ("(bound ?x)", 0),
        ("(bound a)", 1),
        ("(ground ?x)", 0),
        ("(ground a)", 1),
        ("(and (== ?x (?y)) (bound ?x))", 1),
        ("(and (== ?x (?y)) (ground ?x))", 0),
        ("(and (== ?x ?y) (bound ?x))", 0),
        ("(and (== ?x ?y) (ground ?x))", 0),
        ("(and (== ?x 0) (bound ?x))", 1),
        ("(and (== ?x ()) (ground ?x))", 1),
    ],
)
def test_bound_and_ground(rb, goal, n):
    """CRAM's bound/ground cases: (?y) is bound but not ground; ?x = ?y is neither."""
    assert len(q(rb, goal)) == n


# --- findall / bagof / setof / forall -------------------------------------------------------


def test_findall(rb):
    """findall collects every solution in order, () when there is none."""
    assert q(rb, "(findall ?x (member ?x (1 2 3)) ?y)") == [{"?y": (1, 2, 3)}]
    assert q(rb, "(findall ?x (fail) ?y)") == [{"?y": ()}]


def test_findall_nested_template(rb):
    """A nested template with an inner findall: first element is ((1 2 3) (1 11))."""
    [sol] = q(
        rb,
        "(findall (?x (?y ?z))"
        " (and (findall ?a (member ?a (1 2 3)) ?x) (member ?y (1 2 3)) (py-fun + ?y 10 ?z))"
        " ?l)",
    )
    assert sol["?l"][0] == ((1, 2, 3), (1, 11))
    assert [e[1] for e in sol["?l"]] == [(1, 11), (2, 12), (3, 13)]


def test_findall_result_must_unify(rb):
    """The collected list is unified with the third argument."""
    assert q(rb, "(findall ?x (member ?x (1 2)) (1 2))") == [{}]
    assert q(rb, "(findall ?x (member ?x (1 2)) (2 1))") == []


def test_bagof_and_setof(rb):
    """bagof fails when empty; setof drops duplicates and keeps the first-seen order."""
    assert q(rb, "(bagof ?x (member ?x (b a b)) ?l)") == [{"?l": ("b", "a", "b")}]
    assert q(rb, "(bagof ?x (fail) ?l)") == []
    assert q(rb, "(setof ?x (member ?x (b a b c a)) ?l)") == [{"?l": ("b", "a", "c")}]
    assert q(rb, "(setof ?x (fail) ?l)") == []


def test_findall_inside_backtracking(rb):
    """A findall under an outer choice point is recomputed per outer solution."""
    assert q(rb, "(and (member ?n (1 2)) (findall ?x (member ?x (?n ?n)) ?l))") == [
        {"?n": 1, "?l": (1, 1)},
        {"?n": 2, "?l": (2, 2)},
    ]


@pytest.mark.parametrize(
    ("goal", "n"),
    [
        ("(forall (member ?x (1 2 3)) (> ?x 0))", 1),
        ("(forall (fail) (fail))", 1),
        ("(forall (member ?x (1 2 3 4)) (member ?x (1 2 3)))", 0),
    ],
)
def test_forall(rb, goal, n):
    """CRAM's forall cases: all positive, empty condition, and one failing element."""
    assert len(q(rb, goal)) == n


def test_forall_keeps_outer_bindings(rb):
    """(forall (or (== ?x 42) (== ?x 23)) (py-pred typep ?x ?t)) with t = integer keeps t."""
    assert q(rb, "(forall (or (== ?x 42) (== ?x 23)) (py-pred typep ?x ?t))", t="integer") == [
        {"?t": "integer"}
    ]
    assert q(rb, "(forall (or (== ?x 42) (== ?x 23)) (py-pred typep ?x ?t))", t="symbol") == []


# --- comparison, unification, lists ---------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "n"),
    [
        ("(== a a)", 1),
        ("(== a b)", 0),
        ("(== (?x b) (a ?y))", 1),
        ("(\\= a b)", 1),
        ("(\\= a ?x)", 0),
        ("(< 1 2)", 1),
        ("(< 2 1)", 0),
        ("(> 2 1.5)", 1),
        ("(<= 2 2)", 1),
        ("(>= 1 2)", 0),
        ("(equal 1 1.0)", 1),
        ("(equal (a 1) (a 1))", 1),
        ("(equal a b)", 0),
        ("(equal ?x 3)", 1),
    ],
)
def test_comparisons(rb, goal, n):
    """== unifies, \\= is its negation, < > <= >= compare numbers, equal uses == when ground."""
    assert len(q(rb, goal)) == n


@pytest.mark.parametrize("goal", ["(< a 1)", "(< ?x 1)", '(>= "1" 0)', "(> (1) 0)"])
def test_comparisons_need_numbers(rb, goal):
    """Comparing non-numbers or unbound variables raises BuiltinArgumentError."""
    with pytest.raises(BuiltinArgumentError, match="numbers"):
        list(rb.query(goal))


def test_member(rb):
    """member enumerates a list in order; nothing for (); an unbound list is an error."""
    assert q(rb, "(member ?x (a b c))") == [{"?x": "a"}, {"?x": "b"}, {"?x": "c"}]
    assert q(rb, "(member ?x ())") == []
    assert q(rb, "(member (?k 2) ((a 1) (b 2) (c 2)))") == [{"?k": "b"}, {"?k": "c"}]
    assert q(rb, "(member a b)") == []
    with pytest.raises(BuiltinArgumentError):
        list(rb.query("(member a ?l)"))


def test_length(rb):
    """length measures a list, or makes one of fresh variables for a bound length."""
    assert q(rb, "(length (a b c) ?n)") == [{"?n": 3}]
    assert q(rb, "(length () 0)") == [{}]
    [sol] = q(rb, "(length ?l 2)")
    assert len(sol["?l"]) == 2 and all(isinstance(v, Var) for v in sol["?l"])
    with pytest.raises(BuiltinArgumentError):
        list(rb.query("(length ?l ?n)"))


def test_append(rb):
    """append concatenates bound lists and splits a bound third list every way."""
    assert q(rb, "(append (1 2) (3) ?l)") == [{"?l": (1, 2, 3)}]
    assert q(rb, "(append ?a ?b (1 2))") == [
        {"?a": (), "?b": (1, 2)},
        {"?a": (1,), "?b": (2,)},
        {"?a": (1, 2), "?b": ()},
    ]
    assert q(rb, "(append (?h) ?t (1 2 3))") == [{"?h": 1, "?t": (2, 3)}]
    assert q(rb, "(append ?f (3) (1 2 3))") == [{"?f": (1, 2)}]
    assert q(rb, "(append (9) ?t (1 2))") == []
    with pytest.raises(BuiltinArgumentError):
        list(rb.query("(append ?a (1) ?c)"))


# --- host predicates ------------------------------------------------------------------------


def test_define_nondeterministic_handler(rb):
    """A generator handler yields solutions lazily; None items are skipped."""

    def pairs(rb, args, subst):
        for k, v in [("a", 1), ("b", 2), ("c", 3)]:
            yield unify(args[0], (Symbol(k), v), subst)

    rb.define("pair", pairs, arity=1)
    assert q(rb, "(pair (?k ?v))") == [
        {"?k": "a", "?v": 1},
        {"?k": "b", "?v": 2},
        {"?k": "c", "?v": 3},
    ]
    assert q(rb, "(pair (b ?v))") == [{"?v": 2}]


def test_define_deterministic_handler(rb):
    """A deterministic handler returns one substitution or None."""

    def double(rb, args, subst):
        return unify(args[1], 2 * walk(args[0], subst), subst)

    rb.define("double", double, arity=2, deterministic=True)
    assert q(rb, "(and (double 4 ?y) (double ?y ?z))") == [{"?y": 8, "?z": 16}]
    assert q(rb, "(double 4 9)") == []
    with pytest.raises(UnknownNameError, match="double/3"):
        list(rb.query("(double 1 2 3)"))


def test_handler_can_call_solve(rb):
    """Handlers get the rule base and may run sub-goals with solve and fresh variables."""
    rb.add("(weight plate 2) (weight cup 1)")

    def heavy(rb, args, subst):
        w = rb.fresh_var("?w")
        for s in rb.solve((Symbol("weight"), args[0], w), subst):
            if substitute(w, s) > 1:
                yield s

    rb.define("heavy", heavy, arity=1)
    assert q(rb, "(heavy ?o)") == [{"?o": "plate"}]


def test_handler_errors(rb):
    """A handler that raises is wrapped; one that returns None is reported."""

    def broken(rb, args, subst):
        raise KeyError("oops")

    rb.define("broken", broken)
    with pytest.raises(HostCallError, match="broken"):
        list(rb.query("(broken)"))
    rb.define("none", lambda rb, args, subst: None)
    with pytest.raises(HostCallError, match="None"):
        list(rb.query("(none)"))
    with pytest.raises(InvalidInputError):
        rb.define("x", 42)


def test_handler_sees_arguments_and_substitution(rb):
    """Handlers receive the goal's arguments as written plus the substitution."""
    seen = []

    def spy(rb, args, subst):
        seen.append((args, subst))
        yield subst

    rb.define("spy", spy)
    list(rb.query("(and (== ?x 1) (spy ?x b))"))
    [(args, subst)] = seen
    assert args[0] == Var("?x") and walk(args[0], subst) == 1
    assert isinstance(subst, Substitution)


def test_setof_with_unhashable_opaque_objects(rb):
    """setof compares with ==; objects whose == is element-wise (arrays) are kept apart."""
    import numpy as np

    a, b = np.zeros(2), np.zeros(2)
    [sol] = q(rb, "(setof ?x (member ?x ?l) ?s)", l=[a, b, a])
    assert len(sol["?s"]) == 2 and sol["?s"][0] is a and sol["?s"][1] is b
