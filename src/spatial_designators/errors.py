"""The exceptions of spatial_designators.

Every error the library raises on purpose derives from :class:`SpatialDesignatorError`, so a
planner can catch one type. Subclasses are named after the condition, carry the offending values
as attributes, and list the valid alternatives in their message where there are any.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping


class SpatialDesignatorError(Exception):
    """Base class of every error raised by spatial_designators."""


def closest_names(name: str, known: Iterable[str], n: int = 1) -> list[str]:
    """Return up to ``n`` names of ``known`` that are spelled most like ``name``."""
    return difflib.get_close_matches(str(name), [str(k) for k in known], n=n, cutoff=0.5)


def _known_phrase(name: str, known: Iterable[str]) -> str:
    known = sorted(str(k) for k in known)
    suggestion = closest_names(name, known)
    hint = f"; did you mean '{suggestion[0]}'?" if suggestion else ""
    listed = ", ".join(known[:40]) + (", ..." if len(known) > 40 else "")
    if not listed:
        return hint
    return f"{hint} known: {listed}" if hint else f"; known: {listed}"


# --- input and syntax ------------------------------------------------------------------------


class InvalidInputError(SpatialDesignatorError, ValueError):
    """A value handed to the library is malformed (wrong type, NaN, out of range, ...)."""


class FieldError(InvalidInputError):
    """A value of a structured document (scene file, knowledge base) is wrong.

    The message is ``"<field>: <what is wrong>"``.

    Attributes:
        field: The path of the offending field, e.g. ``"objects[2].type"``.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        super().__init__(f"{field}: {message}")


class UnknownNameError(InvalidInputError, KeyError):
    """A name (key, relation, type, object, surface, ...) is not known.

    Attributes:
        kind: What sort of name it is, e.g. ``"relation"`` or ``"object type"``.
        name: The unknown name as given.
        known: The names that would have been accepted.
    """

    def __init__(self, kind: str, name: object, known: Iterable[str] = ()) -> None:
        self.kind = kind
        self.name = name
        self.known = tuple(sorted(str(k) for k in known))
        super().__init__(f"unknown {kind} '{name}'{_known_phrase(str(name), self.known)}")

    def __str__(self) -> str:  # KeyError would quote the message otherwise
        return str(self.args[0])


class SExpressionSyntaxError(InvalidInputError):
    """S-expression text that cannot be read.

    Attributes:
        line: 1-based line of the offending character.
        column: 1-based column of the offending character.
        expected: What the reader expected there.
        text: The text that was being read.
    """

    def __init__(self, message: str, *, line: int, column: int, expected: str, text: str) -> None:
        self.line = line
        self.column = column
        self.expected = expected
        self.text = text
        super().__init__(f"line {line}, column {column}: {message} (expected {expected})")


# --- logic engine ----------------------------------------------------------------------------


class LogicError(SpatialDesignatorError):
    """An error raised while solving a query in the rule base."""


class UnknownPredicateError(LogicError, UnknownNameError):
    """A goal calls a predicate that has neither clauses nor a built-in handler."""

    def __init__(self, name: str, arity: int, known: Iterable[str] = ()) -> None:
        self.arity = arity
        UnknownNameError.__init__(self, "predicate", f"{name}/{arity}", known)


class HostCallError(LogicError):
    """A Python callable registered on a rule base raised while the engine called it.

    Attributes:
        function: The name of the callable or host predicate, or None.
        arguments: The arguments it was called with.
    """

    def __init__(
        self, message: str, *, function: str | None = None, arguments: tuple[object, ...] = ()
    ) -> None:
        super().__init__(message)
        self.function = function
        self.arguments = arguments


# --- designators and resolution --------------------------------------------------------------


class DesignatorError(SpatialDesignatorError):
    """A designator cannot be built, referenced or extended."""


class DesignatorResolutionError(DesignatorError):
    """No candidate solution of a designator passed the validators.

    Attributes:
        description: The designator's description as text.
        candidates: How many candidates the generators produced.
        rejections: For each validator name, how many candidates it rejected.
        reason: A short human explanation of why the stream ended.
        notes: Why generators produced nothing.
        rejection_reasons: For the validators that say why, how many candidates each reason
            rejected (``"support: rests on sink_area_sink, not a surface"`` -> 12).
    """

    def __init__(
        self,
        description: str,
        candidates: int,
        rejections: Mapping[str, int],
        reason: str,
        notes: Iterable[str] = (),
        rejection_reasons: Mapping[str, int] | None = None,
    ) -> None:
        self.description = description
        self.notes = tuple(notes)
        self.candidates = candidates
        self.rejections = dict(rejections)
        self.reason = reason
        self.rejection_reasons = dict(rejection_reasons or {})
        per_validator = ", ".join(f"{k}: {v}" for k, v in sorted(self.rejections.items()))
        if self.rejection_reasons:
            top = sorted(self.rejection_reasons.items(), key=lambda kv: -kv[1])[:3]
            per_validator += " (" + "; ".join(f"{k}: {v}" for k, v in top) + ")"
        super().__init__(
            f"unable to resolve designator {description}: {reason}; "
            f"{candidates} candidate(s) generated; rejections by validator: "
            f"{per_validator or 'none'}" + "".join(f"; {n}" for n in self.notes)
        )


class NoCandidatesError(DesignatorError):
    """Raised by a generator that has no candidates for a known reason (e.g. a vanished costmap).

    The resolution loop records the message as a note, goes on with the next generator, and
    reports the note if the designator cannot be resolved.
    """


# --- costmaps --------------------------------------------------------------------------------


class CostmapError(SpatialDesignatorError):
    """A costmap cannot be built or sampled."""


class NoCostFunctionsError(CostmapError):
    """A costmap was asked for its matrix before any cost function was registered."""


class InvalidDistributionError(CostmapError):
    """The product of a costmap's functions is zero everywhere (or not finite).

    Attributes:
        function_names: The names of the functions whose product vanished.
    """

    def __init__(self, message: str, function_names: Iterable[str] = ()) -> None:
        self.function_names = tuple(str(n) for n in function_names)
        super().__init__(message)


# --- world, scenes, robot --------------------------------------------------------------------


class WorldError(SpatialDesignatorError):
    """A projection-world operation failed (closed world, duplicate name, ...)."""


class ModelLoadError(WorldError):
    """A URDF or mesh file does not exist, does not parse, or names an unresolvable package."""


class SceneFileError(FieldError):
    """A scene file is malformed; ``field`` is the JSON path, e.g. ``"objects[2].type"``."""


class KinematicsError(SpatialDesignatorError):
    """A robot model cannot be loaded or a kinematic query is malformed."""
