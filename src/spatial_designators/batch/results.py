"""RESULTS.jsonl: one result line per finished job, appended whole, resumable.

Opening (:meth:`ResultsFile.open`) reads what an earlier run left:

* every complete line must be a result line (a JSON object with ``job``, ``solutions``,
  ``error``, ``seconds`` and ``version``); a file with any other line (some other program's
  file, a hand-edited line) is refused with :class:`ResultsFileError`, never changed, unless
  ``force`` (which starts it afresh, empty);
* a last line without its newline (a crash or power loss mid-write) is cut off, when it is the
  start of a result line; its job runs again;
* the jobs already there are counted by identity (:attr:`Job.key <.jobs.Job.key>`), so
  :meth:`ResultsFile.claim` tells which jobs to skip: k results with a key account for the first
  k jobs with it.

Writing: each line is one ``write`` of the whole line and its newline, flushed at once (a crash
of the program loses nothing written) and guarded against Ctrl-C
(:func:`~spatial_designators.interrupts.deferred_interrupts`: never half a line); the file is
``fsync``-ed at most every :data:`FSYNC_INTERVAL_S` and when closed (a power loss may lose the
last second, and leaves at most a torn last line, repaired on the next run). Where the system
has ``fcntl``, the file is locked while open: a second batch writing the same RESULTS is
refused instead of doubling jobs. Not shareable between threads: one writer.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Iterator
from pathlib import Path
from types import TracebackType
from typing import IO, TYPE_CHECKING, Any

from ..errors import InvalidInputError
from ..interrupts import deferred_interrupts
from .jobs import Job, canonical_json

if TYPE_CHECKING:
    from .run import JobResult

#: The keys every result line has.
RESULT_KEYS = ("job", "solutions", "error", "seconds", "version")
#: Seconds between two ``fsync`` calls of a results file (it is flushed after every line).
FSYNC_INTERVAL_S = 1.0
#: How every result line starts (what tells a torn last line of ours from someone's text).
LINE_START = b'{"job":'


class ResultsFileError(InvalidInputError):
    """A RESULTS file that cannot be appended to (not a results file, locked, unreadable).

    Attributes:
        path: The file.
    """

    def __init__(self, path: str | os.PathLike[str], message: str) -> None:
        self.path = Path(path)
        super().__init__(message)


def _result_key(text: str) -> tuple[str, bool] | None:
    """The job key and failure flag of a result line, or None if it is not one."""
    try:
        value = json.loads(text)
    except ValueError:
        return None
    if not isinstance(value, dict) or any(k not in value for k in RESULT_KEYS):
        return None
    if not isinstance(value["job"], dict) or not isinstance(value["solutions"], list):
        return None
    try:
        return canonical_json(value["job"]), value["error"] is not None
    except ValueError:
        return None


class ResultsFile:
    """A RESULTS.jsonl file open for appending (see the module docstring); close it.

    Attributes:
        path: The file.
        recorded: Result lines found when it was opened.
        repaired: Whether a torn last line was cut off.
    """

    def __init__(self, path: Path, file: IO[bytes], done: dict[str, list[bool]]) -> None:
        self.path = path
        self._file: IO[bytes] | None = file
        self._done = done
        self._claimed: dict[str, int] = {}
        self.recorded = sum(len(v) for v in done.values())
        self.repaired = False
        self.written = 0
        self._synced = time.monotonic()

    @classmethod
    def open(cls, path: str | os.PathLike[str], *, force: bool = False) -> ResultsFile:
        """Open (or create) ``path`` to append results, reading and repairing what is there.

        Raises:
            ResultsFileError: the file holds lines that are not results (unless ``force``),
                another batch holds it, or it cannot be read or created.
        """
        file_path = Path(path)
        if file_path.is_dir():
            raise ResultsFileError(path, f"'{path}' is a folder; --out names a file")
        if not file_path.parent.is_dir():
            raise ResultsFileError(path, f"the folder of '{path}' does not exist")
        try:
            file = open(file_path, "ab+")  # noqa: SIM115 (the object owns it)
        except OSError as e:
            raise ResultsFileError(path, f"cannot open '{path}': {e.strerror or e}") from e
        try:
            _lock(file, file_path)
            file.seek(0)
            data = file.read()
            done: dict[str, list[bool]] = {}
            repaired = False
            if force:
                file.truncate(0)
            else:
                done, keep = _scan(data, file_path)
                if keep < len(data):
                    file.truncate(keep)
                    repaired = True
        except BaseException:
            file.close()
            raise
        out = cls(file_path, file, done)
        out.repaired = repaired
        return out

    def claim(self, job: Job) -> bool | None:
        """If a result of ``job`` is recorded and not yet claimed, claim it: whether it failed.

        None: no such result; the job is to run.
        """
        flags = self._done.get(job.key)
        k = self._claimed.get(job.key, 0)
        if flags is None or k >= len(flags):
            return None
        self._claimed[job.key] = k + 1
        return flags[k]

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


def _scan(data: bytes, path: Path) -> tuple[dict[str, list[bool]], int]:
    """The recorded results by job key, and how much of ``data`` to keep (a torn line cut)."""
    end = data.rfind(b"\n") + 1
    tail = data[end:]
    torn = tail.startswith(LINE_START)  # a line of ours cut short; anything else is judged
    done: dict[str, list[bool]] = {}
    for number, raw in enumerate((data[:end] if torn else data).split(b"\n"), 1):
        if not raw.strip():
            continue
        try:
            found = _result_key(raw.decode("utf-8"))
        except UnicodeDecodeError:
            found = None
        if found is None:
            shown = raw[:60].decode("utf-8", "replace")
            raise ResultsFileError(
                path,
                f"'{path}' is not a results file of spatial-designators batch (line {number}: "
                f"{shown!r}); give another --out, or --force to start it afresh",
            )
        done.setdefault(found[0], []).append(found[1])
    return done, end if torn else len(data)


def _lock(file: IO[bytes], path: Path) -> None:
    """Lock ``file`` for this process (where ``fcntl`` exists); refuse if another holds it."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover (Windows)
        return
    try:
        fcntl.flock(file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as e:
        raise ResultsFileError(
            path, f"'{path}' is being written by another batch (locked); wait for it to end"
        ) from e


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
