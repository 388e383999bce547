"""Lowering a search limit of the scenario's own reasoner for one step, restored afterwards."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any


@contextlib.contextmanager
def lowered(owner: Any, attribute: str, value: int) -> Iterator[None]:
    """Set ``owner.attribute`` to at most ``value`` for the block; restore it, also on errors.

    For limits of a reasoner (``resolver.max_consecutive_rejections``) or of its robot plug-in
    (``max_base_candidates``, ``max_unreachable_in_a_row``) that only the scenario uses: the
    owner must not be shared with other threads meanwhile.
    """
    before = getattr(owner, attribute)
    setattr(owner, attribute, min(before, value))
    try:
        yield
    finally:
        setattr(owner, attribute, before)
