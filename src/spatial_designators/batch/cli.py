"""The ``spatial-designators batch JOBS.jsonl --out RESULTS.jsonl`` command.

``cli.build_parser`` adds it with :func:`add_batch_command`. Importing this module imports
nothing heavy (the batch layers load when the command runs).

Semantics (:func:`run_batch_file`):

1. Every line of JOBS is checked first (:func:`.jobs.read_jobs`); a line that is not a valid
   job ends the command with exit 2 naming its number, before anything runs or is written.
2. RESULTS is opened: created, or resumed (:class:`.results.ResultsFile`: the jobs it holds
   results of are skipped, a torn last line is cut); a file that is not a results file is
   refused (exit 2) unless ``--force``, which starts it afresh.
3. The remaining jobs run on ``--workers`` processes (default: the CPUs this process may use) or
   on Ray (``--ray auto|ADDRESS|local``), and each result is appended as one line when its job
   finishes (finish order; ``line`` says where the job is in JOBS). A progress line is shown on
   stderr (not with ``-q``).

Exit codes: 0 when every job of JOBS has a result without error (those found in RESULTS
included), 3 when some job's result has an error (the batch still ran every job), 2 for bad
input (a JOBS line, a RESULTS file that is not one, ray not installed), 130 on Ctrl-C: the
workers are stopped, RESULTS holds whole lines only, and the same command resumes.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from .run import JobResult

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED_JOBS = 3

_DESCRIPTION = """\
Run many jobs on worker processes (or Ray) and write one JSON line per job to RESULTS.

A job line: {"scene": "kitchen" | "scene.json" | {...}, "designator": "((on ...))", "seed": 0}
with "arrangement": {"objects": {"NAME": "DESIGNATOR", ...}} or "table_setting": {"sets": N}
in place of "designator"; optional "n" (solutions of a designator), "sampler", "id". Scene
paths are relative to the JOBS file's folder. A result line: {"job": <the job as given>,
"line": N, "solutions": [{"position", "orientation", "yaw", "support", ...}], "error": null or
"message", "diagnostics": {...}, "seconds": s, "version": "..."}, in the order jobs finish.

An existing RESULTS is resumed: jobs it holds results of are skipped (Ctrl-C leaves whole lines;
run the same command again to go on). Exit codes: 0 every job succeeded, 3 some job failed (its
line says why; the others ran), 2 bad input (a JOBS line, a RESULTS file that is not one),
130 interrupted."""


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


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
        type=_positive_int,
        help="worker processes (default: the CPUs this process may use; with --ray, the "
        "cluster's CPUs)",
    )
    cmd.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="run on Ray: 'auto' (the cluster of this machine), an address (ray://host:10001), "
        "or 'local' (start one here); needs pip install \"spatial_designators[ray]\"",
    )
    cmd.add_argument(
        "--force",
        action="store_true",
        help="start RESULTS afresh instead of resuming (also a file that is not a results file)",
    )
    cmd.set_defaults(handler=batch_command)


def batch_command(args: argparse.Namespace) -> int:
    """The handler of ``batch``: :func:`run_batch_file` with the parsed arguments."""
    return run_batch_file(
        args.jobs,
        args.out,
        workers=args.workers,
        ray=args.ray,
        force=args.force,
        quiet=getattr(args, "quiet", False),
    )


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
            (``"auto"``, ``"ray://host:10001"``).
        force: Start ``out`` afresh instead of resuming.
        quiet: No progress line, native output of the workers dropped.
        stderr: Where the progress goes (default: ``sys.stderr``).
        on_result: Called with each result after its line is written.

    Returns:
        0 every job succeeded, 3 some job's result has an error.

    Raises:
        JobLineError: a line of ``jobs_file`` is not a valid job (nothing was run or written).
        ResultsFileError: ``out`` is not a results file (without ``force``), or is locked.
        RayNotInstalledError: ``ray`` given without ray installed.
        KeyboardInterrupt: Ctrl-C; the workers are stopped and ``out`` holds whole lines.
    """
    from .jobs import read_jobs
    from .progress import Progress
    from .results import ResultsFile, ResultsFileError
    from .run import run_batch

    stream = stderr if stderr is not None else sys.stderr
    jobs = read_jobs(jobs_file, source=str(jobs_file))
    out_path = Path(out)
    if out_path.exists() and Path(jobs_file).exists() and os.path.samefile(jobs_file, out_path):
        raise ResultsFileError(out_path, f"--out '{out}' is the JOBS file itself")
    if ray is not None:
        from .ray_backend import import_ray

        import_ray()  # before RESULTS is touched
    results = ResultsFile.open(out_path, force=force)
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
            ray_address=None if ray in (None, "local") else ray,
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
                f"interrupted; {out} holds {results.recorded + results.written} results, whole "
                "lines; run the same command again to go on"
            )
        raise
    finally:
        results.close()
    if progress is not None:
        progress.finish(f"results in {out}")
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
    parts = [f"batch: {total} jobs in {jobs_file}"]
    if total > remaining:
        parts.append(f"{total - remaining} already in {out}")
    if results.repaired:
        parts.append("its torn last line cut off")
    if results.unclaimed():
        parts.append(f"{results.unclaimed()} other result(s) there kept")
    where = f"Ray ({ray})" if ray is not None else f"{workers} worker process(es)"
    parts.append(f"running {remaining} on {where}" if remaining else "nothing to run")
    stream.write("; ".join(parts) + "\n")
    stream.flush()
