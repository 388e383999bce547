"""Validator verdicts and how several of them combine (cram-reference section 9.5)."""

from __future__ import annotations

import enum
from dataclasses import dataclass


class Verdict(enum.Enum):
    """What a validator says about one candidate solution.

    ``ACCEPT`` and ``UNKNOWN`` (the validator does not apply) keep a candidate; ``REJECT`` drops
    it at once; ``MAYBE_REJECT`` drops it unless a validator has accepted it (before or after).
    A validator that returns anything that is not a :class:`Verdict` (``None``, ``False``) is
    treated as ``REJECT``, as in CRAM.
    """

    ACCEPT = "accept"
    REJECT = "reject"
    UNKNOWN = "unknown"
    MAYBE_REJECT = "maybe-reject"


@dataclass(frozen=True)
class Rejected:
    """A validator's ``REJECT`` with the reason, which the diagnostics count.

    Attributes:
        reason: Why the candidate is rejected (``"rests on sink_area_sink, not a surface"``).
    """

    reason: str


def as_verdict(value: object) -> Verdict:
    """Coerce a validator result: a :class:`Verdict` as is, ``True`` as accept, else reject.

    A :class:`Rejected` is a reject with its reason.
    """
    if isinstance(value, Verdict):
        return value
    if value is True:
        return Verdict.ACCEPT
    return Verdict.REJECT


def combine(state: Verdict, verdict: Verdict) -> Verdict:
    """Fold one more verdict into the running state (which starts ``UNKNOWN``).

    ``REJECT`` is final and is handled by the caller (it stops the validator run); the other
    cases follow cram-reference 9.5: accept wins over maybe-reject in either order.
    """
    if verdict is Verdict.ACCEPT:
        return Verdict.ACCEPT
    if verdict is Verdict.MAYBE_REJECT:
        return Verdict.ACCEPT if state is Verdict.ACCEPT else Verdict.MAYBE_REJECT
    if verdict is Verdict.UNKNOWN:
        return state
    return Verdict.REJECT


def is_valid(final_state: Verdict) -> bool:
    """Whether the final combined state keeps the candidate (accept or unknown)."""
    return final_state in (Verdict.ACCEPT, Verdict.UNKNOWN)
