"""The Ray backend: the same jobs on Ray actors, on this machine or a cluster.

Needs the optional extra: ``pip install "spatial_designators[ray]"``; ray is imported only
here, when this backend runs. One actor per worker (``num_cpus=1`` each), each holding its own
:class:`~.worker.WorldCache` (:class:`~.worker.ActorWorker`), so worlds are reused across the
actor's jobs as in a pool process; jobs go to the actor with the fewest in flight (at most two).
Results are those of the process pool: the same job code runs in the actor.

Connection (:func:`connect`, before any job or file is touched): ``"local"`` starts a private
Ray instance here (no dashboard); ``"auto"`` (the cluster this machine belongs to),
``"HOST:PORT"`` or ``"ray://HOST:PORT"`` connect to a cluster, within
:data:`CONNECT_TIMEOUT_S` (a ``HOST:PORT`` is first probed over TCP, so a port where nothing
listens fails at once); None means ``RAY_ADDRESS`` if set, else ``"local"``. Any other address
is refused (:class:`InvalidRayAddressError`), a failure to start or connect is a
:class:`RayConnectError`. A Ray session that is already initialised (``ray.init`` called by the
caller, as the tests do) is used as it is and left running; one started here is shut down by
the caller of :func:`connect` (:func:`.run.run_batch` does). The workers are clamped to the
cluster's CPUs (more actors would never start). On a cluster, every node needs
spatial_designators installed (or a ``runtime_env`` of the caller's ``ray.init``); scene files
must be readable there at the same paths.

An actor that dies (a crash in native code, an out-of-memory kill) fails every job in flight on
it: as in the process pool, those jobs are run again one at a time on the actor that replaces
it, so only the job that kills its actor gets the pool's error result
(:data:`~.worker.CRASH_MESSAGE`, ``error_type`` ``"WorkerDied"``); any other Ray error of a job
(an object lost, a job that cannot be serialised) is that job's error.

Ctrl-C (or closing the results early) cancels the tasks in flight, closes the actors' worlds
(at most :data:`CLOSE_TIMEOUT_S`) and kills the actors.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import os
import re
import signal
import socket
import threading
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

from ..errors import InvalidInputError, SpatialDesignatorError
from .jobs import Job, printable
from .tasks import Outcome
from .worker import CRASH_MESSAGE, WORKER_DIED, ActorWorker, NativeOutput, Reply

#: Jobs in flight per actor: one running, one queued on it.
JOBS_IN_FLIGHT_PER_ACTOR = 2
#: How long closing the actors may take before they are killed, s.
CLOSE_TIMEOUT_S = 10.0
#: How long connecting to a Ray cluster may take, s.
CONNECT_TIMEOUT_S = 30.0
#: How long the TCP probe of a ``HOST:PORT`` address may take, s.
PROBE_TIMEOUT_S = 5.0

_HOST = r"(?:\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9](?:[A-Za-z0-9.-]*[A-Za-z0-9])?)"
_ADDRESS = re.compile(rf"(?P<scheme>ray://)?(?P<host>{_HOST}):(?P<port>[0-9]{{1,5}})")

_log = logging.getLogger(__name__)


class RayNotInstalledError(SpatialDesignatorError, ImportError):
    """The Ray backend was asked for, but ray is not installed."""

    def __init__(self) -> None:
        super().__init__(
            'the Ray backend needs ray: pip install "spatial_designators[ray]" (or pip install ray)'
        )


class InvalidRayAddressError(InvalidInputError):
    """A Ray address that is none of the forms :func:`connect` takes.

    Attributes:
        address: The address as given.
    """

    def __init__(self, address: str) -> None:
        self.address = address
        super().__init__(
            f"--ray must be auto, local, HOST:PORT or ray://HOST:PORT (port 1-65535), got "
            f"'{printable(address)}'"
        )


class RayConnectError(SpatialDesignatorError):
    """Ray could not be started or connected to (the batch cannot run; nothing ran).

    Attributes:
        address: The address (``"local"`` when starting one here).
        reason: Why, in a few words.
    """

    def __init__(self, address: str, reason: str) -> None:
        self.address = address
        self.reason = reason
        if address == "local":
            where = "cannot start a local Ray (--ray local)"
            hint = "see Ray's messages above"
        else:
            where = f"cannot connect to Ray at '{printable(address)}' (--ray)"
            hint = (
                "is the cluster running (ray start --head) and is the address its GCS "
                "HOST:PORT (6379) or ray://HOST:10001? --ray local starts a Ray here"
            )
        super().__init__(f"{where}: {printable(reason, 400)}; {hint}")


def import_ray() -> Any:
    """The ``ray`` module.

    Raises:
        RayNotInstalledError: ray cannot be imported.
    """
    try:
        return importlib.import_module("ray")
    except ImportError as e:
        raise RayNotInstalledError() from e


def check_address(address: str) -> str:
    """``address`` if it is ``auto``, ``local``, ``HOST:PORT`` or ``ray://HOST:PORT``.

    Raises:
        InvalidRayAddressError: it is not.
    """
    if not isinstance(address, str):
        raise InvalidRayAddressError(repr(address))
    if address in ("auto", "local"):
        return address
    m = _ADDRESS.fullmatch(address)
    if m is None or not 1 <= int(m["port"]) <= 65535:
        raise InvalidRayAddressError(address)
    return address


def connect(address: str | None, *, timeout_s: float | None = None) -> bool:
    """Make sure Ray is initialised: start it here, or connect to ``address``.

    Args:
        address: ``"local"``, ``"auto"``, ``"HOST:PORT"``, ``"ray://HOST:PORT"``, or None
            (``RAY_ADDRESS`` if set, else ``"local"``). Unused when Ray is initialised.
        timeout_s: The longest a connection may take (default :data:`CONNECT_TIMEOUT_S`).

    Returns:
        Whether this call initialised Ray (the caller then shuts it down: ``ray.shutdown()``).

    Raises:
        InvalidRayAddressError: ``address`` (or ``RAY_ADDRESS``) is not such an address.
        RayNotInstalledError: ray is not installed.
        RayConnectError: Ray did not start, or the cluster did not answer in time.
    """
    target = check_address(address or os.environ.get("RAY_ADDRESS") or "local")
    ray = import_ray()
    if ray.is_initialized():
        return False
    options: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.WARNING}
    if target == "local":
        _start_local(ray, options)
    else:
        _probe(target)
        _connect(ray, target, options, CONNECT_TIMEOUT_S if timeout_s is None else timeout_s)
    return True


def _start_local(ray: Any, options: dict[str, Any]) -> None:
    """Start a local Ray in this (main) thread: its processes live as long as the thread.

    ``ray.init`` installs a ``SIGTERM`` handler of its own; the previous one is put back.
    """
    main = threading.current_thread() is threading.main_thread()
    previous = signal.getsignal(signal.SIGTERM) if main else None
    try:
        ray.init(address="local", include_dashboard=False, **options)
    except Exception as e:
        raise RayConnectError("local", f"{type(e).__name__}: {_first_line(e)}") from e
    finally:
        if main and previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _probe(address: str) -> None:
    """Refuse at once a ``HOST:PORT`` where nothing listens (Ray would retry for minutes)."""
    m = _ADDRESS.fullmatch(address)
    if m is None:  # "auto": Ray finds the address
        return
    host = m["host"].strip("[]")
    try:
        with socket.create_connection((host, int(m["port"])), timeout=PROBE_TIMEOUT_S):
            pass
    except socket.gaierror as e:
        raise RayConnectError(address, f"unknown host '{printable(host)}' ({e.strerror})") from e
    except TimeoutError as e:
        raise RayConnectError(address, f"no answer within {PROBE_TIMEOUT_S:g} s") from e
    except OSError as e:
        raise RayConnectError(address, f"nothing answers there ({e.strerror or e})") from e


class _DropThreadWarning(logging.Filter):
    """Drop ray's note that a ``ray.init`` outside the main thread sets no SIGTERM handler."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not record.getMessage().startswith("SIGTERM handler is not set")


def _connect(ray: Any, address: str, options: dict[str, Any], timeout_s: float) -> None:
    """``ray.init(address)`` in a helper thread, given up after ``timeout_s``.

    A connection (unlike a local start) spawns no process, so it may run in another thread;
    given up, it is abandoned (and shut down should it still succeed).
    """
    outcome: dict[str, BaseException | None] = {}
    abandoned = threading.Event()

    def init() -> None:
        try:
            ray.init(address=address, **options)
        except BaseException as e:  # handed to the caller's thread
            outcome["error"] = e
            return
        outcome["error"] = None
        if abandoned.is_set():
            with contextlib.suppress(Exception):
                ray.shutdown()

    logger = logging.getLogger("ray._private.worker")
    quiet = _DropThreadWarning()
    logger.addFilter(quiet)
    try:
        thread = threading.Thread(target=init, name="ray-connect", daemon=True)
        thread.start()
        thread.join(timeout_s)
    finally:
        if "error" not in outcome:
            abandoned.set()
        logger.removeFilter(quiet)
    if "error" not in outcome:
        raise RayConnectError(address, f"no connection within {timeout_s:g} s")
    error = outcome["error"]
    if error is not None:
        if not isinstance(error, Exception):
            raise error
        reason = _first_line(error)
        if "Could not find any running Ray instance" in reason:  # Ray's words name its flags
            reason = "no running Ray cluster found (none started on this machine: ray start)"
        raise RayConnectError(address, reason) from error


def _first_line(error: BaseException) -> str:
    lines = str(error).strip().splitlines()
    return lines[0] if lines else type(error).__name__


# --- running jobs ----------------------------------------------------------------------------


@dataclass
class _Slot:
    """One actor place: its actor, its jobs in flight, the jobs it is to run alone."""

    actor: Any
    load: int = 0
    alone: deque[Job] = field(default_factory=deque)


def _error_reply(error: BaseException) -> Reply:
    """A job's error result for a Ray error that is not its actor's death."""
    cause = getattr(error, "cause", None)
    shown = cause if isinstance(cause, BaseException) else error
    name = type(shown).__name__
    return Reply(Outcome([], f"{name}: {_first_line(shown)}", {"error_type": name}), 0.0)


def ray_replies(
    jobs: Iterable[Job],
    workers: int | None,
    native_output: NativeOutput,
    max_worlds: int,
) -> Iterator[tuple[Job, Reply]]:
    """Run ``jobs`` on Ray actors (Ray initialised: :func:`connect`); yield as they finish."""
    ray = import_ray()
    errors = ray.exceptions
    pending = deque(jobs)
    created: list[Any] = []
    slots: list[_Slot] = []
    running: dict[Any, tuple[_Slot, Any, Job, bool]] = {}
    finished = False
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        count = max(1, min(workers or cpus, cpus, len(pending)))
        actor_class = ray.remote(num_cpus=1)(ActorWorker)

        def new_actor() -> Any:
            actor = actor_class.remote(native_output, max_worlds)
            created.append(actor)
            return actor

        slots.extend(_Slot(new_actor()) for _ in range(count))
        while pending or running or any(s.alone for s in slots):
            for slot in slots:  # a slot with jobs to run alone runs them one at a time
                while slot.load < (1 if slot.alone else JOBS_IN_FLIGHT_PER_ACTOR):
                    queue = slot.alone if slot.alone else pending
                    if not queue:
                        break
                    job = queue.popleft()
                    try:
                        ref = slot.actor.run.remote(job)
                    except Exception as e:  # e.g. a job that cannot be serialised
                        yield job, _error_reply(e)
                        continue
                    running[ref] = (slot, slot.actor, job, queue is slot.alone)
                    slot.load += 1
            if not running:
                continue
            ready, _ = ray.wait(list(running), num_returns=1)
            for ref in ready:
                slot, actor, job, alone = running.pop(ref)
                slot.load -= 1
                try:
                    reply = ray.get(ref)
                except errors.RayActorError:
                    if alone:  # it ran alone and its actor died: it is the one
                        reply = Reply(Outcome([], CRASH_MESSAGE, {"error_type": WORKER_DIED}), 0.0)
                    else:  # every job in flight on that actor runs again, alone
                        others = [r for r, v in running.items() if v[1] is actor]
                        suspects = [job] + [running.pop(r)[2] for r in others]
                        slot.alone.extend(sorted(suspects, key=lambda j: j.line))
                    if slot.actor is actor:
                        with contextlib.suppress(Exception):
                            ray.kill(actor)
                        slot.actor = new_actor()
                        slot.load = 0
                    if not alone:
                        continue
                except errors.TaskCancelledError:
                    raise KeyboardInterrupt from None
                except errors.RayError as e:  # an object lost, ...: this job's error
                    reply = _error_reply(e)
                yield job, reply
        finished = True
    finally:
        if not finished:
            for ref in running:
                with contextlib.suppress(Exception):
                    ray.cancel(ref)
        with contextlib.suppress(Exception):
            closing = [slot.actor.close.remote() for slot in slots]
            ray.wait(closing, num_returns=len(closing), timeout=CLOSE_TIMEOUT_S)
        for actor in created:
            with contextlib.suppress(Exception):
                ray.kill(actor)
