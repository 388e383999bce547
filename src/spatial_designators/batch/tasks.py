"""What a batch job does in its world: resolve a designator, arrange objects, or set a table.

Each task is a frozen dataclass, checked when it is built (bad input is a
:class:`~spatial_designators.errors.InvalidInputError` before any job runs), with one verb:
``run(world, seed) -> Outcome``. A run makes its own seeded
:class:`~spatial_designators.SpatialReasoner` (or table-setting run), so its outcome depends only
on the world it is given, the task and the seed. Tasks are immutable and may be shared by
threads; ``run`` uses the world it is given (one thread at a time, as the world's lock
ensures). Importing this module imports no simulator: the layers load inside ``run``.

Outcomes (the ``solutions`` of a result line, numbers rounded as in report.json by
:mod:`spatial_designators.rounding`):

* designator: the resolution's placements in chain order, :meth:`Placement.to_json
  <spatial_designators.reasoner.Placement.to_json>` (``position``, ``orientation``, ``yaw``,
  ``support``; ``base``, ``arm``, ``joint_positions`` when reach was checked); fewer than ``n``
  when the chain has no more (``diagnostics.found``), not an error;
* arrangement: one per object in the input's order, ``{"object": NAME, ...placement}``; none
  and an error when the arrangement cannot be met;
* table setting: one per laid object in the order laid, ``{"object", "type", "position",
  "orientation", "yaw", "support", "base", "arm", "designator", "stable",
  "displacement_m"}``; an error when the run did not succeed (an object not placed or
  unstable), with the objects it did lay.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, Literal, TypeAlias

from ..errors import InvalidInputError

if TYPE_CHECKING:
    from ..typing import CupType, SamplerPolicy
    from ..world import World

TaskKind: TypeAlias = Literal["designator", "arrangement", "table_setting"]
"""The kinds of batch task: the key of the task in a job line."""

#: The most solutions a designator job may ask for (:data:`.reasoner.MAX_SOLUTIONS`).
MAX_SOLUTIONS = 10_000


@dataclass(frozen=True)
class Outcome:
    """What a task produced: the result line's ``solutions``, ``error`` and ``diagnostics``.

    Attributes:
        solutions: JSON-ready poses (m, rad, quaternions ``(x, y, z, w)``), rounded.
        error: None when the task fully succeeded, else a one-line message.
        diagnostics: JSON-ready counts and reasons (candidates, rejections, failures).
    """

    solutions: list[dict[str, Any]] = field(default_factory=list)
    error: str | None = None
    diagnostics: dict[str, Any] = field(default_factory=dict)


def _check_designator(text: Any, what: str) -> str:
    """``text`` if it is a designator that reads and says something, else InvalidInputError."""
    from ..designators.description import parse_description

    if not isinstance(text, str):
        raise InvalidInputError(f"{what} must be designator text, got {type(text).__name__}")
    try:
        properties = parse_description(text)
    except InvalidInputError as e:
        raise InvalidInputError(f"{what}: {e}") from e
    if not properties:
        raise InvalidInputError(f"{what} is empty; say where, e.g. ((on kitchen_island_surface))")
    return text


def _check_sampler(sampler: Any) -> None:
    if sampler not in ("auto", "random", "priority"):
        raise InvalidInputError(f"sampler must be auto, random or priority, got {sampler!r}")


@dataclass(frozen=True)
class DesignatorTask:
    """Resolve one location designator and return its first ``n`` solutions.

    Attributes:
        description: The designator text, e.g. ``"((left-of plate-1) (for fork-1))"``.
        n: Solutions wanted (1 to :data:`MAX_SOLUTIONS`).
        sampler: The reasoner's sampler policy.
    """

    kind: ClassVar[TaskKind] = "designator"
    description: str
    n: int = 1
    sampler: SamplerPolicy = "auto"

    def __post_init__(self) -> None:
        _check_designator(self.description, "designator")
        n = self.n
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_SOLUTIONS:
            raise InvalidInputError(
                f"n must be a whole number from 1 to {MAX_SOLUTIONS}, got {n!r}"
            )
        _check_sampler(self.sampler)

    def run(self, world: World, seed: int) -> Outcome:
        """Resolve in ``world`` (unchanged) with a reasoner and a resolution seeded ``seed``."""
        from ..reasoner import SpatialReasoner

        reasoner = SpatialReasoner(world, seed=seed, sampler=self.sampler)
        result = reasoner.resolve(self.description, n=self.n, seed=seed)
        return Outcome(
            [p.to_json() for p in result.solutions],
            None,
            {
                "designator": result.designator.description_text(),
                "requested": self.n,
                "found": len(result.solutions),
                "candidates": result.candidates,
                "rejections": dict(sorted(result.rejections.items())),
            },
        )


@dataclass(frozen=True)
class ArrangementTask:
    """Place several objects jointly (:meth:`SpatialReasoner.arrange`); the world is unchanged.

    Attributes:
        objects: ``(name, designator text)`` pairs in order, as in an arrangement file.
        sampler: The reasoner's sampler policy.
    """

    kind: ClassVar[TaskKind] = "arrangement"
    objects: tuple[tuple[str, str], ...]
    sampler: SamplerPolicy = "auto"

    def __post_init__(self) -> None:
        pairs = tuple(tuple(p) for p in self.objects)
        if not pairs:
            raise InvalidInputError('arrangement.objects is empty; give {"NAME": "DESIGNATOR"}')
        names = set()
        for pair in pairs:
            if len(pair) != 2 or not isinstance(pair[0], str) or not pair[0]:
                raise InvalidInputError(f"arrangement.objects: a name must be text, got {pair!r}")
            if pair[0] in names:
                raise InvalidInputError(f"arrangement.objects: '{pair[0]}' is given twice")
            names.add(pair[0])
            _check_designator(pair[1], f"arrangement.objects.{pair[0]}")
        object.__setattr__(self, "objects", pairs)
        _check_sampler(self.sampler)

    def run(self, world: World, seed: int) -> Outcome:
        """Arrange in ``world`` with a reasoner and a search seeded ``seed``."""
        from ..reasoner import SpatialReasoner

        reasoner = SpatialReasoner(world, seed=seed, sampler=self.sampler)
        result = reasoner.arrange(dict(self.objects), seed=seed)
        diagnostics = {
            "candidates": result.candidates,
            "backtracks": result.backtracks,
            "failures": [{"object": f.object, "message": f.message} for f in result.failures],
        }
        if not result.success:
            why = result.reason or "; ".join(f"{f.object}: {f.message}" for f in result.failures)
            return Outcome([], f"the arrangement cannot be met: {why}", diagnostics)
        solutions = [{"object": name, **p.to_json()} for name, p in result.placements.items()]
        return Outcome(solutions, None, diagnostics)


@dataclass(frozen=True)
class TableSettingTask:
    """Set a table in projection (:class:`.scenarios.table_setting.TableSetting`).

    The run changes its world (the tableware is laid); the batch worker restores the world
    afterwards. Attributes are those of
    :class:`~spatial_designators.scenarios.items.TableSettingConfig` (``cup`` is its
    ``cup_type``); the seed is the job's.
    """

    kind: ClassVar[TaskKind] = "table_setting"
    #: The keys of a job's ``table_setting`` object.
    OPTIONS: ClassVar[tuple[str, ...]] = (
        "sets",
        "clutter",
        "table",
        "counter",
        "cup",
        "stop_on_failure",
    )
    sets: int = 4
    clutter: int = 0
    table: str = "kitchen_island_surface"
    counter: str = "sink_area_surface"
    cup: CupType = "cup"
    stop_on_failure: bool = False
    sampler: SamplerPolicy = "auto"

    def __post_init__(self) -> None:
        for name in ("table", "counter"):
            value = getattr(self, name)
            if not isinstance(value, str) or not value:
                raise InvalidInputError(
                    f"table_setting.{name} must be a surface name, got {value!r}"
                )
        if not isinstance(self.stop_on_failure, bool):
            raise InvalidInputError(
                f"table_setting.stop_on_failure must be true or false, got {self.stop_on_failure!r}"
            )
        try:
            self._config(0)
        except InvalidInputError as e:
            raise InvalidInputError(f"table_setting: {e}") from e

    def _config(self, seed: int) -> Any:
        from ..scenarios.items import TableSettingConfig

        return TableSettingConfig(
            sets=self.sets,
            seed=seed,
            sampler=self.sampler,
            clutter=self.clutter,
            table=self.table,
            counter=self.counter,
            cup_type=self.cup,
            stop_on_failure=self.stop_on_failure,
        )

    def run(self, world: World, seed: int) -> Outcome:
        """Set the table in ``world`` (which changes) with every choice seeded ``seed``."""
        from .. import rounding
        from ..scenarios.table_setting import TableSetting

        report = TableSetting(world, self._config(seed)).run()
        solutions = []
        for record in report.placements:
            entry = record.to_json()
            solutions.append(
                {
                    "object": entry["object"],
                    "type": entry["type"],
                    "position": entry["position"],
                    "orientation": entry["orientation"],
                    "yaw": entry["yaw"],
                    "support": entry["support"],
                    "base": entry["base"],
                    "arm": entry["arm"],
                    "designator": entry["designator"],
                    "stable": entry["stable"],
                    "displacement_m": rounding.metres(record.displacement_m),
                }
            )
        diagnostics = {
            "expected": report.expected,
            "placed": len(report.placements),
            "candidates": sum(p.candidates for p in report.placements),
            "failures": [f.to_json() for f in report.failures],
            "arrangements": [
                {
                    "objects": list(s.objects),
                    "arranged": s.arranged,
                    "attempts": s.attempts,
                    "candidates": s.candidates,
                    "backtracks": s.backtracks,
                }
                for s in report.arrangements
            ],
        }
        error = None
        if not report.success:
            unstable = [p.object for p in report.placements if not p.stable]
            parts = [f"{len(report.placements)} of {report.expected} objects laid"]
            if report.failures:
                first = report.failures[0]
                parts.append(
                    f"{len(report.failures)} failure(s), first {first.object}: {first.message}"
                )
            if unstable:
                parts.append(f"unstable: {', '.join(unstable)}")
            error = "the table setting failed: " + "; ".join(parts)
        return Outcome(solutions, error, diagnostics)


Task: TypeAlias = DesignatorTask | ArrangementTask | TableSettingTask
"""A batch job's task."""
