"""Running a batch: :func:`run_batch` streams one :class:`JobResult` per job as jobs finish.

>>> from spatial_designators.batch import run_batch
>>> jobs = [{"scene": "kitchen", "designator": "((on kitchen_island_surface) (for plate-1))",
...          "seed": s} for s in range(4)]
>>> with run_batch(jobs, workers=2) as results:  # doctest: +SKIP
...     for result in results:
...         print(result.job.line, result.error, result.solutions[0]["position"])

Backends: ``"process"`` (default) a local pool of spawned processes (:mod:`.pool`), ``"ray"``
Ray actors on this machine or a cluster (:mod:`.ray_backend`), ``"inline"`` the calling thread
(no worker at all: for debugging and small batches). Every backend runs the same job code
(:func:`.worker.run_job`) with one world cache per worker, so a job's result is the same
whichever backend and worker count, except its ``seconds``.

The process backend takes at most :data:`MAX_WORKERS_PER_CPU` workers per CPU (more only
slows CPU-bound jobs down and costs each worker's memory); Ray clamps to its cluster's CPUs.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, TypeAlias

from .. import rounding
from ..errors import InvalidInputError
from .jobs import Job, parse_job
from .worker import DEFAULT_MAX_WORLDS, NativeOutput, Reply, WorldCache, run_job

Backend: TypeAlias = Literal["process", "ray", "inline"]
"""Where jobs run: a local process pool, Ray actors, or the calling thread."""
BACKENDS: tuple[Backend, ...] = ("process", "ray", "inline")

#: Order in which task kinds are submitted: the longest first, so no worker idles at the end.
_SUBMIT_ORDER = {"table_setting": 0, "arrangement": 1, "designator": 2}
#: The most process-backend workers per CPU this process may use.
MAX_WORKERS_PER_CPU = 4


@dataclass(frozen=True)
class JobResult:
    """The result of one job: a line of RESULTS.jsonl (:meth:`to_json`).

    Attributes:
        job: The job.
        solutions: JSON-ready poses (see :mod:`.tasks`): m, rad, quaternions ``(x, y, z, w)``.
        error: None when the job fully succeeded, else a one-line message.
        diagnostics: Counts and reasons (candidates, rejections, failures; ``error_type``).
        seconds: The job's wall time in its worker (scene loading included when it loaded), s.
        version: The library version that ran it.

    Immutable; shareable by threads (do not change the dicts inside).
    """

    job: Job
    solutions: tuple[dict[str, Any], ...]
    error: str | None
    diagnostics: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    version: str = ""

    @property
    def ok(self) -> bool:
        """Whether the job succeeded (no error)."""
        return self.error is None

    def to_json(self) -> dict[str, Any]:
        """The result line: ``job`` (as given), ``line``, ``scene``, ``solutions``, ... .

        Keys: ``job``, ``line`` (of the job in JOBS), ``scene`` (what the job's scene was:
        :meth:`SceneRef.record <.jobs.SceneRef.record>`, a scene file's path and SHA-256),
        ``solutions``, ``error``, ``diagnostics``, ``seconds`` (rounded to 1 microsecond),
        ``version``.
        """
        return {
            "job": self.job.as_given(),
            "line": self.job.line,
            "scene": self.job.scene.record(),
            "solutions": list(self.solutions),
            "error": self.error,
            "diagnostics": self.diagnostics,
            "seconds": rounding.seconds(self.seconds),
            "version": self.version,
        }


def default_workers() -> int:
    """The CPUs this process may use (its affinity mask where the system has one), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


class BatchRun(Iterator[JobResult]):
    """The results of :func:`run_batch` as jobs finish; a context manager that stops the workers.

    Iterate it to the end, or :meth:`close` it (leaving the ``with`` block does) to cancel the
    jobs not yet run and stop the workers. Not shareable between threads: iterate it in one.

    Attributes:
        total: The number of jobs.
        workers: The number of workers asked for (the Ray backend may start fewer).
        backend: The backend.
    """

    def __init__(
        self,
        results: Iterator[JobResult],
        total: int,
        workers: int,
        backend: Backend,
        cleanup: Callable[[], None] | None = None,
    ) -> None:
        self._results = results
        self.total = total
        self.workers = workers
        self.backend = backend
        self._cleanup = cleanup

    def __next__(self) -> JobResult:
        try:
            return next(self._results)
        except StopIteration:
            self._clean_up()
            raise

    def close(self) -> None:
        """Cancel the jobs not yet run, stop the workers (idempotent)."""
        try:
            close = getattr(self._results, "close", None)
            if close is not None:
                close()
        finally:
            self._clean_up()

    def _clean_up(self) -> None:
        cleanup, self._cleanup = self._cleanup, None
        if cleanup is not None:
            cleanup()

    def __enter__(self) -> BatchRun:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_batch(
    jobs: Iterable[Job | Mapping[str, Any]],
    workers: int | None = None,
    backend: Backend = "process",
    *,
    ray_address: str | None = None,
    base_dir: str | os.PathLike[str] | None = None,
    native_output: NativeOutput = "stderr",
    max_worlds: int = DEFAULT_MAX_WORLDS,
) -> BatchRun:
    """Run jobs on workers; return their results as they finish (finish order).

    Every job is checked before any runs. Jobs are submitted the longest kinds first (table
    settings, arrangements, designators), in their given order otherwise. A job's failure
    (bad scene, unknown reference, unresolvable designator, even a bug or a crashed worker) is
    its result's ``error``; the batch goes on.

    Args:
        jobs: :class:`Job` objects (:func:`.jobs.read_jobs`) or job mappings as in a JOBS line
            (numbered from 1 in the order given).
        workers: Worker processes or actors (>= 1; default :func:`default_workers`, for Ray
            the cluster's CPUs); never more than there are jobs; for ``"process"`` at most
            :data:`MAX_WORKERS_PER_CPU` times :func:`default_workers`.
        backend: ``"process"``, ``"ray"`` or ``"inline"`` (see the module docstring).
        ray_address: For ``"ray"`` (unless ray is initialised already, then unused):
            ``"auto"``, ``"local"`` (start a Ray here), ``"HOST:PORT"`` or
            ``"ray://HOST:PORT"``; None: ``RAY_ADDRESS`` if set, else ``"local"``. Ray is
            connected before this function returns (:func:`.ray_backend.connect`).
        base_dir: The folder scene paths of job mappings are relative to (default: the
            working directory).
        native_output: Where the workers' native output (pybullet's warnings) goes:
            ``"stderr"`` or ``"devnull"``.
        max_worlds: The most worlds one worker keeps loaded.

    Raises:
        JobLineError: a job mapping is not a valid job (naming its position).
        InvalidInputError: a bad ``workers``, ``backend``, ``native_output``, ``max_worlds`` or
            ``ray_address``.
        RayNotInstalledError: ``backend="ray"`` without ray installed.
        RayConnectError: Ray cannot be started or connected to.
    """
    checked = [
        j if isinstance(j, Job) else parse_job(j, line=i, base_dir=base_dir)
        for i, j in enumerate(jobs, 1)
    ]
    check_workers(workers, backend)
    if native_output not in ("stderr", "devnull"):
        raise InvalidInputError(f"native_output must be stderr or devnull, got {native_output!r}")
    if isinstance(max_worlds, bool) or not isinstance(max_worlds, int) or max_worlds < 1:
        raise InvalidInputError(f"max_worlds must be a whole number >= 1, got {max_worlds!r}")
    ordered = sorted(checked, key=lambda j: _SUBMIT_ORDER.get(j.task.kind, 3))
    count = max(1, min(workers or default_workers(), len(ordered)))
    replies: Iterator[tuple[Job, Reply]]
    cleanup = None
    if not ordered:
        replies = iter(())
    elif backend == "ray":
        from .ray_backend import check_address, connect, import_ray, ray_replies

        if ray_address is not None:
            check_address(ray_address)
        ray = import_ray()  # the errors now, not at the first result
        if connect(ray_address):
            cleanup = ray.shutdown
        replies = ray_replies(ordered, workers, native_output, max_worlds)
    elif backend == "process":
        from .pool import process_replies

        replies = process_replies(ordered, count, native_output, max_worlds)
    else:
        replies = _inline_replies(ordered, max_worlds)
    return BatchRun(_results(replies), len(ordered), count, backend, cleanup)


def check_workers(workers: int | None, backend: Backend) -> None:
    """Refuse a bad ``workers`` or ``backend`` of :func:`run_batch` (before anything starts).

    Raises:
        InvalidInputError: ``backend`` unknown, ``workers`` not a whole number >= 1, or (the
            process backend) more than :data:`MAX_WORKERS_PER_CPU` times the CPUs.
    """
    if backend not in BACKENDS:
        raise InvalidInputError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if workers is None:
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InvalidInputError(f"workers must be a whole number >= 1, got {workers!r}")
    most = MAX_WORKERS_PER_CPU * default_workers()
    if backend == "process" and workers > most:
        raise InvalidInputError(
            f"workers must be at most {most} ({MAX_WORKERS_PER_CPU} per CPU, "
            f"{default_workers()} CPU(s) here), got {workers}: more processes than that only "
            "slow CPU-bound jobs down"
        )


def _results(replies: Iterator[tuple[Job, Reply]]) -> Iterator[JobResult]:
    from .. import __version__

    try:
        for job, reply in replies:
            outcome = reply.outcome
            yield JobResult(
                job,
                tuple(outcome.solutions),
                outcome.error,
                outcome.diagnostics,
                reply.seconds,
                __version__,
            )
    finally:
        close = getattr(replies, "close", None)
        if close is not None:
            close()


def _inline_replies(jobs: list[Job], max_worlds: int) -> Iterator[tuple[Job, Reply]]:
    """Run the jobs in this thread with one world cache, closed at the end."""
    cache = WorldCache(max_worlds)
    try:
        for job in jobs:
            yield job, run_job(job, cache)
    finally:
        cache.close()
