"""The bookkeeping of a world and its snapshots.

A world's Python-side state is one :class:`Book` of immutable records in plain dicts, so a
snapshot is a pybullet ``saveState`` plus a shallow copy of the book, and restoring is a
``restoreState`` plus another shallow copy: tens of microseconds.

pybullet can only restore a state into a world holding exactly the bodies it held when it was
saved. So while a live snapshot holds a body, removing its object *parks* the body far away
instead of deleting it, and restoring removes the bodies added since the snapshot (a snapshot
taken after those additions is then stale and refuses to restore).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable
from dataclasses import dataclass, field

import pybullet

from ..pose import Pose
from .bodies import BaseFrame, Client
from .collisions import BodyEntry
from .object_types import ObjectShape
from .robot import RobotModel
from .semantic_map import SemanticMap


@dataclass(frozen=True)
class EnvironmentRecord:
    """An environment body: its semantic map and pybullet body id."""

    name: str
    semantic_map: SemanticMap
    body: int


@dataclass(frozen=True)
class ObjectRecord:
    """A household object: type, pybullet body, base frame, link indices, geometry."""

    name: str
    type: str
    body: int
    base_frame: BaseFrame
    link_indices: tuple[int, ...]
    shape: ObjectShape


@dataclass(frozen=True)
class Attachment:
    """An object held by a robot link, with its fixed pose in that link's frame."""

    object_name: str
    link: str
    link_index: int
    object_in_link: Pose


@dataclass
class Book:
    """Everything the world knows besides pybullet's own state (records are immutable)."""

    environments: dict[str, EnvironmentRecord] = field(default_factory=dict)
    objects: dict[str, ObjectRecord] = field(default_factory=dict)
    poses: dict[str, Pose] = field(default_factory=dict)
    attachments: dict[str, Attachment] = field(default_factory=dict)
    robot: RobotModel | None = None
    robot_base: Pose | None = None
    joints: dict[str, float] = field(default_factory=dict)
    bodies: dict[int, BodyEntry] = field(default_factory=dict)
    parked: dict[int, ObjectRecord] = field(default_factory=dict)

    def clone(self) -> Book:
        """Return a copy whose dicts can change without touching this one."""
        return Book(
            dict(self.environments),
            dict(self.objects),
            dict(self.poses),
            dict(self.attachments),
            self.robot,
            self.robot_base,
            dict(self.joints),
            dict(self.bodies),
            dict(self.parked),
        )

    def body_ids(self) -> frozenset[int]:
        """Every pybullet body that exists, live or parked."""
        return frozenset(self.bodies) | frozenset(self.parked)


_PARK_Z_M = -1.0e4  # removed bodies that a snapshot still needs wait down here


def drop_state(client: Client, state_id: int) -> None:
    """Release a saved pybullet state (a snapshot's finalizer; nothing if the client is gone)."""
    if client.connected:
        with contextlib.suppress(pybullet.error):
            pybullet.removeState(state_id, physicsClientId=client.id)


def discard_object_body(
    client: int, book: Book, snapshots: Iterable[WorldSnapshot], record: ObjectRecord
) -> None:
    """Remove a removed object's body, or park it far away while a live snapshot holds it."""
    if any(record.body in s.body_ids for s in snapshots):
        book.parked[record.body] = record
        pybullet.resetBasePositionAndOrientation(
            record.body,
            (1.0e4 + 10.0 * record.body, 1.0e4, _PARK_Z_M),
            (0, 0, 0, 1),
            physicsClientId=client,
        )
    else:
        pybullet.removeBody(record.body, physicsClientId=client)


def collect_parked(client: int, book: Book, snapshots: Iterable[WorldSnapshot]) -> None:
    """Remove the parked bodies that no live snapshot holds any more."""
    held = [s.body_ids for s in snapshots]
    for body in [b for b in book.parked if not any(b in ids for ids in held)]:
        del book.parked[body]
        pybullet.removeBody(body, physicsClientId=client)


@dataclass(frozen=True, eq=False)
class WorldSnapshot:
    """The state of one world at one moment; see :meth:`World.snapshot`.

    Its pybullet state is released when the snapshot is garbage collected.
    """

    owner: Client = field(repr=False)
    state_id: int
    body_ids: frozenset[int] = field(repr=False)
    book: Book = field(repr=False)
