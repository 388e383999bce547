"""Properties of the reader (total, round-tripping), of unification (symmetry, idempotence)
and of term equality (``==`` at any depth, duplicate removal)."""

from __future__ import annotations

from hypothesis import assume, given, settings
from hypothesis import strategies as st

from spatial_designators.errors import SExpressionSyntaxError
from spatial_designators.logic import (
    Substitution,
    Symbol,
    Var,
    read,
    read_all,
    substitute,
    term_variables,
    terms_equal,
    to_text,
    unify,
    unique_terms,
)

FAST = settings(max_examples=250, deadline=None)

# --- strategies -----------------------------------------------------------------------------

sexpr_alphabet = st.sampled_from(list('()()(()"\\?|;; \n\tab1-.e+:<>_'))
biased_text = st.lists(sexpr_alphabet, max_size=60).map("".join)

symbols = st.one_of(
    st.sampled_from(["a", "b", "left-of", "<-", "*->", ":k", "nil", "12", "?x", "a b", ""]),
    st.text(max_size=8),
).map(Symbol)
variables = st.sampled_from(["?x", "?y", "?z", "?long-name", "?_"]).map(Var)
numbers = st.one_of(
    st.integers(-(10**30), 10**30),
    st.floats(allow_nan=False),
)
strings = st.text(max_size=10)
atoms = st.one_of(symbols, variables, numbers, strings)
terms = st.recursive(atoms, lambda inner: st.lists(inner, max_size=4).map(tuple), max_leaves=25)

# Terms for unification: few names so that variables meet and bindings interact. The laws that
# compare substituted terms do not hold for ``?_`` (it matches without binding), so it only
# appears in ``u_terms_anon``.


def _u_terms(var_names: list[str]) -> st.SearchStrategy:
    leaves = st.one_of(
        st.sampled_from(["a", "b", "c"]).map(Symbol),
        st.sampled_from(var_names).map(Var),
        st.integers(0, 2),
    )
    return st.recursive(leaves, lambda inner: st.lists(inner, max_size=3).map(tuple), max_leaves=12)


u_terms = _u_terms(["?x", "?y", "?z", "?w"])
u_terms_anon = _u_terms(["?x", "?y", "?z", "?_"])


# --- reader ---------------------------------------------------------------------------------


@FAST
@given(st.one_of(st.text(max_size=80), biased_text))
def test_reader_raises_only_syntax_errors(text):
    """Whatever the text, read and read_all either return or raise SExpressionSyntaxError."""
    for fn in (read, read_all):
        try:
            fn(text)
        except SExpressionSyntaxError as e:
            assert e.line >= 1 and e.column >= 1 and e.expected


@FAST
@given(terms)
def test_round_trip(term):
    """read(to_text(t)) == t for every readable term."""
    assert read(to_text(term)) == term


@FAST
@given(st.lists(terms, max_size=4))
def test_read_all_round_trip(ts):
    """Printed terms separated by spaces read back as the same list of terms."""
    assert read_all(" ".join(to_text(t) for t in ts)) == ts


# --- unification ----------------------------------------------------------------------------


def is_variant(t1: object, t2: object) -> bool:
    """Whether t1 and t2 are equal up to a one-to-one renaming of variables."""
    forward: dict = {}
    backward: dict = {}
    stack = [(t1, t2)]
    while stack:
        x, y = stack.pop()
        if isinstance(x, Var) or isinstance(y, Var):
            if not (isinstance(x, Var) and isinstance(y, Var)):
                return False
            if forward.setdefault(x, y) != y or backward.setdefault(y, x) != x:
                return False
        elif type(x) is tuple and type(y) is tuple and len(x) == len(y):
            stack.extend(zip(x, y, strict=True))
        elif x != y or type(x) is not type(y):
            return False
    return True


def acyclic(s: Substitution) -> bool:
    """Whether no variable's value contains the variable (no occurs check makes cycles)."""
    return all(v not in term_variables(substitute(v, s)) for v in s)


@FAST
@given(u_terms_anon, u_terms_anon)
def test_unification_succeeds_symmetrically(a, b):
    """unify(a, b) succeeds iff unify(b, a) does (anonymous variables included)."""
    assert (unify(a, b, Substitution()) is None) == (unify(b, a, Substitution()) is None)


@FAST
@given(u_terms, u_terms)
def test_unification_is_symmetric(a, b):
    """unify(a, b) and unify(b, a) both make a and b equal, with equivalent unifiers."""
    s1 = unify(a, b, Substitution())
    s2 = unify(b, a, Substitution())
    assert (s1 is None) == (s2 is None)
    if s1 is not None and s2 is not None:
        assume(acyclic(s1) and acyclic(s2))  # the laws are about finite (acyclic) unifiers
        assert substitute(a, s1) == substitute(b, s1)
        assert substitute(a, s2) == substitute(b, s2)
        # The two unifiers are the same up to renaming the variables they leave free.
        assert is_variant(substitute((a, b), s1), substitute((a, b), s2))


@FAST
@given(u_terms, u_terms)
def test_unifier_is_idempotent(a, b):
    """After unify(a, b) = s, a and b substitute equal, and unifying again adds no bindings."""
    s = unify(a, b, Substitution())
    if s is None:
        return
    assume(acyclic(s))
    left, right = substitute(a, s), substitute(b, s)
    assert left == right
    again = unify(a, b, s)
    assert again is not None and dict(again) == dict(s)
    assert substitute(left, s) == left


@FAST
@given(u_terms)
def test_a_term_unifies_with_itself(a):
    """Every term unifies with itself without new bindings."""
    assert unify(a, a, Substitution()) == {}


# --- comparison -----------------------------------------------------------------------------

eq_terms = st.recursive(
    st.one_of(
        st.sampled_from(["a", "b"]).map(Symbol),
        st.sampled_from(["a", "b"]),
        st.sampled_from([0, 1, 0.0, 1.0, -0.0, True]),
        st.sampled_from(["?x", "?y"]).map(Var),
    ),
    lambda inner: st.lists(inner, max_size=3).map(tuple),
    max_leaves=10,
)


@FAST
@given(eq_terms, eq_terms)
def test_terms_equal_is_python_equality(a, b):
    """On terms shallow enough for Python, the iterative equality is exactly ``==``."""
    assert terms_equal(a, b) == (a == b)


@FAST
@given(st.lists(eq_terms, max_size=12))
def test_unique_terms_is_the_naive_dedup(items):
    """Hash bucketing drops exactly what the quadratic first-occurrence dedup drops."""
    naive: list = []
    for x in items:
        if not any(x == y for y in naive):
            naive.append(x)
    kept = unique_terms(items)
    assert len(kept) == len(naive) and all(x is y for x, y in zip(kept, naive, strict=True))
