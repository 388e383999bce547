"""The worker side of a batch: a cache of loaded worlds and the run of one job.

A worker (a pool process or a Ray actor) keeps the worlds it loaded in a :class:`WorldCache`,
by scene, and reuses them across jobs: loading the kitchen with a robot costs ~0.1 s, a
resolution ~10 ms. Reuse does not change results: each world is snapshot right after loading
and restored to it before a job whenever a job changed it (a table setting lays the tableware;
an arrangement restores the world itself, a resolution never changes it), and every job makes
its own seeded reasoner. The cache closes the worlds it evicts and, at :meth:`WorldCache.close`,
all of them.

Per process, the pool's initializer (:func:`init_process`) creates one cache, the worker's
only global state, and registers its closing at the process's exit
(:class:`multiprocessing.util.Finalize`); nothing happens at import. In a pool process Ctrl-C
(``SIGINT``) interrupts a running job (the world's own guards keep it whole) and is ignored
between jobs, so an idle worker never dies of it; the pool starts its processes with
``SIGINT`` blocked, so a Ctrl-C during their start-up waits until the handler is in place.

A pool process never outlives its parent: on Linux the kernel kills it when the parent dies
(``prctl(PR_SET_PDEATHSIG, SIGKILL)``: the parent's thread that started it, in fact), and
everywhere a watchdog thread ends it within :data:`PARENT_POLL_S` of its parent's death (when
Python code runs). A parent killed by ``SIGKILL`` thus leaves no orphan at 100 % CPU.

A job's scene file is checked against the SHA-256 recorded when the job was read: a file
changed since is that job's error, so a result never claims a content it was not computed from.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import signal
import sys
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, TypeAlias

from ..errors import DesignatorResolutionError, InvalidInputError, SpatialDesignatorError
from .jobs import Job, SceneRef, file_sha256
from .tasks import Outcome

if TYPE_CHECKING:
    from multiprocessing.queues import SimpleQueue

    from ..world import World, WorldSnapshot

NativeOutput: TypeAlias = Literal["stderr", "devnull"]
"""Where a worker's native output (pybullet's ``b3Warning`` lines) goes."""

#: The most worlds one worker keeps loaded (least recently used ones are closed).
DEFAULT_MAX_WORLDS = 8
#: The ``diagnostics.error_type`` of a job whose worker process (or Ray actor) died.
WORKER_DIED = "WorkerDied"
#: The error of that job (it was run alone, so it is the one that kills its worker).
CRASH_MESSAGE = (
    "the worker process died while running this job (a crash in native code, or killed from "
    "outside); it was run alone to be sure"
)
#: How often a pool process checks that its parent is alive, s.
PARENT_POLL_S = 1.0
#: The exit status of a pool process whose parent died.
EXIT_ORPHANED = 70
#: ``prctl``'s option to get a signal when the parent dies (linux/prctl.h).
_PR_SET_PDEATHSIG = 1

_log = logging.getLogger(__name__)


class SceneLoadError(SpatialDesignatorError):
    """A job's scene could not be loaded (the job's error; the batch goes on).

    Attributes:
        error_type: The name of the original error's class (e.g. ``"SceneFileError"``).
    """

    def __init__(self, message: str, error_type: str) -> None:
        self.error_type = error_type
        super().__init__(message)


@dataclass(frozen=True)
class Reply:
    """A worker's answer for one job: its outcome and wall time (s), scene loading included."""

    outcome: Outcome
    seconds: float


@dataclass
class _Entry:
    world: World
    snapshot: WorldSnapshot
    revision: int = field(default=0)


class WorldCache:
    """The worlds one worker loaded, by scene (:attr:`SceneRef.key`), least recently used last.

    Args:
        max_worlds: The most worlds kept open (>= 1); loading one more closes the oldest.

    Thread safety: one per worker; not to be shared by threads.
    """

    def __init__(self, max_worlds: int = DEFAULT_MAX_WORLDS) -> None:
        if isinstance(max_worlds, bool) or not isinstance(max_worlds, int) or max_worlds < 1:
            raise ValueError(f"max_worlds must be an integer >= 1, got {max_worlds!r}")
        self.max_worlds = max_worlds
        self._entries: OrderedDict[str, _Entry] = OrderedDict()
        self._failures: dict[str, tuple[str, str]] = {}
        #: Worlds loaded so far (a count, for tests and diagnostics).
        self.loads = 0

    def __len__(self) -> int:
        return len(self._entries)

    def world(self, scene: SceneRef) -> World:
        """The scene's world as it was loaded: cached (restored if a job changed it) or new.

        Raises:
            SceneLoadError: the scene cannot be loaded (remembered: it is not tried again).
        """
        entry = self._entries.get(scene.key)
        if entry is not None:
            self._entries.move_to_end(scene.key)
            world = entry.world
            if world.revision == entry.revision:
                return world
            try:
                world.restore(entry.snapshot)
                entry.revision = world.revision
                return world
            except SpatialDesignatorError:  # cannot happen by design; start afresh then
                _log.warning("restoring %s failed; loading it again", scene.label, exc_info=True)
                self._drop(scene.key)
        failure = self._failures.get(scene.key)
        if failure is not None:
            raise SceneLoadError(*failure)
        try:
            world = load_world(scene)
        except SpatialDesignatorError as e:
            failure = (f"scene {scene.label}: {e}", type(e).__name__)
            self._failures[scene.key] = failure
            raise SceneLoadError(*failure) from e
        self.loads += 1
        try:
            snapshot = world.snapshot()
        except BaseException:
            world.close()
            raise
        self._entries[scene.key] = _Entry(world, snapshot, world.revision)
        while len(self._entries) > self.max_worlds:
            self._drop(next(iter(self._entries)))
        return world

    def _drop(self, key: str) -> None:
        entry = self._entries.pop(key)
        del entry.snapshot
        entry.world.close()

    def close(self) -> None:
        """Close every world (idempotent)."""
        while self._entries:
            self._drop(next(iter(self._entries)))

    def __enter__(self) -> WorldCache:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def load_world(scene: SceneRef) -> World:
    """Load a job's scene as a new world (the caller closes it)."""
    from ..world import load_scene

    if scene.kind == "builtin":
        return load_scene({"environment": "kitchen"})
    if scene.kind == "file":
        if scene.sha256:
            try:
                now = file_sha256(scene.value)
            except OSError:  # unreadable now: the scene loader says why
                now = scene.sha256
            if now != scene.sha256:
                raise InvalidInputError(
                    "the file changed after the jobs were read (its SHA-256 differs); run the "
                    "batch again on its new content"
                )
        return load_scene(scene.value)
    return load_scene(json.loads(scene.value), base_dir=scene.base_dir)


def run_job(job: Job, cache: WorldCache) -> Reply:
    """Run one job with a world of ``cache``; every error becomes the outcome's ``error``.

    Only :class:`KeyboardInterrupt` (and :class:`SystemExit`) propagate. An error that is not
    the library's (a bug, a pybullet failure) is reported with its type name.
    """
    start = time.perf_counter()
    try:
        world = cache.world(job.scene)
        outcome = job.task.run(world, job.seed)
    except DesignatorResolutionError as e:
        outcome = Outcome(
            [],
            str(e),
            {
                "error_type": type(e).__name__,
                "candidates": e.candidates,
                "rejections": dict(sorted(e.rejections.items())),
                "reason": e.reason,
                "rejection_reasons": dict(e.rejection_reasons),
                "notes": list(e.notes),
            },
        )
    except SceneLoadError as e:
        outcome = Outcome([], str(e), {"error_type": e.error_type})
    except SpatialDesignatorError as e:
        outcome = Outcome([], str(e), {"error_type": type(e).__name__})
    except Exception as e:  # not the library's: still this job's error, never the batch's
        _log.debug("job on line %d failed", job.line, exc_info=True)
        outcome = Outcome([], f"{type(e).__name__}: {e}", {"error_type": type(e).__name__})
    return Reply(outcome, time.perf_counter() - start)


# --- native output ---------------------------------------------------------------------------


def quiet_native_output(native_output: NativeOutput) -> None:
    """In a worker process: import pybullet without its banner; native output to stderr or null.

    Changes the process's descriptor 1 for good (a worker prints nothing of its own).
    """
    import importlib
    import sys

    if native_output not in ("stderr", "devnull"):
        raise ValueError(f"native_output must be 'stderr' or 'devnull', got {native_output!r}")
    with contextlib.suppress(OSError, ValueError):
        sys.stdout.flush()
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        if "pybullet" not in sys.modules:
            saved = os.dup(2)
            os.dup2(null, 2)
            try:
                with contextlib.suppress(ImportError):
                    importlib.import_module("pybullet")
            finally:
                os.dup2(saved, 2)
                os.close(saved)
        os.dup2(null if native_output == "devnull" else 2, 1)
    finally:
        os.close(null)


# --- pool processes --------------------------------------------------------------------------


class _ProcessState:
    """The one worker state of a pool process: its world cache and whether a job runs."""

    def __init__(self, max_worlds: int) -> None:
        self.cache = WorldCache(max_worlds)
        self.in_job = False

    def on_sigint(self, signum: int, frame: Any) -> None:
        """Interrupt a running job; ignore Ctrl-C between jobs."""
        if self.in_job:
            raise KeyboardInterrupt


_STATE: _ProcessState | None = None


def init_process(
    native_output: NativeOutput, max_worlds: int, pids: SimpleQueue[int], parent: int
) -> None:
    """The pool's initializer: create this process's world cache, report the pid.

    The cache is closed at the process's exit. ``pids`` tells the parent which processes to
    forward a Ctrl-C to; ``parent`` is the parent's pid (this process ends when it dies).
    """
    global _STATE
    from multiprocessing.util import Finalize

    die_with_parent(parent)
    state = _STATE = _ProcessState(max_worlds)
    signal.signal(signal.SIGINT, state.on_sigint)
    if hasattr(signal, "pthread_sigmask"):  # blocked by the pool while it started us
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    quiet_native_output(native_output)
    Finalize(state, state.cache.close, exitpriority=10)
    import spatial_designators.reasoner  # noqa: F401  (warm up: the first job does not pay it)

    pids.put(os.getpid())


def die_with_parent(parent: int) -> None:
    """End this process when process ``parent`` (its parent) dies; at once if it is dead.

    Linux: ``PR_SET_PDEATHSIG`` with ``SIGKILL`` (the kernel's, even in native code); every
    system: a daemon thread polling :func:`os.getppid` every :data:`PARENT_POLL_S`.
    """
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    if os.getppid() != parent:  # died before the line above
        os._exit(EXIT_ORPHANED)
    threading.Thread(target=_watch_parent, args=(parent,), name="watch-parent", daemon=True).start()


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(PARENT_POLL_S)
        if os.getppid() != parent:
            os._exit(EXIT_ORPHANED)  # no clean-up: the worlds are in-process memory


def run_in_process(job: Job) -> Reply | None:
    """Run ``job`` in this pool process; None when Ctrl-C interrupted it."""
    state = _STATE
    if state is None:
        raise RuntimeError("run_in_process runs in a pool process set up by init_process")
    state.in_job = True
    try:
        return run_job(job, state.cache)
    except KeyboardInterrupt:
        return None
    finally:
        state.in_job = False


# --- Ray actors ------------------------------------------------------------------------------


class ActorWorker:
    """A Ray actor's state (see :mod:`.ray_backend`): a world cache reused across its jobs.

    Thread safety: Ray runs one method of a (synchronous) actor at a time.
    """

    def __init__(self, native_output: NativeOutput, max_worlds: int) -> None:
        quiet_native_output(native_output)
        self.cache = WorldCache(max_worlds)

    def run(self, job: Job) -> Reply:
        """Run one job."""
        return run_job(job, self.cache)

    def close(self) -> int:
        """Close every world; return the process id (so a caller can wait for it)."""
        self.cache.close()
        return os.getpid()
