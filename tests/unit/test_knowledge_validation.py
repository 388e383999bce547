"""Knowledge validation: every bad value names its field path; typos get suggestions."""

from __future__ import annotations

import math

import pytest

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.knowledge import (
    Knowledge,
    KnowledgeValueError,
    UnknownKnowledgeKeyError,
)


@pytest.fixture(scope="module")
def kb() -> Knowledge:
    return Knowledge.default()


def _field_error(kb, overrides):
    with pytest.raises(KnowledgeValueError) as e:
        kb.merged_with(overrides)
    assert isinstance(e.value, InvalidInputError)
    return e.value


def test_nan_padding_names_the_field(kb):
    err = _field_error(kb, {"types": {"plate": {"padding_m": math.nan}}})
    assert err.field == "types.plate.padding_m"
    assert str(err) == "types.plate.padding_m: must be a finite number >= 0, got nan"


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"types": {"plate": {"padding_m": -0.01}}}, "types.plate.padding_m"),
        ({"types": {"plate": {"padding_m": math.inf}}}, "types.plate.padding_m"),
        ({"types": {"plate": {"padding_m": "0.1"}}}, "types.plate.padding_m"),
        ({"types": {"plate": {"padding_m": True}}}, "types.plate.padding_m"),
        ({"types": {"plate": {"relation_threshold": 1.2}}}, "types.plate.relation_threshold"),
        ({"types": {"fork": {"orientation_matters": 1}}}, "types.fork.orientation_matters"),
        ({"types": {"plate": {"nominal_extents_m": [0.1, 0.1]}}}, "types.plate.nominal_extents_m"),
        (
            {"types": {"plate": {"nominal_extents_m": [0.1, -1, 0.1]}}},
            "types.plate.nominal_extents_m[1]",
        ),
        ({"types": {"plate": {"shape": "complex"}}}, "types.plate.handle_size_m"),
        ({"types": {"teapot": {"shape": "circle"}}}, "types.teapot.padding_m"),
        ({"types": {"plate": "circle"}}, "types.plate"),
        ({"types": {"two words": {"shape": "circle", "padding_m": 0.1}}}, "types.two words"),
        ({"settings": {"costmap_resolution_m": 0.0}}, "settings.costmap_resolution_m"),
        ({"settings": {"costmap_size_m": [7.0]}}, "settings.costmap_size_m"),
        ({"settings": {"costmap_origin_m": [0.0, math.nan]}}, "settings.costmap_origin_m[1]"),
        ({"settings": {"max_consecutive_rejections": 2.5}}, "settings.max_consecutive_rejections"),
        (
            {"settings": {"relation_orientation_samples": 0}},
            "settings.relation_orientation_samples",
        ),
        (
            {"settings": {"directional_field_threshold": -0.2}},
            "settings.directional_field_threshold",
        ),
        (
            {"table_setting": {"supports": {"table_surface": {"paddings_m": {"x_plus": -1.0}}}}},
            "table_setting.supports.table_surface.paddings_m.x_plus",
        ),
        (
            {"table_setting": {"supports": {"shelf": {"preferred_side": "+"}}}},
            "table_setting.supports.shelf.paddings_m",
        ),
        (
            {"table_setting": {"supports": {"table_surface": {"preferred_side": "left"}}}},
            "table_setting.supports.table_surface.preferred_side",
        ),
        (
            {"table_setting": {"placed": {"plate": {"min_slot_size_m": 0.9}}}},
            "table_setting.placed.plate.min_slot_size_m",
        ),
        (
            {"table_setting": {"placed": {"plate": {"position_deviation_threshold_m": 0.0}}}},
            "table_setting.placed.plate.position_deviation_threshold_m",
        ),
        ({"schema_version": 2}, "schema_version"),
    ],
)
def test_bad_values_name_their_field(kb, overrides, field):
    assert _field_error(kb, overrides).field == field


def test_unknown_shape_lists_the_valid_ones(kb):
    err = _field_error(kb, {"types": {"plate": {"shape": "disc"}}})
    assert err.field == "types.plate.shape"
    for shape in ("circle", "rectangle", "oval", "complex"):
        assert f"'{shape}'" in str(err)


@pytest.mark.parametrize(
    ("overrides", "field", "suggestion"),
    [
        ({"typs": {}}, "typs", "types"),
        ({"setings": {}}, "setings", "settings"),
        (
            {"settings": {"far_width_facter": 5.0}},
            "settings.far_width_facter",
            "settings.far_width_factor",
        ),
        ({"types": {"plate": {"padding": 0.1}}}, "types.plate.padding", "types.plate.padding_m"),
        ({"table_setting": {"suports": {}}}, "table_setting.suports", "table_setting.supports"),
        (
            {"table_setting": {"supports": {"table_surface": {"paddings_m": {"x_pluss": 0.1}}}}},
            "table_setting.supports.table_surface.paddings_m.x_pluss",
            "table_setting.supports.table_surface.paddings_m.x_plus",
        ),
    ],
)
def test_unknown_keys_suggest_the_closest(kb, overrides, field, suggestion):
    with pytest.raises(UnknownKnowledgeKeyError) as e:
        kb.merged_with(overrides)
    assert isinstance(e.value, UnknownNameError)
    assert e.value.field == field
    assert f"did you mean '{suggestion}'" in str(e.value)


def test_missing_sections_and_settings():
    with pytest.raises(KnowledgeValueError, match="settings: is required"):
        Knowledge.from_dict({"types": {}})
    doc = Knowledge.default().to_dict()
    del doc["settings"]["near_width_factor"]
    with pytest.raises(KnowledgeValueError) as e:
        Knowledge.from_dict(doc)
    assert e.value.field == "settings.near_width_factor"


def test_minimal_document_is_enough():
    """Table setting is optional; types may be empty."""
    doc = Knowledge.default().to_dict()
    small = Knowledge.from_dict({"settings": doc["settings"], "types": {}})
    assert small.known_types() == () and small.known_supports() == ()
    with pytest.raises(UnknownNameError):
        small.table_setting("table_surface", "plate")


def test_toml_syntax_error_names_the_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[settings\n", encoding="utf-8")
    with pytest.raises(KnowledgeValueError) as e:
        Knowledge.from_file(path)
    assert e.value.field == str(path)
    assert "not valid TOML" in str(e.value)


def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        Knowledge.from_file(tmp_path / "nope.toml")
