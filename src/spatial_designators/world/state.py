"""A world's state: snapshots to return to, and independent copies in a new client.

A snapshot is a pybullet ``saveState`` plus a shallow copy of the world's bookkeeping (see
:mod:`.snapshot` for how removed bodies wait for the snapshots that need them); restoring is a
``restoreState`` plus another copy: tens of microseconds. A copy is a new world (its own
pybullet client) rebuilt from the bookkeeping: same environments, objects, robot, holds.
"""

from __future__ import annotations

import weakref
from typing import TYPE_CHECKING

import pybullet

from .client import WorldClient
from .errors import StaleSnapshotError
from .interrupts import atomic, synchronized
from .snapshot import WorldSnapshot, collect_parked, drop_state

if TYPE_CHECKING:
    from .world import World


class State:
    """Snapshots, restores and copies of one world (see :class:`World` for the API)."""

    def __init__(self, client: WorldClient) -> None:
        """Save and restore ``client``'s pybullet state and bookkeeping."""
        self._client = client
        self._lock = client.lock

    @atomic
    def snapshot(self) -> WorldSnapshot:
        """Save the whole state; see :meth:`World.snapshot`."""
        client = self._client
        cid = client.id
        collect_parked(cid, client.book, client.snapshots)
        state = pybullet.saveState(physicsClientId=cid)
        snap = WorldSnapshot(client.connection, state, client.book.body_ids(), client.book.clone())
        weakref.finalize(snap, drop_state, client.connection, state)
        client.snapshots.add(snap)
        return snap

    @atomic
    def restore(self, snapshot: WorldSnapshot) -> None:
        """Return to the state of ``snapshot``; see :meth:`World.restore`."""
        client = self._client
        cid = client.id
        if snapshot.owner is not client.connection:
            raise StaleSnapshotError("the snapshot belongs to another world")
        current = client.book.body_ids()
        if not snapshot.body_ids <= current:
            raise StaleSnapshotError(
                "the snapshot needs bodies that were discarded by restoring an older snapshot"
            )
        for body in current - snapshot.body_ids:
            pybullet.removeBody(body, physicsClientId=cid)
        pybullet.restoreState(snapshot.state_id, physicsClientId=cid)
        client.book = snapshot.book.clone()
        client.broadphase_stale = True

    @synchronized
    def copy(self, world_type: type[World]) -> World:
        """A new ``world_type`` world with the same state; see :meth:`World.copy`."""
        client = self._client
        client.check_open()
        book = client.book
        other = world_type(
            object_types=client.object_types.copy(), visual_shapes=client.visual_shapes
        )
        try:
            for env in book.environments.values():
                other.add_environment(env.semantic_map, name=env.name)
            for name, record in book.objects.items():
                other.add_object(name, record.type, book.poses[name])
            if book.robot is not None and book.robot_base is not None:
                other._robot_body.load_copy(book.robot, book.robot_base, book.joints)
                other._client.book.attachments = dict(book.attachments)
        except BaseException:
            other.close()
            raise
        return other
