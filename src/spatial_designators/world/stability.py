"""Physics: gravity settling of a world's objects, and stability checks in a robot-free mirror.

:class:`Physics` simulates gravity in the world itself and restores it exactly afterwards
(:meth:`World.settle <spatial_designators.world.World.settle>`). Simulating gravity in a world
that holds a robot costs about ten times more than without it (all its links take part in every
step: 90 for the PR2), and the robot has no business in a check of whether a plate rests on a
counter. A :class:`StabilityChecker` keeps a second world with the same environments
and the same household objects (those not held by the robot), brought up to date before each
check, and runs :meth:`World.settle` there. The checked world is never touched.

A check of some objects simulates only the objects that could touch them within the
simulated time (:func:`interacting`): the checked ones, and every object whose bounding box
comes within free-fall reach of theirs, transitively. On a table being set beside a counter of
staged tableware that keeps each step at the few bodies around the new object instead of all
32 (the 8-set table setting: measured in ``bench/table_setting.py``). It assumes the objects
left out are at rest (they were checked, or laid, resting); when a simulated object moves
farther than free fall allows (a push: contact impulses, tipping), the check is run again with
every object.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pybullet

from ..errors import InvalidInputError
from ..pose import finite_number as finite
from .bodies import set_base_pose
from .client import WorldClient
from .interrupts import atomic, restoring
from .objects import Objects
from .state import State

if TYPE_CHECKING:
    from .world import World

#: Displacement under which an object counts as stable, m.
STABLE_DISPLACEMENT_M = 0.01


def simulate_displacements(
    client: int,
    bodies: Mapping[str, int],
    steps: int,
    time_step_s: float,
    stop: Callable[[], bool] = lambda: False,
) -> dict[str, float]:
    """Step gravity (9.81 m/s^2) ``steps`` times of ``time_step_s``; how far each body moved, m.

    The caller restores the world afterwards (:meth:`World.settle` does); ``stop()`` is asked
    before each step and ends the simulation early when true (an interrupt is pending).
    """
    pybullet.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
    pybullet.setTimeStep(time_step_s, physicsClientId=client)
    start = {
        name: pybullet.getBasePositionAndOrientation(body, physicsClientId=client)[0]
        for name, body in bodies.items()
    }
    for _ in range(steps):
        if stop():
            break
        pybullet.stepSimulation(physicsClientId=client)
    moved = {}
    for name, body in bodies.items():
        end = pybullet.getBasePositionAndOrientation(body, physicsClientId=client)[0]
        moved[name] = float(np.linalg.norm(np.subtract(end, start[name])))
    return moved


def free_fall_m(duration_s: float) -> float:
    """How far a body falls from rest in ``duration_s`` (g = 9.81 m/s^2), m."""
    return 0.5 * 9.81 * duration_s**2


def interacting(
    world: World, names: Sequence[str], duration_s: float, margin_m: float = 0.02
) -> set[str]:
    """The objects that can touch ``names`` within ``duration_s`` of gravity, and those.

    Starting at rest, an object falling freely moves ``g t^2 / 2`` in ``t``: an object at rest
    whose bounding box is farther than that (plus ``margin_m``, m) from every box of the set is
    not reached by it; the set grows by each object within that gap, until it is closed. Held
    objects are never in it. Pushes (impulses, tipping) can move farther:
    :meth:`StabilityChecker.displacements` detects them and simulates everything.
    """
    gap = free_fall_m(duration_s) + margin_m
    held = set(world.attachments)
    boxes = {n: world.object(n).aabb_in_world for n in world.object_names if n not in held}
    found = {n for n in names if n in boxes}
    todo = list(found)
    while todo:
        box = boxes[todo.pop()]
        lo = np.asarray(box.min_m) - gap
        hi = np.asarray(box.max_m) + gap
        for other, b in boxes.items():
            if other in found:
                continue
            if np.all(np.asarray(b.min_m) <= hi) and np.all(np.asarray(b.max_m) >= lo):
                found.add(other)
                todo.append(other)
    return found


class Physics:
    """Gravity simulations in one world, undone afterwards (see :class:`World` for the API)."""

    def __init__(self, client: WorldClient, objects: Objects, state: State) -> None:
        """Simulate ``client``'s bodies; restore them through ``state``'s snapshots."""
        self._client = client
        self._lock = client.lock
        self._objects = objects
        self._state = state

    @atomic
    def settle(
        self,
        names: Sequence[str] | None = None,
        duration_s: float = 0.25,
        time_step_s: float = 1 / 240,
    ) -> dict[str, float]:
        """How far (m) each object moves under gravity; see :meth:`World.settle`."""
        duration = finite(duration_s, "duration_s")
        step = finite(time_step_s, "time_step_s")
        if not (0.0 < duration <= 5.0 and 0.0 < step <= duration):
            raise InvalidInputError(
                f"need 0 < time_step_s <= duration_s <= 5, got {time_step_s!r}, {duration_s!r}"
            )
        book = self._client.book
        held = set(book.attachments)
        if names is None:
            names = [n for n in book.objects if n not in held]
        records = [self._objects.record(n) for n in names]
        cid = self._client.id
        snap = self._state.snapshot()

        def put_back() -> None:
            pybullet.setGravity(0.0, 0.0, 0.0, physicsClientId=cid)
            self._state.restore(snap)

        with restoring(put_back) as interrupt:
            robot = self._client.book.robot
            if robot is not None:
                set_base_pose(cid, robot.body, robot.base_frame, (0.0, 0.0, -1.0e3), (0, 0, 0, 1))
            return simulate_displacements(
                cid,
                {r.name: r.body for r in records},
                max(1, round(duration / step)),
                step,
                stop=lambda: interrupt.interrupted,  # raised after the restore
            )


class StabilityChecker:
    """Physics checks for the objects of ``world``, run in a private robot-free mirror.

    Close it (or use it as a context manager) to release the mirror's pybullet client.
    """

    def __init__(self, world: World) -> None:
        from .world import World

        self._world = world
        self._mirror = World(object_types=world.object_types, visual_shapes=False)
        for name in world.environments:
            self._mirror.add_environment(world.environment(name), name=name)

    def __enter__(self) -> StabilityChecker:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Release the mirror world."""
        self._mirror.close()

    def _sync(self, wanted: set[str]) -> None:
        world, mirror = self._world, self._mirror
        for name in mirror.object_names:
            if name not in wanted or mirror.object_type(name) != world.object_type(name):
                mirror.remove_object(name)
        for name in wanted:
            pose = world.object_pose(name)
            if name in mirror.object_names:
                if mirror.object_pose(name) != pose:
                    mirror.move_object(name, pose)
            else:
                mirror.add_object(name, world.object_type(name), pose)

    def displacements(
        self, names: Sequence[str] | None = None, duration_s: float = 0.2
    ) -> dict[str, float]:
        """How far (m) each named object (default: all not held) moves in ``duration_s``.

        Only the objects that can touch the named ones in that time take part
        (:func:`interacting`; the others must be at rest); when one of them moves farther than
        a free fall, everything is simulated instead. The same verdicts as simulating all, up
        to the solver's round-off, which depends on the bodies simulated (well under a mm).

        Thread safety: holds the checked world's lock, then the mirror's, for the whole check.

        Raises:
            UnknownNameError: a name is not an object of the world.
            InvalidInputError: a named object is held by the robot, or a bad duration.
        """
        world = self._world
        with world.lock, self._mirror.lock:
            held = set(world.attachments)
            if names is None:
                wanted = {n for n in world.object_names if n not in held}
            else:
                names = list(names)
                for name in names:
                    world.object(name)  # UnknownNameError lists the objects
                    if name in held:
                        raise InvalidInputError(
                            f"'{name}' is held by the robot: its stability is not defined"
                        )
                duration = finite(duration_s, "duration_s")
                wanted = interacting(world, names, duration)
                everything = {n for n in world.object_names if n not in held}
                if wanted != everything:
                    self._sync(wanted)
                    moved = self._mirror.settle(None, duration_s)
                    if max(moved.values(), default=0.0) <= free_fall_m(duration) + 1e-3:
                        return {n: moved[n] for n in names}
                    wanted = everything  # something was pushed: simulate all
            self._sync(wanted)
            return self._mirror.settle(names, duration_s)

    def is_stable(self, name: str, duration_s: float = 0.2) -> bool:
        """Whether object ``name`` moves less than 1 cm under gravity."""
        return self.displacements([name], duration_s)[name] < STABLE_DISPLACEMENT_M
