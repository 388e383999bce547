"""The original CRAM costmap tests (reference 13.1, 13.2), adapted to our conventions.

Adaptations, all following the reference's "Decisions" table:

* Cell centres. The fixture (2 m x 2 m, origin (0, 0), resolution 1 m) has cell centres at
  x, y in {0.5, 1.5}, not at the cells' minimum corners {0, 1}. The helper functions therefore
  test cell membership, ``s1 = x < 1`` (column 0) and ``s2 = y < 1`` (row 0), instead of the
  original ``x == 0`` / ``y == 0``. Values are still looked up at the original points (0, 0),
  (0, 1), (1, 0), (1, 1): each is the minimum corner of a cell and lies in that cell.
* Heights. All generators' candidates are united and one is picked at random, so after
  registering h1 = [1] and h2 = [2] the height is "in {1, 2}" (the original expected 2).
* Function names are strings ("1", "2", "3") with the original numbers as scores.
"""

from __future__ import annotations

import math
from itertools import islice

import numpy as np
import pytest

from spatial_designators.costmaps import (
    FunctionCost,
    Grid,
    LocationCostmap,
    MatrixCost,
    RandomSampler,
    merge,
)
from spatial_designators.errors import NoCostFunctionsError
from spatial_designators.pose import IDENTITY_QUATERNION

POINTS = [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]
ROT_X_HALF_PI = (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4))


def fixture_map() -> LocationCostmap:
    return LocationCostmap(Grid.from_size(2.0, 2.0, 1.0, (0.0, 0.0)))


def unit(name: str = "1", score: float = 1.0) -> FunctionCost:
    return FunctionCost(
        name, score, lambda x, y: np.ones(np.broadcast_shapes(np.shape(x), np.shape(y)))
    )


def s1(name: str = "2", score: float = 2.0) -> FunctionCost:
    return FunctionCost(name, score, lambda x, y: np.where(x < 1.0, 1.0, 0.0) + 0.0 * y)


def s2(name: str = "3", score: float = 3.0) -> FunctionCost:
    return FunctionCost(name, score, lambda x, y: np.where(y < 1.0, 1.0, 0.0) + 0.0 * x)


def values(cm: LocationCostmap) -> list[float]:
    return [cm.value(x, y) for x, y in POINTS]


def first_pose(cm: LocationCostmap, seed: int = 0):
    return next(cm.poses(RandomSampler(), np.random.default_rng(seed)))


def test_register_cost_function() -> None:
    """No functions -> error; unit -> 0.25 everywhere, unchanged by a late registration;
    s1 x s2 -> all mass on cell (0, 0)."""
    map1, map2 = fixture_map(), fixture_map()
    with pytest.raises(NoCostFunctionsError):
        _ = map1.matrix
    with pytest.raises(NoCostFunctionsError):
        _ = map2.matrix
    map1.add_function(unit("1", 1.0))
    assert values(map1) == pytest.approx([0.25] * 4)
    map1.add_function(s1("2", 2.0))
    assert values(map1) == pytest.approx([0.25] * 4)  # cached: late registration ignored
    map2.add_function(s1("1", 1.0))
    map2.add_function(s2("2", 2.0))
    assert values(map2) == pytest.approx([1.0, 0.0, 0.0, 0.0])


def test_register_height_generator() -> None:
    """z = 0 without generators, 1 with h1, one of {1, 2} (both seen) with h1 and h2."""
    map1 = fixture_map()
    map1.add_function(unit())
    assert first_pose(map1).z == 0.0
    map1.add_height_generator(lambda x, y: [1.0])
    assert first_pose(map1).z == 1.0
    map1.add_height_generator(lambda x, y: [2.0])
    zs = {p.z for p in islice(map1.poses(RandomSampler(), np.random.default_rng(3)), 200)}
    assert zs == {1.0, 2.0}


def test_register_orientation_generator() -> None:
    """Identity by default; o2 gives rot_x(pi/2); o1 registered later runs first, so o2 (the
    earliest registered) still has the last word."""
    map1 = fixture_map()
    map1.add_function(unit())
    assert first_pose(map1).orientation == pytest.approx(IDENTITY_QUATERNION)
    map1.add_orientation_generator(lambda x, y, prev: [ROT_X_HALF_PI])
    assert first_pose(map1).orientation == pytest.approx(ROT_X_HALF_PI)
    map1.add_orientation_generator(lambda x, y, prev: [IDENTITY_QUATERNION])
    assert first_pose(map1).orientation == pytest.approx(ROT_X_HALF_PI)


def test_merge_costmaps() -> None:
    """merge(map1) = uniform; with s1 the left column; with s1 and s2 cell (0, 0)."""
    map1, map2, map3 = fixture_map(), fixture_map(), fixture_map()
    map1.add_function(unit("1", 1.0))
    map2.add_function(s1("2", 2.0))
    map3.add_function(s2("3", 3.0))
    assert values(merge(map1)) == pytest.approx([0.25] * 4)
    assert values(merge(map1, map2)) == pytest.approx([0.5, 0.5, 0.0, 0.0])
    assert values(merge(map1, map2, map3)) == pytest.approx([1.0, 0.0, 0.0, 0.0])


def matrix_costmap(m: np.ndarray) -> LocationCostmap:
    cm = LocationCostmap(Grid((0.0, 0.0), 1.0, m.shape))
    cm.add_function(MatrixCost.from_origin(m, (0.0, 0.0), 1.0, name="m"))
    return cm


def test_matrix_sampling_one_hot() -> None:
    """1000 times: a 3x3 zero matrix with one cell 1.0 always samples exactly that cell."""
    rng = np.random.default_rng(1)
    for _ in range(1000):
        m = np.zeros((3, 3))
        r, c = int(rng.integers(3)), int(rng.integers(3))
        m[r, c] = 1.0
        assert next(RandomSampler().cells(matrix_costmap(m), rng)) == (r, c)


def test_matrix_sampling_two_cells() -> None:
    """100 matrices with two (possibly equal) cells +0.5: 10 samples each hit only those."""
    rng = np.random.default_rng(2)
    for _ in range(100):
        m = np.zeros((3, 3))
        cells = [(int(rng.integers(3)), int(rng.integers(3))) for _ in range(2)]
        for r, c in cells:
            m[r, c] += 0.5
        for r, c in islice(RandomSampler().cells(matrix_costmap(m), rng), 10):
            assert r in {cells[0][0], cells[1][0]}
            assert c in {cells[0][1], cells[1][1]}
            assert (r, c) in cells
