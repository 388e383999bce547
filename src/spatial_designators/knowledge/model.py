"""The values the knowledge base hands out: frozen dataclasses, one per kind of entry.

These are plain values. They are built (and validated, with field paths in the messages) by
:class:`~spatial_designators.knowledge.base.Knowledge`; build them through it rather than by
hand.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from ..typing import SHAPE_CLASSES as SHAPE_CLASSES
from ..typing import SUPPORT_SIDES as SUPPORT_SIDES
from ..typing import ShapeClass as ShapeClass
from ..typing import SupportSide as SupportSide

DEFAULT_ENTRY = "default"
"""The reserved entry name of the fallback entries (``[types.default]`` and friends)."""


@dataclass(frozen=True)
class ObjectTypeInfo:
    """What the knowledge base says about one object type (reference 11.2).

    Attributes:
        name: The type name as asked for (``"plate"``).
        shape: Shape class for the size rule of reference 5.4.
        padding_m: Free space kept around the object by near / far-from, metres (>= 0).
        handle_size_m: Handle length subtracted from the x-extent of a ``complex`` object,
            metres (>= 0); 0 and unused for the other shape classes.
        relation_threshold: Minimum normalised costmap value (value / max, in [0, 1]) the
            spatial-relation validator (9.2) requires of a pose for this object; None: no
            threshold, the validator accepts.
        orientation_matters: Whether a relation designator for this object gets a
            support-aligned orientation (8.2; fork and knife in the thesis).
        rotationally_symmetric: Whether every yaw looks the same; such objects keep yaw 0.
        nominal_extents_m: Nominal axis-aligned extents ``(x, y, z)`` of the object in its own
            frame, metres, or None. The world supplies real extents; these are for worlds
            without a model of the object.
        from_default: True when this is the ``default`` entry handed out for an unknown name
            (only with ``allow_default=True``).
    """

    name: str
    shape: ShapeClass
    padding_m: float
    handle_size_m: float = 0.0
    relation_threshold: float | None = None
    orientation_matters: bool = False
    rotationally_symmetric: bool = False
    nominal_extents_m: tuple[float, float, float] | None = None
    from_default: bool = False


class SupportPaddings(NamedTuple):
    """Margins (metres, >= 0) kept free on the four sides of a support, in its own frame.

    The support frame has x towards the support's back and y towards its left (reference 5).
    The tuple order ``(x_plus_m, x_minus_m, y_plus_m, y_minus_m)`` is the one
    :func:`~spatial_designators.relations.slots.slot_points` takes.
    """

    x_plus_m: float
    x_minus_m: float
    y_plus_m: float
    y_minus_m: float


@dataclass(frozen=True)
class SupportInfo:
    """Table-setting knowledge about one support surface (reference 11.3).

    Attributes:
        name: The support name (``"kitchen_island_surface"``).
        paddings: Margins kept free of slots.
        preferred_side: Side of the short axis whose row of slots is filled first.
    """

    name: str
    paddings: SupportPaddings
    preferred_side: SupportSide


@dataclass(frozen=True)
class PlacedTypeInfo:
    """Table-setting knowledge about one type of placed object (reference 11.3).

    Attributes:
        name: The placed object type (``"plate"``).
        max_slot_size_m: Largest spacing of neighbouring slots along the long axis, metres.
        min_slot_size_m: Smallest slot length; bounds the number of slots, metres.
        position_deviation_threshold_m: Radius of the disc around each slot point where the
            object may be placed, metres.
    """

    name: str
    max_slot_size_m: float
    min_slot_size_m: float
    position_deviation_threshold_m: float


@dataclass(frozen=True)
class TableSettingInfo:
    """Everything the slot cost function needs for one support and one placed type.

    Attributes:
        support: The support name as asked for.
        placed_type: The placed object type as asked for.
        paddings: Margins of the support, metres.
        preferred_side: The side filled first.
        max_slot_size_m: Largest slot spacing, metres.
        min_slot_size_m: Smallest slot length, metres.
        position_deviation_threshold_m: Slot disc radius, metres.
        support_from_default: True when the support's values come from the ``default`` entry.
        placed_from_default: True when the placed type's values come from the ``default`` entry.
    """

    support: str
    placed_type: str
    paddings: SupportPaddings
    preferred_side: SupportSide
    max_slot_size_m: float
    min_slot_size_m: float
    position_deviation_threshold_m: float
    support_from_default: bool = False
    placed_from_default: bool = False


@dataclass(frozen=True)
class GlobalSettings:
    """Numbers that hold for every designator (reference 2.1, 9, 10, 11.1).

    Attributes:
        costmap_resolution_m: Side of a costmap cell, metres.
        costmap_size_m: Costmap extent ``(width along x, height along y)``, metres.
        costmap_origin_m: Minimum corner ``(x, y)`` of the costmap, metres.
        costmap_padding_m: Free space kept around the environment by robot-pose costmaps, m.
        manipulation_padding_m: The same for manipulation (reach) designators, metres.
        in_reach_distance_m: Largest base-to-target distance of reach designators, metres.
        reach_minimal_distance_m: Smallest base-to-target distance of reach designators, m.
        visibility_costmap_size_m: Radius of the visibility costmap window, metres.
        board_thickness_m: Thickness of a container's bottom board (``in`` heights), metres.
        costmap_validator_threshold: A pose is accepted when value / max > this (9.1), in [0, 1].
        directional_field_threshold: ``|cos|`` below which the directional field is 0 (5.3),
            in [0, 1].
        max_consecutive_rejections: Rejected candidates in a row tolerated before a designator
            fails (10.2).
        relation_orientation_samples: Orientation samples of relation designators (8.2).
        relation_orientation_step_rad: Step between them, radians.
        robot_orientation_samples: Orientation samples of robot-pose designators (7.1).
        robot_orientation_step_rad: Step between them, radians.
        near_width_factor: Width factor ``k`` of the near annulus (5.4).
        far_width_factor: Width factor ``k`` of the far-from annulus (5.4).
        near_gaussian_sigma_m: Standard deviation of the near gaussian, metres.
        collision_padding_m: Padding of the collision costmap, metres.
        default_placed_size_m: Size assumed for the placed object of a relation without
            ``for``, metres.
        default_placed_padding_m: Padding assumed for it, metres.
        default_reference_size_m: Size assumed for a reference that is a location, metres.
        default_reference_padding_m: Padding assumed for it, metres.
        directional_cone_rad: Half-angle of the cone around a directional relation's axis in
            which it holds (``describe``, the ``relations-hold`` validator), radians.
        relation_holds_threshold: The score at or above which a relation holds, in (0, 1].
        facing_tolerance_rad: How far the object's +x may point off the reference and still
            ``facing`` it, radians.
        aligned_tolerance_rad: How far the yaws of ``aligned-with`` objects may differ, rad.
        aligned_offset_m: How far off the row's line an ``aligned-with`` object may be, m.
    """

    costmap_resolution_m: float
    costmap_size_m: tuple[float, float]
    costmap_origin_m: tuple[float, float]
    costmap_padding_m: float
    manipulation_padding_m: float
    in_reach_distance_m: float
    reach_minimal_distance_m: float
    visibility_costmap_size_m: float
    board_thickness_m: float
    costmap_validator_threshold: float
    directional_field_threshold: float
    max_consecutive_rejections: int
    relation_orientation_samples: int
    relation_orientation_step_rad: float
    robot_orientation_samples: int
    robot_orientation_step_rad: float
    near_width_factor: float
    far_width_factor: float
    near_gaussian_sigma_m: float
    collision_padding_m: float
    default_placed_size_m: float
    default_placed_padding_m: float
    default_reference_size_m: float
    default_reference_padding_m: float
    directional_cone_rad: float = 1.0471975511965976
    relation_holds_threshold: float = 0.5
    facing_tolerance_rad: float = 0.2617993877991494
    aligned_tolerance_rad: float = 0.17453292519943295
    aligned_offset_m: float = 0.03
