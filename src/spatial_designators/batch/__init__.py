"""Batches of jobs on worker processes or Ray: per-job seeds, one result per job, resumable.

A job is a (scene, task, seed): the task a designator to resolve, an arrangement to place, or a
table to set (:mod:`.jobs` has the JOBS.jsonl line format, :mod:`.tasks` what each task
returns). :func:`run_batch` runs jobs on a local process pool (one world cache per worker,
reused across jobs), on Ray actors (``pip install "spatial_designators[ray]"``), or inline, and
streams :class:`JobResult` objects as jobs finish; a job's result depends only on the job and
its seed, whichever backend and worker count. The ``spatial-designators batch`` command
(:mod:`.cli`) writes them to a resumable RESULTS.jsonl (:mod:`.results`).

Importing this package imports no simulator and starts nothing: workers, pybullet and ray
load when a batch runs; its names load lazily, from their modules, on first use.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .jobs import Job as Job
    from .jobs import JobLineError as JobLineError
    from .jobs import JobsFileError as JobsFileError
    from .jobs import SceneRef as SceneRef
    from .jobs import parse_job as parse_job
    from .jobs import read_jobs as read_jobs
    from .pool import WorkerStartError as WorkerStartError
    from .ray_backend import InvalidRayAddressError as InvalidRayAddressError
    from .ray_backend import RayConnectError as RayConnectError
    from .ray_backend import RayNotInstalledError as RayNotInstalledError
    from .results import ResultsFile as ResultsFile
    from .results import ResultsFileError as ResultsFileError
    from .results import StaleResultError as StaleResultError
    from .results import iter_results as iter_results
    from .run import BACKENDS as BACKENDS
    from .run import Backend as Backend
    from .run import BatchRun as BatchRun
    from .run import JobResult as JobResult
    from .run import default_workers as default_workers
    from .run import run_batch as run_batch
    from .tasks import ArrangementTask as ArrangementTask
    from .tasks import DesignatorTask as DesignatorTask
    from .tasks import Outcome as Outcome
    from .tasks import TableSettingTask as TableSettingTask
    from .tasks import Task as Task
    from .worker import DEFAULT_MAX_WORLDS as DEFAULT_MAX_WORLDS
    from .worker import WorldCache as WorldCache
    from .worker import run_job as run_job

#: Where each public name lives: it is imported from there on first use (module ``__getattr__``),
#: so importing the package (or :mod:`.cli`, which ``spatial-designators --help`` does) loads
#: neither multiprocessing nor the job code.
_HOMES = {
    "Job": "jobs",
    "JobLineError": "jobs",
    "JobsFileError": "jobs",
    "SceneRef": "jobs",
    "parse_job": "jobs",
    "read_jobs": "jobs",
    "WorkerStartError": "pool",
    "InvalidRayAddressError": "ray_backend",
    "RayConnectError": "ray_backend",
    "RayNotInstalledError": "ray_backend",
    "ResultsFile": "results",
    "ResultsFileError": "results",
    "StaleResultError": "results",
    "iter_results": "results",
    "BACKENDS": "run",
    "Backend": "run",
    "BatchRun": "run",
    "JobResult": "run",
    "default_workers": "run",
    "run_batch": "run",
    "ArrangementTask": "tasks",
    "DesignatorTask": "tasks",
    "Outcome": "tasks",
    "TableSettingTask": "tasks",
    "Task": "tasks",
    "DEFAULT_MAX_WORLDS": "worker",
    "WorldCache": "worker",
    "run_job": "worker",
}

__all__ = [
    "BACKENDS",
    "DEFAULT_MAX_WORLDS",
    "ArrangementTask",
    "Backend",
    "BatchRun",
    "DesignatorTask",
    "InvalidRayAddressError",
    "Job",
    "JobLineError",
    "JobResult",
    "JobsFileError",
    "Outcome",
    "RayConnectError",
    "RayNotInstalledError",
    "ResultsFile",
    "ResultsFileError",
    "SceneRef",
    "StaleResultError",
    "TableSettingTask",
    "Task",
    "WorkerStartError",
    "WorldCache",
    "default_workers",
    "iter_results",
    "parse_job",
    "read_jobs",
    "run_batch",
    "run_job",
]


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{home}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_HOMES})
