"""The process-pool backend: jobs on :class:`concurrent.futures.ProcessPoolExecutor` workers.

Workers are started with the ``spawn`` method (a fresh interpreter: no pybullet client,
lock or thread of the parent is copied, which ``fork`` would do) and keep running for the
whole batch; each holds its own :class:`~.worker.WorldCache`. Start-up (the imports, ~0.5 s)
is paid once per worker; a world once per worker and scene. At most two jobs per worker are
in flight, so a worker never waits for the parent between jobs.

A worker process that dies (a crash in native code, killed from outside) breaks the executor:
the jobs that were in flight are then run again one at a time in a fresh one-worker pool, so
the job that kills its worker is found and gets an error result (the others their normal
one), and the batch goes on in a new pool. Workers that die before they are ready (their
initializer failed) are the batch's failure, not a job's: :class:`WorkerStartError`.

Ctrl-C: a terminal's Ctrl-C reaches the workers too and interrupts their jobs (the worlds'
guards keep them whole); a ``SIGINT`` sent to the parent alone is forwarded to its workers.
Either way the parent cancels the queued jobs, waits up to :data:`STOP_GRACE_S` for the
workers to exit (they close their worlds), kills those still running (a job stuck in a long
native step does not see a ``SIGINT``) and raises :class:`KeyboardInterrupt`; interrupted jobs
yield no reply. Workers are started with ``SIGINT`` blocked (they unblock it once their handler
is in place), so a Ctrl-C while they start never kills one half-started. Closing the results
early stops the workers the same way. Workers never outlive the parent
(:func:`~.worker.die_with_parent`).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import multiprocessing.connection
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Generator, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..errors import SpatialDesignatorError
from .jobs import Job
from .tasks import Outcome
from .worker import (
    CRASH_MESSAGE,
    WORKER_DIED,
    NativeOutput,
    Reply,
    init_process,
    run_in_process,
)

#: Jobs in flight per worker: one running, one waiting in its queue.
JOBS_IN_FLIGHT_PER_WORKER = 2
#: How long interrupted workers may take to exit before they are killed, s.
STOP_GRACE_S = 10.0
#: How often the workers not yet interrupted are looked for while they stop, s.
_TICK_S = 0.25


class WorkerStartError(SpatialDesignatorError):
    """The pool's worker processes exit before they are ready (the batch cannot run).

    Typical cause: a script that starts a batch without an ``if __name__ == "__main__":``
    guard (spawned workers import the main module). The workers' own errors are on stderr.
    """

    def __init__(self) -> None:
        super().__init__(
            "the batch's worker processes exit before they are ready (see their errors above); "
            "a script that runs a batch needs an if __name__ == '__main__': guard, since the "
            "spawned workers import it"
        )


class _Pool:
    """One executor and the jobs in flight on it (not shareable between threads)."""

    def __init__(
        self, workers: int, native_output: NativeOutput, max_worlds: int, depth: int
    ) -> None:
        context = multiprocessing.get_context("spawn")
        self._pid_queue = context.SimpleQueue()
        self._pids: set[int] = set()
        self._interrupted: set[int] = set()
        self.executor = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=context,
            initializer=init_process,
            initargs=(native_output, max_worlds, self._pid_queue, os.getpid()),
        )
        self.depth = depth
        self.running: dict[Future[Reply | None], Job] = {}
        #: The jobs that were in flight when the executor broke (empty: it did not).
        self.suspects: list[Job] = []

    def replies(self, pending: deque[Job]) -> Iterator[tuple[Job, Reply]]:
        """Run ``pending`` (taken from its left) and yield replies as they come.

        Ends early when the executor breaks (:attr:`suspects` then holds the jobs in flight).

        Raises:
            KeyboardInterrupt: a worker's job was interrupted (Ctrl-C).
        """
        while pending or self.running:
            while pending and len(self.running) < self.depth:
                job = pending.popleft()
                try:
                    with _sigint_blocked():  # a submit may start a worker: it inherits the mask
                        future = self.executor.submit(run_in_process, job)
                except BrokenProcessPool:
                    pending.appendleft(job)
                    break
                self.running[future] = job
            if not self.running:  # broken before anything was submitted
                self.suspects = [pending.popleft()]
                return
            done, _ = wait(self.running, return_when=FIRST_COMPLETED)
            broken = any(isinstance(f.exception(), BrokenProcessPool) for f in done)
            if broken:  # every future in flight fails at once: collect them all
                done, _ = wait(self.running)
            for future in sorted(done, key=lambda f: self.running[f].line):
                job = self.running.pop(future)
                error = future.exception()
                if isinstance(error, BrokenProcessPool):
                    self.suspects.append(job)
                    continue
                if error is not None:  # e.g. a job that cannot be pickled
                    name = type(error).__name__
                    yield job, Reply(Outcome([], f"{name}: {error}", {"error_type": name}), 0.0)
                    continue
                reply = future.result()
                if reply is None:
                    raise KeyboardInterrupt
                yield job, reply
            if self.suspects:
                return

    def close(self, *, interrupted: bool) -> None:
        """Cancel what is queued and wait for the workers to exit.

        If ``interrupted``: first interrupt the running jobs (``SIGINT``), wait up to
        :data:`STOP_GRACE_S` for the workers and kill those left.
        """
        if interrupted:
            for future in self.running:
                future.cancel()
            processes = self._processes()
            manager = getattr(self.executor, "_executor_manager_thread", None)
            self._forward_sigint()
            self.executor.shutdown(wait=False, cancel_futures=True)
            _stop(processes, STOP_GRACE_S, self._forward_sigint)
            if isinstance(manager, threading.Thread):  # it ends once the workers are gone
                manager.join(STOP_GRACE_S)
        self.executor.shutdown(wait=True, cancel_futures=True)
        self.running.clear()

    def _processes(self) -> list[Any]:
        """The executor's worker processes (:class:`multiprocessing.Process`), if it says."""
        found = getattr(self.executor, "_processes", None)  # not public: read defensively
        return list(found.values()) if isinstance(found, dict) else []

    def started(self) -> bool:
        """Whether a worker of this pool got ready (its initializer reported its pid)."""
        with contextlib.suppress(OSError, EOFError):
            while not self._pid_queue.empty():
                self._pids.add(self._pid_queue.get())
        return bool(self._pids)

    def _forward_sigint(self) -> None:
        """Send ``SIGINT`` to this pool's workers not sent one yet (their pids were reported)."""
        self.started()
        for pid in self._pids - self._interrupted:
            self._interrupted.add(pid)
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGINT)


@contextlib.contextmanager
def _sigint_blocked() -> Iterator[None]:
    """Block ``SIGINT`` in this thread for the block (it stays pending; none is lost)."""
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover (Windows)
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _stop(processes: list[Any], grace_s: float, tick: Callable[[], None]) -> None:
    """Wait up to ``grace_s`` for ``processes`` to exit, then kill those still running.

    ``tick`` is called every :data:`_TICK_S` meanwhile (to interrupt workers that got ready
    since: a worker started with ``SIGINT`` blocked may have let a Ctrl-C go by).
    """
    deadline = time.monotonic() + grace_s
    alive = [p for p in processes if not _exited(p)]
    while alive:
        left = deadline - time.monotonic()
        if left <= 0:
            break
        with contextlib.suppress(OSError, ValueError):
            multiprocessing.connection.wait([p.sentinel for p in alive], timeout=min(left, _TICK_S))
        tick()
        alive = [p for p in alive if not _exited(p)]
    for process in alive:
        with contextlib.suppress(OSError, ValueError):
            process.kill()
    for process in processes:  # reap them (the executor may have let them go)
        with contextlib.suppress(OSError, ValueError, AssertionError):
            process.join(5.0)


def _exited(process: Any) -> bool:
    """Whether ``process`` ended (its sentinel is ready), without reaping it here."""
    try:
        return bool(multiprocessing.connection.wait([process.sentinel], timeout=0))
    except (OSError, ValueError):  # closed: it was reaped
        return True


def process_replies(
    jobs: Iterable[Job], workers: int, native_output: NativeOutput, max_worlds: int
) -> Iterator[tuple[Job, Reply]]:
    """Run ``jobs`` on ``workers`` spawned processes; yield ``(job, reply)`` as they finish."""
    pending = deque(jobs)
    while pending:
        in_flight = JOBS_IN_FLIGHT_PER_WORKER * workers
        suspects = yield from _drain(pending, workers, in_flight, native_output, max_worlds)
        if suspects:
            yield from _one_at_a_time(suspects, native_output, max_worlds)


def _drain(
    pending: deque[Job], workers: int, in_flight: int, native_output: NativeOutput, max_worlds: int
) -> Generator[tuple[Job, Reply], None, list[Job]]:
    """Run ``pending`` on one pool until it is empty or a worker dies; return the suspects.

    The suspects are the jobs that were in flight when a worker died (one of them killed it).
    """
    pool = _Pool(workers, native_output, max_worlds, in_flight)
    finished = False
    try:
        yield from pool.replies(pending)
        finished = True
    finally:
        pool.close(interrupted=not finished)
    if pool.suspects and not pool.started():
        raise WorkerStartError
    return pool.suspects


def _one_at_a_time(
    suspects: list[Job], native_output: NativeOutput, max_worlds: int
) -> Iterator[tuple[Job, Reply]]:
    """Run jobs one by one in one-worker pools: the one that kills its worker gets an error."""
    pending = deque(suspects)
    while pending:
        for job in (yield from _drain(pending, 1, 1, native_output, max_worlds)):
            yield job, Reply(Outcome([], CRASH_MESSAGE, {"error_type": WORKER_DIED}), 0.0)
