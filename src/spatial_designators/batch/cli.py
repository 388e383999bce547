"""The ``spatial-designators batch JOBS.jsonl --out RESULTS.jsonl`` command.

``cli.build_parser`` adds it with :func:`add_batch_command`. Importing this module imports
nothing heavy (the batch layers load when the command runs).

Semantics (:func:`run_batch_file`):

1. Every line of JOBS is checked first (:func:`.jobs.read_jobs`); a line that is not a valid
   job ends the command with exit 2 naming its number, before anything runs or is written. So
   do a JOBS or ``--out`` that is not a regular file, a bad ``--workers`` (more than 4 per
   CPU) or ``--ray`` address, and a Ray that cannot be started or reached (connected before
   RESULTS is touched, within 30 s).
2. RESULTS is opened: created, or resumed (:class:`.results.ResultsFile`: the jobs it holds
   results of are skipped, a torn last line is cut); a file that is not a results file is
   refused (exit 2) unless ``--force``, which starts it afresh; so is a result of a job of JOBS
   computed with another scene file (path or content) or library version.
3. The remaining jobs run on ``--workers`` processes (default: the CPUs this process may use) or
   on Ray (``--ray auto|ADDRESS|local``), and each result is appended as one line when its job
   finishes (finish order; ``line`` says where the job is in JOBS). A progress line is shown on
   stderr (not with ``-q``).

Exit codes: 0 when every job of JOBS has a result without error (those found in RESULTS
included), 3 when some job's result has an error (the batch still ran every job), 2 for bad
input (a JOBS line, a RESULTS file that is not one, ray not installed or not reachable), 130 on
Ctrl-C and 143 on ``SIGTERM`` (handled alike: the workers are stopped, killed after 10 s if a
job does not stop, RESULTS holds whole lines only, and the same command resumes).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from ..text import positive_int

if TYPE_CHECKING:
    from .run import JobResult

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED_JOBS = 3
EXIT_TERMINATED = 128 + 15

_DESCRIPTION = """\
Run many jobs on worker processes (or Ray) and write one JSON line per job to RESULTS.

A job line: {"scene": "kitchen" | "scene.json" | {...}, "designator": "((on ...))", "seed": 0}
with "arrangement": {"objects": {"NAME": "DESIGNATOR", ...}} or "table_setting": {"sets": N}
in place of "designator"; optional "n" (solutions of a designator), "sampler", "id". Scene
paths are relative to the JOBS file's folder. A result line: {"job": <the job as given>,
"line": N, "solutions": [{"position", "orientation", "yaw", "support", ...}], "error": null or
"message", "diagnostics": {...}, "seconds": s, "version": "..."}, in the order jobs finish.

An existing RESULTS is resumed: jobs it holds results of are skipped (Ctrl-C leaves whole lines;
run the same command again to go on), but not a result computed from another scene file or
library version (refused: another --out, or --force), nor one of a worker that died (run
again). Exit codes: 0 every job succeeded, 3 some job failed (its line says why; the others
ran), 2 bad input (a JOBS line, a RESULTS file that is not one), 130 interrupted (Ctrl-C),
143 terminated (SIGTERM)."""


def add_batch_command(
    subparsers: argparse._SubParsersAction[argparse.ArgumentParser],
    formatter_class: type[argparse.HelpFormatter],
) -> None:
    """Add the ``batch`` command to ``subparsers`` (its handler: :func:`batch_command`)."""
    cmd = subparsers.add_parser(
        "batch",
        help="run many jobs (scene, designator / arrangement / table setting, seed) on worker "
        "processes or Ray; one result line per job",
        description=_DESCRIPTION,
        formatter_class=formatter_class,
    )
    cmd.add_argument("jobs", metavar="JOBS.jsonl", help="the jobs, one JSON object per line")
    cmd.add_argument(
        "--out",
        metavar="RESULTS.jsonl",
        required=True,
        help="results file, one JSON line per job; an existing one is resumed",
    )
    cmd.add_argument(
        "--workers",
        type=positive_int,
        help="worker processes (default: the CPUs this process may use, at most 4 per CPU; "
        "with --ray, the cluster's CPUs)",
    )
    cmd.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="run on Ray: 'auto' (the cluster of this machine), HOST:PORT or ray://HOST:PORT "
        "(a cluster), or 'local' (start one here); needs pip install "
        '"spatial_designators[ray]"',
    )
    cmd.add_argument(
        "--force",
        action="store_true",
        help="start RESULTS afresh instead of resuming (also a file that is not a results file)",
    )
    cmd.set_defaults(handler=batch_command)


def batch_command(args: argparse.Namespace) -> int:
    """The handler of ``batch``: :func:`run_batch_file` with the parsed arguments.

    ``SIGTERM`` stops the batch as Ctrl-C does (:func:`_sigterm_as_ctrl_c`); then the exit code
    is :data:`EXIT_TERMINATED` (143). Ctrl-C's ``KeyboardInterrupt`` propagates (the program
    exits 130).
    """
    with _sigterm_as_ctrl_c() as sigterm:
        try:
            return run_batch_file(
                args.jobs,
                args.out,
                workers=args.workers,
                ray=args.ray,
                force=args.force,
                quiet=getattr(args, "quiet", False),
            )
        except KeyboardInterrupt:
            if not sigterm.received:
                raise
    print("spatial-designators: terminated (SIGTERM)", file=sys.stderr, flush=True)
    return EXIT_TERMINATED


class _Sigterm:
    """Whether a ``SIGTERM`` arrived (see :func:`_sigterm_as_ctrl_c`)."""

    def __init__(self) -> None:
        self.received = False


@contextlib.contextmanager
def _sigterm_as_ctrl_c() -> Iterator[_Sigterm]:
    """For the block, make ``SIGTERM`` do what Ctrl-C does, once (main thread only).

    The handler calls the current ``SIGINT`` handler, so a ``SIGTERM`` arriving while a result
    line is written is held back as a Ctrl-C is; when ``SIGINT`` was ignored from the start (a
    background job), it raises :class:`KeyboardInterrupt` itself. A ``SIGTERM`` after a Ctrl-C,
    or a second one, is ignored: the batch is stopping already.
    """
    state = _Sigterm()
    if threading.current_thread() is not threading.main_thread():
        yield state
        return
    ignored_from_start = signal.getsignal(signal.SIGINT) == signal.SIG_IGN
    previous = signal.getsignal(signal.SIGTERM)

    def on_sigterm(signum: int, frame: Any) -> None:
        if state.received:
            return
        handler = signal.getsignal(signal.SIGINT)
        if callable(handler):
            state.received = True
            handler(signal.SIGINT, frame)
        elif ignored_from_start:
            state.received = True
            raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_sigterm)
    try:
        yield state
    finally:
        signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def run_batch_file(
    jobs_file: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    workers: int | None = None,
    ray: str | None = None,
    force: bool = False,
    quiet: bool = False,
    stderr: TextIO | None = None,
    on_result: Callable[[JobResult], Any] | None = None,
) -> int:
    """Run the jobs of ``jobs_file``, appending results to ``out``; return the exit code.

    Args:
        jobs_file: JOBS.jsonl.
        out: RESULTS.jsonl (created or resumed).
        workers: Worker processes or actors (default: the CPUs; Ray: the cluster's).
        ray: None: the process pool; ``"local"``: a local Ray started here; else a Ray address
            (``"auto"``, ``"HOST:PORT"``, ``"ray://HOST:PORT"``), connected before ``out`` is
            touched.
        force: Start ``out`` afresh instead of resuming.
        quiet: No progress line, native output of the workers dropped.
        stderr: Where the progress goes (default: ``sys.stderr``).
        on_result: Called with each result after its line is written.

    Returns:
        0 every job succeeded, 3 some job's result has an error.

    Raises:
        JobsFileError: ``jobs_file`` is missing, a folder or not a regular file.
        JobLineError: a line of ``jobs_file`` is not a valid job (nothing was run or written).
        ResultsFileError: ``out`` is not a regular file or not a results file (without
            ``force``), is locked, or holds broken result lines; :class:`StaleResultError`:
            it holds a result of a job computed with another scene or library version.
        InvalidInputError: a bad ``workers`` or ``ray`` address.
        RayNotInstalledError: ``ray`` given without ray installed.
        RayConnectError: Ray cannot be started or reached (``out`` untouched).
        KeyboardInterrupt: Ctrl-C; the workers are stopped and ``out`` holds whole lines.
    """
    from .jobs import printable, read_jobs
    from .results import ResultsFile, ResultsFileError
    from .run import check_workers

    jobs = read_jobs(jobs_file, source=str(jobs_file))
    out_path = Path(out)
    ResultsFile.check(out_path)
    if out_path.exists() and os.path.samefile(jobs_file, out_path):
        raise ResultsFileError(out_path, f"--out '{printable(out)}' is the JOBS file itself")
    check_workers(workers, "ray" if ray is not None else "process")
    started = False
    if ray is not None:
        from .ray_backend import check_address, connect

        started = connect(check_address(ray))  # before RESULTS is touched
    try:
        return _run(jobs, jobs_file, out_path, workers, ray, force, quiet, stderr, on_result)
    finally:
        if started:
            from .ray_backend import import_ray

            import_ray().shutdown()


def _run(
    jobs: list[Any],
    jobs_file: str | os.PathLike[str],
    out: Path,
    workers: int | None,
    ray: str | None,
    force: bool,
    quiet: bool,
    stderr: TextIO | None,
    on_result: Callable[[JobResult], Any] | None,
) -> int:
    """:func:`run_batch_file` once the jobs are read and Ray (if any) is connected."""
    from .jobs import printable
    from .progress import Progress
    from .results import ResultsFile
    from .run import run_batch

    stream = stderr if stderr is not None else sys.stderr
    results = ResultsFile.open(out, force=force)
    if results.lock_warning is not None:
        stream.write(f"spatial-designators: warning: {results.lock_warning}\n")
        stream.flush()
    failed = 0
    progress: Progress | None = None
    try:
        remaining = []
        for job in jobs:
            flag = results.claim(job)
            if flag is None:
                remaining.append(job)
            else:
                failed += flag
        run = run_batch(
            remaining,
            workers=workers,
            backend="ray" if ray is not None else "process",
            ray_address=ray,
            native_output="devnull" if quiet else "stderr",
        )
        if not quiet:
            _header(stream, jobs_file, out, len(jobs), len(remaining), results, run.workers, ray)
            progress = Progress(stream, len(jobs), len(jobs) - len(remaining), failed)
        with run:
            for result in run:
                results.append(result)
                failed += not result.ok
                if progress is not None:
                    progress.update(not result.ok)
                if on_result is not None:
                    on_result(result)
    except KeyboardInterrupt:
        if progress is not None:
            progress.finish(
                f"interrupted; {printable(out)} holds {results.recorded + results.written} "
                "results, whole lines; run the same command again to go on"
            )
        raise
    finally:
        results.close()
    if progress is not None:
        progress.finish(f"results in {printable(out)}")
    return EXIT_OK if failed == 0 else EXIT_FAILED_JOBS


def _header(
    stream: TextIO,
    jobs_file: str | os.PathLike[str],
    out: str | os.PathLike[str],
    total: int,
    remaining: int,
    results: Any,
    workers: int,
    ray: str | None,
) -> None:
    """The command's first line on stderr: what is done already, what runs where."""
    from .jobs import printable

    parts = [f"batch: {total} jobs in {printable(jobs_file)}"]
    if total > remaining:
        parts.append(f"{total - remaining} already in {printable(out)}")
    if results.repaired:
        parts.append("its torn last line cut off")
    if results.died:
        parts.append(f"{results.died} result(s) of a worker that died there: run again")
    if results.unclaimed():
        parts.append(f"{results.unclaimed()} other result(s) there kept")
    where = f"Ray ({printable(ray)})" if ray is not None else f"{workers} worker process(es)"
    parts.append(f"running {remaining} on {where}" if remaining else "nothing to run")
    stream.write("; ".join(parts) + "\n")
    stream.flush()
