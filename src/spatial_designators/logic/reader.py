r"""Reading and printing s-expressions.

Syntax read by :func:`read` and :func:`read_all`:

* ``( ... )`` is a list (a ``tuple``); ``()`` is the empty list (``nil`` is just a symbol);
* ``?x`` is a variable, ``?_`` the anonymous one; every token that starts with ``?`` is one;
* ``12``, ``-3``, ``+4`` are ints; ``0.5``, ``-0.5``, ``.5``, ``1.``, ``1e-3``, ``2.5E+4``
  are floats (ASCII digits only; ``1e999`` is infinity);
* ``"text"`` is a string literal; a backslash makes the next character literal (``\"``,
  ``\\``); a string may span lines;
* ``|any text|`` is a symbol with any name (``\|`` and ``\\`` escaped likewise); it is how
  :func:`to_text` prints names that would otherwise read as a number, a variable or a list;
* every other run of characters other than whitespace, ``(``, ``)``, ``"`` and ``;`` (and not
  starting with ``|``) is a symbol: ``left-of``, ``plate-1``, ``<-``, ``*->``, ``:keyword``;
* ``;`` starts a comment that runs to the end of the line.

Lines are separated by ``\n``; line and column numbers in errors are 1-based, columns count
characters. Lists may nest at most ``max_depth`` (default :data:`MAX_DEPTH`) levels; deeper
input is a :class:`~spatial_designators.errors.SExpressionSyntaxError`, like every other problem:
the reader raises nothing else, whatever the text.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

from ..errors import SExpressionSyntaxError
from .terms import FreshVar, Symbol, Term, Var

__all__ = ["MAX_DEPTH", "read", "read_all", "to_text"]

MAX_DEPTH = 500
"""Default limit on list nesting, far beyond hand-written rules and within Python's own limits
for comparing and hashing the nested tuples that come out."""

_SPACE = re.compile(r"(?:\s+|;[^\n]*)+")
_TOKEN = re.compile(r'(\s+|;[^\n]*)|(\()|(\))|(")|(\|)|([^\s()";|][^\s()";]*)')
_STRING_BODY = re.compile(r'((?:[^"\\]+|\\.)*)"', re.DOTALL)
_QUOTED_SYMBOL_BODY = re.compile(r"((?:[^|\\]+|\\.)*)\|", re.DOTALL)
_UNESCAPE = re.compile(r"\\(.)", re.DOTALL)
_INT = re.compile(r"[+-]?[0-9]+")
_FLOAT = re.compile(
    r"[+-]?(?:[0-9]+\.[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|[+-]?[0-9]+[eE][+-]?[0-9]+"
)
_PLAIN_SYMBOL = re.compile(r'[^\s()";|?][^\s()";|]*')


class _Reader:
    """Reads terms one after the other from ``text``; never recursive."""

    def __init__(self, text: str, max_depth: int) -> None:
        self.text = text
        self.pos = 0
        self.max_depth = max_depth
        self.vars: dict[str, Var] = {}

    def error(self, message: str, pos: int, expected: str) -> SExpressionSyntaxError:
        line = self.text.count("\n", 0, pos) + 1
        column = pos - self.text.rfind("\n", 0, pos)
        return SExpressionSyntaxError(
            message, line=line, column=column, expected=expected, text=self.text
        )

    def skip_space(self) -> int:
        """Skip whitespace and comments; return the position of the next token (or the end)."""
        m = _SPACE.match(self.text, self.pos)
        if m is not None:
            self.pos = m.end()
        return self.pos

    def atom(self, token: str, pos: int) -> Term:
        if token[0] == "?":
            var = self.vars.get(token)
            if var is None:
                var = self.vars[token] = Var(token)
            return var
        if _INT.fullmatch(token):
            try:
                return int(token)
            except ValueError:  # more digits than Python converts
                raise self.error("integer literal too long", pos, "a shorter number") from None
        if _FLOAT.fullmatch(token):
            return float(token)
        return Symbol(token)

    def quoted(self, body: re.Pattern[str], start: int, what: str, close: str) -> str:
        m = body.match(self.text, start + 1)
        if m is None:
            raise self.error(f"unterminated {what}", start, f"a closing {close}")
        self.pos = m.end()
        return _UNESCAPE.sub(r"\1", m.group(1))

    def next_term(self) -> Term:
        """Read the next term; the caller made sure one starts at ``self.pos``."""
        text = self.text
        stack: list[tuple[int, list[Term]]] = []  # (position of "(", items so far)
        while True:
            pos = self.skip_space()
            if pos >= len(text):
                open_pos = stack[-1][0]
                raise self.error("list is not closed", open_pos, "')' before the end of input")
            m = _TOKEN.match(text, pos)
            if m is None:  # cannot happen: every character starts one of the alternatives
                raise self.error("unreadable character", pos, "a term")
            kind = m.lastindex
            self.pos = m.end()
            if kind == 2:
                if len(stack) >= self.max_depth:
                    raise self.error(
                        f"lists nested deeper than {self.max_depth} levels",
                        pos,
                        f"at most {self.max_depth} levels of nesting",
                    )
                stack.append((pos, []))
                continue
            if kind == 3:
                if not stack:
                    raise self.error("unexpected ')'", pos, "a term or the end of input")
                term: Term = tuple(stack.pop()[1])
            elif kind == 4:
                term = self.quoted(_STRING_BODY, pos, "string", "'\"'")
            elif kind == 5:
                term = Symbol(self.quoted(_QUOTED_SYMBOL_BODY, pos, "|symbol|", "'|'"))
            else:
                term = self.atom(m.group(6), pos)
            if not stack:
                return term
            stack[-1][1].append(term)

    def check_start(self) -> bool:
        """Return whether a term starts at the next token; raise on a stray ``)``."""
        pos = self.skip_space()
        if pos >= len(self.text):
            return False
        if self.text[pos] == ")":
            raise self.error("unexpected ')'", pos, "a term or the end of input")
        return True


def read(text: str, *, max_depth: int = MAX_DEPTH) -> Term:
    """Read exactly one term from ``text`` (surrounding whitespace and comments allowed).

    Variables of the same name in ``text`` are the same :class:`Var` object. Raises
    :class:`~spatial_designators.errors.SExpressionSyntaxError` on empty input, on a second
    term, and on any syntax error.
    """
    reader = _Reader(_as_text(text), max_depth)
    if not reader.check_start():
        raise reader.error("empty input", reader.pos, "a term")
    term = reader.next_term()
    if reader.check_start():
        raise reader.error("more than one term", reader.pos, "the end of input")
    return term


def read_all(text: str, *, max_depth: int = MAX_DEPTH) -> list[Term]:
    """Read every term of ``text`` (possibly none), in order.

    Variables are shared by name across the whole text.
    """
    reader = _Reader(_as_text(text), max_depth)
    terms = []
    while reader.check_start():
        terms.append(reader.next_term())
    return terms


def _as_text(text: object) -> str:
    if not isinstance(text, str):
        raise SExpressionSyntaxError(
            f"can only read str, got {type(text).__name__}",
            line=1,
            column=1,
            expected="a str",
            text=repr(text),
        )
    return text


def _escape(body: str, quote: str) -> str:
    return body.replace("\\", "\\\\").replace(quote, "\\" + quote)


def _atom_text(term: Term) -> str:
    t = type(term)
    if t is Symbol:
        name = term.name
        if _PLAIN_SYMBOL.fullmatch(name) and not (_INT.fullmatch(name) or _FLOAT.fullmatch(name)):
            return name
        return f"|{_escape(name, '|')}|"
    if t is Var or t is FreshVar:
        return str(term)
    if t is str:
        return f'"{_escape(term, chr(34))}"'
    if t is int:
        return str(term)
    if t is float:
        if math.isinf(term):
            return "1e999" if term > 0 else "-1e999"
        return repr(term)  # shortest text that reads back to the same float; "nan" does not
    if isinstance(term, Var):
        return str(term)
    return f"#<{term!r}>"  # opaque objects are printed for people, not for reading back


def to_text(term: Term) -> str:
    """Print ``term`` as s-expression text.

    ``read(to_text(t)) == t`` for every term the reader can produce. Opaque objects print as
    ``#<repr>``, fresh variables as ``?x_12`` and NaN as ``nan``: those do not read back as
    the same term. Iterative: any nesting depth prints.
    """
    return nested_text(term, _atom_text)


def nested_text(value: Any, leaf: Callable[[Any], str]) -> str:
    """Print nested tuples as ``(a (b c))``, every non-tuple by ``leaf``; iterative (any depth)."""
    if type(value) is not tuple:
        return leaf(value)
    parts: list[str] = ["("]
    stack: list[tuple[tuple[Any, ...], int]] = [(value, 0)]
    while stack:
        items, i = stack.pop()
        if i == len(items):
            parts.append(")")
            continue
        if i:
            parts.append(" ")
        stack.append((items, i + 1))
        x = items[i]
        if type(x) is tuple:
            parts.append("(")
            stack.append((x, 0))
        else:
            parts.append(leaf(x))
    return "".join(parts)
