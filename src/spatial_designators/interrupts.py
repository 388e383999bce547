"""Blocks that Ctrl-C cannot split: ``SIGINT`` is held back and delivered when they end.

Python turns ``SIGINT`` into :class:`KeyboardInterrupt` in the main thread, between any two
bytecodes. A ``try/finally`` alone is not enough for a clean-up that must complete (putting a
probed robot back, writing a file and the manifest that lists it): an interrupt landing inside
the ``finally`` stops it halfway. :func:`deferred_interrupts` installs a recording handler for
the block and calls the previous handler (Python's default raises ``KeyboardInterrupt``) once
the block is done; :func:`restoring` adds an idempotent restore that always completes.

Signals only reach the main thread, so elsewhere the deferral does nothing (and costs nothing).
Nothing here is global: the temporary handler lives only for the guarded block. Pure Python:
no simulator is imported, so the output writers use it too.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any

#: How often :func:`restoring` retries a clean-up that an exception interrupted.
RESTORE_ATTEMPTS = 3


class Deferral:
    """The temporary ``SIGINT`` handler of a guarded block: it records instead of raising.

    Attributes:
        interrupted: Whether a ``SIGINT`` arrived during the block (long loops may poll it and
            stop early; the interrupt is delivered when the block ends either way).
    """

    def __init__(self, previous: Callable[[int, FrameType | None], Any] | None) -> None:
        """Remember the handler to restore and to call with a deferred signal."""
        self.previous = previous
        self.interrupted = False
        self._frame: FrameType | None = None

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        """Record the signal (the C-level handler already acknowledged it)."""
        if not self.interrupted:
            self.interrupted, self._frame = True, frame

    def deliver(self) -> None:
        """Call the previous handler with the recorded signal (default: raise KeyboardInterrupt)."""
        if self.interrupted and self.previous is not None:
            frame, self._frame = self._frame, None
            self.previous(signal.SIGINT, frame)


@contextlib.contextmanager
def deferred_interrupts() -> Iterator[Deferral]:
    """Hold ``SIGINT`` back for the block; deliver it (one, however many came) right after.

    Yields the active :class:`Deferral` (the outer one when nested). Outside the main thread,
    or when ``SIGINT`` has no Python handler (ignored, or the process default), the block runs
    unguarded: no ``KeyboardInterrupt`` can arrive there from a signal anyway.
    """
    if threading.current_thread() is not threading.main_thread():
        yield Deferral(None)  # never installed: never records
        return
    previous = signal.getsignal(signal.SIGINT)
    if isinstance(previous, Deferral):  # nested: the outer block delivers
        yield previous
        return
    if not callable(previous):
        yield Deferral(None)  # never installed: never records
        return
    deferral = Deferral(previous)
    try:
        signal.signal(signal.SIGINT, deferral)
    except ValueError:  # not the main interpreter: signals cannot be handled here
        yield Deferral(None)  # never installed: never records
        return
    try:
        yield deferral
    finally:
        signal.signal(signal.SIGINT, previous)
        deferral.deliver()


def finish(restore: Callable[[], None], attempts: int = RESTORE_ATTEMPTS) -> None:
    """Call the idempotent ``restore`` until it completes (at most ``attempts`` times).

    An exception raised inside it (an asynchronous ``KeyboardInterrupt`` that did not come
    from a signal, an injected fault) does not leave the state half-restored: ``restore`` runs
    again, and the first such exception is re-raised once it has completed (or after the last
    attempt).
    """
    first: BaseException | None = None
    for _ in range(attempts):
        try:
            restore()
        except BaseException as e:  # re-raised below, once restored
            first = first or e
            continue
        break
    if first is not None:
        raise first


@contextlib.contextmanager
def restoring(restore: Callable[[], None]) -> Iterator[Deferral]:
    """Run a block that changes the world, then ``restore`` it; no interrupt can split this.

    ``SIGINT`` is deferred for the whole block and its clean-up (:func:`deferred_interrupts`;
    the yielded :class:`Deferral` says whether one arrived), and the idempotent ``restore``
    always runs to completion (:func:`finish`), also when the block raised. A deferred interrupt
    is raised after the world is restored.
    """
    with deferred_interrupts() as deferral:
        try:
            yield deferral
        finally:
            finish(restore)
