"""The solver: CRAM's and/or/not/cut cases, clauses and modules, laziness, depth, errors."""

from __future__ import annotations

import pytest

from spatial_designators.errors import (
    InvalidInputError,
    LogicError,
    UnknownNameError,
    UnknownPredicateError,
)
from spatial_designators.logic import (
    InvalidClauseError,
    RuleBase,
    SolveDepthError,
    Substitution,
    Var,
    read,
    substitute,
    to_python,
    unify,
    walk,
)


@pytest.fixture
def rb() -> RuleBase:
    return RuleBase()


def bound(solutions):
    """Drop unbound variables from each solution (CRAM lists only bound variables)."""
    return [{k: v for k, v in sol.items() if not isinstance(v, Var)} for sol in solutions]


def q(rb: RuleBase, goal: str, **bindings) -> list[dict]:
    return bound(rb.query(goal, {f"?{k}": v for k, v in bindings.items()}))


def test_contract_example(rb):
    """The documented example of the package."""
    rb.add("(<- (p ?x) (member ?x (1 2)))")
    assert list(rb.query("(p ?x)")) == [{"?x": 1}, {"?x": 2}]


# --- CRAM and / or / not --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "expected"),
    [
        ("(and (== ?x a) (== ?x a) (== ?x ?y))", [{"?x": "a", "?y": "a"}]),
        ("(and (and) (and))", [{}]),
        ("(and (fail))", []),
        ("(and)", [{}]),
        ("(or)", []),
        ("(or (== a a) (== b a) (== a b))", [{}]),
        ("(or (fail) (and))", [{}]),
        ("(or (== ?x a) (== ?x b))", [{"?x": "a"}, {"?x": "b"}]),
        ("(not (fail))", [{}]),
        ("(not (and))", []),
        ("(true)", [{}]),
        ("true", [{}]),
        ("(fail)", []),
    ],
)
def test_and_or_not(rb, goal, expected):
    """CRAM's and/or/not cases, solutions in order."""
    assert q(rb, goal) == expected


# --- CRAM cut cases -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "expected"),
    [
        ("(and (member ?x (1 2 3)) (cut))", [{"?x": 1}]),
        ("(or (== ?x 1) (cut))", [{"?x": 1}, {}]),
        ("(and (== ?x 1) (or (== ?x 1) (== ?x 2) (cut) (== ?y 1)))", [{"?x": 1}, {"?x": 1}]),
        ("(and (member ?x (1 2 3)) (-> (== ?x 2) (cut) (true)))", [{"?x": 1}, {"?x": 2}]),
        (
            "(or (and (member ?x (1 2 3)) (-> (== ?x 2) (cut) (true))) (== ?z 1))",
            [{"?x": 1}, {"?x": 2}],
        ),
        (
            "(or (member ?x (1 2 3)) (and (member ?y (1 2 3)) (cut)) (member ?x (1 2 3)))",
            [{"?x": 1}, {"?x": 2}, {"?x": 3}, {"?y": 1}],
        ),
    ],
)
def test_cram_cut_cases(rb, goal, expected):
    """The six cut cases of CRAM's tests, with their exact solutions."""
    assert q(rb, goal) == expected


def test_cut_commits_to_the_clause(rb):
    """A cut in a clause drops the predicate's later clauses but not the caller's choices."""
    rb.add("""
        (<- (first-big ?x) (member ?x (1 5 7 9)) (> ?x 4) (cut))
        (<- (first-big 100))
        (<- (classify ?x small) (< ?x 5) (cut))
        (<- (classify ?x big))
    """)
    assert q(rb, "(first-big ?x)") == [{"?x": 5}]
    assert q(rb, "(and (member ?n (1 7)) (classify ?n ?c))") == [
        {"?n": 1, "?c": "small"},
        {"?n": 7, "?c": "big"},
    ]


def test_cut_in_condition_is_local(rb):
    """A cut inside the condition of -> / not / once / call does not cut the outer goal."""
    assert q(rb, "(and (member ?x (1 2)) (-> (cut) (true) (fail)))") == [{"?x": 1}, {"?x": 2}]
    assert q(rb, "(and (member ?x (1 2)) (not (and (cut) (fail))))") == [{"?x": 1}, {"?x": 2}]
    assert q(rb, "(and (member ?x (1 2)) (once (cut)))") == [{"?x": 1}, {"?x": 2}]
    assert q(rb, "(and (member ?x (1 2)) (call cut))") == [{"?x": 1}, {"?x": 2}]
    assert q(rb, "(and (member ?x (1 2)) (-> (and (cut) (fail)) (true) (true)))") == [
        {"?x": 1},
        {"?x": 2},
    ]


def test_if_then_else(rb):
    """-> takes the first solution of the condition only; a missing else fails."""
    assert q(rb, "(-> (member ?x (1 2)) (== ?y a) (== ?y b))") == [{"?x": 1, "?y": "a"}]
    assert q(rb, "(-> (fail) (== ?y a) (== ?y b))") == [{"?y": "b"}]
    assert q(rb, "(-> (fail) (== ?y a))") == []
    assert q(rb, "(-> (member ?x (1 2)) (member ?y (a b)))") == [
        {"?x": 1, "?y": "a"},
        {"?x": 1, "?y": "b"},
    ]


def test_soft_cut(rb):
    """*-> keeps every solution of the condition and drops the else branch when one exists."""
    assert q(rb, "(*-> (member ?x (1 2)) (== ?y a) (== ?y b))") == [
        {"?x": 1, "?y": "a"},
        {"?x": 2, "?y": "a"},
    ]
    assert q(rb, "(*-> (fail) (== ?y a) (== ?y b))") == [{"?y": "b"}]
    assert q(rb, "(*-> (member ?x (1 2)) (true))") == [{"?x": 1}, {"?x": 2}]


def test_once_and_call(rb):
    """once keeps the first solution; call appends extra arguments to its goal."""
    assert q(rb, "(once (member ?x (1 2)))") == [{"?x": 1}]
    assert q(rb, "(call member ?x (a b))") == [{"?x": "a"}, {"?x": "b"}]
    assert q(rb, "(call (member ?x) (a b))") == [{"?x": "a"}, {"?x": "b"}]
    assert q(rb, "(and (== ?g (== ?x 3)) (call ?g))") == [{"?g": ("==", 3, 3), "?x": 3}]
    assert q(rb, "(and (== ?g (member ?x (4))) ?g)") == [{"?g": ("member", 4, (4,)), "?x": 4}]


# --- clauses and modules --------------------------------------------------------------------


def test_facts_and_rules_with_prebound_list(rb):
    """CRAM fact-1: a rule over a bound list gives a = 1, a = 2."""
    rb.add("(<- (fact-1 ?a ?b) (member ?a ?b))")
    assert q(rb, "(fact-1 ?a ?b)", b=(1, 2)) == [{"?a": 1, "?b": (1, 2)}, {"?a": 2, "?b": (1, 2)}]


def test_modules_extend_one_predicate_in_order(rb):
    """Two modules adding clauses to one predicate give solutions 1 then 2."""
    rb.add("(extendable 1)", module="group-a")
    rb.add("(extendable 2)", module="group-b")
    assert q(rb, "(extendable ?x)") == [{"?x": 1}, {"?x": 2}]
    assert rb.modules() == ["group-a", "group-b"]


def test_remove_module(rb):
    """remove_module drops that module's clauses and only those."""
    rb.add("(color plate white) (color cup red)", module="kitchen")
    rb.add("(color mug blue)", module="extra")
    assert rb.remove_module("kitchen") == 2
    assert q(rb, "(color ?o ?c)") == [{"?o": "mug", "?c": "blue"}]
    assert rb.remove_module("unknown") == 0
    assert rb.remove_module("extra") == 1
    with pytest.raises(UnknownPredicateError):
        list(rb.query("(color ?o ?c)"))


def test_several_clauses_in_one_text_and_clause_listing(rb):
    """add reads every clause of the text and returns how many; clauses() lists them."""
    assert rb.add("(a 1) ; comment\n (a 2) (<- (b ?x) (a ?x))") == 3
    assert rb.clauses("a", 1) == [read("(a 1)"), read("(a 2)")]
    assert "a/1" in rb.predicates() and "member" in rb.predicates()


def test_same_name_different_arity_are_different_predicates(rb):
    """Predicates are keyed by name and arity."""
    rb.add("(p 1) (p 1 2)")
    assert q(rb, "(p ?x)") == [{"?x": 1}]
    assert q(rb, "(p ?x ?y)") == [{"?x": 1, "?y": 2}]


def test_variable_renaming(rb):
    """Clause variables are renamed apart per use: no clash with the query or other uses."""
    rb.add("""
        (<- (same ?x ?y) (== ?x ?y))
        (parent ann bob) (parent bob cid) (parent cid dan)
        (<- (anc ?x ?y) (parent ?x ?y))
        (<- (anc ?x ?y) (parent ?x ?z) (anc ?z ?y))
        (<- (pair ?x ?y) (== ?x 1) (== ?y 2))
    """)
    assert q(rb, "(and (same a ?x) (same b ?y))") == [{"?x": "a", "?y": "b"}]
    assert q(rb, "(and (same ?y ?x) (== ?x 3))") == [{"?y": 3, "?x": 3}]
    assert [s["?y"] for s in q(rb, "(anc ann ?y)")] == ["bob", "cid", "dan"]
    assert q(rb, "(and (pair ?a ?b) (pair ?c ?d))") == [{"?a": 1, "?b": 2, "?c": 1, "?d": 2}]
    assert q(rb, "(and (pair ?a ?b) (pair ?b ?a))") == []


def test_head_structures_and_anonymous_arguments(rb):
    """Heads with lists unify structurally; `?_` in a call does not leak into the body."""
    rb.add("""
        (<- (first-of (?h ?t) ?h))
        (<- (twice ?x ?y) (== ?x 1) (== ?y ?x))
    """)
    assert q(rb, "(first-of (a b) ?x)") == [{"?x": "a"}]
    [sol] = q(rb, "(first-of ?l z)")
    assert sol["?l"][0] == "z" and isinstance(sol["?l"][1], Var)
    assert q(rb, "(twice ?_ ?y)") == [{"?y": 1}]


def test_first_argument_indexing_keeps_kinds_apart(rb):
    """Indexing on the first argument never loses a clause: 1, 1.0 and a stay distinct."""
    rb.add('(k 1 int) (k 1.0 float) (k a sym) (k "a" str) (<- (k ?x any)) (k (1) list)')
    assert q(rb, "(k 1 ?w)") == [{"?w": "int"}, {"?w": "any"}]
    assert q(rb, "(k 1.0 ?w)") == [{"?w": "float"}, {"?w": "any"}]
    assert q(rb, '(k "a" ?w)') == [{"?w": "str"}, {"?w": "any"}]
    assert q(rb, "(k b ?w)") == [{"?w": "any"}]
    assert len(q(rb, "(k ?x ?w)")) == 6


def test_bad_clauses_are_rejected(rb):
    """Malformed clauses and clauses for built-in names raise InvalidClauseError."""
    for text in ["(<- 3)", "(<-)", "(<- (p) 3)", '(<- (p) "s")', "3", "(1 2)"]:
        with pytest.raises(InvalidClauseError):
            rb.add(text)
    with pytest.raises(InvalidClauseError):
        rb.add("(member a b)")
    with pytest.raises(InvalidClauseError):
        rb.define("and", lambda rb, args, s: iter(()))
    rb.add("(p 1)")
    with pytest.raises(InvalidClauseError):
        rb.define("p", lambda rb, args, s: iter(()))


def test_text_is_checked_before_anything_is_added(rb):
    """A bad clause in a text adds none of its clauses."""
    with pytest.raises(InvalidClauseError):
        rb.add("(good 1) (<- (bad) 3)")
    assert rb.clauses("good", 1) == []


# --- errors ---------------------------------------------------------------------------------


def test_unknown_predicate_names_it_and_suggests(rb):
    """Calling an unknown predicate raises and names the closest known ones."""
    rb.add("(colour plate white)")
    with pytest.raises(UnknownPredicateError) as info:
        list(rb.query("(color ?o ?c)"))
    assert "color/2" in str(info.value) and "colour/2" in str(info.value)
    assert isinstance(info.value, UnknownNameError) and isinstance(info.value, LogicError)
    with pytest.raises(UnknownPredicateError, match="member"):
        list(rb.query("(membr ?x (1))"))
    with pytest.raises(UnknownPredicateError, match="member/3"):
        list(rb.query("(member ?x (1) 3)"))
    with pytest.raises(UnknownPredicateError, match="not/2"):
        list(rb.query("(not (true) (true))"))


def test_unknown_predicate_only_when_reached(rb):
    """Unknown predicates on branches never taken are not an error (lazy solving)."""
    assert next(rb.query("(or (true) (no-such-thing))")) == {}


def test_non_callable_goals(rb):
    """Calling a number, a string or an unbound variable is a typed error."""
    with pytest.raises(InvalidClauseError):
        list(rb.query("(and 3)"))
    with pytest.raises(LogicError):
        list(rb.query("(call ?g)"))
    with pytest.raises(LogicError):
        list(rb.query("(and ?g)"))


# --- laziness -------------------------------------------------------------------------------


def _recording(rb: RuleBase, name: str, log: list) -> None:
    def handler(rb, args, subst):
        items = walk(args[1], subst)
        for item in items:
            log.append((name, to_python(item)))
            yield unify(args[0], item, subst)

    rb.define(name, handler, arity=2)


def test_query_is_lazy(rb):
    """Nothing is solved before the first next()."""
    log: list = []
    _recording(rb, "rec", log)
    it = rb.query("(rec ?x (1 2))")
    assert log == []
    assert next(it) == {"?x": 1}
    assert log == [("rec", 1)]


def test_or_expands_its_second_branch_only_when_asked(rb):
    """The first solution of an or does not touch its second branch."""
    log: list = []
    _recording(rb, "a", log)
    _recording(rb, "b", log)
    it = rb.query("(or (a ?x (1)) (b ?x (2)))")
    assert next(it) == {"?x": 1}
    assert log == [("a", 1)]
    assert next(it) == {"?x": 2}
    assert log == [("a", 1), ("b", 2)]


def test_and_of_two_members_expands_one_element_each(rb):
    """For the first solution of an and of two members, only their first elements are made."""
    log: list = []
    _recording(rb, "a", log)
    _recording(rb, "b", log)
    it = rb.query("(and (a ?x (1 2 3)) (b ?y (4 5 6)))")
    assert next(it) == {"?x": 1, "?y": 4}
    assert log == [("a", 1), ("b", 4)]
    assert next(it) == {"?x": 1, "?y": 5}
    assert log == [("a", 1), ("b", 4), ("b", 5)]


def test_clauses_are_tried_lazily(rb):
    """A predicate's second clause is entered only when its first solution is used up."""
    log: list = []
    _recording(rb, "rec", log)
    rb.add("(<- (p ?x) (rec ?x (1))) (<- (p ?x) (rec ?x (2)))")
    it = rb.query("(p ?x)")
    assert next(it) == {"?x": 1} and log == [("rec", 1)]
    assert next(it) == {"?x": 2} and log == [("rec", 1), ("rec", 2)]


def test_forall_expands_every_condition_but_one_action_solution(rb):
    """forall proves the action once per condition solution, taking only its first solution."""
    log: list = []
    _recording(rb, "cond", log)
    _recording(rb, "act", log)
    assert q(rb, "(forall (cond ?x (1 2)) (act ?y (a b)))") == [{}]
    assert log == [("cond", 1), ("act", "a"), ("cond", 2), ("act", "a")]


# --- depth ----------------------------------------------------------------------------------


def test_deep_recursion_works(rb):
    """10,000-step recursions (tail or not, over a list) solve without Python's stack."""
    rb.add("""
        (<- (count-down 0))
        (<- (count-down ?n) (> ?n 0) (py-fun - ?n 1 ?m) (count-down ?m))
        (<- (sum-from ?l ?i 0) (length ?l ?i))
        (<- (sum-from ?l ?i ?sum)
            (length ?l ?k) (< ?i ?k) (nth ?i ?l ?x) (py-fun + ?i 1 ?j)
            (sum-from ?l ?j ?rest) (py-fun + ?x ?rest ?sum))
    """)

    def nth(rb, args, subst):
        return unify(args[2], walk(args[1], subst)[walk(args[0], subst)], subst)

    rb.define("nth", nth, arity=3, deterministic=True)
    assert q(rb, "(count-down 10000)") == [{}]
    [solution] = q(rb, "(sum-from ?l 0 ?n)", l=tuple(range(10_000)))
    assert solution["?n"] == sum(range(10_000))


def test_endless_recursion_raises_a_typed_error():
    """A looping rule raises SolveDepthError naming the limit, after bounded work.

    The bound is the depth: the loop's host predicate is called once per level, so it runs at
    most ``max_depth`` times before the error.
    """
    rb = RuleBase(max_depth=5000)
    calls = []
    rb.register("tick", lambda: calls.append(1) is None)
    rb.add("(<- (loop) (py-pred tick) (loop)) (<- (grow ?x) (grow (s ?x)))")
    with pytest.raises(SolveDepthError, match="5000") as info:
        list(rb.query("(loop)"))
    assert info.value.max_depth == 5000
    assert 0 < len(calls) <= 5000
    with pytest.raises(SolveDepthError):
        list(rb.query("(grow 0)"))


def test_default_depth_limit_catches_loops(rb):
    """The default limit also ends an endless loop with SolveDepthError."""
    rb.add("(<- (loop ?x) (true) (loop ?x))")
    with pytest.raises(SolveDepthError):
        next(rb.query("(loop 1)"))


def test_deeply_nested_control_needs_no_recursion(rb):
    """10,000 nested ands are handled by the explicit stack."""
    goal: tuple = read("(true)")
    for _ in range(10_000):
        goal = (read("and"), goal)
    assert list(rb.solve(goal)) == [Substitution()]


def test_solve_returns_substitutions(rb):
    """solve is the lower level: substitutions extending the given one."""
    x = Var("?x")
    start = Substitution().bind(Var("?l"), (1, 2))
    sols = list(rb.solve("(member ?x ?l)", start))
    assert [substitute(x, s) for s in sols] == [1, 2]
    assert all(s[Var("?l")] == (1, 2) for s in sols)
    with pytest.raises(InvalidInputError):
        list(rb.solve("(true)", {}))


def test_first(rb):
    """first returns the first solution or None."""
    assert rb.first("(member ?x (a b))") == {"?x": "a"}
    assert rb.first("(fail)") is None


def test_bindings_are_converted_and_checked(rb):
    """Pre-bound values go through to_term; names must look like variables."""
    obj = object()
    assert q(rb, "(== ?a ?b)", a=obj) == [{"?a": obj, "?b": obj}]
    assert q(rb, "(== ?a plate)", a="plate") == [{"?a": "plate"}]
    assert q(rb, "(member ?x ?l)", l=["a", 0]) == [
        {"?x": "a", "?l": ("a", 0)},
        {"?x": 0, "?l": ("a", 0)},
    ]
    with pytest.raises(InvalidInputError):
        rb.query("(true)", {"x": 1})


def test_rule_bases_are_independent():
    """Nothing is shared between rule bases."""
    a, b = RuleBase(), RuleBase()
    a.add("(only-in-a 1)")
    a.register("f", abs)
    assert a.first("(only-in-a ?x)") == {"?x": 1}
    with pytest.raises(UnknownPredicateError):
        b.first("(only-in-a ?x)")
    with pytest.raises(UnknownNameError):
        b.function("f")


def test_public_names_import():
    """Every name in spatial_designators.logic.__all__ exists."""
    import spatial_designators.logic as logic

    for name in logic.__all__:
        assert getattr(logic, name) is not None
