"""Type aliases, ``Literal`` option sets and callable protocols of the whole library.

One home for the shapes that cross module boundaries (style point 8): geometry tuples with
their units, the option sets an API accepts (each with a tuple of its valid values, for
messages and checks), and the callables that plug into costmaps. This module imports nothing
of the package at run time, so any module may import it.

The older ``costmaps.typing`` and ``relations.typing`` modules re-export from here.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TYPE_CHECKING, Literal, Protocol, TypeAlias, runtime_checkable

if TYPE_CHECKING:
    import numpy as np

    from .costmaps.costmap import LocationCostmap
    from .designators.designator import Designator
    from .world import World

# --- geometry ----------------------------------------------------------------------------------

Quaternion: TypeAlias = tuple[float, float, float, float]
"""A unit quaternion ``(x, y, z, w)``."""

Vector3: TypeAlias = tuple[float, float, float]
"""A point or vector ``(x, y, z)``, m unless said otherwise."""
GeometryKind: TypeAlias = Literal["box", "cylinder", "sphere", "mesh"]
"""Collision geometry kinds of a URDF link."""
SurfaceShape: TypeAlias = Literal["box", "disc", "union", "mesh"]
"""The shape kinds of a support surface's region (:mod:`spatial_designators.world.regions`)."""
JointType: TypeAlias = Literal["fixed", "revolute", "continuous", "prismatic", "floating", "planar"]
"""URDF joint types."""

Bounds: TypeAlias = tuple[float, float, float, float]
"""A world rectangle ``(xmin, ymin, xmax, ymax)`` in metres; entries may be infinite."""

BaseXYYaw: TypeAlias = tuple[float, float, float]
"""A robot base pose on the floor: ``(x, y, yaw)`` in m, m, rad (world frame)."""

Axis: TypeAlias = Literal["x", "y"]
"""A world axis."""

AXES: tuple[Axis, ...] = ("x", "y")
"""The valid axes."""

Comparison: TypeAlias = Literal["<", ">", "<=", ">="]
"""A comparison of a coordinate against a bound: ``coordinate <op> bound``."""

# --- spatial relations -------------------------------------------------------------------------

Edge: TypeAlias = Literal["front", "back", "left", "right"]
"""An edge of a support rectangle, named in the support frame (x towards its back, y left)."""

EDGES: tuple[Edge, ...] = ("front", "back", "left", "right")
"""The valid edges."""

DirectionalRelation: TypeAlias = Literal["left-of", "right-of", "behind", "in-front-of"]
"""A relation whose costmap is a directional field (reference 5.2, 5.3)."""

DIRECTIONAL_RELATIONS: tuple[DirectionalRelation, ...] = (
    "left-of",
    "right-of",
    "behind",
    "in-front-of",
)
"""The valid directional relations."""

Predicate: TypeAlias = Literal[">", "<"]
"""The half-plane of a directional field: ``coordinate <predicate> 0``."""

PREDICATES: tuple[Predicate, ...] = (">", "<")
"""The valid predicates."""

# --- knowledge ---------------------------------------------------------------------------------

ShapeClass: TypeAlias = Literal["circle", "rectangle", "oval", "complex"]
"""How an object's "size" is derived from its footprint (reference 5.4)."""

SHAPE_CLASSES: tuple[ShapeClass, ...] = ("circle", "rectangle", "oval", "complex")
"""The valid shape classes."""

SupportSide: TypeAlias = Literal["+", "-"]
"""The side of a support's short axis where table-setting slots are filled first (5.5)."""

SUPPORT_SIDES: tuple[SupportSide, ...] = ("+", "-")
"""The valid preferred sides."""

# --- designators and resolution ------------------------------------------------------------------

DesignatorKind: TypeAlias = Literal["location", "object", "action"]
"""The kinds of designator a :class:`~spatial_designators.designators.Resolver` resolves."""

DESIGNATOR_KINDS: tuple[DesignatorKind, ...] = ("location", "object", "action")
"""The valid designator kinds."""

SamplerName: TypeAlias = Literal["random", "priority"]
"""A costmap sampler: weighted random draws with replacement, or best cell first, once each
(:mod:`spatial_designators.costmaps.samplers`); also the values of a ``(sampler ...)``
property."""

SAMPLERS: tuple[SamplerName, ...] = ("random", "priority")
"""The valid sampler names."""

SamplerPolicy: TypeAlias = Literal["auto", "random", "priority"]
"""How a resolver picks the sampler of a designator without a ``(sampler ...)`` property:
``"auto"`` asks the installed rule modules (priority for directional relations and table
settings, random otherwise), the others force that sampler."""

SAMPLER_POLICIES: tuple[SamplerPolicy, ...] = ("auto", "random", "priority")
"""The valid sampler policies."""

AutoSampler: TypeAlias = Callable[["Designator"], SamplerName]
"""The automatic sampler choice of the ``"auto"`` policy: ``choose(designator) -> name``."""

CostmapExtent: TypeAlias = Literal["world", "knowledge"]
"""What a reasoner's costmaps cover: the world's floor plan, or the knowledge base's square."""

COSTMAP_EXTENTS: tuple[CostmapExtent, ...] = ("world", "knowledge")
"""The valid costmap extents."""

# --- robot -------------------------------------------------------------------------------------

Goal: TypeAlias = Literal["reach", "see"]
"""What a robot location designator's ``(to GOAL)`` asks for."""

GOALS: tuple[Goal, ...] = ("reach", "see")
"""The valid goals."""

GraspKind: TypeAlias = Literal["top", "side"]
"""How the gripper holds an object (:mod:`spatial_designators.robot.grasps`)."""

GRASP_KINDS: tuple[GraspKind, ...] = ("top", "side")

JointKind: TypeAlias = Literal["revolute", "prismatic", "fixed", "other"]
"""A robot joint's kind as the world's joint table records it."""

ContactCategory: TypeAlias = Literal["object", "environment", "robot"]
"""What the other body of a contact is."""

CupType: TypeAlias = Literal["cup", "mug"]
"""The drinking vessel of a table setting."""
"""The valid grasp kinds."""

# --- costmap callables -------------------------------------------------------------------------

HeightGenerator: TypeAlias = Callable[[float, float], Sequence[float]]
"""``h(x_m, y_m) -> candidate heights z (m)`` of a costmap cell centre."""

OrientationGenerator: TypeAlias = Callable[[float, float, list[Quaternion]], list[Quaternion]]
"""``o(x_m, y_m, previous) -> orientations``: quaternions ``(x, y, z, w)``; ``previous`` is the
result of the generators that ran before (empty for the first)."""

DirectionFunction: TypeAlias = Callable[[float, float], float]
"""``d(x_m, y_m) -> yaw`` (radians) a pose at that point should face."""


# --- protocols ---------------------------------------------------------------------------------


@runtime_checkable
class Sampler(Protocol):
    """Yields cells of a costmap: ``(row, col)`` in its full grid."""

    def cells(
        self, costmap: LocationCostmap, rng: np.random.Generator
    ) -> Iterator[tuple[int, int]]:
        """Return an iterator over cells of ``costmap``, drawing randomness from ``rng``."""
        ...


class TypeShape(Protocol):
    """The geometry of a registered object type, as the knowledge base derives entries."""

    @property
    def points_in_object(self) -> np.ndarray:
        """Points ``(N, 3)`` of the type's model in its own frame, m."""
        ...

    @property
    def size_m(self) -> tuple[float, float, float]:
        """Extents of the model's bounding box along its own x, y, z, m."""
        ...


class TypeRegistry(Protocol):
    """The object types a world registered (names and shapes)."""

    @property
    def names(self) -> tuple[str, ...]:
        """The registered type names."""
        ...

    def shape(self, name: str) -> TypeShape:
        """The geometry of type ``name``."""
        ...


class WorldWithTypes(Protocol):
    """A world as far as :func:`~spatial_designators.knowledge.knowledge_for_world` needs it."""

    @property
    def object_types(self) -> TypeRegistry:
        """The world's object type registry."""
        ...


class WorldChange(Protocol):
    """A change a world commits with :meth:`World.apply <spatial_designators.world.World.apply>`.

    E.g. an :class:`~spatial_designators.arrangements.Arrangement` (new objects, moved ones).
    """

    def apply(self, world: World) -> None:
        """Make the change in ``world``."""
        ...


def vector3(values: Iterable[float]) -> Vector3:
    """``values`` (exactly three numbers) as a :data:`Vector3` of floats.

    Raises:
        ValueError: not exactly three values.
    """
    x, y, z = values
    return (float(x), float(y), float(z))
