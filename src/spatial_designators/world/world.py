"""The projection world, a facade: each method names what it offers; a module per concern works.

Life cycle :mod:`.client`, :mod:`.environments` and surfaces, :mod:`.objects`, the robot
:mod:`.robot_body`, :mod:`.contacts`, :mod:`.state` (snapshots, copies), physics :mod:`.stability`.
"""

from __future__ import annotations

import contextlib
import math
import os
import threading
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from ..pose import Pose
from .client import WorldClient
from .collisions import DEFAULT_PENETRATION_TOLERANCE_M, DEFAULT_TOUCH_DISTANCE_M, ContactReport
from .contacts import Contacts
from .environments import Environments, GroundHit
from .object_types import ObjectTypeRegistry
from .objects import Objects, WorldObject
from .robot import RobotModel
from .robot_body import BaseXYYaw, RobotBody, RobotBodySpec
from .semantic_map import SemanticMap, Surface
from .snapshot import WorldSnapshot
from .stability import Physics
from .state import State
from .urdf import PackageMap

if TYPE_CHECKING:
    import numpy as np
    from typing_extensions import Self

    from ..designators.designator import LocationDesignator
    from ..reasoner import SpatialReasoner
    from ..typing import WorldChange
    from ..viewer import Viewer


class World:
    """A projection world owning one pybullet DIRECT client; use it as a context manager.

    Three kinds of bodies: *environments* (fixed furniture, walls, floor, from a URDF with a
    :class:`SemanticMap`), *household objects* (by name, with a type from :attr:`object_types`)
    and at most one *robot* (any URDF, described by a :class:`~.robot_body.RobotBodySpec`).
    Frames: ``*_in_world`` poses are in the world frame (the environments' root frame); metres,
    radians, quaternions ``(x, y, z, w)``. Several worlds may exist at once, each with its own
    pybullet client. After :meth:`close` every operation raises :class:`~.errors.WorldClosedError`.

    Threads and interrupts: every public method holds :attr:`lock` (re-entrant), so calls are
    serialised; the probes (:meth:`robot_collisions`, :meth:`contacts` at a pose,
    :meth:`settle`) move things and put them back inside one locked step, so no other thread
    ever sees a probe pose. ``SIGINT`` is deferred while a method changes the world and while a
    probe puts it back, and delivered (:class:`KeyboardInterrupt`) once the world is exactly as
    before (:mod:`.interrupts`): Ctrl-C cannot split a clean-up.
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
        self.object_types = object_types or ObjectTypeRegistry.with_builtin_types()
        self.visual_shapes = visual_shapes
        self._client = client = WorldClient(self.object_types, visual_shapes)
        self._environments = Environments(client)
        self._robot_body = RobotBody(client)
        self._objects = Objects(client, self._environments, self._robot_body)
        self._contacts = Contacts(client, self._objects, self._robot_body)
        self._state = State(client)
        self._physics = Physics(client, self._objects, self._state)
        self._revision = 0

    @contextlib.contextmanager
    def _changing(self) -> Iterator[None]:
        """Hold the lock for a change; count it in :attr:`revision` once it is done."""
        with self._client.lock:
            try:
                yield
            finally:
                self._revision += 1

    @property
    def revision(self) -> int:
        """A number that grows with every change of the world, failed attempts included.

        Objects added, moved, removed, attached or detached, the robot added, moved or its joints
        set, an environment added, a snapshot restored: caches of derived data key on it
        (a designator's costmap). Probes that put things back exactly (contacts at a pose,
        :meth:`settle`) do not count. Read it while holding :attr:`lock` to pair it with what
        you read.
        """
        return self._revision

    # --- life cycle (client.py) ------------------------------------------------------------
    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return self._client.closed

    @property
    def lock(self) -> threading.RLock:
        """The world's re-entrant lock; hold it to make several calls one step for other threads.

        Every public method takes it, :meth:`SpatialReasoner.resolve
        <spatial_designators.SpatialReasoner.resolve>` for a whole resolution. Hold it around
        raw pybullet queries made through :attr:`client_id` from several threads.
        """
        return self._client.lock

    @property
    def client_id(self) -> int:
        """The pybullet ``physicsClientId`` of this world (for read-only pybullet queries)."""
        return self._client.id

    def close(self) -> None:
        """Release the pybullet client and temporary files (idempotent)."""
        self._client.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        """Summarise the world from its bookkeeping (no pybullet query); never waits.

        ``<World: busy>`` while another thread holds :attr:`lock` (a log line or a debugger in
        one thread must not wait for, or deadlock with, the thread changing the world).
        """
        if getattr(self, "_client", None) is None:  # __init__ failed before the client
            return "<World: not started>"
        if not self.lock.acquire(blocking=False):
            return "<World: busy>"
        with contextlib.ExitStack() as held:
            held.callback(self.lock.release)
            if self.closed:
                return "<World: closed>"
            robot = self.robot
            counts = [
                f"{n} {what}{'' if n == 1 else 's'}"
                for n, what in ((len(self.surfaces), "surface"), (len(self.object_names), "object"))
            ]
            return (
                f"<World: environments {list(self.environments)}, {', '.join(counts)}, "
                f"{'no robot' if robot is None else f'robot {robot.name}'}>"
            )

    def _repr_png_(self) -> bytes | None:
        """A PNG top view of the whole scene for Jupyter; None when closed or empty.

        Every surface, object and the robot, with axes in metres and the summary as caption
        (:func:`~spatial_designators.scenarios.figures.figure`); the world is not changed.
        """
        if getattr(self, "_client", None) is None:  # __init__ failed before the client
            return None
        from ..scenarios import figures  # not at module level: world/ never imports scenarios/

        return figures.display_png(self, lambda world: figures.figure(world, caption=repr(self)))

    def show(
        self,
        designator: str | LocationDesignator | None = None,
        *,
        n: int = 10,
        seed: int = 0,
        host: str = "127.0.0.1",
        port: int = 8080,
        reasoner: SpatialReasoner | None = None,
    ) -> Viewer:
        """Open the scene in an interactive 3D viewer in the browser (viser, extra ``[viewer]``).

        Shows every body (the robot in its current joints), and with a designator its costmap
        as a coloured height field, its first ``n`` solutions as frames with the placed object
        at the selected one, and a slider through the solutions
        (:mod:`spatial_designators.viewer`). The world is read now and not changed; the viewer
        keeps what it read, so the world may be closed while the viewer runs.

        Args:
            designator: A location designator to show, or None for the scene alone.
            n: Solutions to show.
            seed: Seed of the resolution (without ``reasoner``).
            host: Interface to listen on.
            port: TCP port (0: a free one; a taken one: the next free one).
            reasoner: Resolve with this reasoner (default: a new one on this world).

        Returns:
            The running :class:`~spatial_designators.viewer.Viewer`: its ``url`` to open, and
            ``close()`` (or a ``with`` block) to stop it. In Jupyter it displays as the viewer.

        Raises:
            ViewerUnavailableError: viser is not installed.
            InvalidInputError: a malformed designator, bad ``n`` or port.
        """
        from .. import viewer  # not at module level: optional, and it imports world/

        viewer.import_viser()  # fail before any work when the extra is missing
        scene = viewer.viewer_scene(self, designator, n=n, seed=seed, reasoner=reasoner)
        return viewer.Viewer(scene, host=host, port=port)

    # --- environments and surfaces (environments.py) ---------------------------------------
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
        with self._changing():
            return self._environments.add(urdf, packages, name=name, surface_links=surface_links)

    def environment(self, name: str) -> SemanticMap:
        """Return the semantic map of environment ``name``."""
        return self._environments.get(name)

    @property
    def environments(self) -> tuple[str, ...]:
        """Names of the loaded environments."""
        return self._environments.names()

    @property
    def surfaces(self) -> Mapping[str, Surface]:
        """All support surfaces of all environments, by link name."""
        return self._environments.surfaces()

    def surface(self, name: str) -> Surface:
        """Return the surface called ``name``; :class:`UnknownNameError` lists the known ones."""
        return self._environments.surface(name)

    def surface_below(self, x: float, y: float, below_z_m: float = math.inf) -> Surface | None:
        """The highest surface holding world (x, y) with its top at most ``below_z_m``, m."""
        return self._environments.surface_below(x, y, below_z_m)

    def surface_under(self, footprint_xy: Any, below_z_m: float = math.inf) -> Surface | None:
        """The highest surface covering a quarter of a footprint (shapely), top <= below_z_m."""
        return self._environments.surface_under(footprint_xy, below_z_m)

    def ground_hits(self, points_xy: np.ndarray, from_z_m: float, to_z_m: float) -> list[GroundHit]:
        """What rays from ``from_z_m`` down to ``to_z_m`` at (x, y) meet first, m (furniture)."""
        return self._environments.ground_hits(points_xy, from_z_m, to_z_m)

    # --- household objects (objects.py) ----------------------------------------------------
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
        return self._objects.resting_pose(type_or_name, x, y, yaw_rad, surface)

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
        with self._changing():
            return self._objects.add(
                name, object_type, pose_in_world, yaw_rad=yaw_rad, surface=surface
            )

    def object(self, name: str) -> WorldObject:
        """Return the object called ``name`` as it is now."""
        return self._objects.get(name)

    @property
    def object_names(self) -> tuple[str, ...]:
        """Names of the household objects, in the order they were added."""
        return self._objects.names()

    def object_pose(self, name: str) -> Pose:
        """World pose of the object's frame."""
        return self._objects.pose(name)

    def object_type(self, name: str) -> str:
        """Type name of the object."""
        return self._objects.type(name)

    def remove_object(self, name: str) -> None:
        """Remove an object (detaching it first if held)."""
        with self._changing():
            self._objects.remove(name)

    def move_object(
        self,
        name: str,
        pose_in_world: Pose | Sequence[float],
        *,
        yaw_rad: float = 0.0,
        surface: str | Surface | None = None,
    ) -> Pose:
        """Move an object (same forms as :meth:`add_object`; a held one stays held); its pose."""
        with self._changing():
            return self._objects.move(name, pose_in_world, yaw_rad=yaw_rad, surface=surface)

    def attach(self, name: str, robot_link: str) -> None:
        """Fix an object to a robot link at their current relative pose; it follows the link."""
        with self._changing():
            self._objects.attach(name, robot_link)

    def detach(self, name: str) -> None:
        """Release an attached object where it is; :class:`WorldError` if it is not attached."""
        with self._changing():
            self._objects.detach(name)

    @property
    def attachments(self) -> Mapping[str, str]:
        """Attached object name -> robot link name."""
        return self._objects.attachments()

    # --- the robot body (robot_body.py) ----------------------------------------------------
    def add_robot(
        self,
        body: RobotBodySpec | str | None = None,
        *,
        base: BaseXYYaw | Pose = (0.0, 0.0, 0.0),
        joint_positions: Mapping[str, float] | None = None,
    ) -> RobotModel:
        """Load a robot with a fixed base; return its joint and link tables.

        Args:
            body: What to load: a :class:`RobotBodySpec`, or a robot type name known to
                :mod:`spatial_designators.robot.specs` (e.g. ``"pr2"``, ``"tiago"``); None:
                the first built-in type.
            base: Base link pose on the floor, ``(x, y, yaw)`` in m, m, rad, or a Pose.
            joint_positions: Joint positions by URDF joint name (rad or m), set after the
                body's ``initial_joint_positions`` (the torso too: the robot spec's
                ``torso_joint``).

        Raises:
            WorldError: the world has a robot already. UnknownNameError: unknown robot type or
                joint. InvalidInputError: a value outside its joint's limits (nothing is kept).
        """
        with self._changing():
            return self._robot_body.add(body, base=base, joint_positions=joint_positions or {})

    @property
    def robot(self) -> RobotModel | None:
        """The robot's joint and link tables (names, indices, limits), or None."""
        return self._robot_body.model()

    def set_robot_base(self, base: BaseXYYaw | Pose) -> None:
        """Put the robot's base frame at ``(x, y, yaw)`` (m, m, rad) on the floor, or a Pose."""
        with self._changing():
            self._robot_body.set_base(base)

    @property
    def robot_base_pose(self) -> Pose:
        """World pose of the robot's base frame (its URDF root link, e.g. ``base_footprint``)."""
        return self._robot_body.base_pose()

    @property
    def robot_base(self) -> BaseXYYaw:
        """The robot's base as ``(x, y, yaw)``: m, m, rad."""
        pose = self._robot_body.base_pose()
        return (pose.x, pose.y, pose.yaw)

    def set_joint_positions(self, positions: Mapping[str, float]) -> None:
        """Set joints by name (rad or m) in one batched call; attached objects follow.

        Raises:
            UnknownNameError: a name is not a movable joint. InvalidInputError: NaN or a value
                outside the joint's limits. Nothing changes when any value is rejected.
        """
        with self._changing():
            self._robot_body.set_joint_positions(positions)

    def joint_positions(self) -> dict[str, float]:
        """Positions of all movable joints by name (rad or m)."""
        return self._robot_body.joint_positions()

    def robot_link_pose(self, link_name: str) -> Pose:
        """World pose of a robot link's frame (the URDF link frame)."""
        return self._robot_body.link_pose(link_name)

    # --- contact queries (contacts.py) -----------------------------------------------------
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
        return self._contacts.of_object(
            name, pose_in_world, penetration_tolerance_m, touch_distance_m
        )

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
        tolerances = (penetration_tolerance_m, touch_distance_m)
        return self._contacts.of_probe(object_type, pose_in_world, *tolerances)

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
        its own attached objects. ``base`` and ``joint_positions`` test the robot so placed,
        then put it back exactly (base, joints, held objects), also when the query fails or is
        interrupted: Ctrl-C is deferred until the robot is back. Each contact's ``part`` is the
        robot link (or the attached object) concerned.
        """
        tolerances = (penetration_tolerance_m, touch_distance_m)
        return self._contacts.of_robot(base, joint_positions, *tolerances)

    def robot_boxes(
        self,
        base: BaseXYYaw | Pose | None = None,
        joint_positions: Mapping[str, float] | None = None,
    ) -> np.ndarray:
        """Axis-aligned boxes ``(n, 2, 3)`` (min, max corner, m) of the robot's collision links.

        Also of the objects it holds; world frame. ``base`` and ``joint_positions`` place the
        robot as :meth:`robot_collisions` does (and put it back exactly). A cheap
        necessary condition for contact: an object whose box meets none of them touches no
        part of the robot so placed. Holds the world's lock (the robot is moved and put back
        in one step).

        Raises:
            WorldError: the world has no robot. UnknownNameError: an unknown joint.
            InvalidInputError: a joint value out of its limits or not movable.
        """
        return self._contacts.robot_boxes(base, joint_positions)

    # --- state (state.py) ------------------------------------------------------------------
    def snapshot(self) -> WorldSnapshot:
        """Save the whole state (a few ms); :meth:`restore` it, again and again, while it lives."""
        return self._state.snapshot()

    def restore(self, snapshot: WorldSnapshot) -> None:
        """Return to the state of ``snapshot`` (tens of microseconds).

        Objects added since are removed, objects removed since come back.

        Raises:
            StaleSnapshotError: the snapshot is of another world, or a body it needs was
                discarded (by restoring an older snapshot).
        """
        with self._changing():
            self._state.restore(snapshot)

    def copy(self) -> World:
        """An independent copy in a new client: environments, objects, robot and holds."""
        return self._state.copy(World)

    def apply(self, change: WorldChange) -> None:
        """Commit ``change``: ``change.apply(self)``, e.g. an arrangement's new and moved objects.

        See :meth:`Arrangement.apply <spatial_designators.arrangements.Arrangement.apply>`.
        """
        change.apply(self)

    # --- physics (stability.py) ------------------------------------------------------------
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
        return self._physics.settle(names, duration_s, time_step_s)
