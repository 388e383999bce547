"""The generate-then-validate resolution loop (cram-reference sections 9.5 and 10).

A :class:`Resolver` holds, per designator kind, *generators* (callables yielding candidate
solutions) and *validators* (callables judging one candidate), each with a name and a priority
(lower runs first). Referencing a designator opens a :class:`SolutionStream`: the generators'
outputs concatenated lazily in priority order, filtered by the validators in priority order.
At most ``max_consecutive_rejections`` candidates in a row may be rejected; one more ends the
stream, as does the end of every generator, or ``max_seconds`` of work when set.
"""

from __future__ import annotations

import threading
import time
from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import (
    DesignatorError,
    DesignatorResolutionError,
    InvalidInputError,
    NoCandidatesError,
    SpatialDesignatorError,
    UnknownNameError,
)
from ..logic import RuleBase
from .description import DescriptionLike
from .designator import _STREAM_END, DESIGNATOR_CLASSES, Designator
from .verdicts import Verdict, as_verdict, combine, is_valid

Generator = Callable[[Designator], Iterable[Any]]
Validator = Callable[[Designator, Any], Any]

#: CRAM 2012's limit of consecutive rejections (the thesis value; later CRAM used 30).
DEFAULT_MAX_CONSECUTIVE_REJECTIONS = 200


@dataclass
class _Entry:
    name: str
    function: Callable[..., Any]
    priority: float
    kinds: frozenset[str]
    enabled: bool = True


@dataclass
class ResolutionStats:
    """Diagnostics of one candidate stream.

    Attributes:
        candidates: Candidates produced by the generators so far.
        accepted: Candidates that passed every validator.
        rejections: Per validator name, the candidates it rejected.
        by_generator: Per generator name, the candidates it produced.
        seconds: Wall time spent generating and validating, s.
        reason: Why the stream ended, or None while it may go on.
        notes: Why generators produced nothing (e.g. a costmap whose product vanished).
    """

    candidates: int = 0
    accepted: int = 0
    rejections: Counter[str] = field(default_factory=Counter)
    by_generator: Counter[str] = field(default_factory=Counter)
    seconds: float = 0.0
    reason: str | None = None
    notes: list[str] = field(default_factory=list)


class SolutionStream:
    """The lazily filtered candidates of one designator chain (thread-safe)."""

    def __init__(
        self,
        designator: Designator,
        generators: list[_Entry],
        validators: list[_Entry],
        max_consecutive_rejections: int,
        max_seconds: float | None,
    ) -> None:
        self._designator = designator
        self._generators = generators
        self._validators = validators
        self._limit = max_consecutive_rejections
        self._max_seconds = max_seconds
        self._candidates: Iterator[tuple[str, Any]] = self._generate()
        self._lock = threading.Lock()
        self.stats = ResolutionStats()

    def _generate(self) -> Iterator[tuple[str, Any]]:
        for entry in self._generators:
            try:
                produced = entry.function(self._designator)
                for candidate in produced if produced is not None else ():
                    yield entry.name, candidate
            except NoCandidatesError as e:
                self.stats.notes.append(str(e))
            except SpatialDesignatorError:
                raise
            except Exception as e:
                raise DesignatorError(
                    f"generator '{entry.name}' failed on {self._designator.description_text()}: "
                    f"{type(e).__name__}: {e}"
                ) from e

    def _judge(self, candidate: Any) -> tuple[bool, str | None, str | None]:
        """Run the validators; return (valid, rejecting validator, reason to stop searching).

        A validator that raises :class:`NoCandidatesError` rejects the candidate and ends the
        stream (it knows no later candidate can pass, e.g. after many expensive failures).
        """
        state = Verdict.UNKNOWN
        maybe_by: str | None = None
        for entry in self._validators:
            try:
                verdict = as_verdict(entry.function(self._designator, candidate))
            except NoCandidatesError as e:
                return False, entry.name, str(e)
            except SpatialDesignatorError:
                raise
            except Exception as e:
                raise DesignatorError(
                    f"validator '{entry.name}' failed on {self._designator.description_text()}: "
                    f"{type(e).__name__}: {e}"
                ) from e
            if verdict is Verdict.REJECT:
                return False, entry.name, None
            if verdict is Verdict.MAYBE_REJECT and state is not Verdict.ACCEPT:
                maybe_by = entry.name
            state = combine(state, verdict)
        return is_valid(state), maybe_by, None

    def next_solution_or_none(self) -> Any:
        """The next valid candidate, or the end sentinel when the stream has ended."""
        with self._lock:
            if self.stats.reason is not None:
                return _STREAM_END
            start = time.perf_counter()
            try:
                return self._advance(start)
            finally:
                self.stats.seconds += time.perf_counter() - start

    def _advance(self, start: float) -> Any:
        stats = self.stats
        consecutive = 0
        while True:
            if self._max_seconds is not None and (
                stats.seconds + time.perf_counter() - start > self._max_seconds
            ):
                stats.reason = f"time limit of {self._max_seconds:g} s reached"
                return _STREAM_END
            item = next(self._candidates, None)
            if item is None:
                stats.reason = "the generators have no more candidates"
                return _STREAM_END
            generator_name, candidate = item
            stats.candidates += 1
            stats.by_generator[generator_name] += 1
            valid, rejected_by, stop = self._judge(candidate)
            if valid:
                stats.accepted += 1
                return candidate
            stats.rejections[rejected_by or "?"] += 1
            if stop is not None:
                stats.reason = f"validator '{rejected_by}' ended the search: {stop}"
                return _STREAM_END
            consecutive += 1
            if consecutive > self._limit:
                stats.reason = (
                    f"{consecutive} consecutive candidates rejected "
                    f"(limit {self._limit} consecutive rejections)"
                )
                return _STREAM_END

    def next_solution(self) -> Any:
        """The next valid candidate.

        Raises:
            DesignatorResolutionError: the stream has ended; carries the diagnostics.
        """
        solution = self.next_solution_or_none()
        if solution is _STREAM_END:
            raise self.error()
        return solution

    def error(self) -> DesignatorResolutionError:
        """The resolution error describing how this stream ended."""
        s = self.stats
        if not self._generators:
            reason = f"no generator is registered for {self._designator.kind} designators"
        elif s.candidates == 0:
            reason = "no generator produced a candidate"
        else:
            reason = s.reason or "stream ended"
        return DesignatorResolutionError(
            self._designator.description_text(),
            s.candidates,
            dict(s.rejections),
            reason,
            notes=s.notes,
        )


def _seeded(seed: Any) -> np.random.Generator:
    """A generator from a seed numpy accepts (None, an integer >= 0, ...); never a bool."""
    message = f"the seed must be None, an integer >= 0 or a numpy Generator, got {seed!r}"
    if isinstance(seed, bool):
        raise InvalidInputError(message)
    try:
        return np.random.default_rng(seed)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(message) from e


class Resolver:
    """Generators and validators per designator kind, the rule base, and the known keys.

    Args:
        rule_base: The logic engine the rule-based generators query; a fresh one by default.
            The designator predicates (``desig-prop`` ...) and grounding rules are installed.
        max_consecutive_rejections: Rejections in a row tolerated before a stream ends
            (default 200, CRAM 2012).
        max_seconds: Optional bound on the work (s) spent finding one solution.
        rng: The random generator every sampler draws from, or a seed for one (default seed
            0: resolution is reproducible unless the caller asks otherwise).

    Attributes:
        costmaps: The costmap machinery (:class:`CostmapSupport`): the sampler policy, the
            validator threshold and the per-designator costmap cache.
    """

    def __init__(
        self,
        rule_base: RuleBase | None = None,
        *,
        max_consecutive_rejections: int = DEFAULT_MAX_CONSECUTIVE_REJECTIONS,
        max_seconds: float | None = None,
        rng: np.random.Generator | int | None = 0,
    ) -> None:
        from .costmap_rules import install_costmap_rules
        from .rules import install_designator_rules

        self.max_consecutive_rejections = max_consecutive_rejections
        self.max_seconds = max_seconds
        self.rule_base = rule_base if rule_base is not None else RuleBase()
        self._generators: dict[str, _Entry] = {}
        self._validators: dict[str, _Entry] = {}
        self._known_keys: dict[str, set[str]] = {kind: set() for kind in DESIGNATOR_CLASSES}
        self.rng = rng if isinstance(rng, np.random.Generator) else _seeded(rng)
        install_designator_rules(self)
        self.costmaps = install_costmap_rules(self)

    # --- settings ----------------------------------------------------------------------------

    @property
    def max_consecutive_rejections(self) -> int:
        """Rejections in a row tolerated before a stream ends."""
        return self._max_rejections

    @max_consecutive_rejections.setter
    def max_consecutive_rejections(self, value: int) -> None:
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise InvalidInputError(
                f"max_consecutive_rejections must be an integer >= 0, got {value!r}"
            )
        self._max_rejections = value

    @property
    def max_seconds(self) -> float | None:
        """Optional time bound (s) on finding one solution."""
        return self._max_seconds

    @max_seconds.setter
    def max_seconds(self, value: float | None) -> None:
        if value is not None and not (isinstance(value, (int, float)) and value > 0):
            raise InvalidInputError(f"max_seconds must be None or > 0, got {value!r}")
        self._max_seconds = None if value is None else float(value)

    # --- registries --------------------------------------------------------------------------

    def _register(
        self,
        table: dict[str, _Entry],
        name: str,
        function: Callable[..., Any],
        priority: float,
        kinds: Iterable[str],
    ) -> None:
        if not callable(function):
            raise InvalidInputError(f"'{name}' must be callable, got {function!r}")
        kinds = frozenset(kinds)
        unknown = kinds - DESIGNATOR_CLASSES.keys()
        if unknown:
            raise UnknownNameError("designator kind", sorted(unknown)[0], DESIGNATOR_CLASSES)
        table[name] = _Entry(name, function, float(priority), kinds)

    def register_generator(
        self,
        name: str,
        generator: Generator,
        priority: float = 10,
        kinds: Iterable[str] = ("location",),
    ) -> None:
        """Register (or replace) generator ``name``: ``generator(designator) -> iterable``."""
        self._register(self._generators, name, generator, priority, kinds)

    def register_validator(
        self,
        name: str,
        validator: Validator,
        priority: float = 10,
        kinds: Iterable[str] = ("location",),
    ) -> None:
        """Register (or replace) validator ``name``: ``validator(designator, candidate)``.

        It returns a :class:`Verdict`; ``True`` counts as accept, anything else as reject.
        """
        self._register(self._validators, name, validator, priority, kinds)

    def _entry(self, name: str) -> _Entry:
        entry = self._generators.get(name) or self._validators.get(name)
        if entry is None:
            raise UnknownNameError(
                "generator or validator", name, [*self._generators, *self._validators]
            )
        return entry

    def remove(self, name: str) -> None:
        """Delete generator or validator ``name``."""
        self._entry(name)
        self._generators.pop(name, None)
        self._validators.pop(name, None)

    def enable(self, name: str) -> None:
        """Enable generator or validator ``name``."""
        self._entry(name).enabled = True

    def disable(self, name: str) -> None:
        """Disable generator or validator ``name`` (kept registered)."""
        self._entry(name).enabled = False

    def generators(self, kind: str = "location") -> list[str]:
        """Names of the enabled generators for ``kind``, in running order."""
        return [e.name for e in self._active(self._generators, kind)]

    def validators(self, kind: str = "location") -> list[str]:
        """Names of the enabled validators for ``kind``, in running order."""
        return [e.name for e in self._active(self._validators, kind)]

    @staticmethod
    def _active(table: dict[str, _Entry], kind: str) -> list[_Entry]:
        entries = [e for e in table.values() if e.enabled and kind in e.kinds]
        return sorted(entries, key=lambda e: e.priority)  # stable: registration order on ties

    # --- keys --------------------------------------------------------------------------------

    def register_keys(self, kind: str, keys: Iterable[str]) -> None:
        """Declare property keys that designators of ``kind`` may use."""
        if kind not in self._known_keys:
            raise UnknownNameError("designator kind", kind, self._known_keys)
        self._known_keys[kind].update(keys)

    def known_keys(self, kind: str = "location") -> frozenset[str]:
        """The property keys designators of ``kind`` may use."""
        return frozenset(self._known_keys.get(kind, ()))

    def check_keys(self, designator: Designator) -> None:
        """Raise :class:`UnknownNameError` for a key no rule module declared."""
        known = self._known_keys.get(designator.kind, set())
        for key in designator.property_keys():
            if key not in known:
                raise UnknownNameError(f"{designator.kind} designator key", key, known)

    # --- designators -------------------------------------------------------------------------

    def location(self, description: DescriptionLike = ()) -> Designator:
        """A new location designator resolved by this resolver."""
        return DESIGNATOR_CLASSES["location"](description, resolver=self)

    def object(self, description: DescriptionLike = ()) -> Designator:
        """A new object designator resolved by this resolver."""
        return DESIGNATOR_CLASSES["object"](description, resolver=self)

    def action(self, description: DescriptionLike = ()) -> Designator:
        """A new action designator resolved by this resolver."""
        return DESIGNATOR_CLASSES["action"](description, resolver=self)

    def stream(self, designator: Designator) -> SolutionStream:
        """Open the candidate stream of ``designator`` (generators snapshotted now)."""
        self.check_keys(designator)
        return SolutionStream(
            designator,
            self._active(self._generators, designator.kind),
            self._active(self._validators, designator.kind),
            self._max_rejections,
            self._max_seconds,
        )

    def resolve(self, description: DescriptionLike, kind: str = "location") -> Any:
        """Build a designator of ``kind`` and return its first solution."""
        cls = DESIGNATOR_CLASSES.get(kind)
        if cls is None:
            raise UnknownNameError("designator kind", kind, DESIGNATOR_CLASSES)
        return cls(description, resolver=self).reference()
