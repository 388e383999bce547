"""Contact queries of a world: what an object, a would-be object or the robot touches.

The semantics (touching versus penetrating, the categories) are :mod:`.collisions`'. A query
at a probe pose moves the object or the robot there and puts it back inside one locked step,
with Ctrl-C deferred until it is back (:func:`~.interrupts.restoring`): no other thread and no
interrupt ever sees the world at a probe pose. World frame, metres.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping

import numpy as np
import pybullet

from ..errors import InvalidInputError
from ..pose import Pose
from . import collisions
from .bodies import set_base_pose
from .client import WorldClient
from .collisions import DEFAULT_PENETRATION_TOLERANCE_M, DEFAULT_TOUCH_DISTANCE_M, Contact
from .collisions import ContactReport as ContactReport
from .geometry import transform_points
from .interrupts import restoring, synchronized
from .objects import Objects
from .robot_body import BaseXYYaw, RobotBody


class Contacts:
    """Contact queries of one world (see :class:`World` for the API)."""

    def __init__(self, client: WorldClient, objects: Objects, robot: RobotBody) -> None:
        """Query ``client``'s bodies; probe ``objects`` and ``robot`` at other poses."""
        self._client = client
        self._lock = client.lock
        self._objects = objects
        self._robot = robot
        self._probes: dict[str, tuple[int, np.ndarray]] = {}  # type -> (hull shape, points)

    @synchronized
    def of_object(
        self,
        name: str,
        pose_in_world: Pose | None = None,
        penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M,
        touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M,
    ) -> ContactReport:
        """What an object touches, where it is or at a probe pose; see :meth:`World.contacts`."""
        record = self._objects.record(name)
        if pose_in_world is not None and not isinstance(pose_in_world, Pose):
            raise InvalidInputError(f"pose_in_world must be a Pose, got {pose_in_world!r}")
        cid = self._client.fresh_broadphase()
        saved = self._client.book.poses[name]

        def put_back() -> None:
            set_base_pose(cid, record.body, record.base_frame, saved.position, saved.orientation)

        with restoring(put_back) if pose_in_world is not None else contextlib.nullcontext():
            if pose_in_world is not None:
                p, q = pose_in_world.position, pose_in_world.orientation
                set_base_pose(cid, record.body, record.base_frame, p, q)
            out = collisions.parts_contacts(
                cid,
                [(record.body, i, name) for i in record.link_indices],
                self._client.book.bodies,
                (),
                penetration_tolerance_m,
                touch_distance_m,
            )
        return collisions.report(name, out, penetration_tolerance_m, touch_distance_m)

    @synchronized
    def of_probe(
        self,
        object_type: str,
        pose_in_world: Pose,
        penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M,
        touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M,
    ) -> ContactReport:
        """What a type's convex hull would touch there; see :meth:`World.probe_contacts`."""
        if not isinstance(pose_in_world, Pose):
            raise InvalidInputError(f"pose_in_world must be a Pose, got {pose_in_world!r}")
        cid = self._client.fresh_broadphase()
        shape_id, hull = self._probe_shape(object_type)
        points = transform_points(pose_in_world, hull)
        d = touch_distance_m
        lo, hi = points.min(axis=0) - d, points.max(axis=0) + d
        hits = pybullet.getOverlappingObjects(lo.tolist(), hi.tolist(), physicsClientId=cid)
        part = f"{object_type} probe"
        out: list[Contact] = []
        for other, other_link in hits or ():
            entry = self._client.book.bodies.get(other)
            if entry is None:
                continue
            found = pybullet.getClosestPoints(
                bodyA=-1,
                bodyB=other,
                distance=d,
                linkIndexB=other_link,
                collisionShapeA=shape_id,
                collisionShapePositionA=pose_in_world.position,
                collisionShapeOrientationA=pose_in_world.orientation,
                physicsClientId=cid,
            )
            if found:
                out.append(
                    collisions.closest_contact(
                        part, entry, other_link, found, penetration_tolerance_m
                    )
                )
        return collisions.report(part, out, penetration_tolerance_m, touch_distance_m)

    def _probe_shape(self, object_type: str) -> tuple[int, np.ndarray]:
        cached = self._probes.get(object_type)
        if cached is None:
            types = self._client.object_types
            hull = np.asarray(types.shape(object_type).points_in_object, dtype=float)
            shape_id = pybullet.createCollisionShape(
                pybullet.GEOM_MESH, vertices=hull.tolist(), physicsClientId=self._client.id
            )
            cached = self._probes[object_type] = (shape_id, hull)
        return cached

    @contextlib.contextmanager
    def _robot_placed(
        self, base: BaseXYYaw | Pose | None, joint_positions: Mapping[str, float] | None
    ) -> Iterator[None]:
        """Put the robot at ``base`` / ``joint_positions`` for the block, then back exactly.

        Base, joints and held objects come back as they were, also on errors; Ctrl-C is
        deferred until they are. The caller holds the world's lock.
        """
        robot = self._robot.require()
        book = self._client.book
        saved_base, saved_joints = book.robot_base, dict(book.joints)
        saved_held = {n: book.poses[n] for n in book.attachments}
        moves = base is not None or bool(joint_positions)

        def put_back() -> None:
            cid, book = self._client.id, self._client.book
            if joint_positions:
                robot.reset_joints(cid, saved_joints)
                book.joints = dict(saved_joints)
            if base is not None and saved_base is not None:
                pose = saved_base
                set_base_pose(cid, robot.body, robot.base_frame, pose.position, pose.orientation)
                book.robot_base = pose
            for name, pose in saved_held.items():  # exactly as before, no round-off
                record = book.objects[name]
                set_base_pose(cid, record.body, record.base_frame, pose.position, pose.orientation)
                book.poses[name] = pose

        with restoring(put_back) if moves else contextlib.nullcontext():
            if base is not None:
                self._robot.set_base(base)
            if joint_positions:
                self._robot.set_joint_positions(joint_positions)
            yield

    def _robot_parts(self) -> list[tuple[int, int, str]]:
        """(body, link, part name) of the robot's collision links and of what it holds."""
        robot = self._robot.require()
        book = self._client.book
        held = [book.objects[n] for n in book.attachments]
        parts = [(robot.body, i, robot.link_names[i + 1]) for i in robot.collision_links]
        parts += [(r.body, i, r.name) for r in held for i in r.link_indices]
        return parts

    @synchronized
    def of_robot(
        self,
        base: BaseXYYaw | Pose | None = None,
        joint_positions: Mapping[str, float] | None = None,
        penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M,
        touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M,
    ) -> ContactReport:
        """What the robot and what it holds touch; see :meth:`World.robot_collisions`."""
        robot = self._robot.require()
        with self._robot_placed(base, joint_positions):
            cid = self._client.fresh_broadphase()
            book = self._client.book
            skip = {book.objects[n].body for n in book.attachments} | {robot.body}
            out = collisions.parts_contacts(
                cid,
                self._robot_parts(),
                book.bodies,
                skip,
                penetration_tolerance_m,
                touch_distance_m,
            )
        return collisions.report(robot.name, out, penetration_tolerance_m, touch_distance_m)

    @synchronized
    def robot_boxes(
        self,
        base: BaseXYYaw | Pose | None = None,
        joint_positions: Mapping[str, float] | None = None,
    ) -> np.ndarray:
        """The world-frame axis-aligned boxes of the robot's collision links and what it holds.

        Shape ``(n, 2, 3)``: each part's min and max corner, m (pybullet's, which include its
        collision margin), with the robot placed as :meth:`of_robot` places it.
        """
        with self._robot_placed(base, joint_positions):
            cid = self._client.id
            boxes = [
                pybullet.getAABB(body, link, physicsClientId=cid)
                for body, link, _ in self._robot_parts()
            ]
        return np.asarray(boxes, dtype=float).reshape(-1, 2, 3)
