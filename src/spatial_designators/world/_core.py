"""The first half of :class:`~spatial_designators.world.World`: client, environments, objects.

The projection world is one pybullet DIRECT client holding environments, objects and a robot.

Frames: every ``*_in_world`` pose is in the world frame (the environments' root frame), metres
and quaternions ``(x, y, z, w)``. An object's pose is the pose of its own frame (its URDF root
link, or its mesh frame), which need not be the centre of its geometry.

Three kinds of bodies: *environments* (fixed furniture, walls, floor, from a URDF with a
:class:`SemanticMap`), *household objects* (addressed by name, with a type from the world's
:class:`ObjectTypeRegistry`) and at most one *robot* (the PR2).
"""

from __future__ import annotations

import math
import os
import tempfile
import threading
import weakref
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import pybullet

from ..errors import InvalidInputError, UnknownNameError
from ..pose import Pose
from .bodies import BaseFrame, Client, link_names, load_urdf_file, set_base_pose
from .collisions import BodyEntry
from .errors import DuplicateNameError, WorldClosedError
from .geometry import Aabb, OrientedBox, lowest_z, transform_points
from .interrupts import atomic, synchronized
from .object_types import ObjectTypeRegistry, default_kitchen_path
from .semantic_map import SemanticMap, Surface
from .snapshot import Book, EnvironmentRecord, ObjectRecord, WorldSnapshot
from .urdf import PackageMap, UrdfModel

if TYPE_CHECKING:
    from typing_extensions import Self

FLOOR_Z_M = 0.0
"""Height objects rest at when no support surface lies under them, m."""

_PARK_Z_M = -1.0e4  # removed bodies that a snapshot still needs wait down here


@dataclass(frozen=True)
class WorldObject:
    """A household object as seen now: type, pose, boxes, holder."""

    name: str
    type: str
    pose_in_world: Pose
    box_in_object: OrientedBox
    aabb_in_world: Aabb
    attached_to: str | None

    @property
    def box_in_world(self) -> OrientedBox:
        """The object's own bounding box placed at its pose, in the world frame."""
        return self.box_in_object.transformed(self.pose_in_world)


def _check_name(name: object, kind: str) -> str:
    if not isinstance(name, str) or not name:
        raise InvalidInputError(f"{kind} name must be a non-empty string, got {name!r}")
    return name


def _finite(value: object, what: str) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError) as e:
        raise InvalidInputError(f"{what} must be a number, got {value!r}") from e
    if not math.isfinite(v):
        raise InvalidInputError(f"{what} must be finite, got {value!r}")
    return v


class WorldCore:
    """Client lifecycle, environments, surfaces and household objects of a :class:`World`.

    Thread safety: every public method runs holding :attr:`lock`, a re-entrant lock, so
    threads sharing a world take turns and never see a probe (a robot moved to test a base
    pose) half-done. Methods that change the world in several steps also defer Ctrl-C until
    they are complete (:mod:`.interrupts`).
    """

    def __init__(
        self, *, object_types: ObjectTypeRegistry | None = None, visual_shapes: bool = True
    ) -> None:
        """Start an empty world.

        Args:
            object_types: The known object types (default: the shipped tableware). The world
                uses this registry object itself, so types registered on it later are known.
            visual_shapes: Load visual shapes (needed for camera images; loading without them
                is about twice as fast).
        """
        self._lock = threading.RLock()
        self._client = Client()
        self._finalizer = weakref.finalize(self, self._client.close)
        self.object_types = object_types or ObjectTypeRegistry.with_builtin_types()
        self.visual_shapes = visual_shapes
        self._book = Book()
        self._tmp: tempfile.TemporaryDirectory[str] | None = None
        self._files: dict[str, Path] = {}
        self._mesh_shapes: dict[str, tuple[int, int]] = {}
        self._probes: dict[str, tuple[int, Any]] = {}  # type -> (hull shape, hull points)
        self._snapshots: weakref.WeakSet[WorldSnapshot] = weakref.WeakSet()
        self._broadphase_stale = False

    # --- lifecycle -------------------------------------------------------------------------

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return not self._client.connected

    @property
    def lock(self) -> threading.RLock:
        """The world's re-entrant lock; hold it to make several calls one step for other threads.

        Every public method takes it; so does :meth:`SpatialReasoner.resolve
        <spatial_designators.SpatialReasoner.resolve>` for a whole resolution. Hold it around
        raw pybullet queries made through :attr:`client_id` from several threads.
        """
        return self._lock

    @property
    def client_id(self) -> int:
        """The pybullet ``physicsClientId`` of this world (for read-only pybullet queries)."""
        if not self._client.connected:
            raise WorldClosedError("the world is closed")
        return self._client.id

    @synchronized
    def close(self) -> None:
        """Release the pybullet client and temporary files (idempotent)."""
        self._finalizer()
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _urdf_file(self, model: UrdfModel) -> Path:
        """Return a file pybullet can load for ``model``: the original, or a resolved copy."""
        if "filename" not in model.resolved_text:
            return model.path
        key = str(model.path)
        if key not in self._files:
            if self._tmp is None:
                self._tmp = tempfile.TemporaryDirectory(prefix="spatial_designators-")
            path = Path(self._tmp.name) / f"{len(self._files)}-{model.path.name}"
            path.write_text(model.resolved_text, encoding="utf-8")
            self._files[key] = path
        return self._files[key]

    # --- environments and surfaces ---------------------------------------------------------

    @atomic
    def add_environment(
        self,
        urdf: str | os.PathLike[str] | SemanticMap = "kitchen",
        packages: PackageMap | None = None,
        *,
        name: str | None = None,
        surface_links: Iterable[str] | None = None,
    ) -> SemanticMap:
        """Load an environment URDF at the world origin; return its semantic map.

        Args:
            urdf: ``"kitchen"`` (the shipped default kitchen), a URDF path, or a semantic map.
            packages: ROS package name -> folder for ``package://`` mesh paths.
            name: The environment's name (default ``"kitchen"`` or the file's stem).
            surface_links: Links to treat as surfaces (default: names ending in ``_surface``).

        Raises:
            ModelLoadError: the file, a mesh or a package cannot be found or read.
            DuplicateNameError: the environment name or one of its surface names is taken.
        """
        cid = self.client_id
        if isinstance(urdf, SemanticMap):
            semantic_map = urdf
        else:
            path = default_kitchen_path() if urdf == "kitchen" else Path(urdf)
            default_name = "kitchen" if urdf == "kitchen" else Path(urdf).stem
            semantic_map = SemanticMap.from_urdf(
                path, packages, name=name or default_name, surface_links=surface_links
            )
        env_name = name or semantic_map.name
        if env_name in self._book.environments:
            raise DuplicateNameError("environment", env_name)
        for surface in semantic_map.surfaces:
            if surface in self.surfaces:
                raise DuplicateNameError("surface", surface)
        body = load_urdf_file(
            cid,
            self._urdf_file(semantic_map.model),
            fixed_base=True,
            visual_shapes=self.visual_shapes,
            what=f"environment '{env_name}'",
        )
        book = self._book
        book.environments[env_name] = EnvironmentRecord(env_name, semantic_map, body)
        book.bodies[body] = BodyEntry("environment", env_name, link_names(cid, body))
        return semantic_map

    @synchronized
    def environment(self, name: str) -> SemanticMap:
        """Return the semantic map of environment ``name``."""
        self._check_open()
        record = self._book.environments.get(name)
        if record is None:
            raise UnknownNameError("environment", name, self._book.environments)
        return record.semantic_map

    @property
    @synchronized
    def environments(self) -> tuple[str, ...]:
        """Names of the loaded environments."""
        self._check_open()
        return tuple(self._book.environments)

    @property
    @synchronized
    def surfaces(self) -> Mapping[str, Surface]:
        """All support surfaces of all environments, by link name."""
        self._check_open()
        out: dict[str, Surface] = {}
        for record in self._book.environments.values():
            out.update(record.semantic_map.surfaces)
        return MappingProxyType(out)

    @synchronized
    def surface(self, name: str) -> Surface:
        """Return the surface called ``name``; :class:`UnknownNameError` lists the known ones."""
        surfaces = self.surfaces
        if name not in surfaces:
            raise UnknownNameError("surface", name, surfaces)
        return surfaces[name]

    @synchronized
    def surface_below(self, x: float, y: float) -> Surface | None:
        """Return the highest surface whose rectangle contains world (x, y), m, or None."""
        best: Surface | None = None
        for record in self._book.environments.values():
            s = record.semantic_map.surface_below(x, y)
            if s is not None and (best is None or s.top_z_m > best.top_z_m):
                best = s
        return best

    # --- household objects -----------------------------------------------------------------

    @synchronized
    def resting_pose(
        self,
        type_or_name: str,
        x: float,
        y: float,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> Pose:
        """Return the pose at which an object of that type rests on a surface, its frame at (x, y).

        The lowest point of its collision geometry (at yaw ``yaw_rad``) touches the surface top.
        ``type_or_name`` is an object in the world (its type is used) or a type name.
        ``surface`` defaults to :meth:`surface_below` (x, y); without one the object rests on
        the floor, z = ``FLOOR_Z_M``.
        """
        self._check_open()
        x, y = _finite(x, "x"), _finite(y, "y")
        yaw = _finite(yaw_rad, "yaw_rad")
        record = self._book.objects.get(type_or_name)
        type_name = record.type if record is not None else type_or_name
        shape = record.shape if record is not None else self.object_types.shape(type_name)
        if isinstance(surface, str):
            surface = self.surface(surface)
        elif surface is None:
            surface = self.surface_below(x, y)
        top = FLOOR_Z_M if surface is None else surface.top_z_m
        orientation = Pose.from_xyz_yaw(0.0, 0.0, 0.0, yaw).orientation
        z = top - lowest_z(shape.points_in_object, orientation)
        return Pose((x, y, z), orientation)

    def _placement(
        self,
        object_type: str,
        where: Pose | Sequence[float],
        yaw_rad: float,
        surface: str | Surface | None,
    ) -> Pose:
        if isinstance(where, Pose):
            return where
        try:
            values = [float(v) for v in where]
        except (TypeError, ValueError, OverflowError) as e:
            raise InvalidInputError(f"pose must be a Pose, [x, y] or [x, y, z]: {where!r}") from e
        if len(values) == 2:
            return self.resting_pose(object_type, values[0], values[1], yaw_rad, surface)
        if len(values) == 3:
            return Pose.from_xyz_yaw(*values, yaw_rad=_finite(yaw_rad, "yaw_rad"))
        raise InvalidInputError(f"position must have 2 or 3 coordinates, got {where!r}")

    @atomic
    def add_object(
        self,
        name: str,
        object_type: str,
        pose_in_world: Pose | Sequence[float],
        *,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> WorldObject:
        """Add a household object.

        Args:
            name: Its unique name.
            object_type: A type known to :attr:`object_types`.
            pose_in_world: A :class:`Pose`; or ``(x, y)``: resting on the surface below (see
                :meth:`resting_pose`); or ``(x, y, z)``: its frame there. m.
            yaw_rad: Rotation about z for the ``(x, y)`` and ``(x, y, z)`` forms, radians.
            surface: For ``(x, y)``: the surface to rest on (default: the one below).

        Raises:
            DuplicateNameError, UnknownNameError (type), InvalidInputError (NaN, bad shape).
        """
        cid = self.client_id
        _check_name(name, "object")
        if name in self._book.objects:
            raise DuplicateNameError("object", name)
        object_type_record = self.object_types.get(object_type)
        shape = self.object_types.shape(object_type)
        pose = self._placement(object_type, pose_in_world, yaw_rad, surface)
        if shape.mesh_hull_in_object is not None:
            body = self._create_mesh_body(object_type, object_type_record.mass_kg)
        else:
            body = load_urdf_file(
                cid,
                self._urdf_file(shape.urdf),  # type: ignore[arg-type]
                fixed_base=False,
                visual_shapes=self.visual_shapes,
                what=f"object type '{object_type}'",
            )
        names = link_names(cid, body)
        record = ObjectRecord(
            name,
            object_type,
            body,
            BaseFrame.of(cid, body),
            tuple(range(-1, len(names) - 1)),
            shape,
        )
        set_base_pose(cid, body, record.base_frame, pose.position, pose.orientation)
        book = self._book
        book.objects[name] = record
        book.poses[name] = pose
        book.bodies[body] = BodyEntry("object", name, names)
        return self.object(name)

    def _create_mesh_body(self, object_type: str, mass_kg: float) -> int:
        cid = self.client_id
        if object_type not in self._mesh_shapes:
            t = self.object_types.get(object_type)
            hull = self.object_types.shape(object_type).mesh_hull_in_object
            collision = pybullet.createCollisionShape(
                pybullet.GEOM_MESH,
                vertices=hull.tolist(),
                physicsClientId=cid,  # type: ignore[union-attr]
            )
            visual = -1
            if self.visual_shapes:
                visual = pybullet.createVisualShape(
                    pybullet.GEOM_MESH,
                    fileName=str(t.mesh_path),
                    meshScale=list(t.mesh_scale),
                    physicsClientId=cid,
                )
            self._mesh_shapes[object_type] = (collision, visual)
        collision, visual = self._mesh_shapes[object_type]
        return pybullet.createMultiBody(
            baseMass=mass_kg,
            baseCollisionShapeIndex=collision,
            baseVisualShapeIndex=visual,
            physicsClientId=cid,
        )

    def _check_open(self) -> None:
        if not self._client.connected:
            raise WorldClosedError("the world is closed")

    def _record(self, name: str) -> ObjectRecord:
        if not self._client.connected:
            raise WorldClosedError("the world is closed")
        record = self._book.objects.get(name)
        if record is None:
            raise UnknownNameError("object", name, self._book.objects)
        return record

    @synchronized
    def object(self, name: str) -> WorldObject:
        """Return the object called ``name`` as it is now."""
        record = self._record(name)
        pose = self._book.poses[name]
        attachment = self._book.attachments.get(name)
        points = transform_points(pose, record.shape.points_in_object)
        return WorldObject(
            name,
            record.type,
            pose,
            record.shape.box_in_object,
            Aabb.of_points(points),
            None if attachment is None else attachment.link,
        )

    @property
    @synchronized
    def object_names(self) -> tuple[str, ...]:
        """Names of the household objects, in the order they were added."""
        self._check_open()
        return tuple(self._book.objects)

    @synchronized
    def object_pose(self, name: str) -> Pose:
        """World pose of the object's frame."""
        self._record(name)
        return self._book.poses[name]

    @synchronized
    def object_type(self, name: str) -> str:
        """Type name of the object."""
        return self._record(name).type

    @atomic
    def remove_object(self, name: str) -> None:
        """Remove an object (detaching it first if held)."""
        record = self._record(name)
        book = self._book
        book.attachments.pop(name, None)
        del book.objects[name], book.poses[name], book.bodies[record.body]
        if any(record.body in s.body_ids for s in self._snapshots):
            book.parked[record.body] = record
            pybullet.resetBasePositionAndOrientation(
                record.body,
                (1.0e4 + 10.0 * record.body, 1.0e4, _PARK_Z_M),
                (0, 0, 0, 1),
                physicsClientId=self.client_id,
            )
        else:
            pybullet.removeBody(record.body, physicsClientId=self.client_id)
        self._collect_parked()

    def _collect_parked(self) -> None:
        book = self._book
        for body in [b for b in book.parked if not any(b in s.body_ids for s in self._snapshots)]:
            del book.parked[body]
            pybullet.removeBody(body, physicsClientId=self.client_id)
