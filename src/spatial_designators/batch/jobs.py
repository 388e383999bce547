"""Batch jobs: one (scene, task, seed) per line of a JOBS.jsonl file, checked before any runs.

A job line is a JSON object::

    {"scene": "kitchen" | "scenes/a.json" | {scene dict},
     "designator": "((on kitchen_island_surface) (for plate-1))",   (or one of the next two)
     "arrangement": {"objects": {"plate-1": "((on ...))", "fork-1": "((left-of plate-1))"}},
     "table_setting": {"sets": 2, "clutter": 0, "table": "...", "counter": "...",
                       "cup": "cup" | "mug", "stop_on_failure": false},
     "seed": 0,                        (optional, an integer >= 0; default 0)
     "n": 1,                           (optional, designator jobs: solutions wanted, 1..10000)
     "sampler": "auto",                (optional: auto, random or priority)
     "id": "any label"}                (optional: a string or integer of yours, echoed back)

Exactly one of ``designator``, ``arrangement`` and ``table_setting``. A scene path (and every
relative path inside an inline scene) is relative to the JOBS file's folder; ``"kitchen"`` is
the built-in kitchen without a robot (unless a file of that name is there), as for
``spatial-designators resolve``. Unknown keys, a second task, a bad type or a designator that
does not read (:func:`~spatial_designators.designators.description.parse_description`) make the
line invalid: :class:`JobLineError`, naming the line. A scene file's existence is checked (a
folder, a path that cannot be read or is too long is the line's error too) and its content
hashed (:attr:`SceneRef.sha256`, recorded in each result so that a resumed RESULTS never mixes
results of two versions of a scene); what it holds (and whether the references of a
designator exist) is checked only when the job runs, so a bad scene is that job's error, not
the batch's.

The JOBS file must be a regular file (not a folder, FIFO or device: :class:`JobsFileError`),
read line by line; a line longer than :data:`MAX_LINE_BYTES` is refused. Messages escape
control characters (:func:`printable`): a line's text never reaches a terminal raw.

A job's identity (:attr:`Job.key`) is its canonical JSON (keys sorted): a RESULTS file holding
k results with that key accounts for the first k lines of JOBS with it, so two identical lines
are two jobs. Importing this module imports no simulator and no numpy beyond the package's own.
"""

from __future__ import annotations

import errno
import hashlib
import json
import math
import os
import stat
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Literal, TypeAlias

from ..errors import InvalidInputError
from ..text import printable as _printable
from .tasks import ArrangementTask, DesignatorTask, TableSettingTask, Task

SceneKind: TypeAlias = Literal["builtin", "file", "inline"]
"""Where a job's scene comes from: the built-in kitchen, a scene file, or the job line itself."""

#: The keys a job line may have.
JOB_KEYS = ("scene", "designator", "arrangement", "table_setting", "seed", "n", "sampler", "id")
#: The task keys, exactly one of which a job line has.
TASK_KEYS = ("designator", "arrangement", "table_setting")
#: The deepest JSON nesting of a job line (an inline scene needs 5).
MAX_JOB_NESTING = 20
#: The longest number text a job line may hold (a float's repr needs at most 24).
MAX_NUMBER_CHARS = 100
#: Seeds are integers in ``[0, MAX_SEED)``.
MAX_SEED = 2**64
#: The longest line of a JOBS (or RESULTS) file, in bytes (its newline not counted).
MAX_LINE_BYTES = 16 * 2**20
#: The longest text of a user's value (a path, a key) shown in a message; longer is cut.
SHOWN_CHARS = 200


def printable(text: object, limit: int = SHOWN_CHARS) -> str:
    """``text`` for a message: control characters escaped, cut at ``limit`` characters."""
    return _printable(text, limit)


class JobLineError(InvalidInputError):
    """A line of a JOBS file (or a job given to :func:`run_batch`) is not a valid job.

    The message is ``"<source> line <N>: <what is wrong>"``.

    Attributes:
        source: The JOBS file as named by the user (or ``"job"`` for jobs given in Python).
        line: The 1-based line number (the position for jobs given in Python).
        problem: What is wrong, without the location.
    """

    def __init__(self, source: str, line: int, problem: str) -> None:
        self.source = source
        self.line = line
        self.problem = problem
        super().__init__(f"{printable(source)} line {line}: {printable(problem, 2000)}")


class JobsFileError(InvalidInputError):
    """The JOBS file itself cannot be read: missing, a folder, not a regular file, unreadable.

    Attributes:
        path: The file as named by the user.
        problem: What is wrong, e.g. ``"is a folder"``.
    """

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"JOBS file '{printable(path)}' {problem}")


@dataclass(frozen=True)
class SceneRef:
    """A job's scene: how to load it, and the key a worker caches its world under.

    Attributes:
        kind: ``"builtin"`` (the kitchen), ``"file"`` or ``"inline"``.
        value: ``"kitchen"``, the scene file's absolute path, or the inline scene's JSON.
        base_dir: The folder relative paths inside an inline scene are relative to (absolute).
        sha256: For a scene file, the SHA-256 of its content when the job was checked (hex);
            else empty.
    """

    kind: SceneKind
    value: str
    base_dir: str
    sha256: str = ""

    @property
    def key(self) -> str:
        """The worker's cache key: equal keys give equal worlds."""
        if self.kind == "inline":
            return f"inline:{self.base_dir}:{self.value}"
        if self.kind == "file":
            return f"file:{self.sha256}:{self.value}"
        return f"{self.kind}:{self.value}"

    def record(self) -> dict[str, str]:
        """What a result line records of its scene (its ``scene``), compared when resuming.

        ``{"kind": "file", "path": ABSOLUTE PATH, "sha256": HEX}``, ``{"kind": "builtin",
        "name": "kitchen"}`` or ``{"kind": "inline", "base_dir": ABSOLUTE PATH}`` (an inline
        scene's content is in the job itself).
        """
        if self.kind == "file":
            return {"kind": "file", "path": self.value, "sha256": self.sha256}
        if self.kind == "inline":
            return {"kind": "inline", "base_dir": self.base_dir}
        return {"kind": "builtin", "name": self.value}

    @property
    def label(self) -> str:
        """A short name for messages: the file, ``kitchen``, or ``inline scene``."""
        return "inline scene" if self.kind == "inline" else self.value


@dataclass(frozen=True)
class Job:
    """One batch job: a scene, a task and a seed (immutable, picklable, shareable by threads).

    Attributes:
        line: The 1-based line of the job in its JOBS file (or position in a Python list).
        given: The job's JSON as given (compact, its keys in their order): a result's ``job``.
        key: The job's canonical JSON (keys sorted), its identity when resuming.
        scene: Its scene.
        task: What to do there.
        seed: The seed of every random choice of the job (an integer >= 0).
    """

    line: int
    given: str
    key: str
    scene: SceneRef
    task: Task
    seed: int

    def as_given(self) -> dict[str, Any]:
        """The job as given (a new dict each call)."""
        loaded: dict[str, Any] = json.loads(self.given)
        return loaded


def canonical_json(value: Any) -> str:
    """``value`` as canonical JSON: keys sorted, no spaces, ASCII (the identity of a job)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


# --- reading lines ---------------------------------------------------------------------------


class _DuplicateKey(ValueError):
    pass


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


def _number(text: str, parse: Any) -> Any:
    if len(text) > MAX_NUMBER_CHARS:
        raise ValueError(f"a number of {len(text)} characters (at most {MAX_NUMBER_CHARS})")
    return parse(text)


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def load_line(text: str) -> Any:
    """Parse one JSON line safely: no key twice, no NaN, bounded nesting and number length.

    Linear in the line's length: :func:`json.loads` parses (a line nested past Python's
    recursion limit fails there), then the value's depth is measured without recursion.

    Raises:
        ValueError: the line is not such JSON (the message says why).
    """
    try:
        value = json.loads(
            text,
            object_pairs_hook=_pairs,
            parse_int=lambda t: _number(t, int),
            parse_float=lambda t: _number(t, float),
            parse_constant=_refuse_constant,
        )
    except _DuplicateKey as e:
        raise ValueError(f"key '{e}' given twice (only one may be given)") from None
    except json.JSONDecodeError as e:
        where = "column" if e.msg.endswith(" at") else "at column"
        raise ValueError(f"invalid JSON: {e.msg} {where} {e.colno}") from None
    except RecursionError:
        raise ValueError(f"nested deeper than {MAX_JOB_NESTING} levels") from None
    if nesting(value, MAX_JOB_NESTING) > MAX_JOB_NESTING:
        raise ValueError(f"nested deeper than {MAX_JOB_NESTING} levels")
    return value


def nesting(value: Any, limit: int | None = None) -> int:
    """How deeply lists and objects nest in ``value`` (a scalar: 0), walked without recursion.

    Stops early (returning a depth above ``limit``) once ``limit`` is exceeded.
    """
    deepest = 0
    stack: list[tuple[Any, int]] = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            children: Any = item.values()
        elif isinstance(item, list):
            children = item
        else:
            continue
        deepest = max(deepest, depth)
        if limit is not None and deepest > limit:
            return deepest
        stack.extend((c, depth + 1) for c in children if isinstance(c, dict | list))
    return deepest


@dataclass(frozen=True)
class Line:
    """One line of a file read by :func:`read_lines`.

    Attributes:
        number: Its 1-based number.
        start: Its offset in the file, bytes.
        data: Its bytes without the newline (the first ``limit`` bytes when too long).
        complete: Whether it ends with a newline (only the last line may not).
        too_long: Whether it is longer than the limit (the rest of it was skipped).
    """

    number: int
    start: int
    data: bytes
    complete: bool
    too_long: bool = False


def read_lines(file: IO[bytes], limit: int | None = None) -> Iterator[Line]:
    """The lines of ``file`` one by one, none held longer than ``limit`` bytes in memory.

    Args:
        file: A binary file open for reading, at its start.
        limit: The longest line kept whole (default :data:`MAX_LINE_BYTES`); of a longer line
            only the first ``limit`` bytes are yielded, marked ``too_long``.
    """
    cap = MAX_LINE_BYTES if limit is None else limit
    number = 0
    offset = 0
    while True:
        raw = file.readline(cap + 1)
        if not raw:
            return
        number += 1
        start = offset
        offset += len(raw)
        if raw.endswith(b"\n"):
            yield Line(number, start, raw[:-1], True)
        elif len(raw) <= cap:
            yield Line(number, start, raw, False)
        else:
            complete = False
            while True:  # skip the rest of the line
                rest = file.readline(2**20)
                offset += len(rest)
                if not rest or rest.endswith(b"\n"):
                    complete = rest.endswith(b"\n")
                    break
            yield Line(number, start, raw[:cap], complete, too_long=True)


def open_regular(path: str | os.PathLike[str], name: str) -> IO[bytes]:
    """``path`` open for reading in binary, if it is a regular file (a FIFO is never waited on).

    Raises:
        JobsFileError: missing, a folder, not a regular file, or unreadable (``name`` is the
            file in its message).
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError as e:
        raise JobsFileError(name, "not found") from e
    except IsADirectoryError as e:
        raise JobsFileError(name, "is a folder; give a JOBS.jsonl file") from e
    except (OSError, ValueError) as e:
        if os.path.isdir(path):
            raise JobsFileError(name, "is a folder; give a JOBS.jsonl file") from e
        raise JobsFileError(name, f"cannot be read: {os_reason(e)}") from e
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            raise JobsFileError(name, "is a folder; give a JOBS.jsonl file")
        if not stat.S_ISREG(mode):
            raise JobsFileError(
                name, f"is not a regular file ({file_kind(mode)}); give a JOBS.jsonl file"
            )
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def size_text(size: int) -> str:
    """A size in bytes for a message: ``"16 MiB"`` when a whole number of MiB."""
    return f"{size // 2**20} MiB" if size and size % 2**20 == 0 else f"{size} bytes"


def file_kind(mode: int) -> str:
    """What a non-regular file is, for messages: ``"a FIFO"``, ``"a device"``, ..."""
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISDIR(mode):
        return "a folder"
    return "not a file"


def os_reason(error: BaseException) -> str:
    """The reason of an :class:`OSError` (or a path's ``ValueError``) for a message."""
    if isinstance(error, OSError):
        if error.errno == errno.ENAMETOOLONG:
            return "the path is too long"
        return error.strerror or str(error)
    if "null" in str(error):
        return "the path holds a NUL character"
    return str(error)


def file_sha256(path: str | os.PathLike[str]) -> str:
    """The SHA-256 of a file's content, hex (read in 1 MiB blocks).

    Raises:
        OSError: the file cannot be read.
    """
    digest = hashlib.sha256()
    with open(path, "rb") as file:
        for block in iter(lambda: file.read(2**20), b""):
            digest.update(block)
    return digest.hexdigest()


def job_lines(path: str | os.PathLike[str], name: str | None = None) -> Iterator[tuple[int, str]]:
    """The non-blank lines of a JOBS file with their 1-based numbers (UTF-8, a BOM allowed).

    Args:
        path: The file (a regular file).
        name: The file's name in messages (default: ``path``).

    Raises:
        JobsFileError: the file is missing, a folder, not a regular file, or unreadable.
        JobLineError: a line is not UTF-8 text, or longer than :data:`MAX_LINE_BYTES`.
    """
    shown = str(path) if name is None else name
    with open_regular(path, shown) as file:
        try:
            for line in read_lines(file):
                if line.too_long:
                    raise JobLineError(
                        shown,
                        line.number,
                        f"longer than {size_text(MAX_LINE_BYTES)} (a job line is one JSON object)",
                    )
                raw = line.data
                if line.number == 1 and raw.startswith(b"\xef\xbb\xbf"):
                    raw = raw[3:]
                try:
                    text = raw.decode("utf-8")
                except UnicodeDecodeError as e:
                    raise JobLineError(
                        shown,
                        line.number,
                        f"not UTF-8 text (byte 0x{raw[e.start]:02x}); save it as UTF-8",
                    ) from e
                if text.strip():
                    yield line.number, text
        except OSError as e:
            raise JobsFileError(shown, f"cannot be read: {os_reason(e)}") from e


def read_jobs(path: str | os.PathLike[str], *, source: str | None = None) -> list[Job]:
    """Every job of a JOBS.jsonl file, all checked (see the module docstring).

    Args:
        path: The file: one JSON object per line; blank lines are skipped.
        source: The file's name in messages (default: ``path`` as given).

    Raises:
        JobsFileError: the file is missing, a folder, not a regular file, or unreadable.
        JobLineError: the first line that is not a valid job, naming its number.
    """
    name = source if source is not None else str(path)
    base_dir = Path(path).resolve().parent
    digests: dict[str, str] = {}
    jobs = []
    for number, text in job_lines(path, name):
        try:
            value = load_line(text)
        except ValueError as e:
            raise JobLineError(name, number, str(e)) from None
        jobs.append(_checked(value, number, base_dir, name, digests))
    return jobs


# --- checking a job --------------------------------------------------------------------------


def parse_job(
    value: Any,
    *,
    line: int,
    base_dir: str | os.PathLike[str] | None = None,
    source: str = "job",
) -> Job:
    """Check one job (a parsed JSON object) and return it as a :class:`Job`.

    Args:
        value: The job, e.g. ``{"scene": "kitchen", "designator": "((on ...))", "seed": 3}``.
        line: Its line number (or position), for messages and results.
        base_dir: The folder scene paths are relative to (default: the working directory).
        source: The JOBS file's name in messages.

    Raises:
        JobLineError: naming ``source`` and ``line``.
    """
    root = Path(base_dir if base_dir is not None else Path.cwd()).resolve()
    return _checked(value, line, root, source, {})


def _checked(value: Any, line: int, root: Path, source: str, digests: dict[str, str]) -> Job:
    """:func:`parse_job` with a cache of scene files' digests (by absolute path)."""
    try:
        return _parse(value, line, root, digests)
    except JobLineError:
        raise
    except InvalidInputError as e:
        raise JobLineError(source, line, str(e)) from e


def _parse(value: Any, line: int, root: Path, digests: dict[str, str]) -> Job:
    if not isinstance(value, dict):
        raise InvalidInputError(f"a job is a JSON object, got {_kind(value)}")
    unknown = [k for k in value if k not in JOB_KEYS]
    if unknown:
        raise InvalidInputError(
            f"unknown key '{printable(unknown[0])}'; a job has {', '.join(JOB_KEYS)} "
            f"(exactly one of {', '.join(TASK_KEYS)})"
        )
    tasks = [k for k in TASK_KEYS if k in value]
    if len(tasks) != 1:
        given = f"{' and '.join(tasks)}" if tasks else "none"
        raise InvalidInputError(f"a job has exactly one of {', '.join(TASK_KEYS)}; got {given}")
    if "scene" not in value:
        raise InvalidInputError('missing key "scene" (a scene file, "kitchen" or a scene object)')
    seed = value.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < MAX_SEED:
        raise InvalidInputError(f"seed must be an integer from 0 to 2**64 - 1, got {seed!r}")
    if "id" in value and (isinstance(value["id"], bool) or not isinstance(value["id"], str | int)):
        raise InvalidInputError(f"id must be a string or an integer, got {_kind(value['id'])}")
    sampler = value.get("sampler", "auto")
    if sampler not in ("auto", "random", "priority"):
        raise InvalidInputError(f"sampler must be auto, random or priority, got {sampler!r}")
    if "n" in value and tasks[0] != "designator":
        raise InvalidInputError('"n" (the number of solutions) is for designator jobs only')
    task = _task(tasks[0], value, sampler)
    try:
        given = json.dumps(value, separators=(",", ":"), allow_nan=False)
        key = canonical_json(value)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"a job must be JSON data: {e}") from e
    return Job(line, given, key, _scene(value["scene"], root, digests), task, seed)


def _task(kind: str, value: Mapping[str, Any], sampler: Any) -> Task:
    if kind == "designator":
        n = value.get("n", 1)
        return DesignatorTask(value["designator"], n=n, sampler=sampler)
    if kind == "arrangement":
        spec = value["arrangement"]
        if not isinstance(spec, dict):
            raise InvalidInputError(
                'arrangement must be {"objects": {"NAME": "DESIGNATOR", ...}} like an '
                f"arrangement file, got {_kind(spec)}"
            )
        for k in spec:
            if k not in ("objects", "description"):
                raise InvalidInputError(
                    f"arrangement: unknown key '{printable(k)}'; "
                    "an arrangement has objects, description"
                )
        objects = spec.get("objects")
        if not isinstance(objects, dict):
            raise InvalidInputError(
                'arrangement.objects must be {"NAME": "DESIGNATOR", ...}, got '
                + ("nothing" if objects is None else _kind(objects))
            )
        return ArrangementTask(tuple(objects.items()), sampler=sampler)
    spec = value["table_setting"]
    if not isinstance(spec, dict):
        raise InvalidInputError(f'table_setting must be an object {{"sets": N, ...}}, got {spec!r}')
    known = TableSettingTask.OPTIONS
    for k in spec:
        if k not in known:
            raise InvalidInputError(
                f"table_setting: unknown key '{printable(k)}'; "
                f"a table setting has {', '.join(known)}"
            )
    return TableSettingTask(**spec, sampler=sampler)


def _scene(value: Any, root: Path, digests: dict[str, str]) -> SceneRef:
    if isinstance(value, dict):
        try:
            text = canonical_json(value)
        except ValueError as e:
            raise InvalidInputError(f"scene: {e}") from e
        return SceneRef("inline", text, str(root))
    if not isinstance(value, str) or not value:
        raise InvalidInputError(
            f'scene must be a scene file, "kitchen" or a scene object, got {_kind(value)}'
        )
    shown = printable(value)
    try:
        path = Path(value) if Path(value).is_absolute() else root / value
        mode = os.stat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):
        if value == "kitchen":
            return SceneRef("builtin", "kitchen", str(root))
        raise InvalidInputError(
            f"scene file '{shown}' not found (looked for {printable(path)}); "
            'paths are relative to the JOBS file\'s folder, "kitchen" is the built-in one'
        ) from None
    except (OSError, ValueError) as e:
        raise InvalidInputError(f"scene file '{shown}' cannot be read: {os_reason(e)}") from e
    if stat.S_ISDIR(mode):
        raise InvalidInputError(
            f"scene '{shown}' is a folder ({printable(path)}); a scene is a JSON file, "
            '"kitchen" (when nothing of that name is in the JOBS file\'s folder) or an object'
        )
    if not stat.S_ISREG(mode):
        raise InvalidInputError(
            f"scene file '{shown}' is not a regular file ({file_kind(mode)}); give a JSON file"
        )
    resolved = str(path.resolve())
    digest = digests.get(resolved)
    if digest is None:
        try:
            digest = digests[resolved] = file_sha256(resolved)
        except OSError as e:
            raise InvalidInputError(f"scene file '{shown}' cannot be read: {os_reason(e)}") from e
    return SceneRef("file", resolved, str(root), digest)


def _kind(value: Any) -> str:
    if isinstance(value, str):
        return f"the text {value[:60]!r}"
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    names = {dict: "an object", list: "a list", bool: "a boolean", type(None): "null"}
    for t, name in names.items():
        if isinstance(value, t):
            return name
    return f"the number {value!r}" if isinstance(value, int | float) else type(value).__name__
