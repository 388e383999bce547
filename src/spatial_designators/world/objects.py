"""Household objects: adding, placing, moving, removing, and holding them in a robot link.

An object is addressed by its unique name and has a type from the world's
:class:`~.object_types.ObjectTypeRegistry`. Its pose is the pose of its own frame (its URDF
root link, or its mesh frame), which need not be the centre of its geometry. Frames: every
``*_in_world`` pose is in the world frame, metres and quaternions ``(x, y, z, w)``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import pybullet

from ..errors import InvalidInputError, UnknownNameError, WorldError
from ..pose import Pose
from ..pose import finite_number as finite
from .bodies import BaseFrame, link_names, load_urdf_file, set_base_pose
from .checks import check_name
from .client import WorldClient
from .collisions import BodyEntry
from .environments import Environments
from .errors import DuplicateNameError
from .geometry import Aabb, OrientedBox, lowest_z, transform_points
from .interrupts import atomic, synchronized
from .robot_body import RobotBody
from .semantic_map import Surface
from .snapshot import Attachment, ObjectRecord, collect_parked, discard_object_body

FLOOR_Z_M = 0.0
"""Height objects rest at when no support surface lies under them, m."""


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


class Objects:
    """The household objects of one world (see :class:`World` for the API)."""

    def __init__(self, client: WorldClient, environments: Environments, robot: RobotBody) -> None:
        """Work on ``client``'s bookkeeping; rest objects on ``environments``' surfaces."""
        self._client = client
        self._lock = client.lock
        self._environments = environments
        self._robot = robot
        self._mesh_shapes: dict[str, tuple[int, int]] = {}  # type -> (collision, visual)

    def record(self, name: str) -> ObjectRecord:
        """The record of object ``name``.

        Raises:
            WorldClosedError: the world is closed. UnknownNameError: no such object.
        """
        self._client.check_open()
        record = self._client.book.objects.get(name)
        if record is None:
            raise UnknownNameError("object", name, self._client.book.objects)
        return record

    @synchronized
    def resting_pose(
        self,
        type_or_name: str,
        x: float,
        y: float,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> Pose:
        """The pose resting on a surface, its frame at (x, y); see :meth:`World.resting_pose`."""
        self._client.check_open()
        x, y = finite(x, "x"), finite(y, "y")
        yaw = finite(yaw_rad, "yaw_rad")
        record = self._client.book.objects.get(type_or_name)
        type_name = record.type if record is not None else type_or_name
        types = self._client.object_types
        shape = record.shape if record is not None else types.shape(type_name)
        if isinstance(surface, str):
            surface = self._environments.surface(surface)
        elif surface is None:
            surface = self._environments.surface_below(x, y)
        orientation = Pose.from_xyz_yaw(0.0, 0.0, 0.0, yaw).orientation
        if surface is None:
            top = FLOOR_Z_M
        elif surface.region.flat:  # one box or disc, boxes with equal tops
            top = surface.top_z_m
        else:  # the real top under the footprint: a union of boxes may differ in height
            hull = transform_points(Pose((x, y, 0.0), orientation), shape.points_in_object)
            top = self._environments.ground_top(surface, hull[:, :2])
        z = top - lowest_z(shape.points_in_object, orientation)
        return Pose((x, y, z), orientation)

    def placement(
        self,
        object_type: str,
        where: Pose | Sequence[float],
        yaw_rad: float,
        surface: str | Surface | None,
    ) -> Pose:
        """The pose meant by a Pose, ``(x, y)`` (resting) or ``(x, y, z)`` and a yaw (rad)."""
        if isinstance(where, Pose):
            return where
        try:
            values = [float(v) for v in where]
        except (TypeError, ValueError, OverflowError) as e:
            raise InvalidInputError(f"pose must be a Pose, [x, y] or [x, y, z]: {where!r}") from e
        if len(values) == 2:
            return self.resting_pose(object_type, values[0], values[1], yaw_rad, surface)
        if len(values) == 3:
            x, y, z = values
            return Pose.from_xyz_yaw(x, y, z, yaw_rad=finite(yaw_rad, "yaw_rad"))
        raise InvalidInputError(f"position must have 2 or 3 coordinates, got {where!r}")

    @atomic
    def add(
        self,
        name: str,
        object_type: str,
        pose_in_world: Pose | Sequence[float],
        *,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> WorldObject:
        """Add a household object; see :meth:`World.add_object`."""
        client = self._client
        cid = client.id
        check_name(name, "object")
        if name in client.book.objects:
            raise DuplicateNameError("object", name)
        object_type_record = client.object_types.get(object_type)
        shape = client.object_types.shape(object_type)
        pose = self.placement(object_type, pose_in_world, yaw_rad, surface)
        if shape.mesh_hull_in_object is not None:
            body = self._create_mesh_body(object_type, object_type_record.mass_kg)
        else:
            if shape.urdf is None:  # never: a type has a mesh or a URDF
                raise WorldError(f"object type '{object_type}' has neither a mesh nor a URDF")
            body = load_urdf_file(
                cid,
                client.urdf_file(shape.urdf),
                fixed_base=False,
                visual_shapes=client.visual_shapes,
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
        book = client.book
        book.objects[name] = record
        book.poses[name] = pose
        book.bodies[body] = BodyEntry("object", name, names)
        return self.get(name)

    def _create_mesh_body(self, object_type: str, mass_kg: float) -> int:
        client = self._client
        cid = client.id
        if object_type not in self._mesh_shapes:
            t = client.object_types.get(object_type)
            hull = client.object_types.shape(object_type).mesh_hull_in_object
            if hull is None:  # never: called for mesh types only
                raise WorldError(f"object type '{object_type}' has no mesh")
            collision = pybullet.createCollisionShape(
                pybullet.GEOM_MESH, vertices=hull.tolist(), physicsClientId=cid
            )
            visual = -1
            if client.visual_shapes:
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

    @synchronized
    def get(self, name: str) -> WorldObject:
        """The object called ``name`` as it is now."""
        record = self.record(name)
        book = self._client.book
        pose = book.poses[name]
        attachment = book.attachments.get(name)
        points = transform_points(pose, record.shape.points_in_object)
        return WorldObject(
            name,
            record.type,
            pose,
            record.shape.box_in_object,
            Aabb.of_points(points),
            None if attachment is None else attachment.link,
        )

    @synchronized
    def names(self) -> tuple[str, ...]:
        """Names of the household objects, in the order they were added."""
        self._client.check_open()
        return tuple(self._client.book.objects)

    @synchronized
    def pose(self, name: str) -> Pose:
        """World pose of the object's frame."""
        self.record(name)
        return self._client.book.poses[name]

    @synchronized
    def type(self, name: str) -> str:
        """Type name of the object."""
        return self.record(name).type

    @atomic
    def remove(self, name: str) -> None:
        """Remove an object (detaching it first if held)."""
        record = self.record(name)
        client = self._client
        book = client.book
        book.attachments.pop(name, None)
        del book.objects[name], book.poses[name], book.bodies[record.body]
        discard_object_body(client.id, book, client.snapshots, record)
        collect_parked(client.id, book, client.snapshots)

    @atomic
    def move(
        self,
        name: str,
        pose_in_world: Pose | Sequence[float],
        *,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> Pose:
        """Move an object; an attached one stays attached with its new offset to the link."""
        record = self.record(name)
        pose = self.placement(record.type, pose_in_world, yaw_rad, surface)
        cid = self._client.id
        set_base_pose(cid, record.body, record.base_frame, pose.position, pose.orientation)
        self._client.book.poses[name] = pose
        attachment = self._client.book.attachments.get(name)
        if attachment is not None:
            self.attach(name, attachment.link)
        return pose

    @atomic
    def attach(self, name: str, robot_link: str) -> None:
        """Fix an object to a robot link at their current relative pose."""
        record = self.record(name)
        robot = self._robot.require()
        index = robot.link_index(robot_link)
        link_in_world = robot.link_pose(self._client.id, index)
        object_in_link = link_in_world.inverse() @ self._client.book.poses[record.name]
        self._client.book.attachments[name] = Attachment(name, robot_link, index, object_in_link)

    @atomic
    def detach(self, name: str) -> None:
        """Release an attached object where it is; :class:`WorldError` if it is not attached."""
        self.record(name)
        if self._client.book.attachments.pop(name, None) is None:
            raise WorldError(f"object '{name}' is not attached")

    @synchronized
    def attachments(self) -> Mapping[str, str]:
        """Attached object name -> robot link name."""
        self._client.check_open()
        return {n: a.link for n, a in self._client.book.attachments.items()}
