"""The Ray backend: the same jobs on Ray actors, on this machine or a cluster.

Needs the optional extra: ``pip install "spatial_designators[ray]"``; ray is imported only
here, when this backend runs. One actor per worker (``num_cpus=1`` each), each holding its own
:class:`~.worker.WorldCache` (:class:`~.worker.ActorWorker`), so worlds are reused across the
actor's jobs as in a pool process; jobs go to the actor with the fewest in flight (at most two).
Results are those of the process pool: the same job code runs in the actor.

Connection: an address (``"auto"``: the cluster this machine belongs to, ``"ray://host:10001"``,
``"host:6379"``) is passed to :func:`ray.init`; None starts a private local Ray instance (no
dashboard). A Ray session that is already initialised (``ray.init`` called by the caller, as
the tests do) is used as it is and left running; one started here is shut down at the end.
The workers are clamped to the cluster's CPUs (more actors would never start). On a cluster,
every node needs spatial_designators installed (or a ``runtime_env`` of the caller's
``ray.init``); scene files must be readable there at the same paths.

Ctrl-C (or closing the results early) cancels the tasks in flight, closes the actors' worlds and
kills the actors. An actor that dies gives its jobs in flight an error result and is replaced.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
from collections import deque
from collections.abc import Iterable, Iterator
from typing import Any

from ..errors import SpatialDesignatorError
from .jobs import Job
from .tasks import Outcome
from .worker import ActorWorker, NativeOutput, Reply

#: Jobs in flight per actor: one running, one queued on it.
JOBS_IN_FLIGHT_PER_ACTOR = 2
#: How long closing the actors may take before they are killed, s.
CLOSE_TIMEOUT_S = 30.0


class RayNotInstalledError(SpatialDesignatorError, ImportError):
    """The Ray backend was asked for, but ray is not installed."""

    def __init__(self) -> None:
        super().__init__(
            'the Ray backend needs ray: pip install "spatial_designators[ray]" (or pip install ray)'
        )


def import_ray() -> Any:
    """The ``ray`` module.

    Raises:
        RayNotInstalledError: ray cannot be imported.
    """
    try:
        return importlib.import_module("ray")
    except ImportError as e:
        raise RayNotInstalledError() from e


def ray_replies(
    jobs: Iterable[Job],
    workers: int | None,
    address: str | None,
    native_output: NativeOutput,
    max_worlds: int,
) -> Iterator[tuple[Job, Reply]]:
    """Run ``jobs`` on Ray actors; yield ``(job, reply)`` as they finish."""
    ray = import_ray()
    pending = deque(jobs)
    started = False
    if not ray.is_initialized():
        options: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.WARNING}
        if address is None:
            options["include_dashboard"] = False
        ray.init(address=address, **options)
        started = True
    actors: list[Any] = []
    running: dict[Any, tuple[int, Any, Job]] = {}
    finished = False
    try:
        cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
        count = max(1, min(workers or cpus, cpus, len(pending)))
        actor_class = ray.remote(num_cpus=1)(ActorWorker)

        def new_actor() -> Any:
            return actor_class.remote(native_output, max_worlds)

        actors = [new_actor() for _ in range(count)]
        load = [0] * count
        while pending or running:
            while pending and min(load) < JOBS_IN_FLIGHT_PER_ACTOR:
                k = load.index(min(load))
                job = pending.popleft()
                running[actors[k].run.remote(job)] = (k, actors[k], job)
                load[k] += 1
            ready, _ = ray.wait(list(running), num_returns=1)
            for ref in ready:
                k, actor, job = running.pop(ref)
                load[k] -= 1
                try:
                    reply = ray.get(ref)
                except ray.exceptions.RayActorError as e:  # the actor died: replace it
                    message = f"the Ray actor running this job died: {e}".splitlines()[0]
                    reply = Reply(Outcome([], message, {"error_type": "WorkerDied"}), 0.0)
                    if actors[k] is actor:  # its other jobs in flight fail the same way
                        actors[k] = new_actor()
                except ray.exceptions.TaskCancelledError:
                    raise KeyboardInterrupt from None
                yield job, reply
        finished = True
    finally:
        if not finished:
            for ref in running:
                with contextlib.suppress(Exception):
                    ray.cancel(ref)
        with contextlib.suppress(Exception):
            ray.get([a.close.remote() for a in actors], timeout=CLOSE_TIMEOUT_S)
        for actor in actors:
            with contextlib.suppress(Exception):
                ray.kill(actor)
        if started:
            ray.shutdown()
