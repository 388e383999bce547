"""The location costmap: cost functions, height and orientation generators, lazy product."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, TypeVar, cast

import numpy as np

from ..errors import InvalidInputError
from ..pose import Pose, Quaternion
from ..typing import HeightGenerator, OrientationGenerator
from .functions.base import MATRIX_DTYPE, CostFunction
from .generators import choose_height, fold_orientations, union_heights
from .grid import Grid
from .product import compute_product, evaluation_order
from .workspace import Workspace

if TYPE_CHECKING:
    from .samplers import Sampler

T = TypeVar("T")


class LocationCostmap:
    """A probability distribution over a grid: the normalised product of cost functions.

    The matrix is computed lazily on first use and cached (see :mod:`.product`): functions are
    deduplicated by name (the first registered of a name is kept), sorted by score (highest
    first), evaluated only on the intersection of their bounds (:attr:`window`), and the
    product is normalised to sum 1. **Registering a function after the matrix was computed
    does not change it** (as the original tests require); it is kept, listed by
    :attr:`function_names` and carried into :func:`merge`, which computes afresh.

    Args:
        grid: The full grid (metadata: origin, resolution, shape).
        name: Optional label (diagnostics, rendering).
        workspace: Scratch buffers to share with other costmaps built one after another
            (avoids re-faulting large temporaries); a private one by default.
    """

    def __init__(
        self, grid: Grid, *, name: str | None = None, workspace: Workspace | None = None
    ) -> None:
        if not isinstance(grid, Grid):
            raise InvalidInputError(f"grid must be a Grid, got {type(grid).__name__}")
        self._grid = grid
        self.name = name
        self._workspace = workspace
        self._functions: list[CostFunction] = []
        self._heights: list[HeightGenerator] = []
        self._orientations: list[OrientationGenerator] = []  # newest first (evaluation order)
        self._window: Grid | None = None
        self._window_matrix: np.ndarray | None = None
        self._window_offset = (0, 0)
        self._derived: dict[str, object] = {}

    def shared_copy(self) -> LocationCostmap:
        """A costmap of the same functions and generators that shares this one's matrix.

        When this costmap is computed, the copy shares its read-only matrix and the tables
        derived from it (:meth:`derived`: sampler tables), so neither is built again; else the
        copy computes its own. Functions or generators registered on either later do not
        reach the other (the plans of :mod:`~spatial_designators.designators.costmap_rules`
        hand out such copies of one derivation).
        """
        copy = LocationCostmap(self._grid, name=self.name, workspace=self._workspace)
        copy._functions = list(self._functions)
        copy._heights = list(self._heights)
        copy._orientations = list(self._orientations)
        if self.computed:
            copy._window, copy._window_matrix = self._window, self._window_matrix
            copy._window_offset = self._window_offset
            copy._derived = self._derived
        return copy

    # --- registration --------------------------------------------------------------------------

    def add_function(self, fn: CostFunction) -> None:
        """Register a cost function (ignored by an already computed matrix)."""
        if not isinstance(fn, CostFunction):
            raise InvalidInputError(f"expected a CostFunction, got {type(fn).__name__}")
        self._functions.append(fn)

    def add_height_generator(self, h: HeightGenerator) -> None:
        """Register ``h(x_m, y_m) -> candidate z values (m)``."""
        if not callable(h):
            raise InvalidInputError(f"a height generator must be callable, got {h!r}")
        self._heights.append(h)

    def add_orientation_generator(self, o: OrientationGenerator) -> None:
        """Register ``o(x_m, y_m, previous) -> quaternions``; the same object twice is ignored.

        Generators run newest first, so the earliest registered one has the last word.
        """
        if not callable(o):
            raise InvalidInputError(f"an orientation generator must be callable, got {o!r}")
        if not any(g is o for g in self._orientations):
            self._orientations.insert(0, o)

    @property
    def grid(self) -> Grid:
        """The full grid."""
        return self._grid

    @property
    def workspace(self) -> Workspace:
        """The scratch buffers used to build this costmap and its sampler tables."""
        if self._workspace is None:
            self._workspace = Workspace()
        return self._workspace

    @property
    def functions(self) -> tuple[CostFunction, ...]:
        """The registered cost functions, in registration order (duplicates included)."""
        return tuple(self._functions)

    @property
    def height_generators(self) -> tuple[HeightGenerator, ...]:
        """The height generators, in registration order."""
        return tuple(self._heights)

    @property
    def orientation_generators(self) -> tuple[OrientationGenerator, ...]:
        """The orientation generators, in evaluation order (newest registered first)."""
        return tuple(self._orientations)

    @property
    def function_names(self) -> tuple[str, ...]:
        """Names of the registered functions after deduplication, in evaluation order."""
        return tuple(f.name for f in evaluation_order(self._functions))

    # --- the matrix ----------------------------------------------------------------------------

    @property
    def computed(self) -> bool:
        """Whether the matrix has been computed (and is now fixed)."""
        return self._window_matrix is not None

    def _compute(self) -> tuple[Grid, np.ndarray]:
        if self._window is None or self._window_matrix is None:
            window, m = compute_product(
                self._grid, evaluation_order(self._functions), self.workspace
            )
            m.flags.writeable = False
            self._window, self._window_matrix = window, m
            self._window_offset = self._grid.offset_of(window)
        return self._window, self._window_matrix

    @property
    def window(self) -> Grid:
        """The sub-grid actually evaluated (outside it every value is 0)."""
        return self._compute()[0]

    @property
    def window_matrix(self) -> np.ndarray:
        """The normalised values on :attr:`window`: read-only float32, ``window.shape``."""
        return self._compute()[1]

    @property
    def window_offset(self) -> tuple[int, int]:
        """``(row0, col0)`` of the window's cell (0, 0) in the full grid."""
        self._compute()
        return self._window_offset

    @property
    def matrix(self) -> np.ndarray:
        """The normalised values on the full grid: read-only float32, ``grid.shape``, sum 1.

        Built from the window on first use (zeros outside it); the window matrix itself when
        the window is the whole grid.
        """

        def build(cm: LocationCostmap) -> np.ndarray:
            window, m = cm._compute()
            if window.shape == cm.grid.shape:
                return m
            full = np.zeros(cm.grid.shape, dtype=MATRIX_DTYPE)
            full[cm.grid.slices_of(window)] = m
            full.flags.writeable = False
            return full

        return self.derived("matrix", build)

    @property
    def max_value(self) -> float:
        """The largest normalised value."""
        return self.derived("max_value", lambda cm: float(cm.window_matrix.max()))

    def value(self, x_m: float, y_m: float) -> float:
        """The normalised value of the cell containing ``(x_m, y_m)``; 0.0 outside the grid."""
        window, m = self._compute()
        cell = self._grid.cell_of(x_m, y_m)
        if cell is None:
            return 0.0
        r, c = cell[0] - self._window_offset[0], cell[1] - self._window_offset[1]
        inside = 0 <= r < window.rows and 0 <= c < window.cols
        return float(m[r, c]) if inside else 0.0

    def values(self, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`value`: float32 array of the broadcast shape of the inputs."""
        window, m = self._compute()
        rows, cols = self._grid.world_to_cell(x_m, y_m)  # -1 outside the grid
        rows = rows - self._window_offset[0]
        cols = cols - self._window_offset[1]
        inside = (rows >= 0) & (rows < window.rows) & (cols >= 0) & (cols < window.cols)
        r = np.where(inside, rows, 0)
        c = np.where(inside, cols, 0)
        if m.size == 0:
            return np.zeros(np.shape(r), dtype=MATRIX_DTYPE)
        return np.where(inside, m[r, c], 0.0).astype(MATRIX_DTYPE)

    def derived(self, key: str, build: Callable[[LocationCostmap], T]) -> T:
        """Return ``build(self)``, computed once per ``key`` and cached with the costmap.

        For data derived from the (fixed) matrix: samplers cache their tables here.
        """
        if key not in self._derived:
            self._compute()
            self._derived[key] = build(self)
        return cast(T, self._derived[key])  # stored by build under this key

    # --- heights, orientations, poses ----------------------------------------------------------

    def heights(self, x_m: float, y_m: float) -> list[float]:
        """The union of all height generators' candidates (m) at the point."""
        return union_heights(self._heights, x_m, y_m)

    def sample_height(self, x_m: float, y_m: float, rng: np.random.Generator) -> float:
        """A random candidate of :meth:`heights` (m); 0.0 when there is none."""
        return choose_height(self.heights(x_m, y_m), rng)

    def orientations(self, x_m: float, y_m: float) -> list[Quaternion]:
        """The orientations at the point (reference 3.5 fold; ``[identity]`` if empty)."""
        return fold_orientations(self._orientations, x_m, y_m)

    def poses(self, sampler: Sampler, rng: np.random.Generator) -> Iterator[Pose]:
        """Poses from the cells ``sampler`` draws: one per orientation at each cell.

        Each cell's centre gives x, y; z comes from :meth:`sample_height`. The stream ends when
        the sampler's does (never, for random sampling).
        """
        for row, col in sampler.cells(self, rng):
            x, y = self._grid.cell_to_world(row, col)
            xf, yf = float(x), float(y)
            z = self.sample_height(xf, yf, rng)
            for q in self.orientations(xf, yf):
                yield Pose((xf, yf, z), q)

    # --- display -------------------------------------------------------------------------------

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        state = f"window {self._window.shape}" if self._window is not None else "not computed"
        return (
            f"<LocationCostmap{label} grid {self._grid.shape} at {self._grid.resolution_m} m, "
            f"{len(self._functions)} function(s), {state}>"
        )

    def _repr_png_(self) -> bytes | None:
        """A PNG figure for Jupyter; None when the matrix cannot be computed or drawn.

        The window plus a tenth of its longer side, with axes in metres and a colour bar
        (:func:`~spatial_designators.scenarios.figures.figure`, no world: no top view).
        """
        from ..errors import SpatialDesignatorError
        from ..scenarios.figures import figure, png_bytes

        try:
            return png_bytes(figure(None, costmap=self, caption=self.name))
        except (SpatialDesignatorError, ImportError):
            return None


def merge(
    *costmaps: LocationCostmap | Iterable[LocationCostmap], name: str | None = None
) -> LocationCostmap:
    """Merge costmaps (reference 2.5); list or tuple arguments are flattened.

    The result has the first costmap's grid and workspace; its functions, height generators
    and orientation generators are the concatenations in argument order. Because functions are
    deduplicated by name and ordered by (score, name), the merged matrix does not depend on
    the argument order (given that equal names mean equal functions). The orientation fold,
    by design, does.
    """
    flat: list[LocationCostmap] = []
    for c in costmaps:
        if isinstance(c, LocationCostmap):
            flat.append(c)
        else:
            flat.extend(c)
    if not flat or not all(isinstance(c, LocationCostmap) for c in flat):
        raise InvalidInputError("merge needs at least one LocationCostmap")
    first = flat[0]
    out = LocationCostmap(first.grid, name=name, workspace=first.workspace)
    for c in flat:
        out._functions.extend(c._functions)
        out._heights.extend(c._heights)
        out._orientations.extend(c._orientations)
    return out
