"""Physics: gravity settling of a world's objects, and stability checks in a robot-free mirror.

:class:`Physics` simulates gravity in the world itself and restores it exactly afterwards
(:meth:`World.settle <spatial_designators.world.World.settle>`). Simulating gravity in a world
that holds a robot costs about ten times more than without it (all its links take part in every
step: 90 for the PR2), and the robot has no business in a check of whether a plate rests on a
counter. A :class:`StabilityChecker` keeps a second world with the same environments
and the same household objects (those not held by the robot), brought up to date before each
check, and runs :meth:`World.settle` there. The checked world is never touched.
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

    def _sync(self) -> None:
        world, mirror = self._world, self._mirror
        held = set(world.attachments)
        wanted = {n for n in world.object_names if n not in held}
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

        Thread safety: holds the checked world's lock, then the mirror's, for the whole check.
        """
        with self._world.lock, self._mirror.lock:
            self._sync()
            return self._mirror.settle(names, duration_s)

    def is_stable(self, name: str, duration_s: float = 0.2) -> bool:
        """Whether object ``name`` moves less than 1 cm under gravity."""
        return self.displacements([name], duration_s)[name] < STABLE_DISPLACEMENT_M
