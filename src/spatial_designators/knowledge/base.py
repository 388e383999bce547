"""The knowledge base: validated, immutable data loaded from TOML (or dicts).

Example::

    kb = Knowledge.default()
    kb.object_type("plate").padding_m                      # 0.005
    kb.table_setting("kitchen_island_surface", "plate")    # paddings, side, slot sizes
    kb2 = kb.merged_with({"settings": {"far_width_factor": 5.0}})   # HEAD's value
    kb3 = kb.with_type("teapot", shape="complex", handle_size_m=0.05, padding_m=0.02)

A :class:`Knowledge` never changes; overrides return a new one. The document layout is
described in :mod:`spatial_designators.knowledge.schema` and shown by ``default.toml``.

Fallback entries are named ``default``. The ``default`` object type is **not** applied
silently: :meth:`Knowledge.object_type` raises :class:`~spatial_designators.errors.UnknownNameError`
for an unknown type unless called with ``allow_default=True`` (and the result then has
``from_default=True``). The table-setting ``default`` entries (CRAM HEAD's fallbacks) apply
unless ``allow_default=False``; the result records whether they did.
"""

from __future__ import annotations

import copy
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import UnknownNameError
from .model import (
    DEFAULT_ENTRY,
    GlobalSettings,
    ObjectTypeInfo,
    PlacedTypeInfo,
    SupportInfo,
    TableSettingInfo,
)
from .schema import (
    SCHEMA_VERSION,
    KnowledgeValueError,
    parse_document,
    placed_to_table,
    settings_to_table,
    support_to_table,
    type_to_table,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10: the same parser, packaged
    import tomli as tomllib

DEFAULT_FILE = "default.toml"
"""The name of the packaged default knowledge file (in this package's folder)."""


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """Return ``base`` updated by ``override``, recursively; neither input is modified.

    Tables (mappings) merge key by key; any other value (numbers, strings, lists) replaces the
    base value; an override value of None deletes the key.
    """
    out = copy.deepcopy(dict(base))
    for key, value in override.items():
        if value is None:
            out.pop(key, None)
        elif isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def read_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a TOML file into a dict; a syntax error raises :class:`KnowledgeValueError`.

    Raises:
        OSError: When the file cannot be read.
    """
    p = Path(path)
    text = p.read_text(encoding="utf-8")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise KnowledgeValueError(str(p), f"not valid TOML: {e}") from e


@dataclass(frozen=True)
class Knowledge:
    """Validated knowledge: global settings, object types and table-setting entries.

    Build it with :meth:`default`, :meth:`from_file` or :meth:`from_dict` (which validate),
    not with the constructor. The mappings include the ``default`` entries; they are
    read-only.

    Attributes:
        settings: The global numbers.
        types: Object type name -> info.
        supports: Support name -> table-setting info.
        placed: Placed object type -> table-setting slot info.
    """

    settings: GlobalSettings
    types: Mapping[str, ObjectTypeInfo] = field(hash=False)
    supports: Mapping[str, SupportInfo] = field(hash=False)
    placed: Mapping[str, PlacedTypeInfo] = field(hash=False)

    def __post_init__(self) -> None:
        for name in ("types", "supports", "placed"):
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))

    # --- construction ------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, document: Mapping[str, Any]) -> Knowledge:
        """Validate a complete knowledge document given as nested dicts.

        Raises:
            KnowledgeValueError: A value is missing, mistyped or out of range (names the field).
            UnknownKnowledgeKeyError: A key is not in the schema (suggests the closest one).
        """
        doc = parse_document(document)
        return cls(doc.settings, doc.types, doc.supports, doc.placed)

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Knowledge:
        """Load and validate a complete knowledge document from a TOML file."""
        return cls.from_dict(read_toml(path))

    @classmethod
    def default(cls) -> Knowledge:
        """Load the packaged default knowledge (thesis values; see ``default.toml``)."""
        text = resources.files(__package__).joinpath(DEFAULT_FILE).read_text(encoding="utf-8")
        return cls.from_dict(tomllib.loads(text))

    def to_dict(self) -> dict[str, Any]:
        """Return the knowledge as a fresh document dict; ``from_dict(k.to_dict()) == k``."""
        return {
            "schema_version": SCHEMA_VERSION,
            "settings": settings_to_table(self.settings),
            "types": {k: type_to_table(v) for k, v in self.types.items()},
            "table_setting": {
                "supports": {k: support_to_table(v) for k, v in self.supports.items()},
                "placed": {k: placed_to_table(v) for k, v in self.placed.items()},
            },
        }

    def merged_with(
        self, other: Knowledge | Mapping[str, Any] | str | os.PathLike[str]
    ) -> Knowledge:
        """Return this knowledge overridden by ``other`` (a deep merge, see :func:`deep_merge`).

        Args:
            other: A partial document as a dict, the path of a partial TOML document, or another
                :class:`Knowledge` (whose entries then all override).

        Raises:
            KnowledgeValueError, UnknownKnowledgeKeyError: The merged document is invalid.
        """
        if isinstance(other, Knowledge):
            overrides = other.to_dict()
        elif isinstance(other, Mapping):
            overrides = dict(other)
        else:
            overrides = read_toml(other)
        return Knowledge.from_dict(deep_merge(self.to_dict(), overrides))

    def with_type(self, name: str, **fields: Any) -> Knowledge:
        """Return this knowledge with object type ``name`` added or updated.

        The keyword arguments are the fields of the ``types.<name>`` table (``shape``,
        ``padding_m``, ``handle_size_m``, ``relation_threshold``, ``orientation_matters``,
        ``rotationally_symmetric``, ``nominal_extents_m``); they update an existing entry
        field by field (None removes an optional field) or make a new one, which then needs
        at least ``shape`` and ``padding_m``.
        """
        return self.merged_with({"types": {name: fields}})

    # --- accessors ---------------------------------------------------------------------------

    def known_types(self) -> tuple[str, ...]:
        """Return the names of the object types, sorted, without the ``default`` entry."""
        return tuple(sorted(k for k in self.types if k != DEFAULT_ENTRY))

    def known_supports(self) -> tuple[str, ...]:
        """Return the names of the table-setting supports, sorted, without ``default``."""
        return tuple(sorted(k for k in self.supports if k != DEFAULT_ENTRY))

    @property
    def has_default_type(self) -> bool:
        """Whether there is a ``default`` object type entry for ``allow_default=True``."""
        return DEFAULT_ENTRY in self.types

    def object_type(self, name: str, allow_default: bool = False) -> ObjectTypeInfo:
        """Return the knowledge about object type ``name``.

        Args:
            name: An object type such as ``"plate"``.
            allow_default: For an unknown name, hand out the ``default`` entry (renamed to
                ``name``, with ``from_default=True``) instead of raising.

        Raises:
            UnknownNameError: ``name`` is unknown (and no default is allowed or present); the
                message lists the known types.
        """
        info = self.types.get(name) if name != DEFAULT_ENTRY else None
        if info is not None:
            return info
        default = self.types.get(DEFAULT_ENTRY)
        if allow_default and default is not None:
            return replace(default, name=name, from_default=True)
        raise UnknownNameError("object type", name, self.known_types())

    def table_setting(
        self, support: str, placed_type: str, allow_default: bool = True
    ) -> TableSettingInfo:
        """Return the table-setting parameters for placing ``placed_type`` objects on ``support``.

        Args:
            support: The support surface name, e.g. ``"kitchen_island_surface"``.
            placed_type: The type of the objects laid out, e.g. ``"plate"``.
            allow_default: Use the ``default`` support / placed entries for unknown names
                (CRAM HEAD's behaviour); otherwise raise.

        Raises:
            UnknownNameError: A name is unknown and no default applies.
        """
        support_info, support_default = self._entry(
            self.supports, support, "support", allow_default
        )
        placed_info, placed_default = self._entry(
            self.placed, placed_type, "table-setting object type", allow_default
        )
        return TableSettingInfo(
            support=support,
            placed_type=placed_type,
            paddings=support_info.paddings,
            preferred_side=support_info.preferred_side,
            max_slot_size_m=placed_info.max_slot_size_m,
            min_slot_size_m=placed_info.min_slot_size_m,
            position_deviation_threshold_m=placed_info.position_deviation_threshold_m,
            support_from_default=support_default,
            placed_from_default=placed_default,
        )

    @staticmethod
    def _entry(
        table: Mapping[str, Any], name: str, kind: str, allow_default: bool
    ) -> tuple[Any, bool]:
        if name != DEFAULT_ENTRY and name in table:
            return table[name], False
        if allow_default and DEFAULT_ENTRY in table:
            return table[DEFAULT_ENTRY], True
        raise UnknownNameError(kind, name, [k for k in table if k != DEFAULT_ENTRY])
