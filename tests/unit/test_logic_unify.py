"""Terms, substitutions, unification and substitution (including CRAM's unify tests)."""

from __future__ import annotations

import numpy as np
import pytest

from spatial_designators.errors import InvalidInputError, LogicError
from spatial_designators.logic import (
    FreshVar,
    Substitution,
    Symbol,
    Var,
    is_ground,
    read,
    substitute,
    to_python,
    to_term,
    unify,
    walk,
)

X, Y, Z = Var("?x"), Var("?y"), Var("?z")


def u(a: str, b: str, s: Substitution | None = None) -> Substitution | None:
    return unify(read(a), read(b), Substitution() if s is None else s)


# --- terms -----------------------------------------------------------------------------------


def test_symbols_compare_by_name_and_never_equal_strings():
    """Symbol equality is by name; a symbol is not the str of its name."""
    assert Symbol("a") == Symbol("a")
    assert hash(Symbol("a")) == hash(Symbol("a"))
    assert Symbol("a") != "a"
    assert Symbol("a") != Symbol("b")


def test_symbols_and_vars_are_immutable():
    """Symbols and variables cannot be changed after creation."""
    with pytest.raises(AttributeError):
        Symbol("a").name = "b"
    with pytest.raises(AttributeError):
        Var("?a").name = "?b"


def test_var_names_are_checked():
    """Variable names start with `?` and hold no delimiters."""
    for bad in ["x", "?a b", "?(", ""]:
        with pytest.raises(InvalidInputError):
            Var(bad)


def test_fresh_vars_are_equal_only_to_themselves():
    """Fresh variables (renaming apart) are distinct even with the same name and serial."""
    a, b = FreshVar("?x", 1), FreshVar("?x", 1)
    assert a == a and a != b
    assert a != Var("?x") and Var("?x") != a


def test_to_python_and_to_term():
    """Symbols <-> str, tuples/lists <-> tuples, opaque objects and numbers unchanged."""
    obj = object()
    term = to_term(["on", ("plate", [1, 2.5]), obj, True, None])
    assert term == (Symbol("on"), (Symbol("plate"), (1, 2.5)), obj, True, None)
    assert to_python(term) == ("on", ("plate", (1, 2.5)), obj, True, None)
    assert to_python(X) is X
    assert to_term(np.float64(0.5)) == 0.5 and type(to_term(np.float64(0.5))) is float
    assert type(to_term(np.int64(3))) is int


# --- substitutions -----------------------------------------------------------------------------


def test_substitution_is_immutable():
    """bind returns a new substitution and leaves the old one as it was."""
    s0 = Substitution()
    s1 = s0.bind(X, 1)
    assert X not in s0 and s1[X] == 1
    assert len(s0) == 0 and len(s1) == 1


def test_falsy_values_are_bound():
    """A variable bound to 0, (), "", False or None is bound (the classic bug)."""
    for value in [0, (), "", False, None, 0.0]:
        s = Substitution().bind(X, value)
        assert X in s
        assert walk(X, s) is value or walk(X, s) == value
        assert unify(X, 1, s) is None or value == 1
        assert is_ground(X, s)


def test_empty_substitution_is_truthy():
    """Failure is None; an empty substitution is a success and is truthy."""
    s = u("a", "a")
    assert s is not None and len(s) == 0 and bool(s)


def test_many_bindings_stay_consistent():
    """Past the young-dict limit, layered storage still finds every binding."""
    s = Substitution()
    vars_ = [Var(f"?v{i}") for i in range(1000)]
    for i, v in enumerate(vars_):
        s = s.bind(v, i)
    assert all(s[v] == i for i, v in enumerate(vars_))
    assert len(s) == 1000 and set(s) == set(vars_)
    assert Substitution({X: 1}) == {X: 1}


def test_substitution_rejects_non_variable_keys():
    """Only variables can be keys."""
    with pytest.raises(InvalidInputError):
        Substitution({"?x": 1})


def test_walk_follows_chains_and_detects_cycles():
    """walk dereferences variable chains; a hand-made cyclic chain raises LogicError."""
    s = Substitution({X: Y, Y: 3})
    assert walk(X, s) == 3
    with pytest.raises(LogicError):
        walk(X, Substitution({X: Y, Y: X}))


# --- unification ----------------------------------------------------------------------------


def test_constants():
    """Equal constants unify without bindings; different ones do not."""
    assert u("a", "a") == {}
    assert u("1", "1") == {}
    assert u('"s"', '"s"') == {}
    assert u("a", "b") is None
    assert u("1", "2") is None
    assert u("(a b)", "(a b)") == {}


def test_kinds_are_distinct():
    """1 and 1.0, 1 and True, a symbol and its string do not unify."""
    s = Substitution()
    assert unify(1, 1.0, s) is None
    assert unify(1, True, s) is None
    assert unify(Symbol("a"), "a", s) is None
    assert unify(0, False, s) is None


def test_length_mismatch_fails():
    """Lists of different lengths do not unify."""
    assert u("(a b)", "(a b c)") is None
    assert u("(?x ?y)", "(a)") is None
    assert u("()", "(a)") is None


def test_variable_binding():
    """A variable unifies with anything and gets bound."""
    s = u("?x", "(a b)")
    assert substitute(X, s) == (Symbol("a"), Symbol("b"))
    s = u("(?x b)", "(a ?y)")
    assert substitute(X, s) == Symbol("a") and substitute(Y, s) == Symbol("b")


def test_repeated_variable_must_match():
    """`(?x ?x)` does not unify with `(a b)` but does with `(a a)`."""
    assert u("(?x ?x)", "(a b)") is None
    assert u("(?x ?x)", "(a a)") is not None


def test_cram_cross_bound_case():
    """`(?x ?y ?x)` vs `((?y) a (a))`: x = (?y) as bound, y = a, x substitutes to (a)."""
    s = u("(?x ?y ?x)", "((?y) a (a))")
    assert s is not None
    assert s[X] == (Y,)
    assert substitute(Y, s) == Symbol("a")
    assert substitute(X, s) == (Symbol("a"),)


def test_anonymous_variable_never_binds():
    """`?_` matches anything, each occurrence independently, and is never bound."""
    s = u("(?_ ?_ ?x)", "(a b c)")
    assert s is not None and list(s) == [X]
    assert u("?_", "?x") == {}


def test_same_named_variables_do_not_make_a_cycle():
    """Two Var objects of one name are one variable: unifying them binds nothing."""
    assert unify(Var("?x"), Var("?x"), Substitution()) == {}


def test_opaque_objects():
    """Opaque objects unify with themselves; arrays compare by identity, never raise."""
    obj, arr = object(), np.zeros(3)
    s = Substitution()
    assert unify(obj, obj, s) == {}
    assert unify(obj, object(), s) is None
    assert unify(arr, arr, s) == {}
    assert unify(arr, np.zeros(3), s) is None
    assert unify(arr, 0.0, s) is None
    assert unify(None, None, s) == {}


def test_no_occurs_check_and_substitute_terminates():
    """Without occurs check ?x = (f ?x) binds; substitute leaves the inner ?x."""
    s = u("?x", "(f ?x)")
    assert s is not None
    assert substitute(X, s) == (Symbol("f"), X)
    s = u("(?x ?y)", "((g ?y) (h ?x))")
    assert s is not None
    result = substitute(X, s)
    assert result[0] == Symbol("g") and result[1][0] == Symbol("h")
    assert is_ground(X, s) is True  # a cyclic term with no free variable is ground


def test_deep_terms_unify_and_substitute_iteratively():
    """Unification and substitution of 50,000-deep terms need no Python recursion."""
    a: object = X
    b: object = Symbol("end")
    for _ in range(50_000):
        a, b = (Symbol("s"), a), (Symbol("s"), b)
    s = unify(a, b, Substitution())
    assert s is not None and s[X] == Symbol("end")
    deep = substitute(a, s)
    for _ in range(50_000):
        deep = deep[1]
    assert deep == Symbol("end")


def test_substitute_keeps_unchanged_subterms():
    """Subterms without bound variables come back as the same objects."""
    term = read("((a b) ?x (c ?y))")
    s = Substitution().bind(X, 1)
    out = substitute(term, s)
    assert out[0] is term[0] and out[1] == 1 and out[2] is term[2]


def test_is_ground():
    """Ground means no unbound variable after substitution; `?_` is a variable."""
    s = Substitution().bind(X, (Y,))
    assert not is_ground(X, s)
    assert is_ground(X, s.bind(Y, 1))
    assert not is_ground(Var("?_"), s)
    assert is_ground((), s)
