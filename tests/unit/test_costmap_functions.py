"""Cost functions: values, the grid path agreeing with the pointwise path, bounds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spatial_designators.costmaps import (
    AxisBoundaryCost,
    FunctionCost,
    GaussianCost,
    Grid,
    MatrixCost,
    OrientedBoxCost,
    PaddedOccupancyCost,
    PolygonCost,
    RangeCost,
    dilate_disc,
)
from spatial_designators.errors import InvalidInputError

GRID = Grid.from_size(4.0, 3.0, 0.05, (-2.0, -1.5))


def pointwise(fn, grid: Grid = GRID) -> np.ndarray:
    """The function evaluated with values() at every cell centre (full mesh)."""
    x, y = np.meshgrid(grid.xs, grid.ys)
    return np.broadcast_to(fn.values(x, y), grid.shape).astype(np.float32)


# --- gaussian --------------------------------------------------------------------------------


def test_gaussian_peak_for_identity_covariance() -> None:
    """N(mean) = 1 / (2 pi) = 0.159155 for the identity covariance."""
    g = GaussianCost((1.0, 2.0))
    assert g.peak == pytest.approx(0.159155, abs=1e-6)
    assert float(g.values(np.array(1.0), np.array(2.0))) == pytest.approx(0.159155, abs=1e-6)


def test_gaussian_matches_the_reference_formula_for_full_covariance() -> None:
    """exp(-1/2 d^T S^-1 d) / (2 pi sqrt(det S)), on the grid path and pointwise."""
    cov = np.array([[0.5, 0.3], [0.3, 0.8]])
    g = GaussianCost((0.2, -0.1), cov)
    assert not g.separable and not g.cheap
    x, y = np.meshgrid(GRID.xs, GRID.ys)
    d = np.stack([x - 0.2, y + 0.1], axis=-1)
    q = np.einsum("...i,ij,...j->...", d, np.linalg.inv(cov), d)
    expected = np.exp(-0.5 * q) / (2 * math.pi * math.sqrt(np.linalg.det(cov)))
    np.testing.assert_allclose(g.evaluate(GRID), expected, rtol=2e-5, atol=1e-9)
    np.testing.assert_allclose(pointwise(g), expected, rtol=2e-6, atol=1e-12)


def test_separable_and_full_paths_agree() -> None:
    """A diagonal covariance (outer product path) equals the full path's result."""
    diag = GaussianCost((0.3, 0.1), ((0.2, 0.0), (0.0, 0.6)))
    nearly = GaussianCost((0.3, 0.1), ((0.2, 1e-13), (1e-13, 0.6)))
    assert diag.separable and not nearly.separable
    np.testing.assert_allclose(diag.evaluate(GRID), nearly.evaluate(GRID), rtol=2e-5, atol=1e-9)
    out = np.full(GRID.shape, 2.0, np.float32)
    from spatial_designators.costmaps import Workspace

    diag.multiply_into(GRID, out, Workspace())
    np.testing.assert_allclose(out, 2.0 * diag.evaluate(GRID), rtol=1e-6)


def test_isotropic_gaussian_and_validation() -> None:
    """isotropic(mean, sigma) has covariance sigma^2 I; bad covariances are rejected."""
    g = GaussianCost.isotropic((0.0, 0.0, 5.0), 2.0)
    assert g.covariance_m2 == ((4.0, 0.0), (0.0, 4.0)) and g.mean_xy_m == (0.0, 0.0)
    for cov in ([[1, 2], [2, 1]], [[1, 0.1], [0.2, 1]], [[-1, 0], [0, 1]], [[np.nan, 0], [0, 1]]):
        with pytest.raises(InvalidInputError):
            GaussianCost((0, 0), cov)
    assert g.bounds() is None


# --- discs, half-planes, boxes ---------------------------------------------------------------


def test_range_boundary_counts_inside_for_both_variants() -> None:
    """range: 1 iff dist <= r; inverted: 0 iff dist <= r (the rim is inside)."""
    keep = RangeCost((0.0, 0.0), 1.0)
    drop = RangeCost((0.0, 0.0), 1.0, invert=True)
    x = np.array([0.0, 1.0, 1.0 + 1e-9, 0.6])
    y = np.array([0.0, 0.0, 0.0, 0.8])  # the last is exactly on the rim
    assert keep.values(x, y).tolist() == [1.0, 1.0, 0.0, 1.0]
    assert drop.values(x, y).tolist() == [0.0, 0.0, 1.0, 0.0]
    assert keep.bounds() == (-1.0, -1.0, 1.0, 1.0) and drop.bounds() is None
    assert keep.name != drop.name != RangeCost((0.0, 0.0), 2.0).name


@pytest.mark.parametrize("invert", [False, True])
@pytest.mark.parametrize("radius", [0.0, 0.03, 0.4, 1.3, 5.0])
def test_range_grid_path_matches_pointwise(invert: bool, radius: float) -> None:
    """The row-interval rasterisation equals the pointwise test at every cell centre."""
    fn = RangeCost((0.11, -0.07), radius, invert=invert)
    np.testing.assert_array_equal(fn.evaluate(GRID), pointwise(fn))


@pytest.mark.parametrize("predicate", ["<", ">", "<=", ">="])
@pytest.mark.parametrize("axis", ["x", "y"])
def test_axis_boundary(axis: str, predicate: str) -> None:
    """1 where coordinate <predicate> bound; grid path equals pointwise; bounds half-plane."""
    fn = AxisBoundaryCost(axis, 0.375, predicate)  # 0.375 is a cell centre: strictness shows
    np.testing.assert_array_equal(fn.evaluate(GRID), pointwise(fn))
    c = np.array([0.375])
    other = np.array([0.0])
    v = fn.values(c, other) if axis == "x" else fn.values(other, c)
    assert v.tolist() == [1.0 if "=" in predicate else 0.0]
    b = fn.bounds()
    assert 0.375 in b and (math.inf in b or -math.inf in b)


def test_axis_boundary_rejects_unknown_options() -> None:
    """Only x / y and the four comparisons are accepted."""
    with pytest.raises(InvalidInputError):
        AxisBoundaryCost("z", 0.0, "<")
    with pytest.raises(InvalidInputError):
        AxisBoundaryCost("x", 0.0, "==")


def test_oriented_box_respects_yaw() -> None:
    """A 1.0 x 0.2 box at yaw 30 deg contains points along its own axes and excludes the
    world-axis-aligned points an unrotated box would contain."""
    yaw = math.radians(30.0)
    box = OrientedBoxCost((1.0, 2.0), yaw, (0.5, 0.1))
    c, s = math.cos(yaw), math.sin(yaw)

    def along(u: float, v: float) -> tuple[float, float]:
        return (1.0 + c * u - s * v, 2.0 + s * u + c * v)

    inside = [along(0.45, 0.0), along(-0.45, 0.0), along(0.0, 0.09), along(0.4, -0.08)]
    outside = [along(0.55, 0.0), along(0.0, 0.11), (1.45, 2.0), (0.55, 2.0)]
    pts = np.array(inside + outside)
    assert box.values(pts[:, 0], pts[:, 1]).tolist() == [1.0] * 4 + [0.0] * 4
    ex, ey = 0.5 * c + 0.1 * s, 0.5 * s + 0.1 * c
    assert box.bounds() == pytest.approx((1.0 - ex, 2.0 - ey, 1.0 + ex, 2.0 + ey))


@pytest.mark.parametrize("yaw_deg", [0.0, 30.0, 90.0, 135.0, -60.0, 180.0])
@pytest.mark.parametrize("invert", [False, True])
def test_oriented_box_grid_path_matches_pointwise(yaw_deg: float, invert: bool) -> None:
    """Row intervals (rotated) or a row/column block (axis-aligned) equal the pointwise test."""
    box = OrientedBoxCost(
        (0.13, -0.21), math.radians(yaw_deg), (0.61, 0.27), padding_m=0.02, invert=invert
    )
    np.testing.assert_array_equal(box.evaluate(GRID), pointwise(box))


def test_oriented_box_padding_and_validation() -> None:
    """Padding grows both half extents; negative padded extents are rejected."""
    box = OrientedBoxCost((0.0, 0.0), 0.0, (0.5, 0.2), padding_m=0.1)
    assert box.values(np.array([0.59, 0.61]), np.array([0.29, 0.0])).tolist() == [1.0, 0.0]
    with pytest.raises(InvalidInputError):
        OrientedBoxCost((0.0, 0.0), 0.0, (0.5, 0.2), padding_m=-0.3)


# --- polygon ---------------------------------------------------------------------------------

L_SHAPE = ((-1.0, -1.0), (1.0, -1.0), (1.0, 0.0), (0.0, 0.0), (0.0, 1.0), (-1.0, 1.0))


def test_polygon_point_in_polygon() -> None:
    """The L-shape contains (-0.5, 0.5) and (0.5, -0.5) but not its notch (0.5, 0.5)."""
    poly = PolygonCost(L_SHAPE)
    x = np.array([-0.5, 0.5, 0.5, 1.5, -0.99])
    y = np.array([0.5, -0.5, 0.5, 0.0, 0.99])
    assert poly.values(x, y).tolist() == [1.0, 1.0, 0.0, 0.0, 1.0]
    assert poly.bounds() == (-1.0, -1.0, 1.0, 1.0)
    assert PolygonCost(L_SHAPE, invert=True).values(x, y).tolist() == [0.0, 0.0, 1.0, 1.0, 0.0]


@pytest.mark.parametrize(
    "vertices",
    [
        L_SHAPE,
        ((0.0, 0.0), (1.3, 0.2), (0.4, 1.1)),
        ((-1.5, -1.0), (1.5, -1.0), (0.0, 1.2), (-0.3, -0.2), (0.3, -0.2)),  # self-intersecting
        ((-0.72, -0.41), (0.93, -0.41), (0.93, 0.38), (-0.72, 0.38)),
    ],
)
@pytest.mark.parametrize("invert", [False, True])
def test_polygon_grid_path_matches_pointwise(vertices, invert: bool) -> None:
    """Sorted row crossings give the same cells as the even-odd test per point."""
    poly = PolygonCost(vertices, invert=invert)
    np.testing.assert_array_equal(poly.evaluate(GRID), pointwise(poly))


def test_polygon_needs_three_vertices() -> None:
    """Fewer than three vertices is an error."""
    with pytest.raises(InvalidInputError):
        PolygonCost(((0.0, 0.0), (1.0, 1.0)))


# --- dilation, padded occupancy, matrices ----------------------------------------------------


def brute_dilation(occ: np.ndarray, radius: float) -> np.ndarray:
    rows, cols = np.nonzero(occ)
    rr, cc = np.mgrid[0 : occ.shape[0], 0 : occ.shape[1]]
    out = np.zeros(occ.shape, bool)
    for r, c in zip(rows, cols, strict=True):
        out |= (rr - r) ** 2 + (cc - c) ** 2 <= radius * radius + 1e-9
    return out


@pytest.mark.parametrize("radius", [0.0, 1.0, 1.5, 2.0, 3.0, 4.7])
def test_dilate_disc_is_an_exact_centred_disc(radius: float) -> None:
    """One set cell becomes exactly the cells within the radius of its centre; random maps
    match a brute-force union of discs."""
    occ = np.zeros((15, 17), bool)
    occ[7, 8] = True
    np.testing.assert_array_equal(dilate_disc(occ, radius), brute_dilation(occ, radius))
    rng = np.random.default_rng(int(radius * 10))
    occ = rng.random((23, 31)) < 0.04
    np.testing.assert_array_equal(dilate_disc(occ, radius), brute_dilation(occ, radius))


@pytest.mark.parametrize("path", ["opencv", "numpy"])
def test_dilate_disc_matches_brute_force_on_rim_radii(path: str, monkeypatch) -> None:
    """Radii exactly on cell distances (sqrt of integers) keep the rim cells, on both paths
    (opencv up to a radius of 724 cells, the numpy passes above)."""
    from spatial_designators.costmaps import morphology

    if path == "numpy":
        monkeypatch.setattr(morphology, "_OPENCV_MAX_RADIUS_SQUARED", -1.0)
    rng = np.random.default_rng(7)
    for k in range(40):
        occ = rng.random((int(rng.integers(1, 40)), int(rng.integers(1, 40)))) < 0.05
        radius = math.sqrt(int(rng.integers(0, 400))) if k % 2 else float(rng.uniform(0, 20))
        np.testing.assert_array_equal(
            dilate_disc(occ, radius), brute_dilation(occ, radius), err_msg=f"radius {radius}"
        )


def test_dilate_disc_radius_three_cells_is_symmetric() -> None:
    """The disc of radius 3 is centred: 29 cells, symmetric under flips."""
    occ = np.zeros((9, 9), bool)
    occ[4, 4] = True
    d = dilate_disc(occ, 3.0)
    assert d.sum() == 29
    assert np.array_equal(d, d[::-1]) and np.array_equal(d, d[:, ::-1])
    assert d[4, 1] and d[4, 7] and d[1, 4] and not d[4, 0] and not d[1, 3]


def test_padded_occupancy_grows_obstacles_by_the_radius() -> None:
    """An obstacle cell padded by 0.3 m covers the cells whose centres lie within 0.3 m of
    its centre, also beyond the source grid's border; inverted it keeps the free space."""
    src = Grid((0.0, 0.0), 0.1, (5, 5))
    occ = np.zeros(src.shape)
    occ[0, 0] = 1.0  # centre (0.05, 0.05), at the grid's corner
    pad = PaddedOccupancyCost(occ, src, 0.3, name="obstacles")
    # cell centres at distance 0, 0.3, 0.3, 0.3, 0.283 (inside) and 0.316, 0.4 (outside)
    x = np.array([0.05, 0.35, 0.05, -0.25, 0.25, 0.35, 0.45])
    y = np.array([0.05, 0.05, -0.25, 0.05, 0.25, 0.15, 0.05])
    assert pad.values(x, y).tolist() == [1.0] * 5 + [0.0] * 2
    assert pad.bounds() == pytest.approx((-0.3, -0.3, 0.8, 0.8))
    free = PaddedOccupancyCost(occ, src, 0.3, invert=True, name="free")
    assert free.values(x, y).tolist() == [0.0] * 5 + [1.0] * 2
    assert float(free.values(np.array(5.0), np.array(5.0))) == 0.0  # unknown space


def test_matrix_cost_resamples_and_zeros_outside() -> None:
    """Aligned equal resolution copies a block; other resolutions take the containing cell."""
    m = np.arange(12, dtype=float).reshape(3, 4)
    fn = MatrixCost.from_origin(m, (1.0, 1.0), 0.5, name="m")
    g = Grid((0.0, 0.0), 0.5, (6, 6))
    v = fn.evaluate(g)
    assert np.array_equal(v[2:5, 2:6], m) and v.sum() == m.sum()
    fine = Grid((0.0, 0.0), 0.25, (12, 12))
    np.testing.assert_array_equal(fn.evaluate(fine), pointwise(fn, fine))
    assert fn.evaluate(fine)[4 + 2 * 2, 4 + 2 * 3] == m[2, 3]
    coarse = Grid((0.0, 0.0), 1.0, (3, 3))
    np.testing.assert_array_equal(fn.evaluate(coarse), pointwise(fn, coarse))
    assert fn.bounds() == (1.0, 1.0, 3.0, 2.5)
    with pytest.raises(InvalidInputError):
        MatrixCost.from_origin(-m, (0.0, 0.0), 1.0, name="negative")


# --- generic ---------------------------------------------------------------------------------


def test_function_cost_receives_open_or_full_grids() -> None:
    """Open mesh by default ((1, cols) and (rows, 1)); full shapes with full_grid."""
    seen = []

    def fn(x, y):
        seen.append((x.shape, y.shape))
        return x + y

    g = Grid((0.0, 0.0), 1.0, (2, 3))
    np.testing.assert_allclose(FunctionCost("f", 1.0, fn).evaluate(g), [[1, 2, 3], [2, 3, 4]])
    FunctionCost("f", 1.0, fn, full_grid=True).evaluate(g)
    assert seen == [((1, 3), (2, 1)), ((2, 3), (2, 3))]


def test_function_cost_validation() -> None:
    """Name, score, callable and bounds are checked."""
    with pytest.raises(InvalidInputError):
        FunctionCost("", 1.0, lambda x, y: x)
    with pytest.raises(InvalidInputError):
        FunctionCost("f", math.nan, lambda x, y: x)
    with pytest.raises(InvalidInputError):
        FunctionCost("f", 1.0, 3.0)
    with pytest.raises(InvalidInputError):
        FunctionCost("f", 1.0, lambda x, y: x, bounds_xy_m=(1.0, 0.0, 0.0, 1.0))
    assert FunctionCost("f", 1.0, lambda x, y: x, (0, 0, 1, 2)).bounds() == (0.0, 0.0, 1.0, 2.0)


def test_a_near_singular_covariance_is_refused_like_numpy_refuses_it():
    """The plain-tuple check agrees with numpy's determinant (a review found one it passed)."""
    from spatial_designators.costmaps import GaussianCost
    from spatial_designators.errors import InvalidInputError

    cov = ((5.07766478786265, -6.798279362624313), (-6.798279362624313, 9.101940404328595))
    with pytest.raises(InvalidInputError, match="positive definite"):
        GaussianCost((0.0, 0.0), cov)
    with pytest.raises(InvalidInputError, match="positive definite"):
        GaussianCost((0.0, 0.0), ((10**20, 10**20 - 1), (10**20 - 1, 10**20)))
    ok = GaussianCost((0.0, 0.0), ((2.0, 0.5), (0.5, 1.0)))
    assert ok.covariance_m2 == ((2.0, 0.5), (0.5, 1.0))


def test_a_subclass_with_values_of_its_own_is_not_trusted_to_stay_non_negative():
    from dataclasses import dataclass

    from spatial_designators.costmaps import Grid, LocationCostmap, RangeCost
    from spatial_designators.errors import InvalidDistributionError

    @dataclass(frozen=True)
    class Negative(RangeCost):
        def values(self, x_m, y_m):
            return -np.ones(np.broadcast(x_m, y_m).shape)

        def multiply_into(self, grid, out, work):
            out *= -1.0

    assert RangeCost((0.0, 0.0), 1.0).nonnegative
    assert not Negative((0.0, 0.0), 1.0).nonnegative
    cm = LocationCostmap(Grid.from_size(1.0, 1.0, 0.1, (-0.5, -0.5)))
    cm.add_function(RangeCost((0.0, 0.0), 10.0, name="all"))
    cm.add_function(Negative((0.0, 0.0), 1.0, name="neg", score=1.0))
    with pytest.raises(InvalidDistributionError, match="negative"):
        cm.window_matrix  # noqa: B018
