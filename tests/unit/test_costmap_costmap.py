"""LocationCostmap: laziness, caching, deduplication, windows, sparsity, errors, merging,
heights, orientations and poses."""

from __future__ import annotations

import math
from itertools import islice

import numpy as np
import pytest

from spatial_designators.costmaps import (
    FunctionCost,
    GaussianCost,
    Grid,
    LocationCostmap,
    MatrixCost,
    OrientedBoxCost,
    PrioritySampler,
    RandomSampler,
    RangeCost,
    Workspace,
    angle_to_point_generator,
    constant_height_generator,
    make_orientation_generator,
    merge,
    yaw_offsets,
)
from spatial_designators.costmaps.product import SPARSE_FRACTION
from spatial_designators.errors import (
    InvalidDistributionError,
    InvalidInputError,
    NoCostFunctionsError,
)
from spatial_designators.pose import IDENTITY_QUATERNION, quaternion_from_yaw

ROOM = Grid.from_size(7.0, 7.0, 0.01, (-3.5, -3.5))


class Spy:
    """A FunctionCost body that records the shapes it is called with."""

    def __init__(self, value: float = 1.0) -> None:
        self.shapes: list[tuple[tuple[int, ...], tuple[int, ...]]] = []
        self.value = value

    def __call__(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        self.shapes.append((np.shape(x), np.shape(y)))
        return np.full(np.broadcast_shapes(np.shape(x), np.shape(y)), self.value)


def small() -> LocationCostmap:
    return LocationCostmap(Grid((0.0, 0.0), 1.0, (2, 2)))


def test_matrix_is_lazy_and_cached() -> None:
    """No evaluation before the first request; one evaluation however often it is read."""
    spy = Spy()
    cm = small()
    cm.add_function(FunctionCost("spy", 1.0, spy))
    assert spy.shapes == [] and not cm.computed
    m1 = cm.matrix
    _ = cm.window_matrix, cm.value(0.5, 0.5), cm.max_value, cm.matrix
    assert len(spy.shapes) == 1 and cm.computed
    assert m1.dtype == np.float32 and not m1.flags.writeable
    assert float(m1.sum()) == pytest.approx(1.0)


def test_registration_after_computation_does_not_change_the_matrix() -> None:
    """A late function is kept (names, merge) but the cached matrix stays."""
    cm = small()
    cm.add_function(FunctionCost("unit", 1.0, Spy()))
    before = cm.matrix.copy()
    cm.add_function(FunctionCost("left", 2.0, lambda x, y: (x < 1.0) + 0.0 * y))
    assert np.array_equal(cm.matrix, before)
    assert cm.function_names == ("left", "unit")
    assert merge(cm).value(1.5, 0.5) == 0.0


def test_duplicate_names_keep_the_first_registered() -> None:
    """Two functions named alike: the first one registered is evaluated, the other is not."""
    first, second = Spy(1.0), Spy(1.0)
    cm = small()
    cm.add_function(FunctionCost("same", 1.0, first))
    cm.add_function(FunctionCost("same", 9.0, second))
    _ = cm.matrix
    assert len(first.shapes) == 1 and second.shapes == []
    assert cm.function_names == ("same",)


def test_functions_are_evaluated_by_score_highest_first() -> None:
    """The highest score writes the matrix first (ties broken by name)."""
    order: list[str] = []

    def tracer(name: str):
        def fn(x, y):
            order.append(name)
            return np.ones(np.broadcast_shapes(np.shape(x), np.shape(y)))

        return fn

    cm = small()
    for name, score in [("low", 1.0), ("high", 5.0), ("mid-b", 3.0), ("mid-a", 3.0)]:
        cm.add_function(FunctionCost(name, score, tracer(name)))
    _ = cm.matrix
    assert order == ["high", "mid-a", "mid-b", "low"]


def test_support_box_bounds_restrict_the_evaluated_window() -> None:
    """A 2.45 m x 0.8 m counter in a 7 m room at 1 cm: only its cells are evaluated."""
    spy = Spy()
    cm = LocationCostmap(ROOM)
    cm.add_function(OrientedBoxCost((0.5, 0.3), 0.0, (1.225, 0.4), name="counter"))
    cm.add_function(FunctionCost("unbounded", 7.0, spy))
    w = cm.window
    # x centres -0.725 .. 1.725 lie (to round-off) on the box's border: 245 or 246 columns
    assert w.shape[0] == 80 and w.shape[1] in (245, 246)
    assert spy.shapes == [((1, w.cols), (80, 1))]  # ~19,600 cells, not 490,000
    _, c0 = cm.window_offset
    assert ROOM.xs[c0] == pytest.approx(-0.725, abs=0.0101)
    full = cm.matrix
    assert full.shape == ROOM.shape and float(full.sum()) == pytest.approx(1.0)
    box = OrientedBoxCost((0.5, 0.3), 0.0, (1.225, 0.4)).evaluate(ROOM)
    assert np.array_equal(full > 0, box > 0)
    assert cm.value(0.5, 0.3) > 0.0 and cm.value(2.0, 0.3) == 0.0 and cm.value(9.0, 9.0) == 0.0


def test_disjoint_bounds_raise_naming_the_functions() -> None:
    """Two boxes that do not overlap: InvalidDistributionError names both."""
    cm = LocationCostmap(ROOM)
    cm.add_function(OrientedBoxCost((-1.0, 0.0), 0.0, (0.2, 0.2), name="box-a"))
    cm.add_function(OrientedBoxCost((1.0, 0.0), 0.0, (0.2, 0.2), name="box-b"))
    cm.add_function(GaussianCost((0.0, 0.0), name="g"))
    with pytest.raises(InvalidDistributionError) as e:
        _ = cm.matrix
    assert set(e.value.function_names) == {"box-a", "box-b"}


def test_bounds_outside_the_grid_raise() -> None:
    """A bounded function entirely outside the grid leaves nothing to evaluate."""
    cm = LocationCostmap(ROOM)
    cm.add_function(RangeCost((10.0, 10.0), 0.5, name="far"))
    with pytest.raises(InvalidDistributionError) as e:
        _ = cm.window
    assert e.value.function_names == ("far",)


def test_vanishing_product_raises_naming_the_functions() -> None:
    """left-half x right-half is zero everywhere; the error names both functions."""
    cm = LocationCostmap(Grid((0.0, 0.0), 0.1, (10, 10)))
    cm.add_function(FunctionCost("left", 2.0, lambda x, y: (x < 0.5) + 0.0 * y))
    cm.add_function(FunctionCost("right", 1.0, lambda x, y: (x > 0.5) + 0.0 * y))
    with pytest.raises(InvalidDistributionError) as e:
        _ = cm.matrix
    assert e.value.function_names == ("left", "right")


@pytest.mark.parametrize("bad", [-1.0, math.inf, math.nan])
def test_negative_or_non_finite_products_raise(bad: float) -> None:
    """A function returning negative, infinite or NaN values is an invalid distribution."""
    cm = small()
    cm.add_function(FunctionCost("bad", 1.0, lambda x, y: np.where(x < 1.0, bad, 1.0) + 0.0 * y))
    with pytest.raises(InvalidDistributionError):
        _ = cm.matrix


def test_no_functions_raises() -> None:
    """Asking for the window of an empty costmap is NoCostFunctionsError."""
    with pytest.raises(NoCostFunctionsError):
        _ = small().window


def test_expensive_functions_see_only_the_non_zero_cells_of_a_sparse_product() -> None:
    """After a small disc, an expensive function is called on the disc's cells only (1-D
    arrays), and the result equals the dense evaluation."""
    spy = Spy()

    def bump(x, y):
        spy(x, y)
        return 1.0 + x * x + y

    grid = Grid.from_size(2.0, 2.0, 0.01, (-1.0, -1.0))
    rng = np.random.default_rng(0)
    scattered = (rng.random(grid.shape) < 0.03).astype(float)  # unbounded within the grid
    cm = LocationCostmap(grid)
    cm.add_function(MatrixCost(scattered, grid, name="scattered", score=9.0))
    cm.add_function(FunctionCost("bump", 1.0, bump))
    cm.add_function(OrientedBoxCost((0.0, 0.0), 0.0, (3.0, 3.0), name="everything", score=5.0))
    m = cm.matrix
    nnz = int(np.count_nonzero(scattered))
    assert cm.window == grid and nnz <= SPARSE_FRACTION * grid.size  # one expensive function
    assert spy.shapes == [((nnz,), (nnz,))]  # the sparse path: 1-D arrays of the live cells
    x, y = np.meshgrid(grid.xs, grid.ys)
    dense = scattered * (1.0 + x * x + y)
    np.testing.assert_allclose(m, dense / dense.sum(), rtol=1e-5, atol=1e-9)


def test_dense_products_evaluate_expensive_functions_densely() -> None:
    """When most cells are non-zero, the expensive function gets the open mesh."""
    spy = Spy()
    cm = LocationCostmap(Grid((0.0, 0.0), 0.1, (20, 30)))
    cm.add_function(RangeCost((0.0, 0.0), 0.2, invert=True, score=9.0))
    cm.add_function(FunctionCost("spy", 1.0, spy))
    _ = cm.matrix
    assert spy.shapes == [((1, 30), (20, 1))]


def test_a_shared_workspace_gives_identical_results() -> None:
    """Costmaps built one after another with one workspace equal privately built ones."""
    work = Workspace()
    fns = [
        GaussianCost((0.1, 0.0), ((0.3, 0.1), (0.1, 0.2))),
        RangeCost((0.0, 0.0), 0.3, invert=True),
        OrientedBoxCost((0.0, 0.0), 0.4, (1.0, 0.5)),
    ]
    grid = Grid.from_size(3.0, 3.0, 0.02, (-1.5, -1.5))
    results = []
    for w in (work, work, None):
        cm = LocationCostmap(grid, workspace=w)
        for f in fns:
            cm.add_function(f)
        results.append(cm.matrix)
    assert work.nbytes > 0
    assert np.array_equal(results[0], results[1]) and np.array_equal(results[0], results[2])


# --- merge -----------------------------------------------------------------------------------


def test_merge_concatenates_and_flattens() -> None:
    """merge takes costmaps and lists; the first's grid; all generators concatenated."""
    a, b, c = small(), LocationCostmap(Grid((0.0, 0.0), 0.5, (4, 4))), small()
    a.add_function(FunctionCost("a", 1.0, Spy()))
    b.add_function(FunctionCost("b", 2.0, Spy()))
    c.add_height_generator(constant_height_generator(3.0))
    a.add_height_generator(constant_height_generator(1.0))
    m = merge(a, [b, c], name="merged")
    assert m.grid == a.grid and m.name == "merged"
    assert m.function_names == ("b", "a") and len(m.height_generators) == 2
    assert m.heights(0.5, 0.5) == [1.0, 3.0]
    with pytest.raises(InvalidInputError):
        merge()


def test_merge_order_does_not_change_the_matrix() -> None:
    """The product is ordered by (score, name), so any merge order gives the same bits."""
    maps = []
    for i, fn in enumerate(
        [
            GaussianCost((0.3, 0.2), ((0.5, 0.1), (0.1, 0.4))),
            RangeCost((0.0, 0.0), 0.2, invert=True),
            OrientedBoxCost((0.1, 0.0), 0.3, (1.2, 0.6)),
        ]
    ):
        cm = LocationCostmap(Grid.from_size(3.0, 3.0, 0.03, (-1.5, -1.5)), name=str(i))
        cm.add_function(fn)
        maps.append(cm)
    ref = merge(maps).matrix
    for order in ([2, 0, 1], [1, 2, 0], [2, 1, 0]):
        assert np.array_equal(merge([maps[i] for i in order]).matrix, ref)


# --- heights, orientations, poses ------------------------------------------------------------


def test_heights_are_the_union_and_default_to_zero() -> None:
    """Union of the candidates (repeats once); 0.0 with no generator or an empty union."""
    cm = small()
    cm.add_function(FunctionCost("u", 1.0, Spy()))
    rng = np.random.default_rng(0)
    assert cm.heights(0.5, 0.5) == [] and cm.sample_height(0.5, 0.5, rng) == 0.0
    cm.add_height_generator(lambda x, y: [])
    assert cm.sample_height(0.5, 0.5, rng) == 0.0
    cm.add_height_generator(lambda x, y: [0.7, 0.9])
    cm.add_height_generator(lambda x, y: [0.9, x])
    assert cm.heights(0.5, 0.5) == [0.7, 0.9, 0.5]
    seen = {cm.sample_height(0.5, 0.5, rng) for _ in range(200)}
    assert seen == {0.7, 0.9, 0.5}


@pytest.mark.parametrize(
    "samples, count", [(1, 1), (2, 1), (3, 3), (4, 3), (5, 5), (6, 5), (7, 7), (20, 19)]
)
def test_orientation_sample_counts(samples: int, count: int) -> None:
    """Reference 3.5: always odd; 2 * ceil(n / 2) - 1, except n <= 2 -> 1."""
    assert len(yaw_offsets(samples, 0.1)) == count
    gen = make_orientation_generator(lambda x, y: 0.0, samples, 0.1)
    assert len(gen(0.0, 0.0, [])) == count


def test_orientation_offsets_alternate_around_the_direction() -> None:
    """Step 10 deg: samples 4 -> [0, +10, -10]; 5 -> [0, +10, -10, +20, -20]; no step -> [0]."""
    s = math.radians(10.0)
    assert yaw_offsets(4, s) == pytest.approx([0.0, s, -s])
    assert yaw_offsets(5, s) == pytest.approx([0.0, s, -s, 2 * s, -2 * s])
    assert yaw_offsets(5, None) == [0.0]
    with pytest.raises(InvalidInputError):
        yaw_offsets(0, s)


def test_orientation_generators_keep_a_previous_result() -> None:
    """make_orientation_generator returns a non-empty previous result unchanged."""
    gen = make_orientation_generator(lambda x, y: 1.0, 3, 0.1)
    prev = [quaternion_from_yaw(2.0)]
    assert gen(0.0, 0.0, prev) == prev


def test_angle_to_point_faces_the_point() -> None:
    """The yaw of the first orientation is atan2(P.y - y, P.x - x)."""
    from spatial_designators.pose import yaw_from_quaternion

    gen = angle_to_point_generator((1.0, 1.0), 3, math.radians(5.0))
    qs = gen(0.0, 0.0, [])
    yaws = [yaw_from_quaternion(q) for q in qs]
    assert yaws == pytest.approx(
        [math.pi / 4, math.pi / 4 + math.radians(5), math.pi / 4 - math.radians(5)]
    )


def test_orientation_fold_earliest_registered_has_the_last_word() -> None:
    """Newest runs first: a newer generator's output is overridden by an older one that
    ignores its input; one that keeps a previous result does not override."""
    cm = small()
    cm.add_function(FunctionCost("u", 1.0, Spy()))
    assert cm.orientations(0.5, 0.5) == [IDENTITY_QUATERNION]
    a = quaternion_from_yaw(0.3)
    b = quaternion_from_yaw(-0.3)
    cm.add_orientation_generator(make_orientation_generator(lambda x, y: 0.3))  # keeps previous
    cm.add_orientation_generator(lambda x, y, prev: [b])
    assert cm.orientations(0.5, 0.5) == [pytest.approx(b)]
    cm2 = small()
    cm2.add_orientation_generator(lambda x, y, prev: [a])
    cm2.add_orientation_generator(lambda x, y, prev: [b])
    assert cm2.orientations(0.5, 0.5) == [pytest.approx(a)]
    gen = lambda x, y, prev: [b]  # noqa: E731
    cm2.add_orientation_generator(gen)
    cm2.add_orientation_generator(gen)  # the same object twice is ignored
    assert len(cm2.orientation_generators) == 3


def test_poses_one_per_orientation_at_cell_centres() -> None:
    """Each sampled cell gives one pose per orientation at its centre, z from the heights."""
    cm = LocationCostmap(Grid((0.0, 0.0), 0.5, (4, 4)))
    cm.add_function(RangeCost((1.25, 0.75), 0.01, name="one-cell"))
    cm.add_height_generator(constant_height_generator(0.75))
    cm.add_orientation_generator(make_orientation_generator(lambda x, y: 0.0, 3, 0.2))
    poses = list(islice(cm.poses(RandomSampler(), np.random.default_rng(0)), 6))
    assert [p.position for p in poses] == [pytest.approx((1.25, 0.75, 0.75))] * 6
    assert [round(p.yaw, 6) for p in poses[:3]] == [0.0, 0.2, -0.2]
    finite = list(cm.poses(PrioritySampler(), np.random.default_rng(0)))
    assert len(finite) == 3  # one cell, three orientations, then the stream ends


def test_repr_and_png() -> None:
    """repr names the state; _repr_png_ gives PNG bytes, or None when not computable."""
    cm = small()
    assert "not computed" in repr(cm)
    assert cm._repr_png_() is None
    cm.add_function(FunctionCost("u", 1.0, Spy()))
    assert cm._repr_png_().startswith(b"\x89PNG")
    assert "window (2, 2)" in repr(cm)


def test_vectorised_values_match_value() -> None:
    """values(x, y) equals value() point by point, 0 outside the window and the grid."""
    cm = LocationCostmap(Grid.from_size(2.0, 2.0, 0.1, (-1.0, -1.0)))
    cm.add_function(OrientedBoxCost((0.2, 0.1), 0.5, (0.4, 0.2), name="box"))
    cm.add_function(GaussianCost((0.0, 0.0)))
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-1.5, 1.5, 300), rng.uniform(-1.5, 1.5, 300)
    expected = [cm.value(a, b) for a, b in zip(x, y, strict=True)]
    np.testing.assert_array_equal(cm.values(x, y), np.asarray(expected, np.float32))
    assert cm.values(np.array(5.0), np.array(0.0)).shape == ()
