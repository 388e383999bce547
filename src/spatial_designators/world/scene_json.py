"""Reading a scene file's JSON safely: encodings, nesting, huge numbers and duplicate keys.

Every problem is a :class:`~spatial_designators.errors.SceneFileError` (field ``scene`` or the
JSON path of the offending key), never a traceback or a hang; see :mod:`.scene` for the rules.
:func:`read_json_object` applies the same rules to other JSON documents (an arrangement file),
with their own error type and name.
"""

from __future__ import annotations

import codecs
import json
import re
from pathlib import Path
from typing import Any

from ..errors import FieldError, SceneFileError

MAX_NESTING = 20
"""The deepest JSON nesting of arrays and objects a scene file may have (a scene needs 4)."""

MAX_NUMBER_CHARS = 100
"""The longest number text a scene file may hold (a float's repr needs at most 24)."""


class _LongNumber:
    """A JSON number with more than :data:`MAX_NUMBER_CHARS` characters, kept as its length."""

    def __init__(self, text: str) -> None:
        self.chars = len(text)

    def __repr__(self) -> str:
        return f"a number of {self.chars} characters"


def _parse_number(text: str, parse: Any) -> Any:
    return _LongNumber(text) if len(text) > MAX_NUMBER_CHARS else parse(text)


_BOMS = (
    (codecs.BOM_UTF32_LE, "utf-32", "UTF-32"),
    (codecs.BOM_UTF32_BE, "utf-32", "UTF-32"),
    (codecs.BOM_UTF8, "utf-8-sig", "UTF-8"),
    (codecs.BOM_UTF16_LE, "utf-16", "UTF-16"),
    (codecs.BOM_UTF16_BE, "utf-16", "UTF-16"),
)
_JSON_TOKENS = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"|[\[\]{}]')


def _decode(data: bytes, path: Path, error: type[FieldError], kind: str) -> str:
    """The text of a scene file: UTF-8, or UTF-16 / UTF-32 with a byte-order mark."""
    codec, label = "utf-8", "UTF-8"
    for bom, bom_codec, bom_label in _BOMS:
        if data.startswith(bom):
            codec, label = bom_codec, bom_label
            break
    advice = "save it as UTF-8 (UTF-16 and UTF-32 need a byte-order mark)"
    if b"\x00" in data and codec == "utf-8":
        advice = f"it holds NUL bytes (UTF-16 without a byte-order mark?); {advice}"
    try:
        text = data.decode(codec)
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise error(
            kind,
            f"'{path}' is not {label} text (byte 0x{data[e.start]:02x} on line {line}); {advice}",
        ) from e
    if "\x00" in text:
        raise error(kind, f"'{path}' is not {label} text; {advice}")
    return text


def _check_nesting(
    text: str, path: Path, error: type[FieldError], kind: str, levels_needed: int
) -> None:
    depth = 0
    for m in _JSON_TOKENS.finditer(text):
        token = m.group()
        if token in "[{":
            depth += 1
            if depth > MAX_NESTING:
                line = text.count("\n", 0, m.start()) + 1
                raise error(
                    kind,
                    f"'{path}' is nested deeper than {MAX_NESTING} levels (line {line}); "
                    f"{_article(kind)} {kind} needs {levels_needed}",
                )
        elif token in "]}":
            depth -= 1


class _JsonObject(dict[str, Any]):
    """A parsed JSON object that remembers the first key it was given twice."""

    duplicate: str | None = None


def _json_object(pairs: list[tuple[str, Any]]) -> _JsonObject:
    out = _JsonObject()
    for key, value in pairs:
        if key in out and out.duplicate is None:
            out.duplicate = key
        out[key] = value
    return out


def _check_duplicates(data: Any, error: type[FieldError]) -> None:
    """Refuse the first key (in document order) that a JSON object holds twice."""
    stack: list[tuple[Any, str]] = [(data, "")]
    while stack:
        value, where = stack.pop()
        if isinstance(value, dict):
            key = getattr(value, "duplicate", None)
            if key is not None:
                raise error(
                    f"{where}.{key}" if where else key,
                    "given twice in one JSON object (only one may be given)",
                )
            items = [(v, f"{where}.{k}" if where else k) for k, v in value.items()]
            stack.extend(reversed(items))
        elif isinstance(value, list):
            stack.extend(reversed([(v, f"{where}[{i}]") for i, v in enumerate(value)]))


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def read_scene_json(path: Path) -> dict[str, Any]:
    """The JSON object in the scene file at ``path``, checked as the module says.

    Raises:
        SceneFileError: unreadable, not UTF-8 (or UTF-16/32 with a mark), too deep, a key twice,
            invalid JSON, or not an object at the top.
    """
    return read_json_object(path)


def read_json_object(
    path: Path,
    *,
    error: type[FieldError] = SceneFileError,
    kind: str = "scene",
    levels_needed: int = 4,
) -> dict[str, Any]:
    """The JSON object in the file at ``path``, checked as the module says for scene files.

    Args:
        path: The file.
        error: The error type raised (a :class:`FieldError`: ``field`` is ``kind`` or the JSON
            path of the offending key).
        kind: What the document is, in messages and as the field of file-level problems.
        levels_needed: The nesting the document needs, named when it is nested too deeply.

    Raises:
        FieldError: (``error``) unreadable, not UTF-8 (or UTF-16/32 with a mark), nested deeper
            than :data:`MAX_NESTING`, a key twice, invalid JSON, or not an object at the top.
    """
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise error(kind, f"cannot read '{path}': {e.strerror or e}") from e
    text = _decode(raw, path, error, kind)
    _check_nesting(text, path, error, kind, levels_needed)
    try:
        data = json.loads(
            text,
            object_pairs_hook=_json_object,
            parse_int=lambda t: _parse_number(t, int),
            parse_float=lambda t: _parse_number(t, float),
        )
    except json.JSONDecodeError as e:
        raise error(kind, f"invalid JSON in '{path}': {e}") from e
    except RecursionError as e:  # not reached after _check_nesting; kept as a safety net
        raise error(kind, f"'{path}' is nested too deeply") from e
    if not isinstance(data, dict):
        raise error(kind, f"must be a JSON object, got {type(data).__name__}")
    _check_duplicates(data, error)
    return data
