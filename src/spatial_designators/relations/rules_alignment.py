"""``aligned-with R`` and ``facing R``: relations about the placed object's yaw.

``(aligned-with R)`` (a row of cups, cutlery in a row): the same yaw as R, and on the **row
line** through R's centre (the centre of its bounding box) parallel to the edge of R's support
closest to R. That edge is the one the directional relations' viewer stands at
(:func:`~.orientation.viewer_yaw_rad` at R's centre: the viewer faces
into the support, the row runs across the viewer's line of sight, so ``left-of`` and
``right-of`` R lie along it). A reference on no surface is seen from the world's front, as by
the directional relations (a viewer facing world +x): its row runs along world y.

* costmap: 1 on the band ``|lateral offset| <= aligned_offset_m`` (knowledge, 0.03 m) around
  the row line, else 0; the object's bounding-box centre is what must lie on it (the
  validators evaluate cost functions there). Nearness along the row is not part of it:
  combine with ``near`` or ``next-to``;
* orientation: R's yaw, exactly one (the knowledge's orientation samples, +-10 deg, are the
  tolerance itself, where the yaw factor of the score is 0.5, so a sampled yaw would fail with
  any lateral offset). A rotationally symmetric R has no yaw to copy: the other rules decide
  (a fork keeps its support-edge yaw, any other object yaw 0);
* score: ``soft_at_most(offset, aligned_offset_m) * soft_at_most(dyaw, aligned_tolerance_rad)``
  with ``dyaw`` the yaw difference modulo the pair's symmetry period (:func:`yaw_period_rad`):
  ignored when either object is rotationally symmetric (cup, plate), modulo pi when neither
  object's orientation matters and neither has a handle (a box turned by half a turn looks the
  same), modulo 2 pi otherwise (fork, knife; a mug's handle).

``(facing R)`` turns the placed object so that its +x axis points at R; it places nothing
(``locating`` False), so it needs a position from another relation or an ``(on S)``. R is an
object (its bounding-box centre), ``robot`` (the world robot's base position) or a point
``(x y)`` in the world, m (a ``(x y z)`` ignores z, as ``(viewpoint V)`` does).

* costmap: no cost function; a designator whose only relations are ``facing`` (no ``on``, no
  position relation) is an :class:`~spatial_designators.errors.InvalidInputError`;
* orientation: for each cell, the one yaw ``atan2(R - cell)`` measured from the object's frame
  origin (the axis starts there; a mug's frame is its body's centre, its handle on +x);
* score: ``soft_at_most(angle between the +x axis and the direction from the frame origin to
  R, facing_tolerance_rad)`` (knowledge, 15 deg), for every object alike: a rotationally
  symmetric one faces where its frame's +x points.

Units: metres and radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import FunctionCost
from ..errors import InvalidInputError
from ..pose import Quaternion, normalize_angle, quaternion_from_yaw
from .context import ReferenceInfo, RelationContext
from .contract import Relation, Subject, angle_between, refuse_itself, soft_at_most
from .orientation import viewer_yaw_rad
from .rules_directional import viewer_xy

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator
    from ..knowledge import ObjectTypeInfo
    from ..typing import OrientationGenerator

#: Evaluation order of the row band: thin and cheap, so evaluated before the wider functions
#: (the directional field has 7, the support footprint 3).
ALIGNED_SCORE = 8.0
#: Closer than this (m) to its target a pose has no direction to face.
FACING_MIN_DISTANCE_M = 1e-9


# --- aligned-with ------------------------------------------------------------------------------


def row_normal(ref: ReferenceInfo) -> tuple[float, float]:
    """The unit normal (x, y) of the row line through ``ref``: the viewer's direction.

    The viewer stands at the edge of ``ref``'s support closest to its centre, facing into the
    support (world +x for a reference on no surface); the row runs across that direction.
    """
    viewer_yaw = (
        0.0 if ref.support is None else viewer_yaw_rad(ref.support, *ref.center_xy_in_world)
    )
    return (math.cos(viewer_yaw), math.sin(viewer_yaw))


def lateral_offset_m(ref: ReferenceInfo, x_m: Any, y_m: Any) -> Any:
    """The distance (m) of points from ``ref``'s row line (numpy arrays or floats)."""
    nx, ny = row_normal(ref)
    rx, ry = ref.center_xy_in_world
    return np.abs((x_m - rx) * nx + (y_m - ry) * ny)


def yaw_period_rad(a: ObjectTypeInfo | None, b: ObjectTypeInfo | None) -> float | None:
    """The yaw period (rad) under which two objects' yaws are compared, or None to ignore yaw.

    None when either is rotationally symmetric; pi when neither's orientation matters and
    neither has a handle (shape class ``complex``); else 2 pi. An unknown type (a designator
    without ``for``) counts as neither symmetric nor oriented nor handled.
    """
    infos = [info for info in (a, b) if info is not None]
    if any(info.rotationally_symmetric for info in infos):
        return None
    if any(info.orientation_matters or info.shape == "complex" for info in infos):
        return 2.0 * math.pi
    return math.pi


def yaw_difference_rad(a_rad: float, b_rad: float, period_rad: float) -> float:
    """``|a - b|`` wrapped to ``[0, period / 2]``, radians."""
    return abs(math.remainder(a_rad - b_rad, period_rad))


class AlignedWith(Relation):
    """``(aligned-with R)``: R's yaw, on R's row line (see the module docstring).

    Locating: R's support is the placement's support. No sampler hint (any cell of the row
    is as good), threshold the knowledge base's ``relation_holds_threshold`` (0.5).
    """

    key = "aligned-with"

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The band of half-width ``aligned_offset_m`` around the row line (1 inside).

        Raises:
            InvalidInputError: R is the placed object itself.
            OutsideCostmapError: R lies off ``costmap``'s grid.
        """
        name = refs[0]
        refuse_itself(self.key, (name,), designator)
        ref = ctx.reference_on(name, costmap)
        half_width_m = ctx.knowledge.settings.aligned_offset_m

        def values(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
            return (lateral_offset_m(ref, x_m, y_m) <= half_width_m).astype(np.float32)

        return (FunctionCost(f"aligned-with-{name}", ALIGNED_SCORE, values),)

    def orientation(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> OrientationGenerator:
        """R's yaw (one); for a rotationally symmetric R, whatever the other rules give.

        Generators run in turn, each given the previous one's yaws, and the first that
        gives any wins (the others pass them on): R's yaw replaces any yaw given before it,
        and a symmetric R passes on what it was given (nothing, when it runs first).
        """
        ref = ctx.reference(refs[0])
        own = [quaternion_from_yaw(normalize_angle(ref.yaw_rad))]
        if ctx.knowledge.object_type(ref.type).rotationally_symmetric:

            def defer(x_m: float, y_m: float, previous: list[Quaternion]) -> list[Quaternion]:
                return previous

            return defer

        def generate(x_m: float, y_m: float, previous: list[Quaternion]) -> list[Quaternion]:
            return list(own)

        return generate

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """The offset factor times the yaw factor (see the module docstring).

        ``soft_at_most(offset, aligned_offset_m) * soft_at_most(dyaw, aligned_tolerance_rad)``,
        the yaw factor 1 when the pair's yaws are not compared.
        """
        ref = ctx.reference(refs[0])
        s = ctx.knowledge.settings
        x, y = subject.centre_xy_in_world
        score = soft_at_most(float(lateral_offset_m(ref, x, y)), s.aligned_offset_m)
        period = yaw_period_rad(subject.placed.type_info, ctx.knowledge.object_type(ref.type))
        if period is not None:
            dyaw = yaw_difference_rad(subject.yaw_rad, ref.yaw_rad, period)
            score *= soft_at_most(dyaw, s.aligned_tolerance_rad)
        return score


# --- facing ------------------------------------------------------------------------------------


def facing_target(value: Any) -> str | tuple[float, float]:
    """A ``(facing R)`` value checked: an object name or ``robot``, or a point (x, y), m.

    Raises:
        InvalidInputError: anything else (a point must have 2 or 3 finite numbers).
    """
    if isinstance(value, str):
        return value
    if isinstance(value, tuple) and len(value) in (2, 3):
        numbers = [v for v in value if isinstance(v, int | float) and not isinstance(v, bool)]
        if len(numbers) == len(value) and all(math.isfinite(v) for v in numbers):
            return (float(value[0]), float(value[1]))
    raise InvalidInputError(
        f"(facing {value!r}): expected an object name, robot, or a point (x y) in m"
    )


def target_xy(ctx: RelationContext, target: str | tuple[float, float]) -> tuple[float, float]:
    """Where a facing target is in the world, m (an object's bounding-box centre).

    Raises:
        InvalidInputError: ``robot`` in a world without one.
        UnknownObjectError: no such object (the message lists the world's objects).
    """
    if target == "robot" and ctx.world.robot is None:
        raise InvalidInputError(
            "(facing robot): the world has no robot; add one to the scene, or face an object"
            " or a point (x y)"
        )
    return viewer_xy(ctx, target)


def direction_to_rad(from_xy: tuple[float, float], to_xy: tuple[float, float]) -> float | None:
    """The yaw (rad) from one point to another, or None when they (nearly) coincide."""
    dx, dy = to_xy[0] - from_xy[0], to_xy[1] - from_xy[1]
    if math.hypot(dx, dy) < FACING_MIN_DISTANCE_M:
        return None
    return math.atan2(dy, dx)


def has_position(ctx: RelationContext, designator: Designator) -> bool:
    """Whether the designator places its object somewhere: ``on``, or a relation that places.

    Every registered relation other than ``facing`` places (``aligned-with``, ``near``, ...).
    """
    for key, value in designator.properties:
        if key == "on":
            return True
        relation = ctx.relations.for_value(ctx, key, value)
        if relation is not None and not isinstance(relation, Facing):
            return True
    return False


class Facing(Relation):
    """``(facing R)``: the object's +x axis points at R (see the module docstring).

    Not locating (it only turns the object); no sampler hint; threshold the knowledge base's
    ``relation_holds_threshold`` (0.5), so it holds within ``facing_tolerance_rad``.
    """

    key = "facing"
    locating = False

    def references(self, value: Any) -> tuple[Any, ...]:
        """``(R,)``: an object name, ``robot``, or a point ``(x, y)`` (m).

        Raises:
            InvalidInputError: any other value.
        """
        return (facing_target(value),)

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """None; checks that the designator has a position and a target that exists.

        Raises:
            InvalidInputError: no ``on`` and no placing relation, R is the placed object
                itself, or ``robot`` in a world without one.
            UnknownObjectError: R names no object of the world.
        """
        if not has_position(ctx, designator):
            raise InvalidInputError(
                f"(facing {_text(refs[0])}) only turns the object and gives it no position: add"
                f" an (on S) or a placing relation such as (near R) to"
                f" {designator.description_text()}"
            )
        if isinstance(refs[0], str):
            refuse_itself(self.key, (refs[0],), designator)
        target_xy(ctx, refs[0])
        return ()

    def orientation(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> OrientationGenerator:
        """At each cell, the one yaw pointing the object's +x axis at R."""
        target = target_xy(ctx, refs[0])

        def generate(x_m: float, y_m: float, previous: list[Quaternion]) -> list[Quaternion]:
            yaw = direction_to_rad((x_m, y_m), target)
            return previous if yaw is None else [quaternion_from_yaw(yaw)]

        return generate

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """``soft_at_most(angle from +x to R, facing_tolerance_rad)``; 0 at R itself."""
        pose = subject.pose_in_world
        yaw = direction_to_rad((pose.x, pose.y), target_xy(ctx, refs[0]))
        if yaw is None:
            return 0.0
        limit = ctx.knowledge.settings.facing_tolerance_rad
        return soft_at_most(angle_between(pose.yaw, yaw), limit)


def _text(target: str | tuple[float, float]) -> str:
    return target if isinstance(target, str) else f"({target[0]:g} {target[1]:g})"
