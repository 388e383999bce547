"""Reusable scratch memory for costmap evaluation.

Allocating and freeing large numpy temporaries on every build makes glibc return the pages to
the operating system and fault them in again on the next build (1.8-3x slower builds, see
``performance-notes.md``). A :class:`Workspace` keeps a few flat float32 buffers alive and hands
out views of them. Share one workspace between costmaps that are built one after the other
(e.g. by one designator resolver); it is not thread-safe.
"""

from __future__ import annotations

import numpy as np


class Workspace:
    """Scratch buffers, one per slot and dtype, grown on demand and reused across builds."""

    def __init__(self) -> None:
        self._buffers: dict[tuple[int, str], np.ndarray] = {}

    def scratch(
        self, shape: tuple[int, ...], slot: int = 0, dtype: type[np.generic] = np.float32
    ) -> np.ndarray:
        """Return a C-contiguous array of ``shape`` and ``dtype`` with undefined content.

        Two calls with the same ``slot`` and dtype return views of the same memory: a caller
        must not hold a slot's array across another call with that slot. The built-in cost
        functions use slots 0 and 1 within one ``multiply_into`` call and hold nothing after
        it returns.
        """
        n = 1
        for s in shape:
            n *= int(s)
        key = (slot, np.dtype(dtype).str)
        buf = self._buffers.get(key)
        if buf is None or buf.size < n:
            buf = np.empty(max(n, 1024), dtype=dtype)
            self._buffers[key] = buf
        return buf[:n].reshape(shape)

    @property
    def nbytes(self) -> int:
        """Bytes held by all buffers."""
        return sum(b.nbytes for b in self._buffers.values())
