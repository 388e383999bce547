"""Candidate streams: the generators' outputs filtered by the validators (cram-reference 10).

A :class:`SolutionStream` is opened by :meth:`~.resolver.Resolver.stream` for one designator
chain: the generators' outputs concatenated lazily in priority order, filtered by the
validators in priority order. At most ``max_consecutive_rejections`` candidates in a row may be
rejected; one more ends the stream, as does the end of every generator, or ``max_seconds`` of
work when set. :class:`ResolutionStats` holds its diagnostics.
"""

from __future__ import annotations

import threading
import time
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from ..errors import (
    DesignatorError,
    DesignatorResolutionError,
    NoCandidatesError,
    SpatialDesignatorError,
)
from .designator import _STREAM_END, Designator
from .verdicts import Rejected, Verdict, as_verdict, combine, is_valid


@dataclass
class Entry:
    """A registered generator or validator: name, callable, priority, designator kinds."""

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
        reasons: Per ``"validator: reason"``, the candidates rejected with a
            :class:`~.verdicts.Rejected` reason.
    """

    candidates: int = 0
    accepted: int = 0
    rejections: Counter[str] = field(default_factory=Counter)
    by_generator: Counter[str] = field(default_factory=Counter)
    seconds: float = 0.0
    reason: str | None = None
    notes: list[str] = field(default_factory=list)
    reasons: Counter[str] = field(default_factory=Counter)


class SolutionStream:
    """The lazily filtered candidates of one designator chain (thread-safe)."""

    def __init__(
        self,
        designator: Designator,
        generators: list[Entry],
        validators: list[Entry],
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
                result = entry.function(self._designator, candidate)
                verdict = as_verdict(result)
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
                if isinstance(result, Rejected):
                    self.stats.reasons[f"{entry.name}: {result.reason}"] += 1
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

    def judge(self, candidate: Any) -> bool:
        """Judge ``candidate`` with this stream's validators now; the stream does not advance.

        For a solution accepted earlier, in a world that changed since (an arrangement adds
        the objects it places): whether it is still valid. It counts in :attr:`stats` as one
        more candidate (accepted, or rejected by its validator), like a generated one.
        """
        with self._lock:
            start = time.perf_counter()
            try:
                valid, rejected_by, _ = self._judge(candidate)
            finally:
                self.stats.seconds += time.perf_counter() - start
            self.stats.candidates += 1
            if valid:
                self.stats.accepted += 1
            else:
                self.stats.rejections[rejected_by or "?"] += 1
            return valid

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
            rejection_reasons=s.reasons,
        )
