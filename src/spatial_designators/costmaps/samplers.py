"""Samplers: streams of costmap cells, random (weighted) or by priority (highest first).

A sampler yields ``(row, col)`` indices in the costmap's **full** grid. Tables a sampler
derives from the matrix are cached on the costmap (:meth:`LocationCostmap.derived`), so
they are built once per costmap whatever the number of streams or draws.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidInputError
from ..typing import Sampler as Sampler
from .costmap import LocationCostmap
from .workspace import Workspace


class _RowTable:
    """Two-level inverse-CDF table: row sums, then the drawn rows' cumulative sums.

    Building it costs one pass over the window (the row sums); a batch of draws costs
    one binary search per draw plus a cumulative sum over each drawn row.
    """

    def __init__(self, costmap: LocationCostmap) -> None:
        m = costmap.window_matrix
        self.matrix = m
        self.offset = costmap.window_offset
        self.row_sums = m.sum(axis=1).astype(np.float64)  # float32 pairwise sums: accurate
        self.row_cdf = np.cumsum(self.row_sums)
        self.last_row = int(np.flatnonzero(self.row_sums > 0.0)[-1])

    def draw(self, u: np.ndarray) -> list[tuple[int, int]]:
        """Map uniforms ``u`` in [0, 1) to full-grid cells; zero cells are never returned.

        Both levels search with ``side="right"`` (the first cumulative sum ``> t``), which
        never lands on a zero cell; round-off beyond the last cell is clamped to the last
        non-zero row / column.
        """
        t = u * self.row_cdf[-1]
        rows = np.minimum(np.searchsorted(self.row_cdf, t, side="right"), self.last_row)
        below = np.where(rows > 0, self.row_cdf[rows - 1], 0.0)
        frac = np.clip((t - below) / self.row_sums[rows], 0.0, 1.0)
        sub = self.matrix[rows]  # (n, cols)
        cdf = np.cumsum(sub, axis=1, dtype=np.float64)
        cols = np.count_nonzero(cdf <= (frac * cdf[:, -1])[:, None], axis=1)
        last = sub.shape[1] - 1 - np.argmax(sub[:, ::-1] != 0.0, axis=1)
        cols = np.minimum(cols, last)
        r0, c0 = self.offset
        return list(zip((rows + r0).tolist(), (cols + c0).tolist(), strict=True))


@dataclass(frozen=True)
class RandomSampler:
    """Independent draws weighted by value, with replacement; the stream never ends.

    Uniforms are drawn from the generator in batches of 1, 2, 4, ... up to ``batch_size``, so
    the first cell is cheap and long streams are vectorised.

    Attributes:
        batch_size: The largest batch (>= 1).
    """

    batch_size: int = 64

    def __post_init__(self) -> None:
        if int(self.batch_size) != self.batch_size or self.batch_size < 1:
            raise InvalidInputError(f"batch_size must be an integer >= 1, got {self.batch_size!r}")

    def cells(
        self, costmap: LocationCostmap, rng: np.random.Generator
    ) -> Iterator[tuple[int, int]]:
        """Yield weighted random cells forever."""
        table = costmap.derived("random-sampler", _RowTable)
        n = 1
        while True:
            yield from table.draw(rng.random(n))
            n = min(2 * n, self.batch_size)


_ZERO_KEY = np.uint64(0xFFFFFFFF) << np.uint64(32)


class _PriorityOrder:
    """The cells in descending value, ties in row-major order, built lazily.

    1. The first cell is an ``argmax`` (first maximum = row-major tie-break).
    2. Then the cells get unique 64-bit keys, ``(~float32 bits) << 32 | index``, whose
       ascending order is exactly (descending value, ascending index), zero cells last; the
       smallest ``min(chunk, non-zero count)`` keys are selected with ``np.partition`` (in
       scratch memory) and sorted.
    3. When those run out, the keys are rebuilt and the non-zero ones beyond the block are
       sorted.

    Zero cells are never sorted. Because the keys are unique, ``partition`` cannot degenerate
    on ties (it does on raw values: 5-14 ms at 1 cm on half-zero maps); on mostly-zero windows
    the zero cells are dropped (``flatnonzero``) before keying.
    """

    def __init__(self, costmap: LocationCostmap, chunk: int) -> None:
        if costmap.window.size >= 2**32:
            raise InvalidInputError("priority sampling supports windows of fewer than 2**32 cells")
        self.values = costmap.window_matrix.ravel()
        self.cols = costmap.window.cols
        self.offset = costmap.window_offset
        self.chunk = chunk
        self.order = np.array([int(np.argmax(self.values))], dtype=np.intp)
        self.work = costmap.workspace
        self._last_key = _ZERO_KEY
        self.stage = 1

    def _keys(self, work: Workspace | None = None) -> tuple[np.ndarray, int]:
        """Return the sort keys of the window's cells and the number of non-zero cells.

        The keys cover all cells, or only the non-zero ones when those are fewer than a
        quarter. With ``work`` the keys live in its scratch memory (valid until its next use).
        """
        v = self.values
        mask = v != 0.0
        nnz = int(np.count_nonzero(mask))
        if nnz * 4 < v.size:
            idx = np.flatnonzero(mask).astype(np.uint32)
            bits = v[idx].view(np.uint32)
        else:
            idx = np.arange(v.size, dtype=np.uint32)
            bits = v.view(np.uint32)
        # A uint64 from two uint32 halves: low = index, high = ~|bits|. Positive float32 bit
        # patterns grow with the value, so ascending keys = (descending value, ascending index).
        hi, lo = (1, 0) if sys.byteorder == "little" else (0, 1)
        shape = (idx.size, 2)
        halves = np.empty(shape, np.uint32) if work is None else work.scratch(shape, 0, np.uint32)
        halves[:, lo] = idx
        np.bitwise_and(bits, np.uint32(0x7FFFFFFF), out=halves[:, hi])
        np.invert(halves[:, hi], out=halves[:, hi])
        return halves.view(np.uint64).ravel(), nnz

    def extend(self) -> bool:
        """Add the next block to :attr:`order`; False once every non-zero cell is in it."""
        if self.stage == 1:
            keys, nnz = self._keys(self.work)  # transient: scratch memory
            k = min(self.chunk, nnz)
            if k < keys.size:
                keys.partition(k - 1)
            head = np.sort(keys[:k])
            self._last_key = head[-1]
            self._append(head[1:])  # head[0] is the argmax cell
            self.stage = 2
            return True
        if self.stage == 2:
            self.stage = 3
            keys, _ = self._keys()
            rest = keys[(keys > self._last_key) & (keys < _ZERO_KEY)]
            if rest.size == 0:
                return False
            self._append(np.sort(rest))
            return True
        return False

    def _append(self, keys: np.ndarray) -> None:
        keys = keys[keys < _ZERO_KEY]
        idx = (keys & np.uint64(0xFFFFFFFF)).astype(np.intp)
        self.order = np.concatenate([self.order, idx])

    def cell(self, i: int) -> tuple[int, int]:
        r, c = divmod(int(self.order[i]), self.cols)
        return (self.offset[0] + r, self.offset[1] + c)


@dataclass(frozen=True)
class PrioritySampler:
    """Every non-zero cell once, in descending value (ties in row-major order); then ends.

    Deterministic: the generator is not used. The order is cached on the costmap and built
    lazily (the first cell costs one ``argmax``).

    Attributes:
        chunk: How many cells the first sorted block holds after the first cell.
    """

    chunk: int = 256

    def __post_init__(self) -> None:
        if int(self.chunk) != self.chunk or self.chunk < 1:
            raise InvalidInputError(f"chunk must be an integer >= 1, got {self.chunk!r}")

    def cells(
        self, costmap: LocationCostmap, rng: np.random.Generator
    ) -> Iterator[tuple[int, int]]:
        """Yield the non-zero cells in priority order, each exactly once."""
        order = costmap.derived(
            f"priority-sampler/{self.chunk}", lambda cm: _PriorityOrder(cm, self.chunk)
        )
        i = 0
        while True:
            while i >= order.order.size:
                if not order.extend():
                    return
            yield order.cell(i)
            i += 1
