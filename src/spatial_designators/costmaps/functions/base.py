"""The cost-function contract and the bounds arithmetic shared by all cost functions.

A cost function is a small named object: ``name`` (costmaps keep one function per name),
``score`` (evaluation order: highest first; the result is a product, so scores only affect
speed) and three verbs:

* :meth:`CostFunction.values` -- pointwise values at world points (broadcasting arrays);
* :meth:`CostFunction.multiply_into` -- multiply the function into a float32 matrix laid out
  on a :class:`~spatial_designators.costmaps.grid.Grid` (the fast path; the default implementation
  evaluates :meth:`values` on the grid's open coordinate mesh);
* :meth:`CostFunction.bounds` -- the world rectangle outside of which the function is zero
  (None: unbounded). A costmap evaluates only the intersection of its functions' bounds.

:meth:`CostFunction.evaluate` is the template built on them.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from ...errors import InvalidInputError
from ...typing import Bounds
from ..grid import Grid
from ..workspace import Workspace

MATRIX_DTYPE = np.float32
"""The dtype of every costmap matrix and of :meth:`CostFunction.evaluate` results."""


class CostFunction(ABC):
    """Base class of cost functions: ``name``, ``score``, values, bounds.

    Subclasses are frozen dataclasses that declare ``name`` and ``score`` as keyword-only
    fields and call :meth:`_check_name_and_score` in ``__post_init__``.

    Attributes:
        name: Identifies the function; a costmap keeps only one function of each name.
        score: Evaluation priority, highest first.
    """

    name: str
    score: float
    _cheap: ClassVar[bool] = False
    _nonnegative: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        # a subclass computing its own values is not known to stay >= 0 unless it says so
        overrides = any(n in cls.__dict__ for n in ("values", "multiply_into", "assign_into"))
        if overrides and "_nonnegative" not in cls.__dict__:
            cls._nonnegative = False

    @property
    def nonnegative(self) -> bool:
        """Whether the function's values are >= 0 by construction (checked when it is built).

        A product of such functions needs no search for negative values when normalised
        (one pass over the window fewer); user functions (:class:`FunctionCost`) say False.
        """
        return self._nonnegative

    @property
    def cheap(self) -> bool:
        """Whether :meth:`multiply_into` costs about two passes over the matrix or less.

        Before an expensive function the costmap checks whether the product is sparse enough
        to evaluate only its non-zero cells (with :meth:`values`).
        """
        return self._cheap

    def _check_name_and_score(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidInputError(
                f"a cost function name must be a non-empty str, got {self.name!r}"
            )
        try:
            score = float(self.score)
        except (TypeError, ValueError) as e:
            raise InvalidInputError(f"score must be a number, got {self.score!r}") from e
        if not math.isfinite(score):
            raise InvalidInputError(f"score must be finite, got {self.score!r}")
        object.__setattr__(self, "score", score)

    def bounds(self) -> Bounds | None:
        """Return ``(xmin, ymin, xmax, ymax)`` (m) outside of which the function is 0, or None."""
        return None

    @abstractmethod
    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Return the function's values at the points ``(x_m, y_m)``.

        Args:
            x_m: x coordinates, metres, float64; any shape broadcastable with ``y_m`` (the grid
                path passes shape ``(1, cols)``, the sparse path shape ``(n,)``).
            y_m: y coordinates, metres, float64 (grid path: shape ``(rows, 1)``).

        Returns:
            Non-negative values, an array broadcastable to the broadcast shape of the inputs.
        """

    def multiply_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Multiply the function, evaluated at ``grid``'s cell centres, into ``out`` in place.

        Args:
            grid: The cells ``out`` stands for.
            out: Float32 array of shape ``grid.shape``, modified in place.
            work: Scratch buffers the implementation may use during the call.
        """
        v = self.values(grid.xs[None, :], grid.ys[:, None])
        np.multiply(out, v, out=out, casting="unsafe")

    def assign_into(self, grid: Grid, out: np.ndarray, work: Workspace) -> None:
        """Write the function's values on ``grid`` into ``out`` (shape ``grid.shape``).

        The default fills ``out`` with 1 and calls :meth:`multiply_into` (the grid path).
        """
        out.fill(1.0)
        self.multiply_into(grid, out, work)

    def evaluate(self, grid: Grid) -> NDArray[np.float32]:
        """Return the function's values at the cell centres of ``grid``, float32, ``grid.shape``."""
        out = np.empty(grid.shape, dtype=MATRIX_DTYPE)
        self.assign_into(grid, out, Workspace())
        return out


def intersect_bounds(a: Bounds | None, b: Bounds | None) -> Bounds | None:
    """Return the intersection of two bounds (None = unbounded); it may be empty."""
    if a is None:
        return b
    if b is None:
        return a
    return (max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3]))


def bounds_empty(b: Bounds | None) -> bool:
    """Whether ``b`` is an empty rectangle (None, unbounded, is not empty)."""
    return b is not None and (b[0] > b[2] or b[1] > b[3])


def check_bounds(b: Bounds, what: str) -> Bounds:
    """Validate a bounds tuple (no NaN, ``min <= max``) and return it as floats."""
    try:
        out = tuple(float(v) for v in b)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(
            f"{what} must be 4 numbers (xmin, ymin, xmax, ymax), got {b!r}"
        ) from e
    if len(out) != 4 or any(math.isnan(v) for v in out) or out[0] > out[2] or out[1] > out[3]:
        raise InvalidInputError(
            f"{what} must be (xmin, ymin, xmax, ymax) with min <= max, got {b!r}"
        )
    xmin, ymin, xmax, ymax = out
    return (xmin, ymin, xmax, ymax)
