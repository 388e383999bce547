"""The knowledge base as fact texts for the rule engine.

:func:`knowledge_facts` turns a :class:`~spatial_designators.knowledge.base.Knowledge` into
s-expression facts (one ground term per string, no ``<-``), named after CRAM's predicates
where CRAM had one. Numbers print as the shortest text that reads back to the same float;
metres and radians throughout. The list, in its (deterministic) order:

Global settings, one fact each::

    (costmap-resolution 0.01)                       ; m per cell
    (costmap-size 7.0 7.0)                          ; width (x), height (y), m
    (costmap-origin -3.5 -3.5)                      ; minimum corner, m
    (costmap-padding 0.38)  (costmap-manipulation-padding 0.38)
    (costmap-in-reach-distance 1.0)  (costmap-reach-minimal-distance 0.2)
    (visibility-costmap-size 3.0)  (board-thickness 0.035)
    (costmap-valid-solution-threshold 0.2)          ; costmap validator, value / max
    (potential-field-threshold 0.0)                 ; directional field |cos| cut-off
    (max-consecutive-rejections 200)
    (relation-orientation-samples 4)  (relation-orientation-sample-step 0.1745...)
    (robot-orientation-samples 5)  (robot-orientation-sample-step 0.1745...)
    (costmap-width-in-obj-size-percentage-near 1.0)
    (costmap-width-in-obj-size-percentage-far 0.5)
    (near-costmap-gauss-std 1.0)  (collision-costmap-padding-in-meters 0.01)
    (default-placed-object-size 0.1)  (default-placed-object-padding 0.1)
    (default-reference-object-size 0.1)  (default-reference-object-padding 0.1)

Per object type ``T`` (sorted by name; optional facts only when they hold)::

    (known-object-type T)
    (object-shape T circle|rectangle|oval|complex)
    (object-handle-size T 0.04)                     ; complex shapes only
    (object-padding T 0.005)
    (object-costmap-threshold T 0.8)                ; when the type has a threshold
    (orientation-matters T)
    (rotationally-symmetric T)
    (object-nominal-extents T 0.26 0.26 0.02)       ; x, y, z, m

Per table-setting support ``S`` and placed type ``P`` (sorted)::

    (table-setting-paddings S x+ x- y+ y-)          ; m, support frame
    (preferred-supporting-object-side S +)          ; + or -
    (max-slot-size P 0.8)  (min-slot-size P 0.5)  (position-deviation-threshold P 0.03)

The ``default`` entries become separate predicates, so that enumerating ``(known-object-type ?t)``
or ``(object-shape ?t ?s)`` never yields a pseudo-type ``default``; rules fall back on them
explicitly (e.g. a clause that tries ``(max-slot-size ?p ?v)`` first and cuts)::

    (default-object-shape rectangle)  (default-object-padding 0.01)
    (default-object-handle-size 0.0)  (default-object-costmap-threshold 0.2)
    (default-table-setting-paddings 0.0 0.0 0.0 0.0)  (default-preferred-supporting-object-side +)
    (default-max-slot-size 0.8)  (default-min-slot-size 0.5)
    (default-position-deviation-threshold 0.03)
"""

from __future__ import annotations

from collections.abc import Iterable

from .base import Knowledge
from .model import DEFAULT_ENTRY, ObjectTypeInfo

_SETTING_FACTS = (
    ("costmap-resolution", "costmap_resolution_m"),
    ("costmap-size", "costmap_size_m"),
    ("costmap-origin", "costmap_origin_m"),
    ("costmap-padding", "costmap_padding_m"),
    ("costmap-manipulation-padding", "manipulation_padding_m"),
    ("costmap-in-reach-distance", "in_reach_distance_m"),
    ("costmap-reach-minimal-distance", "reach_minimal_distance_m"),
    ("visibility-costmap-size", "visibility_costmap_size_m"),
    ("board-thickness", "board_thickness_m"),
    ("costmap-valid-solution-threshold", "costmap_validator_threshold"),
    ("potential-field-threshold", "directional_field_threshold"),
    ("max-consecutive-rejections", "max_consecutive_rejections"),
    ("relation-orientation-samples", "relation_orientation_samples"),
    ("relation-orientation-sample-step", "relation_orientation_step_rad"),
    ("robot-orientation-samples", "robot_orientation_samples"),
    ("robot-orientation-sample-step", "robot_orientation_step_rad"),
    ("costmap-width-in-obj-size-percentage-near", "near_width_factor"),
    ("costmap-width-in-obj-size-percentage-far", "far_width_factor"),
    ("near-costmap-gauss-std", "near_gaussian_sigma_m"),
    ("collision-costmap-padding-in-meters", "collision_padding_m"),
    ("default-placed-object-size", "default_placed_size_m"),
    ("default-placed-object-padding", "default_placed_padding_m"),
    ("default-reference-object-size", "default_reference_size_m"),
    ("default-reference-object-padding", "default_reference_padding_m"),
)
"""(predicate, GlobalSettings attribute) of the settings facts, in output order."""


def _text(value: object) -> str:
    """Format a fact argument: ints as ints, floats by repr (round-trips), names as they are."""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _fact(predicate: str, *args: object) -> str:
    return "(" + " ".join([predicate, *(_text(a) for a in args)]) + ")"


def _flatten(value: object) -> Iterable[object]:
    return value if isinstance(value, tuple) else (value,)


def _type_facts(name: str, info: ObjectTypeInfo) -> list[str]:
    out = [
        _fact("known-object-type", name),
        _fact("object-shape", name, info.shape),
    ]
    if info.shape == "complex":
        out.append(_fact("object-handle-size", name, info.handle_size_m))
    out.append(_fact("object-padding", name, info.padding_m))
    if info.relation_threshold is not None:
        out.append(_fact("object-costmap-threshold", name, info.relation_threshold))
    if info.orientation_matters:
        out.append(_fact("orientation-matters", name))
    if info.rotationally_symmetric:
        out.append(_fact("rotationally-symmetric", name))
    if info.nominal_extents_m is not None:
        out.append(_fact("object-nominal-extents", name, *info.nominal_extents_m))
    return out


def _default_type_facts(info: ObjectTypeInfo) -> list[str]:
    out = [
        _fact("default-object-shape", info.shape),
        _fact("default-object-padding", info.padding_m),
        _fact("default-object-handle-size", info.handle_size_m),
    ]
    if info.relation_threshold is not None:
        out.append(_fact("default-object-costmap-threshold", info.relation_threshold))
    return out


def knowledge_facts(knowledge: Knowledge) -> list[str]:
    """Return the knowledge as s-expression fact texts (see the module docstring).

    The result is a fresh list in a fixed order: settings, object types, supports, placed
    types (entries sorted by name, each ``default`` entry after the named ones); equal
    knowledge gives equal lists.
    """
    s = knowledge.settings
    facts = [_fact(pred, *_flatten(getattr(s, attr))) for pred, attr in _SETTING_FACTS]

    for name in knowledge.known_types():
        facts += _type_facts(name, knowledge.types[name])
    if DEFAULT_ENTRY in knowledge.types:
        facts += _default_type_facts(knowledge.types[DEFAULT_ENTRY])

    for name in knowledge.known_supports():
        support = knowledge.supports[name]
        facts.append(_fact("table-setting-paddings", name, *support.paddings))
        facts.append(_fact("preferred-supporting-object-side", name, support.preferred_side))
    if DEFAULT_ENTRY in knowledge.supports:
        support = knowledge.supports[DEFAULT_ENTRY]
        facts.append(_fact("default-table-setting-paddings", *support.paddings))
        facts.append(_fact("default-preferred-supporting-object-side", support.preferred_side))

    placed_names = sorted(k for k in knowledge.placed if k != DEFAULT_ENTRY)
    for name in placed_names:
        placed = knowledge.placed[name]
        facts.append(_fact("max-slot-size", name, placed.max_slot_size_m))
        facts.append(_fact("min-slot-size", name, placed.min_slot_size_m))
        facts.append(
            _fact("position-deviation-threshold", name, placed.position_deviation_threshold_m)
        )
    if DEFAULT_ENTRY in knowledge.placed:
        placed = knowledge.placed[DEFAULT_ENTRY]
        facts.append(_fact("default-max-slot-size", placed.max_slot_size_m))
        facts.append(_fact("default-min-slot-size", placed.min_slot_size_m))
        facts.append(
            _fact("default-position-deviation-threshold", placed.position_deviation_threshold_m)
        )
    return facts
