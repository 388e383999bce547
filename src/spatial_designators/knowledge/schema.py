"""The knowledge document's schema: validation of a nested dict into the value classes.

A knowledge document (the TOML file, or the same structure as Python dicts) has three
sections::

    schema_version = 1                      # optional; 1 is the only version
    [settings]                              # GlobalSettings fields, all required
    [types.<name>]                          # ObjectTypeInfo fields; shape and padding_m required
    [table_setting.supports.<name>]         # paddings_m {x_plus, x_minus, y_plus, y_minus},
                                            # preferred_side "+" | "-"
    [table_setting.placed.<name>]           # max_slot_size_m, min_slot_size_m,
                                            # position_deviation_threshold_m

Every problem raises an error naming the field path: :class:`KnowledgeValueError` for a bad
value (``types.plate.padding_m: must be a finite number >= 0, got nan``) and
:class:`UnknownKnowledgeKeyError` for a misspelt key (with the closest known key).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import MISSING, dataclass
from typing import Any

from ..errors import FieldError, UnknownNameError
from .model import (
    SHAPE_CLASSES,
    SUPPORT_SIDES,
    GlobalSettings,
    ObjectTypeInfo,
    PlacedTypeInfo,
    SupportInfo,
    SupportPaddings,
)

SCHEMA_VERSION = 1
"""The only document version this module reads."""

TOP_LEVEL_KEYS = ("schema_version", "settings", "types", "table_setting")
TABLE_SETTING_KEYS = ("supports", "placed")
PADDING_KEYS = ("x_plus", "x_minus", "y_plus", "y_minus")

MAX_ORIENTATION_SAMPLES = 360
"""The most orientation samples per cell (one a degree at a step of 1 degree): every sample is a
candidate pose, so a huge count would make one cell's candidates exhaust memory."""

_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")


class KnowledgeValueError(FieldError):
    """A knowledge value is missing, of the wrong type or out of range.

    ``field`` is the dotted path, e.g. ``"types.plate.padding_m"``.
    """


class UnknownKnowledgeKeyError(UnknownNameError):
    """A knowledge document has a key the schema does not know (usually a typo).

    Attributes:
        field: The dotted path of the unknown key.
    """

    def __init__(self, field: str, known_fields: Iterable[str]) -> None:
        self.field = field
        super().__init__("knowledge key", field, known_fields)


# --- value checks ----------------------------------------------------------------------------


@dataclass(frozen=True)
class _Number:
    """A finite real number with optional bounds."""

    minimum: float | None = None
    exclusive_minimum: bool = False
    maximum: float | None = None

    def describe(self) -> str:
        if self.minimum is not None and self.maximum is not None:
            left = "(" if self.exclusive_minimum else "["
            return f"a finite number in {left}{self.minimum:g}, {self.maximum:g}]"
        if self.minimum is not None:
            op = ">" if self.exclusive_minimum else ">="
            return f"a finite number {op} {self.minimum:g}"
        return "a finite number"

    def check(self, path: str, value: object) -> float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        f = float(value) if isinstance(value, (int, float)) and ok else math.nan
        if ok and math.isfinite(f):
            low_ok = (
                self.minimum is None
                or f > self.minimum
                or (f == self.minimum and not self.exclusive_minimum)
            )
            if low_ok and (self.maximum is None or f <= self.maximum):
                return f
        raise KnowledgeValueError(path, f"must be {self.describe()}, got {value!r}")


NON_NEGATIVE = _Number(minimum=0.0)
POSITIVE = _Number(minimum=0.0, exclusive_minimum=True)
FINITE = _Number()
FRACTION = _Number(minimum=0.0, maximum=1.0)


def _integer(path: str, value: object, minimum: int, maximum: int | None = None) -> int:
    if (
        isinstance(value, int)
        and not isinstance(value, bool)
        and value >= minimum
        and (maximum is None or value <= maximum)
    ):
        return value
    bounds = f">= {minimum}" if maximum is None else f"in [{minimum}, {maximum}]"
    raise KnowledgeValueError(path, f"must be an integer {bounds}, got {value!r}")


def _boolean(path: str, value: object) -> bool:
    if isinstance(value, bool):
        return value
    raise KnowledgeValueError(path, f"must be true or false, got {value!r}")


def _choice(path: str, value: object, valid: Iterable[str]) -> Any:
    valid = tuple(valid)
    if isinstance(value, str) and value in valid:
        return value
    listed = ", ".join(f"'{v}'" for v in valid)
    raise KnowledgeValueError(path, f"must be one of {listed}, got {value!r}")


def _numbers(path: str, value: object, n: int, check: _Number) -> tuple[float, ...]:
    if isinstance(value, (list, tuple)) and len(value) == n:
        return tuple(check.check(f"{path}[{i}]", v) for i, v in enumerate(value))
    raise KnowledgeValueError(path, f"must be a list of {n} numbers, got {value!r}")


def _xyz(values: tuple[float, ...]) -> tuple[float, float, float]:
    x, y, z = values
    return (x, y, z)


def _table(path: str, value: object, known: Iterable[str] | None = None) -> Mapping[str, Any]:
    """Check that ``value`` is a mapping with string keys, all in ``known`` (if given)."""
    if not isinstance(value, Mapping):
        raise KnowledgeValueError(path, f"must be a table, got {value!r}")
    prefix = f"{path}." if path else ""
    for key in value:
        if not isinstance(key, str):
            raise KnowledgeValueError(path or "<top level>", f"keys must be strings, got {key!r}")
        if known is not None and key not in known:
            raise UnknownKnowledgeKeyError(prefix + key, [prefix + k for k in known])
    return value


def _required(path: str, table: Mapping[str, Any], key: str) -> Any:
    if key not in table:
        raise KnowledgeValueError(f"{path}.{key}", "is required but missing")
    return table[key]


def _entry_name(path: str, name: str) -> str:
    if not _NAME.match(name):
        raise KnowledgeValueError(
            path, "entry names must start with a letter and hold only letters, digits, _ and -"
        )
    return name


# --- sections --------------------------------------------------------------------------------

_SETTING_CHECKS: dict[str, Any] = {
    "costmap_resolution_m": POSITIVE,
    "costmap_size_m": (2, POSITIVE),
    "costmap_origin_m": (2, FINITE),
    "costmap_padding_m": NON_NEGATIVE,
    "manipulation_padding_m": NON_NEGATIVE,
    "in_reach_distance_m": POSITIVE,
    "reach_minimal_distance_m": NON_NEGATIVE,
    "visibility_costmap_size_m": POSITIVE,
    "board_thickness_m": NON_NEGATIVE,
    "costmap_validator_threshold": FRACTION,
    "directional_field_threshold": FRACTION,
    "max_consecutive_rejections": 0,
    "relation_orientation_samples": range(1, MAX_ORIENTATION_SAMPLES + 1),
    "relation_orientation_step_rad": NON_NEGATIVE,
    "robot_orientation_samples": range(1, MAX_ORIENTATION_SAMPLES + 1),
    "robot_orientation_step_rad": NON_NEGATIVE,
    "near_width_factor": NON_NEGATIVE,
    "far_width_factor": NON_NEGATIVE,
    "near_gaussian_sigma_m": POSITIVE,
    "collision_padding_m": NON_NEGATIVE,
    "default_placed_size_m": NON_NEGATIVE,
    "default_placed_padding_m": NON_NEGATIVE,
    "default_reference_size_m": NON_NEGATIVE,
    "default_reference_padding_m": NON_NEGATIVE,
    "directional_cone_rad": _Number(minimum=0.0, maximum=0.5 * math.pi, exclusive_minimum=True),
    "relation_holds_threshold": _Number(minimum=0.0, maximum=1.0, exclusive_minimum=True),
    "facing_tolerance_rad": _Number(minimum=0.0, maximum=math.pi, exclusive_minimum=True),
    "aligned_tolerance_rad": _Number(minimum=0.0, maximum=math.pi, exclusive_minimum=True),
    "aligned_offset_m": POSITIVE,
}
"""Per settings key: a _Number, (count, _Number) for a list, an int minimum for integers, or
a range of integers."""

_SETTING_DEFAULTS: dict[str, Any] = {
    f.name: f.default for f in dataclasses.fields(GlobalSettings) if f.default is not MISSING
}
"""Settings added after schema version 1 was written (issue 14's relations; their defaults are
:class:`GlobalSettings`'): a knowledge file without them gets these."""

TYPE_KEYS = (
    "shape",
    "padding_m",
    "handle_size_m",
    "relation_threshold",
    "orientation_matters",
    "rotationally_symmetric",
    "nominal_extents_m",
)
SUPPORT_KEYS = ("paddings_m", "preferred_side")
PLACED_KEYS = ("max_slot_size_m", "min_slot_size_m", "position_deviation_threshold_m")


def parse_settings(raw: object, path: str = "settings") -> GlobalSettings:
    """Validate the ``settings`` table into :class:`GlobalSettings`."""
    table = _table(path, raw, _SETTING_CHECKS)
    values: dict[str, Any] = {}
    for key, check in _SETTING_CHECKS.items():
        value = table[key] if key in table else _SETTING_DEFAULTS.get(key)
        if value is None:
            value = _required(path, table, key)
        field = f"{path}.{key}"
        if isinstance(check, _Number):
            values[key] = check.check(field, value)
        elif isinstance(check, tuple):
            values[key] = _numbers(field, value, *check)
        elif isinstance(check, range):
            values[key] = _integer(field, value, check.start, check.stop - 1)
        else:
            values[key] = _integer(field, value, check)
    return GlobalSettings(**values)


def parse_type(name: str, raw: object, path: str | None = None) -> ObjectTypeInfo:
    """Validate one ``types.<name>`` table into :class:`ObjectTypeInfo`."""
    path = path or f"types.{name}"
    table = _table(path, raw, TYPE_KEYS)
    shape = _choice(f"{path}.shape", _required(path, table, "shape"), SHAPE_CLASSES)
    padding = NON_NEGATIVE.check(f"{path}.padding_m", _required(path, table, "padding_m"))
    if shape == "complex":
        handle = NON_NEGATIVE.check(
            f"{path}.handle_size_m", _required(path, table, "handle_size_m")
        )
    else:
        handle = NON_NEGATIVE.check(f"{path}.handle_size_m", table.get("handle_size_m", 0.0))
    threshold = table.get("relation_threshold")
    extents = table.get("nominal_extents_m")
    return ObjectTypeInfo(
        name=name,
        shape=shape,
        padding_m=padding,
        handle_size_m=handle,
        relation_threshold=(
            None if threshold is None else FRACTION.check(f"{path}.relation_threshold", threshold)
        ),
        orientation_matters=_boolean(
            f"{path}.orientation_matters", table.get("orientation_matters", False)
        ),
        rotationally_symmetric=_boolean(
            f"{path}.rotationally_symmetric", table.get("rotationally_symmetric", False)
        ),
        nominal_extents_m=(
            None
            if extents is None
            else _xyz(_numbers(f"{path}.nominal_extents_m", extents, 3, NON_NEGATIVE))
        ),
    )


def parse_support(name: str, raw: object) -> SupportInfo:
    """Validate one ``table_setting.supports.<name>`` table into :class:`SupportInfo`."""
    path = f"table_setting.supports.{name}"
    table = _table(path, raw, SUPPORT_KEYS)
    ppath = f"{path}.paddings_m"
    paddings = _table(ppath, _required(path, table, "paddings_m"), PADDING_KEYS)
    values = [
        NON_NEGATIVE.check(f"{ppath}.{k}", _required(ppath, paddings, k)) for k in PADDING_KEYS
    ]
    side = _choice(
        f"{path}.preferred_side", _required(path, table, "preferred_side"), SUPPORT_SIDES
    )
    return SupportInfo(name=name, paddings=SupportPaddings(*values), preferred_side=side)


def parse_placed(name: str, raw: object) -> PlacedTypeInfo:
    """Validate one ``table_setting.placed.<name>`` table into :class:`PlacedTypeInfo`."""
    path = f"table_setting.placed.{name}"
    table = _table(path, raw, PLACED_KEYS)
    values = {k: POSITIVE.check(f"{path}.{k}", _required(path, table, k)) for k in PLACED_KEYS}
    if values["min_slot_size_m"] > values["max_slot_size_m"]:
        raise KnowledgeValueError(
            f"{path}.min_slot_size_m",
            f"must be <= max_slot_size_m ({values['max_slot_size_m']!r}), "
            f"got {values['min_slot_size_m']!r}",
        )
    return PlacedTypeInfo(name=name, **values)


@dataclass(frozen=True)
class ParsedDocument:
    """The validated sections of a knowledge document (entry dicts in document order)."""

    settings: GlobalSettings
    types: dict[str, ObjectTypeInfo]
    supports: dict[str, SupportInfo]
    placed: dict[str, PlacedTypeInfo]


def parse_document(raw: object) -> ParsedDocument:
    """Validate a whole knowledge document (see the module docstring for its layout)."""
    doc = _table("", raw, TOP_LEVEL_KEYS)
    if "schema_version" in doc and doc["schema_version"] != SCHEMA_VERSION:
        raise KnowledgeValueError(
            "schema_version", f"must be {SCHEMA_VERSION}, got {doc['schema_version']!r}"
        )
    settings = parse_settings(_required("<top level>", doc, "settings"))
    types_table = _table("types", _required("<top level>", doc, "types"))
    ts = _table("table_setting", doc.get("table_setting", {}), TABLE_SETTING_KEYS)
    supports_table = _table("table_setting.supports", ts.get("supports", {}))
    placed_table = _table("table_setting.placed", ts.get("placed", {}))
    return ParsedDocument(
        settings=settings,
        types={_entry_name(f"types.{k}", k): parse_type(k, v) for k, v in types_table.items()},
        supports={
            _entry_name(f"table_setting.supports.{k}", k): parse_support(k, v)
            for k, v in supports_table.items()
        },
        placed={
            _entry_name(f"table_setting.placed.{k}", k): parse_placed(k, v)
            for k, v in placed_table.items()
        },
    )


# --- back to a document ----------------------------------------------------------------------


def type_to_table(info: ObjectTypeInfo) -> dict[str, Any]:
    """Return the document table of an object type (optional fields left out when unset)."""
    out: dict[str, Any] = {"shape": info.shape, "padding_m": info.padding_m}
    if info.shape == "complex" or info.handle_size_m:
        out["handle_size_m"] = info.handle_size_m
    if info.relation_threshold is not None:
        out["relation_threshold"] = info.relation_threshold
    out["orientation_matters"] = info.orientation_matters
    out["rotationally_symmetric"] = info.rotationally_symmetric
    if info.nominal_extents_m is not None:
        out["nominal_extents_m"] = list(info.nominal_extents_m)
    return out


def settings_to_table(settings: GlobalSettings) -> dict[str, Any]:
    """Return the document table of the global settings (pairs as lists)."""
    out: dict[str, Any] = {}
    for key in _SETTING_CHECKS:
        value = getattr(settings, key)
        out[key] = list(value) if isinstance(value, tuple) else value
    return out


def support_to_table(info: SupportInfo) -> dict[str, Any]:
    """Return the document table of a support."""
    return {
        "paddings_m": dict(zip(PADDING_KEYS, info.paddings, strict=True)),
        "preferred_side": info.preferred_side,
    }


def placed_to_table(info: PlacedTypeInfo) -> dict[str, Any]:
    """Return the document table of a placed type."""
    return {k: getattr(info, k) for k in PLACED_KEYS}
