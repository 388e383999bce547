"""The knowledge base: packaged defaults (thesis values), accessors, overrides, immutability."""

from __future__ import annotations

import dataclasses
import math

import pytest

from spatial_designators.errors import UnknownNameError
from spatial_designators.knowledge import (
    Knowledge,
    ObjectTypeInfo,
    SupportPaddings,
    deep_merge,
)


@pytest.fixture(scope="module")
def kb() -> Knowledge:
    return Knowledge.default()


def test_thesis_settings(kb):
    """Decisions table and reference 11.1: the 2012 values are the defaults."""
    s = kb.settings
    assert s.costmap_resolution_m == 0.01
    assert s.costmap_size_m == (7.0, 7.0)
    assert s.costmap_origin_m == (-3.5, -3.5)
    assert s.costmap_validator_threshold == 0.2
    assert s.directional_field_threshold == 0.0
    assert s.max_consecutive_rejections == 200
    assert s.relation_orientation_samples == 4
    assert s.relation_orientation_step_rad == pytest.approx(math.pi / 18, abs=1e-15)
    assert s.robot_orientation_samples == 5
    assert s.robot_orientation_step_rad == pytest.approx(math.pi / 18, abs=1e-15)
    assert s.near_width_factor == 1.0
    assert s.far_width_factor == 0.5
    assert s.near_gaussian_sigma_m == 1.0
    assert s.collision_padding_m == 0.01
    assert (s.default_placed_size_m, s.default_placed_padding_m) == (0.1, 0.1)
    assert (s.default_reference_size_m, s.default_reference_padding_m) == (0.1, 0.1)
    assert (s.costmap_padding_m, s.in_reach_distance_m, s.reach_minimal_distance_m) == (
        0.38,
        1.0,
        0.2,
    )
    assert s.board_thickness_m == 0.035


@pytest.mark.parametrize(
    ("name", "shape", "padding", "threshold"),
    [
        ("plate", "circle", 0.005, 0.8),
        ("fork", "rectangle", 0.005, 0.8),
        ("knife", "rectangle", 0.005, 0.8),
        ("mug", "complex", 0.01, 0.8),
        ("pot", "complex", 0.04, 0.85),
        ("bowl", "circle", 0.03, 0.9),
        ("mondamin", "oval", 0.01, 0.9),
        ("cup", "circle", 0.1, 0.8),
        ("spoon", "rectangle", 0.01, 0.8),
    ],
)
def test_thesis_object_types(kb, name, shape, padding, threshold):
    """Reference 11.2 (2012 column; HEAD values for cup and spoon, which 2012 lacked)."""
    info = kb.object_type(name)
    assert (info.name, info.shape, info.padding_m, info.relation_threshold) == (
        name,
        shape,
        padding,
        threshold,
    )
    assert not info.from_default


def test_handles_orientation_and_symmetry(kb):
    assert kb.object_type("mug").handle_size_m == 0.04
    assert kb.object_type("pot").handle_size_m == 0.12
    assert {t for t in kb.known_types() if kb.object_type(t).orientation_matters} == {
        "fork",
        "knife",
    }
    symmetric = {t for t in kb.known_types() if kb.object_type(t).rotationally_symmetric}
    assert symmetric == {"plate", "bowl", "cup", "bottle"}


def test_nominal_extents_match_the_tableware_models(kb):
    assert kb.object_type("plate").nominal_extents_m == (0.26, 0.26, 0.02)
    assert kb.object_type("fork").nominal_extents_m == (0.2, 0.027, 0.016)
    assert kb.object_type("knife").nominal_extents_m[:2] == (0.215, 0.021)
    assert kb.object_type("spoon").nominal_extents_m[:2] == (0.186, 0.04)
    assert kb.object_type("pot").nominal_extents_m is None


def test_unknown_type_raises_unless_default_allowed(kb):
    """The default type is never applied silently."""
    with pytest.raises(UnknownNameError) as e:
        kb.object_type("teapot")
    assert e.value.kind == "object type" and e.value.name == "teapot"
    assert "plate" in e.value.known and "default" not in e.value.known
    with pytest.raises(UnknownNameError, match="did you mean 'plate'"):
        kb.object_type("plat")
    info = kb.object_type("teapot", allow_default=True)
    assert info.from_default and info.name == "teapot"
    assert (info.shape, info.padding_m, info.relation_threshold) == ("rectangle", 0.01, 0.2)
    assert "default" not in kb.known_types()


def test_no_default_entry_means_no_fallback(kb):
    stripped = kb.merged_with({"types": {"default": None}})
    assert not stripped.has_default_type and kb.has_default_type
    with pytest.raises(UnknownNameError):
        stripped.object_type("teapot", allow_default=True)


def test_default_is_a_reserved_name(kb):
    with pytest.raises(UnknownNameError):
        kb.object_type("default")


def test_table_setting_for_our_kitchen(kb):
    ts = kb.table_setting("kitchen_island_surface", "plate")
    assert ts.paddings == SupportPaddings(0.03, 0.03, 0.03, 0.03)
    assert ts.preferred_side == "+"
    assert (ts.max_slot_size_m, ts.min_slot_size_m) == (0.8, 0.35)  # rows fit a 0.8 m counter
    assert ts.position_deviation_threshold_m == 0.03
    assert not ts.support_from_default and not ts.placed_from_default
    bowl = kb.table_setting("table_surface", "bowl")
    assert (bowl.max_slot_size_m, bowl.min_slot_size_m) == (0.6, 0.2)
    assert kb.table_setting("sink_area_surface", "plate").paddings == (0.03,) * 4
    assert set(kb.known_supports()) == {
        "kitchen_island_surface",
        "sink_area_surface",
        "table_surface",
    }


def test_table_setting_defaults_are_flagged(kb):
    ts = kb.table_setting("shelf", "saucer")
    assert ts.support_from_default and ts.placed_from_default
    assert ts.paddings == (0.0, 0.0, 0.0, 0.0) and ts.preferred_side == "+"
    assert (ts.max_slot_size_m, ts.min_slot_size_m) == (0.8, 0.5)
    with pytest.raises(UnknownNameError, match="kitchen_island_surface"):
        kb.table_setting("shelf", "plate", allow_default=False)
    with pytest.raises(UnknownNameError, match="plate"):
        kb.table_setting("table_surface", "saucer", allow_default=False)


def test_override_from_a_dict(kb):
    """HEAD's values by deep merge; the original is unchanged."""
    head = kb.merged_with(
        {
            "settings": {"far_width_factor": 5.0, "max_consecutive_rejections": 30},
            "types": {"fork": {"padding_m": 0.01}},
            "table_setting": {"placed": {"plate": {"position_deviation_threshold_m": 0.08}}},
        }
    )
    assert head.settings.far_width_factor == 5.0
    assert head.settings.max_consecutive_rejections == 30
    assert head.object_type("fork").padding_m == 0.01
    assert head.object_type("fork").orientation_matters  # untouched fields survive
    assert (
        head.table_setting("kitchen_island_surface", "plate").position_deviation_threshold_m == 0.08
    )
    assert kb.settings.far_width_factor == 0.5 and kb.object_type("fork").padding_m == 0.005


def test_override_from_a_file(kb, tmp_path):
    path = tmp_path / "head.toml"
    path.write_text(
        "[settings]\ncostmap_validator_threshold = 0.1\n"
        '[types.teapot]\nshape = "complex"\nhandle_size_m = 0.05\npadding_m = 0.02\n'
        "[table_setting.supports.kitchen_island_surface.paddings_m]\ny_plus = 0.8\n",
        encoding="utf-8",
    )
    merged = kb.merged_with(path)
    assert merged.settings.costmap_validator_threshold == 0.1
    assert merged.object_type("teapot").handle_size_m == 0.05
    island = merged.table_setting("kitchen_island_surface", "plate")
    assert island.paddings == SupportPaddings(0.03, 0.03, 0.8, 0.03)
    assert merged.merged_with(str(path)) == merged


def test_complete_file_round_trip(kb, tmp_path):
    """A complete document written as TOML loads to equal knowledge."""
    lines = []
    doc = kb.to_dict()
    lines.append(f"schema_version = {doc['schema_version']}")
    lines.append("[settings]")
    for k, v in doc["settings"].items():
        lines.append(f"{k} = {v!r}")
    for name, t in doc["types"].items():
        lines.append(f"[types.{name}]")
        for k, v in t.items():
            lines.append(f"{k} = {_toml(v)}")
    for name, t in doc["table_setting"]["supports"].items():
        lines.append(f"[table_setting.supports.{name}]")
        pads = ", ".join(f"{k} = {v!r}" for k, v in t["paddings_m"].items())
        lines.append(f"paddings_m = {{ {pads} }}")
        lines.append(f'preferred_side = "{t["preferred_side"]}"')
    for name, t in doc["table_setting"]["placed"].items():
        lines.append(f"[table_setting.placed.{name}]")
        for k, v in t.items():
            lines.append(f"{k} = {v!r}")
    path = tmp_path / "full.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert Knowledge.from_file(path) == kb


def _toml(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    return repr(v)


def test_dict_round_trip(kb):
    assert Knowledge.from_dict(kb.to_dict()) == kb
    assert kb.merged_with(kb) == kb
    assert Knowledge.default() == kb


def test_with_type_adds_and_updates(kb):
    more = kb.with_type("teapot", shape="complex", handle_size_m=0.05, padding_m=0.02)
    assert more.object_type("teapot") == ObjectTypeInfo("teapot", "complex", 0.02, 0.05)
    assert "teapot" in more.known_types() and "teapot" not in kb.known_types()
    spoon = kb.with_type("spoon", orientation_matters=True).object_type("spoon")
    assert spoon.orientation_matters and spoon.padding_m == 0.01
    no_thr = kb.with_type("spoon", relation_threshold=None).object_type("spoon")
    assert no_thr.relation_threshold is None


def test_knowledge_is_immutable(kb):
    with pytest.raises(dataclasses.FrozenInstanceError):
        kb.settings = None
    with pytest.raises(TypeError):
        kb.types["plate"] = None
    with pytest.raises(dataclasses.FrozenInstanceError):
        kb.object_type("plate").padding_m = 1.0
    doc = kb.to_dict()
    doc["settings"]["far_width_factor"] = 99.0
    assert kb.settings.far_width_factor == 0.5
    hash(kb)


def test_deep_merge_semantics():
    base = {"a": {"b": 1, "c": [1, 2]}, "d": 2}
    out = deep_merge(base, {"a": {"c": [3], "e": 4}, "d": None})
    assert out == {"a": {"b": 1, "c": [3], "e": 4}}
    assert base == {"a": {"b": 1, "c": [1, 2]}, "d": 2}
