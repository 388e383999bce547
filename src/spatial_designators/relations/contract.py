"""The relation contract: one object per spatial relation, used by every part that needs it.

A :class:`Relation` gives, for its designator key (``left-of``, ``near``, ``between``, ...):

* its **references**: the property's value read as ``arity`` object names (or other values a
  relation accepts, such as ``robot`` for ``facing``);
* its **contributions** to a designator's costmap: cost functions (:meth:`Relation.functions`),
  an orientation generator and a height generator (None when it has none);
* a graded **score** in [0, 1] of how well it holds for a :class:`Subject` (an object at a
  pose) relative to its references, and :meth:`Relation.holds`: the score at or above its
  threshold from the knowledge base;
* its **sampler hint**: ``"priority"`` where the best cell is the intended placement (the
  directional relations), else None.

Generation (one generic rule clause asks the relation of each relation property for its
contributions), the ``relations-hold`` validator and :func:`~.describe.describe` all use the
same object, so no relation is defined twice. A :class:`RelationRegistry` holds the relations
of one reasoner in registration order (the order ``describe`` lists them in); a user adds one
with :meth:`~spatial_designators.reasoner.SpatialReasoner.register_relation`.

Scores use one soft step, :func:`soft_at_most` (0.5 exactly at the limit), so the knowledge
base's ``relation_holds_threshold`` (0.5) puts ``holds`` exactly at each relation's boundary.
"""

from __future__ import annotations

import math
import threading
from abc import ABC, abstractmethod
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

from ..errors import InvalidInputError, UnknownNameError
from ..pose import Pose

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator
    from ..typing import HeightGenerator, OrientationGenerator, SamplerName
    from .context import PlacedInfo, RelationContext

#: Steepness of :func:`soft_at_most`: the score falls from 0.9 to 0.1 between 0.76 and 1.32
#: times the limit.
SOFT_POWER = 8


def soft_at_most(value: float, limit: float) -> float:
    """A graded "value <= limit" for value >= 0: 1 at 0, 0.5 at the limit, -> 0 beyond it.

    ``1 / (1 + (value / limit) ** SOFT_POWER)``; a limit <= 0 gives 1 for value <= 0 else 0.
    """
    if limit <= 0.0:
        return 1.0 if value <= 0.0 else 0.0
    ratio = max(value, 0.0) / limit
    if ratio > 1e3:
        return 0.0
    return 1.0 / (1.0 + ratio**SOFT_POWER)


def soft_at_least(value: float, limit: float) -> float:
    """A graded "value >= limit" for value >= 0: 0 at 0, 0.5 at the limit, -> 1 beyond it."""
    if value <= 0.0:
        return 0.0 if limit > 0.0 else 1.0
    return soft_at_most(limit, value) if limit > 0.0 else 1.0


@dataclass(frozen=True)
class Subject:
    """An object (existing or to be placed) at a pose: what a relation's score judges.

    Attributes:
        name: The object's name, or None (a designator without ``for``).
        placed: Its type, sizes and paddings (:class:`~.context.PlacedInfo`).
        pose_in_world: Its frame, m and quaternion.
        centre_xy_in_world: The centre of its bounding box, m (relations measure from it).
        viewpoint: The ``(viewpoint V)`` the directional relations are seen from, or None.
    """

    name: str | None
    placed: PlacedInfo
    pose_in_world: Pose
    centre_xy_in_world: tuple[float, float]
    viewpoint: Any = None

    @property
    def yaw_rad(self) -> float:
        """Its yaw in the world, radians."""
        return self.pose_in_world.yaw


class Relation(ABC):
    """One spatial relation (see the module docstring).

    Instances are immutable and may be shared by threads and reasoners.

    Class attributes:
        key: The designator key, e.g. ``"between"``.
        arity: How many references its value names (``(between A B)``: 2).
        sampler: ``"priority"`` when the best cell is the intended placement, else None.
        locating: Whether its (first) reference's support is the placement's support (the
            position relations); False for one that only turns the object (``facing``).
    """

    key: ClassVar[str]
    arity: ClassVar[int] = 1
    sampler: ClassVar[SamplerName | None] = None
    locating: ClassVar[bool] = True

    def references(self, value: Any) -> tuple[Any, ...]:
        """The property's value as ``arity`` references (object names by default).

        Raises:
            InvalidInputError: the wrong number of references, or one that is not a name.
        """
        refs = tuple(value) if isinstance(value, tuple) else (value,)
        if len(refs) != self.arity:
            raise InvalidInputError(
                f"({self.key} ...) takes {self.arity} reference(s), got {len(refs)}: {value!r}"
            )
        for ref in refs:
            if not isinstance(ref, str):
                raise InvalidInputError(f"({self.key} ...): expected object names, got {ref!r}")
        return refs

    def applies(self, ctx: RelationContext, value: Any) -> bool:
        """Whether a property ``(key value)`` is this relation's (``(on X)``: X an object)."""
        return True

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The cost functions it multiplies into the designator's costmap."""
        return ()

    def orientation(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> OrientationGenerator | None:
        """Yaws it gives the placed object, or None (the other rules decide)."""
        return None

    def height(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator
    ) -> HeightGenerator | None:
        """Heights it gives the placed object, or None (its support's height)."""
        return None

    @abstractmethod
    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """How well it holds for ``subject``, in [0, 1]."""

    def threshold(self, ctx: RelationContext) -> float:
        """The score at or above which it holds (the knowledge base's)."""
        return ctx.knowledge.settings.relation_holds_threshold

    def holds(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> bool:
        """Whether it holds for ``subject`` (:meth:`score` >= :meth:`threshold`)."""
        return self.score(ctx, refs, subject) >= self.threshold(ctx) - 1e-12


class DuplicateRelationError(InvalidInputError):
    """A relation of the same class is registered under that key already."""


class RelationRegistry:
    """The relations of one reasoner by key, in registration order.

    Thread safety: registering takes a lock; reading (``get``, iteration) is safe at any
    time, as a registration replaces the mapping instead of changing it.
    """

    def __init__(self, relations: Iterable[Relation] = ()) -> None:
        self._lock = threading.Lock()
        self._by_key: dict[str, tuple[Relation, ...]] = {}
        #: Grows with every relation added: caches derived from the relations key on it.
        self.revision = 0
        for relation in relations:
            self.add(relation)

    def add(self, relation: Relation) -> None:
        """Add a relation.

        A key may hold several when their :meth:`Relation.applies` differ (``(on SURFACE)``
        and ``(on OBJECT)``).

        Raises:
            InvalidInputError: not a :class:`Relation`, or no key / a bad arity.
            DuplicateRelationError: a relation of the same class has this key already.
        """
        if not isinstance(relation, Relation):
            raise InvalidInputError(f"not a Relation: {relation!r}")
        key = getattr(relation, "key", None)
        if not isinstance(key, str) or not key:
            raise InvalidInputError(f"relation {relation!r} has no key")
        if not isinstance(relation.arity, int) or not 1 <= relation.arity <= 8:
            raise InvalidInputError(f"relation '{key}': arity must be 1..8, got {relation.arity!r}")
        with self._lock:
            if any(type(r) is type(relation) for r in self._by_key.get(key, ())):
                raise DuplicateRelationError(
                    f"relation '{key}' ({type(relation).__name__}) is already registered"
                )
            by_key = dict(self._by_key)
            by_key[key] = (*by_key.get(key, ()), relation)
            self._by_key = by_key
            self.revision += 1

    def keys(self) -> tuple[str, ...]:
        """The relation keys, in registration order."""
        return tuple(self._by_key)

    def __contains__(self, key: object) -> bool:
        return key in self._by_key

    def __iter__(self) -> Iterator[Relation]:
        for relations in self._by_key.values():
            yield from relations

    def for_value(self, ctx: RelationContext, key: str, value: Any) -> Relation | None:
        """The relation of the property ``(key value)``, or None when none applies."""
        for relation in self._by_key.get(key, ()):
            if relation.applies(ctx, value):
                return relation
        return None

    def get(self, key: str) -> Relation:
        """The (first) relation with ``key``; :class:`UnknownNameError` lists the keys."""
        found = self._by_key.get(key)
        if not found:
            raise UnknownNameError("relation", key, self._by_key)
        return found[0]


def subject_at(ctx: RelationContext, designator: Designator, pose: Pose) -> Subject:
    """The designator's placed object with its frame at ``pose`` (a candidate)."""
    from .properties import single

    placed = ctx.placed(designator)
    centre = ctx.centre_at(placed, pose)
    return Subject(placed.name, placed, pose, centre, single(designator, "viewpoint"))


def subject_of(ctx: RelationContext, name: str, viewpoint: Any = None) -> Subject:
    """An object of the world where it is (seen from ``viewpoint``, if given)."""
    from ..designators import LocationDesignator

    placed = ctx.placed(LocationDesignator([("for", name)]))
    obj = ctx.world.object(name)
    c = obj.box_in_world.center.position
    return Subject(name, placed, obj.pose_in_world, (float(c[0]), float(c[1])), viewpoint)


def refuse_itself(key: str, refs: tuple[Any, ...], designator: Designator) -> None:
    """Raise :class:`InvalidInputError` when the designator's placed object is a reference.

    ``(left-of plate-1)`` for ``plate-1`` relates it to itself.
    """
    from .properties import single

    placed = single(designator, "for")
    if placed is not None and placed in refs:
        text = " ".join(map(str, refs))
        raise InvalidInputError(f"({key} {text}) relates '{placed}' to itself")


def fixed_yaws(yaws_rad: Sequence[float]) -> OrientationGenerator:
    """An orientation generator giving these yaws (rad) at every cell.

    Unless an earlier generator gave some: the first generator with yaws wins.
    """
    from ..pose import quaternion_from_yaw

    orientations = [quaternion_from_yaw(math.remainder(y, 2.0 * math.pi)) for y in yaws_rad]

    def generate(x_m: float, y_m: float, previous: list[Any]) -> list[Any]:
        return previous if previous else list(orientations)

    return generate


def resting_at(ctx: RelationContext, designator: Designator, top_z_m: float) -> HeightGenerator:
    """A height generator: the placed object's frame z when its lowest point is at top_z_m."""
    from ..costmaps import constant_height_generator

    return constant_height_generator(top_z_m - ctx.bottom_z(ctx.placed(designator), Pose()))


def resting_footprint(
    ctx: RelationContext, subject: Subject, top_z_m: float, slack_m: float
) -> tuple[float, Any, Any] | None:
    """How well ``subject`` rests at ``top_z_m`` (m), its footprint, and that in the world.

    ``(soft_at_most(|bottom - top_z_m|, slack_m), footprint, world outline polygon)``, or None
    when it does not rest there at all: the first half of the scores of ``(on OBJ)`` and
    ``(in C)``.
    """
    from .footprint import footprint_in_world, placed_footprint

    pose = subject.pose_in_world
    rests = soft_at_most(abs(ctx.bottom_z(subject.placed, pose) - top_z_m), slack_m)
    if rests == 0.0:
        return None
    shape = placed_footprint(ctx, subject.placed)
    return rests, shape, footprint_in_world(shape, pose.x, pose.y, pose.yaw)


def angle_between(a_rad: float, b_rad: float) -> float:
    """The absolute difference of two angles, wrapped to [0, pi], radians."""
    return abs(math.remainder(a_rad - b_rad, 2.0 * math.pi))
