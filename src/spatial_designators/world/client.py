"""A world's life cycle: its pybullet client and what lives as long as the client.

A :class:`WorldClient` owns one pybullet DIRECT client, the world's re-entrant lock, its
bookkeeping (:class:`~.snapshot.Book`), the temporary URDF copies pybullet loads, and the
registry of live snapshots. Every part of a :class:`~spatial_designators.world.World`
(environments, objects, robot body, contacts, state, physics) works on one shared
:class:`WorldClient`. The client is released by :meth:`WorldClient.close`, or when the world is
garbage collected.
"""

from __future__ import annotations

import tempfile
import threading
import weakref
from pathlib import Path

import pybullet

from .bodies import Client
from .errors import WorldClosedError
from .interrupts import synchronized
from .object_types import ObjectTypeRegistry
from .snapshot import Book, WorldSnapshot
from .urdf import UrdfModel


class WorldClient:
    """One pybullet DIRECT client with the world's lock, bookkeeping and temporary files.

    Attributes:
        connection: The pybullet client; snapshots remember it to recognise their world.
        object_types: The object types the world knows (shared with its owner, not copied).
        visual_shapes: Whether bodies are loaded with their visual shapes.
        book: The world's bookkeeping (records of environments, objects, the robot).
        snapshots: The live snapshots (a body one of them holds is parked, not removed).
        broadphase_stale: pybullet's broadphase AABBs lag behind (after a ``restoreState``).
    """

    def __init__(self, object_types: ObjectTypeRegistry, visual_shapes: bool) -> None:
        """Connect a new DIRECT client (never pybullet's implicit default client)."""
        self._lock = threading.RLock()
        self.connection = Client()
        self._finalizer = weakref.finalize(self, self.connection.close)
        self.object_types = object_types
        self.visual_shapes = visual_shapes
        self.book = Book()
        self.snapshots: weakref.WeakSet[WorldSnapshot] = weakref.WeakSet()
        self.broadphase_stale = False
        self._tmp: tempfile.TemporaryDirectory[str] | None = None
        self._files: dict[str, Path] = {}

    @property
    def lock(self) -> threading.RLock:
        """The world's re-entrant lock (every public world method holds it)."""
        return self._lock

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return not self.connection.connected

    @property
    def id(self) -> int:
        """The pybullet ``physicsClientId``.

        Raises:
            WorldClosedError: the world is closed.
        """
        if not self.connection.connected:
            raise WorldClosedError("the world is closed")
        return self.connection.id

    def check_open(self) -> None:
        """Raise :class:`WorldClosedError` if the world is closed."""
        if not self.connection.connected:
            raise WorldClosedError("the world is closed")

    @synchronized
    def close(self) -> None:
        """Release the pybullet client and the temporary files (idempotent)."""
        self._finalizer()
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None

    def urdf_file(self, model: UrdfModel) -> Path:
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

    def fresh_broadphase(self) -> int:
        """Bring pybullet's broadphase up to date if a restore left it behind; the client id."""
        cid = self.id
        if self.broadphase_stale:  # restoreState leaves the broadphase AABBs behind
            pybullet.performCollisionDetection(physicsClientId=cid)
            self.broadphase_stale = False
        return cid
