"""World operations that neither a thread nor an interrupt can split.

Two guards, used by :class:`~spatial_designators.world.World`'s methods:

- :func:`synchronized`: the method runs holding the world's re-entrant lock
  (:attr:`~spatial_designators.world.World.lock`), so a probe that moves the robot and puts it
  back is never seen half-done by another thread, and two threads never interleave their steps.
- :func:`atomic`: the lock, and Ctrl-C held back for the block
  (:func:`spatial_designators.interrupts.deferred_interrupts`, re-exported here with
  :func:`~spatial_designators.interrupts.restoring`), so an interrupt cannot leave the robot
  at a probe pose or pybullet and the world's bookkeeping disagreeing.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable
from typing import Any, Protocol, TypeVar, cast

from ..interrupts import RESTORE_ATTEMPTS as RESTORE_ATTEMPTS
from ..interrupts import Deferral as Deferral
from ..interrupts import deferred_interrupts as deferred_interrupts
from ..interrupts import finish as finish
from ..interrupts import restoring as restoring

F = TypeVar("F", bound=Callable[..., Any])


class _Lockable(Protocol):
    _lock: threading.RLock


def synchronized(method: F) -> F:
    """Decorate a world method to run holding ``self._lock`` (a :class:`threading.RLock`)."""

    @functools.wraps(method)
    def locked(self: _Lockable, *args: Any, **kwargs: Any) -> Any:
        with self._lock:
            return method(self, *args, **kwargs)

    return cast(F, locked)


def atomic(method: F) -> F:
    """Decorate a world method that changes the world in several steps.

    It runs holding ``self._lock`` (as :func:`synchronized`) and with ``SIGINT`` deferred
    (:func:`deferred_interrupts`), so Ctrl-C cannot leave pybullet and the world's
    bookkeeping disagreeing. The lock is taken first: waiting for it stays interruptible.
    """

    @functools.wraps(method)
    def guarded(self: _Lockable, *args: Any, **kwargs: Any) -> Any:
        with self._lock, deferred_interrupts():
            return method(self, *args, **kwargs)

    return cast(F, guarded)
