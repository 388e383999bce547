"""Known household-object types: type name -> model file (URDF or mesh) and its geometry.

The built-in tableware (plate, cup, mug, bowl, fork, knife, spoon, and a tray with an interior:
:mod:`.containers`) and clutter (cereal, bottle) are URDFs of primitive shapes shipped in
``spatial_designators/data/urdf``. A registry is an ordinary object (no global
registry): each :class:`~spatial_designators.world.World` owns one, and users register their
own types on it from a URDF or a mesh (STL/OBJ, collided with as its convex hull).

An :class:`ObjectShape` is the type's geometry in its own frame: the convex-hull points of all
its collision shapes and the bounding box they span (centre offset + half extents), both from
the geometry, never from the mesh origin (YCB scans are up to 5 cm off centre).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError, ModelLoadError, UnknownNameError
from .geometry import (
    MAX_MODEL_LENGTH_M,
    OrientedBox,
    box_of_points,
    read_only,
    transform_points,
)
from .meshes import mesh_hull_points
from .semantic_map import geometry_points
from .urdf import PackageMap, UrdfModel, read_urdf

BUILTIN_TYPES: tuple[str, ...] = (
    "plate",
    "cup",
    "mug",
    "bowl",
    "fork",
    "knife",
    "spoon",
    "cereal",
    "bottle",
    "tray",
)


def data_urdf_dir() -> Path:
    """Return the folder of the URDF files shipped with the package."""
    return Path(str(resources.files("spatial_designators").joinpath("data").joinpath("urdf")))


def default_kitchen_path() -> Path:
    """Return the project's default kitchen URDF (boxes only; see the comment at its top)."""
    return data_urdf_dir() / "kitchen.urdf"


@dataclass(frozen=True)
class ObjectType:
    """A household-object type.

    Exactly one of ``urdf_path`` and ``mesh_path`` is set. ``mass_kg`` and ``mesh_scale`` apply
    to meshes (a URDF carries its own). ``packages`` resolves ``package://`` in a URDF.
    """

    name: str
    urdf_path: Path | None = None
    mesh_path: Path | None = None
    mass_kg: float = 0.1
    mesh_scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    packages: Mapping[str, str] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidInputError(f"object type name must be a non-empty string: {self.name!r}")
        if (self.urdf_path is None) == (self.mesh_path is None):
            raise InvalidInputError(f"object type '{self.name}' needs a URDF or a mesh path")
        try:
            mass = float(self.mass_kg)
            scale = tuple(float(s) for s in self.mesh_scale)
        except (TypeError, ValueError, OverflowError) as e:
            raise InvalidInputError(
                f"object type '{self.name}': mass and mesh scale must be finite numbers"
            ) from e
        if not (math.isfinite(mass) and mass > 0.0):
            raise InvalidInputError(f"object type '{self.name}': mass must be > 0 kg")
        if len(scale) != 3 or not all(
            math.isfinite(s) and 0.0 < abs(s) <= MAX_MODEL_LENGTH_M for s in scale
        ):
            raise InvalidInputError(
                f"object type '{self.name}': mesh scale must be 3 non-zero factors within "
                f"+-{MAX_MODEL_LENGTH_M:g}, got {self.mesh_scale!r}"
            )


@dataclass(frozen=True)
class ObjectShape:
    """The geometry of a type in its own frame (the URDF root link frame or the mesh frame).

    Attributes:
        points_in_object: Convex-hull points of every collision shape, ``(N, 3)``, m, read-only.
        box_in_object: Their bounding box aligned with the object frame: centre offset + half
            extents, m.
        mesh_hull_in_object: For a mesh type the hull vertices handed to pybullet, else None.
        urdf: For a URDF type the parsed file (mesh paths resolved), else None.
    """

    points_in_object: np.ndarray
    box_in_object: OrientedBox
    mesh_hull_in_object: np.ndarray | None = None
    urdf: UrdfModel | None = None

    @property
    def size_m(self) -> tuple[float, float, float]:
        """Extents of ``box_in_object`` along the object's x, y, z, m."""
        return self.box_in_object.size_m


def _shape_of(object_type: ObjectType) -> ObjectShape:
    if object_type.mesh_path is not None:
        hull = mesh_hull_points(object_type.mesh_path, object_type.mesh_scale)
        return ObjectShape(hull, box_of_points(hull), hull)
    if object_type.urdf_path is None:
        raise InvalidInputError(f"object type '{object_type.name}' has no model file")
    model = read_urdf(object_type.urdf_path, object_type.packages)
    parts = [
        transform_points(link.pose_in_root @ g.origin_in_link, geometry_points(g))
        for link in model.links.values()
        for g in link.collisions
    ]
    if not parts:
        raise ModelLoadError(f"object URDF '{object_type.urdf_path}' has no collision geometry")
    points = read_only(np.vstack(parts))
    return ObjectShape(points, box_of_points(points), urdf=model)


class ObjectTypeRegistry:
    """Object types by name, with their geometry computed once on first use."""

    def __init__(self, types: Iterable[ObjectType] = ()) -> None:
        """Start with ``types`` (see :meth:`with_builtin_types` for the tableware)."""
        self._types: dict[str, ObjectType] = {}
        self._shapes: dict[str, ObjectShape] = {}
        #: Grows with every registration: caches derived from the types key on it.
        self.revision = 0
        for t in types:
            self.register(t)

    @classmethod
    def with_builtin_types(cls) -> ObjectTypeRegistry:
        """Return a registry of the shipped types (:data:`BUILTIN_TYPES`)."""
        folder = data_urdf_dir()
        return cls(ObjectType(n, urdf_path=folder / f"{n}.urdf") for n in BUILTIN_TYPES)

    def register(self, object_type: ObjectType, *, replace: bool = False) -> ObjectType:
        """Add a type; an existing name raises :class:`InvalidInputError` unless ``replace``."""
        if object_type.name in self._types and not replace:
            raise InvalidInputError(f"object type '{object_type.name}' is already registered")
        for path in (object_type.urdf_path, object_type.mesh_path):
            if path is not None and not Path(path).is_file():
                raise ModelLoadError(f"model file '{path}' of type '{object_type.name}' not found")
        self._types[object_type.name] = object_type
        self._shapes.pop(object_type.name, None)
        self.revision += 1
        return object_type

    def register_urdf(
        self,
        name: str,
        urdf_path: str | os.PathLike[str],
        packages: PackageMap | None = None,
        *,
        replace: bool = False,
    ) -> ObjectType:
        """Register a type modelled by a URDF (its root link frame is the object frame)."""
        pkgs = {k: str(v) for k, v in (packages or {}).items()}
        return self.register(
            ObjectType(name, urdf_path=Path(urdf_path).resolve(), packages=pkgs), replace=replace
        )

    def register_mesh(
        self,
        name: str,
        mesh_path: str | os.PathLike[str],
        *,
        mass_kg: float = 0.1,
        scale: float | tuple[float, float, float] = 1.0,
        replace: bool = False,
    ) -> ObjectType:
        """Register a type modelled by a mesh file in metres (collided with as its hull).

        ``scale`` multiplies the mesh's coordinates (one factor or one per axis); ``mass_kg``
        is the body's mass, kg.
        """
        try:
            s = (float(scale),) * 3 if isinstance(scale, int | float) else tuple(map(float, scale))
            mass = float(mass_kg)
        except (TypeError, ValueError, OverflowError) as e:
            raise InvalidInputError(
                f"object type '{name}': scale and mass must be finite numbers, "
                f"got {scale!r} and {mass_kg!r}"
            ) from e
        if len(s) != 3:
            raise InvalidInputError(f"object type '{name}': scale needs 1 or 3 factors: {scale!r}")
        factors = (s[0], s[1], s[2])
        t = ObjectType(name, mesh_path=Path(mesh_path).resolve(), mass_kg=mass, mesh_scale=factors)
        return self.register(t, replace=replace)

    def get(self, name: str) -> ObjectType:
        """Return the type called ``name``; :class:`UnknownNameError` lists the known types."""
        try:
            return self._types[name]
        except (KeyError, TypeError):
            raise UnknownNameError("object type", name, self._types) from None

    def shape(self, name: str) -> ObjectShape:
        """Return the geometry of type ``name`` (computed on first use, then memoised)."""
        shape = self._shapes.get(name)
        if shape is None:
            shape = self._shapes[name] = _shape_of(self.get(name))
        return shape

    def size_m(self, name: str) -> tuple[float, float, float]:
        """Return the nominal size of type ``name``: its box along its own x, y, z, m."""
        return self.shape(name).size_m

    def copy(self) -> ObjectTypeRegistry:
        """Return an independent registry with the same types (frozen geometry is shared)."""
        other = ObjectTypeRegistry()
        other._types = dict(self._types)
        other._shapes = dict(self._shapes)
        return other

    @property
    def names(self) -> tuple[str, ...]:
        """The registered type names, in registration order."""
        return tuple(self._types)

    def __contains__(self, name: object) -> bool:
        return name in self._types

    def __iter__(self) -> Iterator[str]:
        return iter(self._types)

    def __len__(self) -> int:
        return len(self._types)
