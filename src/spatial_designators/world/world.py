"""The projection world: environments, household objects and the PR2 in one pybullet client.

:class:`World` adds to :class:`~spatial_designators.world._core.WorldCore` (client, environments,
surfaces, objects) the robot, attachments, collision queries, snapshots and copies. Frames:
``*_in_world`` poses are in the world frame; metres, radians, quaternions ``(x, y, z, w)``.
"""

from __future__ import annotations

import contextlib
import weakref
from collections.abc import Mapping, Sequence

import numpy as np
import pybullet

from ..errors import InvalidInputError, WorldError
from ..pose import Pose
from . import collisions
from ._core import WorldCore, _finite
from .bodies import load_urdf_file, set_base_pose
from .collisions import (
    DEFAULT_PENETRATION_TOLERANCE_M,
    DEFAULT_TOUCH_DISTANCE_M,
    BodyEntry,
    Contact,
    ContactReport,
)
from .errors import StaleSnapshotError
from .geometry import transform_points
from .interrupts import atomic, restoring, synchronized
from .robot import PR2_TORSO_JOINT, RobotModel, robot_urdf
from .semantic_map import Surface
from .snapshot import Attachment, WorldSnapshot, _drop_state
from .stability import simulate_displacements

BaseXYYaw = tuple[float, float, float]


class World(WorldCore):
    """A projection world owning one pybullet DIRECT client; use it as a context manager.

    Several worlds may exist at once; each passes its own ``physicsClientId`` to pybullet.
    After :meth:`close` every operation raises :class:`~.errors.WorldClosedError`.

    Thread safety: a world may be shared by threads. Every public method holds :attr:`lock`
    (re-entrant), so calls are serialised; the probes (:meth:`robot_collisions`,
    :meth:`contacts` at a pose, :meth:`settle`) move things and put them back inside one
    locked step, so no other thread ever sees the robot or an object at a probe pose.

    Interrupts: a probe's clean-up cannot be split by Ctrl-C. ``SIGINT`` is deferred while a
    method changes the world and while a probe puts it back, and delivered (as
    :class:`KeyboardInterrupt`) once the world is exactly as before (:mod:`.interrupts`).
    """

    # --- moving objects, attachments -------------------------------------------------------

    @atomic
    def move_object(
        self,
        name: str,
        pose_in_world: Pose | Sequence[float],
        *,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> Pose:
        """Move an object (same forms as :meth:`add_object`); return its new pose.

        An attached object stays attached, with its new offset to the link.
        """
        record = self._record(name)
        pose = self._placement(record.type, pose_in_world, yaw_rad, surface)
        cid = self.client_id
        set_base_pose(cid, record.body, record.base_frame, pose.position, pose.orientation)
        self._book.poses[name] = pose
        attachment = self._book.attachments.get(name)
        if attachment is not None:
            self.attach(name, attachment.link)
        return pose

    @atomic
    def attach(self, name: str, robot_link: str) -> None:
        """Fix an object to a robot link at their current relative pose.

        From then on the object follows the link when the base or the joints move.
        """
        record = self._record(name)
        robot = self._require_robot()
        index = robot.link_index(robot_link)
        link_in_world = robot.link_pose(self.client_id, index)
        object_in_link = link_in_world.inverse() @ self._book.poses[record.name]
        self._book.attachments[name] = Attachment(name, robot_link, index, object_in_link)

    @atomic
    def detach(self, name: str) -> None:
        """Release an attached object where it is; :class:`WorldError` if it is not attached."""
        self._record(name)
        if self._book.attachments.pop(name, None) is None:
            raise WorldError(f"object '{name}' is not attached")

    @property
    @synchronized
    def attachments(self) -> Mapping[str, str]:
        """Attached object name -> robot link name."""
        self._check_open()
        return {n: a.link for n, a in self._book.attachments.items()}

    def _follow_links(self) -> None:
        book = self._book
        robot = book.robot
        if robot is None or not book.attachments:
            return
        cid = self.client_id
        for name, a in book.attachments.items():
            pose = robot.link_pose(cid, a.link_index) @ a.object_in_link
            record = book.objects[name]
            set_base_pose(cid, record.body, record.base_frame, pose.position, pose.orientation)
            book.poses[name] = pose

    # --- the robot ---------------------------------------------------------------------------

    @atomic
    def add_robot(
        self,
        robot_type: str = "pr2",
        *,
        base: BaseXYYaw | Pose = (0.0, 0.0, 0.0),
        torso_height_m: float | None = None,
        joint_positions: Mapping[str, float] | None = None,
    ) -> RobotModel:
        """Load the robot (only ``"pr2"``: example-robot-data's PR2 URDF) with a fixed base.

        Args:
            robot_type: ``"pr2"``.
            base: Base footprint pose on the floor, ``(x, y, yaw)`` in m, m, rad, or a Pose.
            torso_height_m: Position of ``torso_lift_joint`` (m, 0 .. 0.31 on this PR2).
            joint_positions: Further joint positions by name (rad or m).

        Raises:
            WorldError: the world has a robot already. UnknownNameError: unknown robot type.
        """
        cid = self.client_id
        if self._book.robot is not None:
            raise WorldError(f"the world already has a robot ('{self._book.robot.name}')")
        model = robot_urdf(robot_type)
        body = load_urdf_file(
            cid,
            self._urdf_file(model),
            fixed_base=True,
            visual_shapes=self.visual_shapes,
            what=f"robot '{robot_type}'",
        )
        robot = RobotModel(robot_type, model, cid, body)
        book = self._book
        book.robot = robot
        book.bodies[body] = BodyEntry("robot", robot.name, robot.link_names)
        book.joints = robot.read_joint_positions(cid)
        positions = dict(joint_positions or {})
        if torso_height_m is not None:
            positions[PR2_TORSO_JOINT] = torso_height_m
        try:
            self.set_robot_base(base)
            self.set_joint_positions(positions)
        except BaseException:  # leave no half-configured robot behind
            del book.bodies[body]
            book.robot, book.robot_base, book.joints = None, None, {}
            pybullet.removeBody(body, physicsClientId=cid)
            raise
        return robot

    @property
    @synchronized
    def robot(self) -> RobotModel | None:
        """The robot's joint and link tables (names, indices, limits), or None."""
        self._check_open()
        return self._book.robot

    def _require_robot(self) -> RobotModel:
        robot = self._book.robot
        if robot is None:
            self._check_open()
            raise WorldError("the world has no robot; add one with add_robot()")
        return robot

    @atomic
    def set_robot_base(self, base: BaseXYYaw | Pose) -> None:
        """Put the robot's base frame at ``(x, y, yaw)`` (m, m, rad) on the floor, or a Pose."""
        robot = self._require_robot()
        if isinstance(base, Pose):
            pose = base
        else:
            try:
                x, y, yaw = base
            except (TypeError, ValueError) as e:
                raise InvalidInputError(f"robot base must be (x, y, yaw), got {base!r}") from e
            pose = Pose.from_xyz_yaw(_finite(x, "x"), _finite(y, "y"), 0.0, _finite(yaw, "yaw"))
        set_base_pose(self.client_id, robot.body, robot.base_frame, pose.position, pose.orientation)
        self._book.robot_base = pose
        self._follow_links()

    @property
    @synchronized
    def robot_base_pose(self) -> Pose:
        """World pose of the robot's base frame (``base_footprint`` for the PR2)."""
        self._require_robot()
        return self._book.robot_base  # type: ignore[return-value]

    @property
    @synchronized
    def robot_base(self) -> BaseXYYaw:
        """The robot's base as ``(x, y, yaw)``: m, m, rad."""
        pose = self.robot_base_pose
        return (pose.x, pose.y, pose.yaw)

    @atomic
    def set_joint_positions(self, positions: Mapping[str, float]) -> None:
        """Set joints by name (rad or m) in one batched call; attached objects follow.

        Raises:
            UnknownNameError: a name is not a movable joint. InvalidInputError: NaN or a value
                outside the joint's limits. Nothing changes when any value is rejected.
        """
        robot = self._require_robot()
        checked: dict[str, float] = {}
        for name, value in positions.items():
            joint = robot.joint(name)
            if joint.kind not in ("revolute", "prismatic"):
                raise InvalidInputError(f"joint '{name}' is {joint.kind}, not movable")
            checked[name] = joint.check(value)
        if not checked:
            return
        robot.reset_joints(self.client_id, checked)
        self._book.joints.update(checked)
        self._follow_links()

    @synchronized
    def joint_positions(self) -> dict[str, float]:
        """Positions of all movable joints by name (rad or m)."""
        self._require_robot()
        return dict(self._book.joints)

    @synchronized
    def set_torso_height(self, height_m: float) -> None:
        """Set the PR2 torso (``torso_lift_joint``), m."""
        self.set_joint_positions({PR2_TORSO_JOINT: height_m})

    @property
    @synchronized
    def torso_height_m(self) -> float:
        """Position of the PR2's ``torso_lift_joint``, m."""
        self._require_robot()
        return self._book.joints[PR2_TORSO_JOINT]

    @synchronized
    def robot_link_pose(self, link_name: str) -> Pose:
        """World pose of a robot link's frame (the URDF link frame)."""
        robot = self._require_robot()
        return robot.link_pose(self.client_id, robot.link_index(link_name))

    # --- collision queries -----------------------------------------------------------------

    def _fresh_broadphase(self) -> int:
        cid = self.client_id
        if self._broadphase_stale:  # restoreState leaves the broadphase AABBs behind
            pybullet.performCollisionDetection(physicsClientId=cid)
            self._broadphase_stale = False
        return cid

    @synchronized
    def contacts(
        self,
        name: str,
        pose_in_world: Pose | None = None,
        *,
        penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M,
        touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M,
    ) -> ContactReport:
        """Report what an object touches or penetrates (semantics: :mod:`.collisions`).

        Args:
            name: The object.
            pose_in_world: Test the object there instead, then put it back: the world is left
                exactly as it was (also when interrupted: Ctrl-C waits until it is back).
            penetration_tolerance_m: Overlap depth still counted as touching, m.
            touch_distance_m: Gap still counted as touching, m.
        """
        record = self._record(name)
        if pose_in_world is not None and not isinstance(pose_in_world, Pose):
            raise InvalidInputError(f"pose_in_world must be a Pose, got {pose_in_world!r}")
        cid = self._fresh_broadphase()
        saved = self._book.poses[name]

        def put_back() -> None:
            set_base_pose(cid, record.body, record.base_frame, saved.position, saved.orientation)

        with restoring(put_back) if pose_in_world is not None else contextlib.nullcontext():
            if pose_in_world is not None:
                p, q = pose_in_world.position, pose_in_world.orientation
                set_base_pose(cid, record.body, record.base_frame, p, q)
            out = collisions.parts_contacts(
                cid,
                [(record.body, i, name) for i in record.link_indices],
                self._book.bodies,
                (),
                penetration_tolerance_m,
                touch_distance_m,
            )
        return collisions.report(name, out, penetration_tolerance_m, touch_distance_m)

    @atomic
    def settle(
        self,
        names: Sequence[str] | None = None,
        duration_s: float = 0.25,
        time_step_s: float = 1 / 240,
    ) -> dict[str, float]:
        """Simulate gravity for ``duration_s`` and report how far each object moved, m.

        A stability check: objects resting properly move less than a few millimetres. Objects
        held by the robot stay put and the robot takes no part (it is moved out of the way for
        the simulation). The world is restored exactly afterwards, also when interrupted: a
        Ctrl-C ends the simulation early and is raised once the world is restored.

        Args:
            names: The objects to report (default: all that are not held).
            duration_s: Simulated time, s (at most 5 s).
            time_step_s: The physics step, s.
        """
        duration = _finite(duration_s, "duration_s")
        step = _finite(time_step_s, "time_step_s")
        if not (0.0 < duration <= 5.0 and 0.0 < step <= duration):
            raise InvalidInputError(
                f"need 0 < time_step_s <= duration_s <= 5, got {time_step_s!r}, {duration_s!r}"
            )
        held = set(self._book.attachments)
        if names is None:
            names = [n for n in self._book.objects if n not in held]
        records = [self._record(n) for n in names]
        cid = self.client_id
        snap = self.snapshot()

        def put_back() -> None:
            pybullet.setGravity(0.0, 0.0, 0.0, physicsClientId=cid)
            self.restore(snap)

        with restoring(put_back) as interrupt:
            robot = self._book.robot
            if robot is not None:
                set_base_pose(cid, robot.body, robot.base_frame, (0.0, 0.0, -1.0e3), (0, 0, 0, 1))
            return simulate_displacements(
                cid,
                {r.name: r.body for r in records},
                max(1, round(duration / step)),
                step,
                stop=lambda: interrupt.interrupted,  # raised after the restore
            )

    @synchronized
    def probe_contacts(
        self,
        object_type: str,
        pose_in_world: Pose,
        *,
        penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M,
        touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M,
    ) -> ContactReport:
        """Report what an object of ``object_type`` would touch at ``pose_in_world``.

        No body is added: the type's convex hull (a cached collision shape, not a body, so
        snapshots and copies are unaffected) is tested against the world's bodies, broadphase
        first. The hull is conservative for concave types (a mug's handle gap is filled).
        Contacts carry the part name ``"<type> probe"``.
        """
        if not isinstance(pose_in_world, Pose):
            raise InvalidInputError(f"pose_in_world must be a Pose, got {pose_in_world!r}")
        cid = self._fresh_broadphase()
        shape_id, hull = self._probe_shape(object_type)
        points = transform_points(pose_in_world, hull)
        d = touch_distance_m
        lo, hi = points.min(axis=0) - d, points.max(axis=0) + d
        hits = pybullet.getOverlappingObjects(lo.tolist(), hi.tolist(), physicsClientId=cid)
        part = f"{object_type} probe"
        out: list[Contact] = []
        for other, other_link in hits or ():
            entry = self._book.bodies.get(other)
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
            hull = np.asarray(self.object_types.shape(object_type).points_in_object, dtype=float)
            shape_id = pybullet.createCollisionShape(
                pybullet.GEOM_MESH, vertices=hull.tolist(), physicsClientId=self.client_id
            )
            cached = self._probes[object_type] = (shape_id, hull)
        return cached

    @synchronized
    def robot_collisions(
        self,
        base: BaseXYYaw | Pose | None = None,
        joint_positions: Mapping[str, float] | None = None,
        *,
        penetration_tolerance_m: float = DEFAULT_PENETRATION_TOLERANCE_M,
        touch_distance_m: float = DEFAULT_TOUCH_DISTANCE_M,
    ) -> ContactReport:
        """Report what the robot and what it holds touch or penetrate.

        Contacts with the environment and the objects; no self-collisions, nor contacts with
        its own attached objects.

        ``base`` and ``joint_positions`` test the robot so placed, then put it back exactly
        (base, joints, held objects), also when the query fails or is interrupted: Ctrl-C is
        deferred until the robot is back. Each contact's ``part`` is the robot link (or the
        attached object) concerned.
        """
        robot = self._require_robot()
        saved_base, saved_joints = self._book.robot_base, dict(self._book.joints)
        saved_held = {n: self._book.poses[n] for n in self._book.attachments}
        moves = base is not None or bool(joint_positions)

        def put_back() -> None:
            cid, book = self.client_id, self._book
            if joint_positions:
                robot.reset_joints(cid, saved_joints)
                book.joints = dict(saved_joints)
            if base is not None:
                pose = saved_base
                set_base_pose(cid, robot.body, robot.base_frame, pose.position, pose.orientation)
                book.robot_base = pose
            for name, pose in saved_held.items():  # exactly as before, no round-off
                record = book.objects[name]
                set_base_pose(cid, record.body, record.base_frame, pose.position, pose.orientation)
                book.poses[name] = pose

        with restoring(put_back) if moves else contextlib.nullcontext():
            if base is not None:
                self.set_robot_base(base)
            if joint_positions:
                self.set_joint_positions(joint_positions)
            cid = self._fresh_broadphase()
            book = self._book
            held = [book.objects[n] for n in book.attachments]
            parts = [(robot.body, i, robot.link_names[i + 1]) for i in robot.collision_links]
            parts += [(r.body, i, r.name) for r in held for i in r.link_indices]
            skip = {r.body for r in held} | {robot.body}
            out = collisions.parts_contacts(
                cid, parts, book.bodies, skip, penetration_tolerance_m, touch_distance_m
            )
        return collisions.report(robot.name, out, penetration_tolerance_m, touch_distance_m)

    # --- snapshots and copies --------------------------------------------------------------

    @atomic
    def snapshot(self) -> WorldSnapshot:
        """Save the whole state (pybullet ``saveState``, a few ms, plus the bookkeeping).

        Restore it with :meth:`restore`, as often as wanted, until it is garbage collected.
        """
        cid = self.client_id
        self._collect_parked()
        state = pybullet.saveState(physicsClientId=cid)
        snap = WorldSnapshot(self._client, state, self._book.body_ids(), self._book.clone())
        weakref.finalize(snap, _drop_state, self._client, state)
        self._snapshots.add(snap)
        return snap

    @atomic
    def restore(self, snapshot: WorldSnapshot) -> None:
        """Return to the state of ``snapshot`` (tens of microseconds).

        Objects added since are removed, objects removed since come back.

        Raises:
            StaleSnapshotError: the snapshot is of another world, or a body it needs was
                discarded (by restoring an older snapshot).
        """
        cid = self.client_id
        if snapshot.owner is not self._client:
            raise StaleSnapshotError("the snapshot belongs to another world")
        current = self._book.body_ids()
        if not snapshot.body_ids <= current:
            raise StaleSnapshotError(
                "the snapshot needs bodies that were discarded by restoring an older snapshot"
            )
        for body in current - snapshot.body_ids:
            pybullet.removeBody(body, physicsClientId=cid)
        pybullet.restoreState(snapshot.state_id, physicsClientId=cid)
        self._book = snapshot.book.clone()
        self._broadphase_stale = True

    @synchronized
    def copy(self) -> World:
        """Return an independent world in a new client with the same state.

        Same environments, objects (types, poses), robot (base, joints) and attachments;
        snapshots are not carried over.
        """
        self._check_open()
        book = self._book
        other = World(object_types=self.object_types.copy(), visual_shapes=self.visual_shapes)
        try:
            for env in book.environments.values():
                other.add_environment(env.semantic_map, name=env.name)
            for name, record in book.objects.items():
                other.add_object(name, record.type, book.poses[name])
            if book.robot is not None:
                other._copy_robot(book.robot, book.robot_base, book.joints)  # type: ignore[arg-type]
                other._book.attachments = dict(book.attachments)
        except BaseException:
            other.close()
            raise
        return other

    def _copy_robot(self, robot: RobotModel, base: Pose, joints: Mapping[str, float]) -> None:
        cid = self.client_id
        body = load_urdf_file(
            cid,
            self._urdf_file(robot.urdf),
            fixed_base=True,
            visual_shapes=self.visual_shapes,
            what=f"robot '{robot.type}'",
        )
        mine = RobotModel(robot.type, robot.urdf, cid, body)
        self._book.robot = mine
        self._book.bodies[body] = BodyEntry("robot", mine.name, mine.link_names)
        mine.reset_joints(cid, joints)
        self._book.joints = dict(joints)
        set_base_pose(cid, body, mine.base_frame, base.position, base.orientation)
        self._book.robot_base = base
