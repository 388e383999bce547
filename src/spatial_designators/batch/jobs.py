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
line invalid: :class:`JobLineError`, naming the line. A scene file's existence is checked; its
content (and whether the references of a designator exist) only when the job runs, so a bad
scene is that job's error, not the batch's.

A job's identity (:attr:`Job.key`) is its canonical JSON (keys sorted): a RESULTS file holding
k results with that key accounts for the first k lines of JOBS with it, so two identical lines
are two jobs. Importing this module imports no simulator and no numpy beyond the package's own.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, TypeAlias

from ..errors import InvalidInputError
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
        super().__init__(f"{source} line {line}: {problem}")


@dataclass(frozen=True)
class SceneRef:
    """A job's scene: how to load it, and the key a worker caches its world under.

    Attributes:
        kind: ``"builtin"`` (the kitchen), ``"file"`` or ``"inline"``.
        value: ``"kitchen"``, the scene file's absolute path, or the inline scene's JSON.
        base_dir: The folder relative paths inside an inline scene are relative to (absolute).
    """

    kind: SceneKind
    value: str
    base_dir: str

    @property
    def key(self) -> str:
        """The worker's cache key: equal keys give equal worlds."""
        if self.kind == "inline":
            return f"inline:{self.base_dir}:{self.value}"
        return f"{self.kind}:{self.value}"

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

_TOKENS = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"|[\[\]{}]')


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

    Raises:
        ValueError: the line is not such JSON (the message says why).
    """
    depth = 0
    for m in _TOKENS.finditer(text):
        token = m.group()
        if token in "[{":
            depth += 1
            if depth > MAX_JOB_NESTING:
                raise ValueError(f"nested deeper than {MAX_JOB_NESTING} levels")
        elif token in "]}":
            depth -= 1
    try:
        return json.loads(
            text,
            object_pairs_hook=_pairs,
            parse_int=lambda t: _number(t, int),
            parse_float=lambda t: _number(t, float),
            parse_constant=_refuse_constant,
        )
    except _DuplicateKey as e:
        raise ValueError(f"key '{e}' given twice (only one may be given)") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"invalid JSON: {e.msg} at column {e.colno}") from None
    except RecursionError:
        raise ValueError("nested too deeply") from None


def job_lines(path: Path) -> Iterator[tuple[int, str]]:
    """The non-blank lines of a JOBS file with their 1-based numbers (UTF-8, a BOM allowed).

    Raises:
        JobLineError: a line is not UTF-8 text (``line 0``: the file cannot be read).
    """
    try:
        data = path.read_bytes()
    except OSError as e:
        raise JobLineError(str(path), 0, f"cannot read the file: {e.strerror or e}") from e
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    for number, raw in enumerate(data.split(b"\n"), 1):
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as e:
            raise JobLineError(
                str(path), number, f"not UTF-8 text (byte 0x{raw[e.start]:02x}); save it as UTF-8"
            ) from e
        if text.strip():
            yield number, text


def read_jobs(path: str | os.PathLike[str], *, source: str | None = None) -> list[Job]:
    """Every job of a JOBS.jsonl file, all checked (see the module docstring).

    Args:
        path: The file: one JSON object per line; blank lines are skipped.
        source: The file's name in messages (default: ``path`` as given).

    Raises:
        JobLineError: the first line that is not a valid job, naming its number.
    """
    file = Path(path)
    name = source if source is not None else str(path)
    base_dir = file.resolve().parent
    jobs = []
    for number, text in job_lines(file):
        try:
            value = load_line(text)
        except ValueError as e:
            raise JobLineError(name, number, str(e)) from None
        jobs.append(parse_job(value, line=number, base_dir=base_dir, source=name))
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
    try:
        return _parse(value, line, root)
    except JobLineError:
        raise
    except InvalidInputError as e:
        raise JobLineError(source, line, str(e)) from e


def _parse(value: Any, line: int, root: Path) -> Job:
    if not isinstance(value, dict):
        raise InvalidInputError(f"a job is a JSON object, got {_kind(value)}")
    unknown = [k for k in value if k not in JOB_KEYS]
    if unknown:
        raise InvalidInputError(
            f"unknown key '{unknown[0]}'; a job has {', '.join(JOB_KEYS)} "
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
    return Job(line, given, key, _scene(value["scene"], root), task, seed)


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
                    f"arrangement: unknown key '{k}'; an arrangement has objects, description"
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
                f"table_setting: unknown key '{k}'; a table setting has {', '.join(known)}"
            )
    return TableSettingTask(**spec, sampler=sampler)


def _scene(value: Any, root: Path) -> SceneRef:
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
    path = Path(value) if Path(value).is_absolute() else root / value
    if value == "kitchen" and not path.exists():
        return SceneRef("builtin", "kitchen", str(root))
    if not path.is_file():
        raise InvalidInputError(
            f"scene file '{value}' not found (looked for {path}); "
            'paths are relative to the JOBS file\'s folder, "kitchen" is the built-in one'
        )
    return SceneRef("file", str(path.resolve()), str(root))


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
