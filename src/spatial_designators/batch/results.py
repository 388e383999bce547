"""RESULTS.jsonl: one result line per finished job, appended whole, resumable.

Opening (:meth:`ResultsFile.open`) reads what an earlier run left, line by line (a line longer
than :data:`~.jobs.MAX_LINE_BYTES` is not one of ours):

* ``--out`` must be a regular file or not exist yet: a folder, a FIFO or a device
  (``/dev/null``, ``/dev/stdout``) is refused before anything runs (:meth:`ResultsFile.check`);
* every complete line must be a result line (a JSON object with ``job``, ``solutions``,
  ``error``, ``seconds`` and ``version``); a file with any other line (some other program's
  file, a hand-edited line) is refused with :class:`ResultsFileError`, never changed, unless
  ``force`` (which starts it afresh, empty);
* a line that starts as ours (``{"job":``) but is not a result line (cut short by a crash, two
  files joined, edited) is refused naming it, to be deleted: the good results are never
  discarded;
* a last line without its newline (a crash or power loss mid-write) is cut off when it is the
  start of a result line, however short (``{"jo`` after at least one result); its job runs
  again;
* the jobs already there are counted by identity (:attr:`Job.key <.jobs.Job.key>`), so
  :meth:`ResultsFile.claim` tells which jobs to skip: k results with a key account for the first
  k jobs with it. A result whose worker died (``diagnostics.error_type`` ``"WorkerDied"``: a
  crash, an out-of-memory kill) does not count: its job runs again and its new line is
  appended. A result recorded with another scene (its ``scene``: the file's path and SHA-256)
  or by another library version is never reused silently: claiming it raises
  :class:`StaleResultError`.

Writing: each line is one ``write`` of the whole line and its newline, flushed at once (a crash
of the program loses nothing written) and guarded against Ctrl-C
(:func:`~spatial_designators.interrupts.deferred_interrupts`: never half a line); the file is
``fsync``-ed at most every :data:`FSYNC_INTERVAL_S` and when closed (a power loss may lose the
last second, and leaves at most a torn last line, repaired on the next run). Where the system
has ``fcntl``, the file is locked while open: a second batch writing the same RESULTS is
refused instead of doubling jobs; on a file system without locks (some NFS mounts) the file is
used unlocked and :attr:`ResultsFile.lock_warning` says so. Not shareable between threads: one
writer.
"""

from __future__ import annotations

import errno
import json
import math
import os
import stat
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import IO, TYPE_CHECKING, Any

from ..errors import InvalidInputError
from ..interrupts import deferred_interrupts
from .jobs import Job, canonical_json, file_kind, os_reason, printable, read_lines
from .worker import WORKER_DIED

if TYPE_CHECKING:
    from .run import JobResult

#: The keys every result line has.
RESULT_KEYS = ("job", "solutions", "error", "seconds", "version")
#: Seconds between two ``fsync`` calls of a results file (it is flushed after every line).
FSYNC_INTERVAL_S = 1.0
#: How every result line starts (what tells a torn line of ours from someone's text).
LINE_START = b'{"job":'
#: The most broken line numbers named in a message.
SHOWN_LINES = 10


class ResultsFileError(InvalidInputError):
    """A RESULTS file that cannot be appended to (not a results file, locked, unreadable).

    Attributes:
        path: The file.
    """

    def __init__(self, path: str | os.PathLike[str], message: str) -> None:
        self.path = Path(path)
        super().__init__(message)


class StaleResultError(ResultsFileError):
    """RESULTS holds a result of a job of JOBS computed with another scene or library version.

    Resuming would mix results of two scenes in one file; the remedy is another ``--out``, or
    ``--force`` to start RESULTS afresh.

    Attributes:
        path: The RESULTS file.
        job_line: The job's line in JOBS.
        result_line: The result's line in RESULTS.
        reason: What differs, e.g. ``"scene.json changed since (its SHA-256 differs)"``.
    """

    def __init__(self, path: Path, job_line: int, result_line: int, reason: str) -> None:
        self.job_line = job_line
        self.result_line = result_line
        self.reason = reason
        name = printable(path)
        super().__init__(
            path,
            f"'{name}' line {result_line} holds a result of the job on line {job_line} computed "
            f"{reason}; resuming would mix results of two scenes: give another --out, or "
            f"--force to start '{name}' afresh",
        )


@dataclass(frozen=True)
class _Recorded:
    """One result line found in RESULTS: where, whether it failed, what it was computed from."""

    line: int
    failed: bool
    died: bool
    scene: Any
    version: Any

    def mismatch(self, job: Job, version: str) -> str | None:
        """Why this result is not one of ``job`` now (None: it is)."""
        if self.version != version:
            return f"by spatial_designators {printable(self.version)} (this is {version})"
        now = job.scene.record()
        if self.scene == now:
            return None
        was = self.scene
        if not isinstance(was, dict):
            return "without a record of its scene (by an earlier batch command)"
        if was.get("kind") == now["kind"] == "file":
            if was.get("path") == now["path"]:
                return (
                    f"from another content of {printable(now['path'])} (the file changed since: "
                    "its SHA-256 differs)"
                )
            return (
                f"from the scene file {printable(was.get('path'))}, not {printable(now['path'])}"
                " (a scene file of the same name in another folder)"
            )
        return f"from another scene ({_describe(was)}; now {_describe(now)})"


def _describe(scene: dict[str, Any]) -> str:
    kind = scene.get("kind")
    if kind == "file":
        return f"the file {printable(scene.get('path'))}"
    if kind == "inline":
        return f"an inline scene in {printable(scene.get('base_dir'))}"
    return f"the built-in {printable(scene.get('name'))}"


def _result(text: str, number: int) -> tuple[str, _Recorded] | None:
    """The job key and record of a result line, or None if it is not one."""
    try:
        value = json.loads(text)
        if not isinstance(value, dict) or any(k not in value for k in RESULT_KEYS):
            return None
        if not isinstance(value["job"], dict) or not isinstance(value["solutions"], list):
            return None
        key = canonical_json(value["job"])
    except (ValueError, RecursionError):
        return None
    diagnostics = value.get("diagnostics")
    died = isinstance(diagnostics, dict) and diagnostics.get("error_type") == WORKER_DIED
    failed = value["error"] is not None
    return key, _Recorded(number, failed, died, value.get("scene"), value["version"])


def _starts_like_ours(data: bytes) -> bool:
    """Whether a line starts as a result line does (maybe after the torn start of another)."""
    return any(data.startswith(LINE_START[:i] + LINE_START) for i in range(len(LINE_START)))


class ResultsFile:
    """A RESULTS.jsonl file open for appending (see the module docstring); close it.

    Attributes:
        path: The file.
        recorded: Result lines found when it was opened (those of dead workers included).
        died: Of those, the results of jobs whose worker died (their jobs run again).
        repaired: Whether a torn last line was cut off.
        written: Result lines written since it was opened.
        lock_warning: None when the file is locked for this batch (or the system has no
            ``fcntl``), else why it could not be (the file system does not support locks).
    """

    def __init__(self, path: Path, file: IO[bytes], done: dict[str, list[_Recorded]]) -> None:
        self.path = path
        self._file: IO[bytes] | None = file
        self._done = {k: [r for r in v if not r.died] for k, v in done.items()}
        self._claimed: dict[str, int] = {}
        self.recorded = sum(len(v) for v in done.values())
        self.died = self.recorded - sum(len(v) for v in self._done.values())
        self.repaired = False
        self.written = 0
        self.lock_warning: str | None = None
        self._synced = time.monotonic()

    @staticmethod
    def check(path: str | os.PathLike[str]) -> None:
        """Refuse a path that cannot be a RESULTS file (nothing is created or opened).

        A folder, a FIFO or a device, a path in a missing folder are refused; a regular file or
        a new path in an existing folder pass.

        Raises:
            ResultsFileError: naming the path and what it is.
        """
        name = printable(path)
        try:
            mode = os.stat(path).st_mode
        except FileNotFoundError:
            if not Path(path).parent.is_dir():
                raise ResultsFileError(path, f"the folder of '{name}' does not exist") from None
            return
        except (OSError, ValueError) as e:
            raise ResultsFileError(path, f"cannot use '{name}': {os_reason(e)}") from e
        if stat.S_ISDIR(mode):
            raise ResultsFileError(path, f"'{name}' is a folder; --out names a file")
        if not stat.S_ISREG(mode):
            raise ResultsFileError(
                path,
                f"'{name}' is not a regular file ({file_kind(mode)}); --out names a file that "
                "results are appended to and read back when resuming",
            )

    @classmethod
    def open(cls, path: str | os.PathLike[str], *, force: bool = False) -> ResultsFile:
        """Open (or create) ``path`` to append results, reading and repairing what is there.

        Raises:
            ResultsFileError: ``path`` is not a regular file (:meth:`check`), holds lines that
                are not results (unless ``force``) or broken result lines, another batch holds
                it, or it cannot be read or created.
        """
        file_path = Path(path)
        cls.check(file_path)
        name = printable(path)
        try:
            file = open(file_path, "ab+")  # noqa: SIM115 (the object owns it)
        except OSError as e:
            raise ResultsFileError(path, f"cannot open '{name}': {os_reason(e)}") from e
        try:
            if not stat.S_ISREG(os.fstat(file.fileno()).st_mode):  # replaced since the check
                cls.check(file_path)
            warning = _lock(file, file_path)
            file.seek(0)
            done: dict[str, list[_Recorded]] = {}
            repaired = False
            if force:
                file.truncate(0)
            else:
                try:
                    done, keep = _scan(file, file_path)
                except OSError as e:
                    raise ResultsFileError(path, f"cannot read '{name}': {os_reason(e)}") from e
                if keep is not None:
                    file.truncate(keep)
                    repaired = True
        except BaseException:
            file.close()
            raise
        out = cls(file_path, file, done)
        out.repaired = repaired
        out.lock_warning = warning
        return out

    def claim(self, job: Job) -> bool | None:
        """If a result of ``job`` is recorded and not yet claimed, claim it: whether it failed.

        None: no such result (results of dead workers do not count); the job is to run.

        Raises:
            StaleResultError: the result to claim was computed with another scene (file path
                or content) or library version than ``job`` has now.
        """
        from .. import __version__

        entries = self._done.get(job.key)
        k = self._claimed.get(job.key, 0)
        if entries is None or k >= len(entries):
            return None
        entry = entries[k]
        reason = entry.mismatch(job, __version__)
        if reason is not None:
            raise StaleResultError(self.path, job.line, entry.line, reason)
        self._claimed[job.key] = k + 1
        return entry.failed

    def unclaimed(self) -> int:
        """Recorded results no job claimed (results of jobs not in this JOBS file)."""
        return sum(len(v) - self._claimed.get(k, 0) for k, v in self._done.items())

    def append(self, result: JobResult) -> None:
        """Write one result line, whole, and flush it (``fsync`` at most every second)."""
        file = self._file
        if file is None:
            raise ResultsFileError(self.path, "the results file is closed")
        data = (_dumps(result.to_json()) + "\n").encode("ascii")
        with deferred_interrupts():
            file.write(data)
            file.flush()
            self.written += 1
            if time.monotonic() - self._synced >= FSYNC_INTERVAL_S:
                os.fsync(file.fileno())
                self._synced = time.monotonic()

    def close(self) -> None:
        """``fsync`` and close (idempotent)."""
        file, self._file = self._file, None
        if file is None:
            return
        with deferred_interrupts():
            try:
                file.flush()
                os.fsync(file.fileno())
            finally:
                file.close()

    def __enter__(self) -> ResultsFile:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


def _scan(file: IO[bytes], path: Path) -> tuple[dict[str, list[_Recorded]], int | None]:
    """The recorded results by job key, and where to cut a torn last line (None: keep all).

    Raises:
        ResultsFileError: a line that is not a result line, or broken result lines.
    """
    done: dict[str, list[_Recorded]] = {}
    broken: list[int] = []
    name = printable(path)
    for line in read_lines(file):
        raw = line.data
        if not line.complete:
            tail = raw.strip()
            torn = tail.startswith(LINE_START) or (
                bool(tail) and bool(done or broken) and LINE_START.startswith(tail)
            )
            if torn:  # a line of ours cut short by a crash: its job runs again
                _refuse_broken(broken, name, path)
                return done, line.start
        if not raw.strip():
            continue
        found = None
        if not line.too_long:
            try:
                found = _result(raw.decode("utf-8"), line.number)
            except UnicodeDecodeError:
                found = None
        if found is not None:
            done.setdefault(found[0], []).append(found[1])
            continue
        if _starts_like_ours(raw):
            broken.append(line.number)
            continue
        shown = raw[:60].decode("utf-8", "replace")
        raise ResultsFileError(
            path,
            f"'{name}' is not a results file of spatial-designators batch (line {line.number}: "
            f"{printable(repr(shown))}); give another --out, or --force to start it afresh",
        )
    _refuse_broken(broken, name, path)
    return done, None


def _refuse_broken(broken: list[int], name: str, path: Path) -> None:
    """Refuse a RESULTS with result lines cut short inside it, naming the lines to delete."""
    if not broken:
        return
    numbers = ", ".join(str(n) for n in broken[:SHOWN_LINES])
    if len(broken) > SHOWN_LINES:
        numbers += f" and {len(broken) - SHOWN_LINES} more"
    one = len(broken) == 1
    which = f"line {numbers} is a broken result line" if one else f"lines {numbers} are broken"
    sed = ";".join(f"{n}d" for n in broken[:SHOWN_LINES])
    raise ResultsFileError(
        path,
        f"'{name}' {which} (cut short by a crash while writing, two files joined, or edited): "
        f"delete "
        f"{'it' if one else 'them'} (sed -i '{sed}' {name}) and run again; "
        f"{'its job runs' if one else 'their jobs run'} again, every other result is kept",
    )


def _lock(file: IO[bytes], path: Path) -> str | None:
    """Lock ``file`` for this process (where ``fcntl`` exists); refuse if another holds it.

    Returns:
        None when locked (or there is no ``fcntl``), else why the file system cannot lock it.

    Raises:
        ResultsFileError: another process holds the lock.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover (Windows)
        return None
    try:
        fcntl.flock(file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as e:
        name = printable(path)
        if e.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            raise ResultsFileError(
                path, f"'{name}' is being written by another batch (locked); wait for it to end"
            ) from e
        return (
            f"cannot lock '{name}' ({os_reason(e)}: the file system does not support locks); "
            "writing it unlocked: do not run two batches on it at once"
        )
    return None


def _dumps(value: dict[str, Any]) -> str:
    """Compact ASCII JSON; a non-finite number (not JSON) becomes null."""
    try:
        return json.dumps(value, separators=(",", ":"), allow_nan=False)
    except ValueError:
        return json.dumps(_finite(value), separators=(",", ":"), allow_nan=False)


def _finite(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def iter_results(path: str | os.PathLike[str]) -> Iterator[dict[str, Any]]:
    """The result lines of a RESULTS file as dicts, in file order (a torn last line skipped)."""
    with open(path, "rb") as file:
        for raw in file:
            if raw.endswith(b"\n") and raw.strip():
                yield json.loads(raw)
