"""S-expression reader and printer: syntax, round trips, and errors that name where and what."""

from __future__ import annotations

import math

import pytest

from spatial_designators.errors import SExpressionSyntaxError
from spatial_designators.logic import FreshVar, Symbol, Var, read, read_all, to_text
from spatial_designators.logic.reader import MAX_DEPTH


def test_reads_the_rule_vocabulary():
    """Symbols, operators and keywords read as symbols, `?x` as variables, numbers as numbers."""
    term = read("(<- (left-of plate-1 kitchen_island_surface) (*-> (== ?x :keyword) (<= 1 -0.5)))")
    assert term == (
        Symbol("<-"),
        (Symbol("left-of"), Symbol("plate-1"), Symbol("kitchen_island_surface")),
        (
            Symbol("*->"),
            (Symbol("=="), Var("?x"), Symbol(":keyword")),
            (Symbol("<="), 1, -0.5),
        ),
    )


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("0", 0),
        ("-3", -3),
        ("+4", 4),
        ("-0.5", -0.5),
        ("1e-3", 1e-3),
        ("2.5E+4", 2.5e4),
        (".5", 0.5),
        ("1.", 1.0),
        ("1e999", math.inf),
        ("-1e999", -math.inf),
    ],
)
def test_numbers(text, value):
    """Ints stay ints and floats floats; `1e999` is how infinity reads."""
    result = read(text)
    assert result == value
    assert type(result) is type(value)


@pytest.mark.parametrize("text", ["-", "+", "1-2", "1e", "e5", "1.2.3", "--1", "nil", "٣"])
def test_number_lookalikes_are_symbols(text):
    """Anything that is not exactly a number (ASCII digits only) is a symbol."""
    assert read(text) == Symbol(text)


def test_strings_and_escapes():
    """Double-quoted strings are `str`; backslash escapes `"` and `\\`; newlines allowed."""
    assert read(r'"a \"quoted\" \\ word"') == 'a "quoted" \\ word'
    assert read('"two\nlines"') == "two\nlines"
    assert read('""') == ""
    assert read('("a" a)') == ("a", Symbol("a"))


def test_quoted_symbols():
    """`|...|` reads a symbol with any name, including ones that look like numbers or vars."""
    assert read("|12|") == Symbol("12")
    assert read("|?x|") == Symbol("?x")
    assert read("|a b|") == Symbol("a b")
    assert read("||") == Symbol("")
    assert read(r"|a\|b|") == Symbol("a|b")


def test_variables_share_objects_within_one_read():
    """Equal names give one Var object per read; `?_` is anonymous."""
    term = read("(?x ?y ?x ?_)")
    assert term[0] is term[2]
    assert term[3].anonymous
    assert not term[0].anonymous


def test_comments_and_whitespace():
    """`;` comments run to the end of the line; whitespace of any kind separates tokens."""
    assert read("; header\n (a\t; inner\n b)\r\n ; trailer") == (Symbol("a"), Symbol("b"))


def test_read_all():
    """read_all returns every term in order, and nothing for blank text."""
    assert read_all('(a) b ; c\n 1 "s"') == [(Symbol("a"),), Symbol("b"), 1, "s"]
    assert read_all("  ; only a comment") == []
    assert read_all("") == []


def test_lists():
    """Lists are tuples, `()` is the empty tuple."""
    assert read("()") == ()
    assert read("(() (()))") == ((), ((),))


@pytest.mark.parametrize(
    "text",
    [
        '(a (b "c d" ?x) () -0.5 1e-3 |1| |a b| :k)',
        '"esc \\" \\\\"',
        "(<- (p ?x) (member ?x (1 2)))",
        "((((((deep))))))",
    ],
)
def test_round_trip(text):
    """read(to_text(t)) == t."""
    term = read(text)
    assert read(to_text(term)) == term


def test_printer_output():
    """The printer writes plain syntax and quotes only where it must."""
    assert to_text((Symbol("a"), 1, 2.5, "s", Var("?x"), ())) == '(a 1 2.5 "s" ?x ())'
    assert to_text(Symbol("12")) == "|12|"
    assert to_text(Symbol("?x")) == "|?x|"
    assert to_text(Symbol("a b")) == "|a b|"
    assert to_text('say "hi"') == r'"say \"hi\""'
    assert to_text(math.inf) == "1e999"
    assert to_text(FreshVar("?x", 7)) == "?x_7"
    assert to_text(None).startswith("#<")


def test_printer_handles_deep_nesting():
    """Printing is iterative: 100,000 nested lists print without RecursionError."""
    term: tuple = ()
    for _ in range(100_000):
        term = (term,)
    text = to_text(term)
    assert text.startswith("((((") and len(text) == 200_002


def _error(text, **kwargs) -> SExpressionSyntaxError:
    with pytest.raises(SExpressionSyntaxError) as info:
        read(text, **kwargs)
    return info.value


def test_error_empty_input():
    """Empty or comment-only input for `read` expects a term at its end."""
    err = _error("")
    assert (err.line, err.column, err.expected) == (1, 1, "a term")
    err = _error("  ; nothing\n  ")
    assert (err.line, err.column, err.expected) == (2, 3, "a term")


def test_error_unclosed_list_points_at_the_open_parenthesis():
    """An unclosed list is reported at its `(` with `)` expected."""
    err = _error("(a (b c)\n  (d e")
    assert (err.line, err.column) == (2, 3)
    assert "')'" in err.expected
    err = _error("(a")
    assert (err.line, err.column) == (1, 1)
    assert "line 1, column 1" in str(err)


def test_error_stray_close():
    """A `)` without its `(` is reported where it stands."""
    err = _error(")")
    assert (err.line, err.column) == (1, 1)
    assert "unexpected ')'" in str(err)
    err = _error("(a b)\n  )")
    assert (err.line, err.column, err.expected) == (2, 3, "a term or the end of input")
    with pytest.raises(SExpressionSyntaxError) as info:
        read_all("(a) ) (b)")
    assert info.value.column == 5


def test_error_more_than_one_term():
    """`read` wants exactly one term; the second is reported."""
    err = _error("(a)\n (b)")
    assert (err.line, err.column, err.expected) == (2, 2, "the end of input")


def test_error_unterminated_string_and_symbol():
    """Unterminated strings and |symbols| are reported at their opening quote."""
    err = _error('(a\n  "abc')
    assert (err.line, err.column) == (2, 3)
    assert err.expected == "a closing '\"'"
    err = _error('"ends with backslash\\"')
    assert (err.line, err.column) == (1, 1)
    err = _error("(|open")
    assert (err.line, err.column, err.expected) == (1, 2, "a closing '|'")


def test_error_carries_the_text():
    """The error keeps the text being read."""
    assert _error("(x").text == "(x"


def test_nesting_limit():
    """Nesting beyond the limit is a syntax error, not a RecursionError; the limit is settable."""
    ok = "(" * MAX_DEPTH + ")" * MAX_DEPTH
    assert read(ok) is not None
    err = _error("(" * (MAX_DEPTH + 1) + ")" * (MAX_DEPTH + 1))
    assert err.column == MAX_DEPTH + 1
    assert str(MAX_DEPTH) in err.expected
    assert _error("((()))", max_depth=2).column == 3
    assert read("(" * 10_000 + ")" * 10_000, max_depth=20_000)


def test_huge_integer_is_a_syntax_error():
    """An integer Python refuses to convert (too many digits) is a syntax error."""
    err = _error("(1 " + "9" * 5000 + ")")
    assert err.column == 4


def test_non_text_input():
    """Reading a non-str is an SExpressionSyntaxError too (it is an InvalidInputError)."""
    with pytest.raises(SExpressionSyntaxError):
        read(b"(a)")
