"""Table-setting slot points (reference 5.5, HEAD algorithm) and the slot disc field."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.knowledge import Knowledge
from spatial_designators.relations.slots import (
    max_slot_count,
    slot_field,
    slot_points,
    support_points_to_world,
)

NO_PADDING = (0.0, 0.0, 0.0, 0.0)


def _as_set(points):
    return sorted((round(float(x), 9), round(float(y), 9)) for x, y in points)


def test_slots_3x1_four_objects():
    """Reference 14: 3 x 1, no padding, min 0.5, max 0.8, side + -> (+-0.4, +-0.25)."""
    pts = slot_points((3.0, 1.0), NO_PADDING, 4, 0.5, 0.8, "+")
    assert pts == pytest.approx(np.array([[0.4, 0.25], [-0.4, 0.25], [0.4, -0.25], [-0.4, -0.25]]))


def test_slots_3x1_five_objects():
    """Reference 14: N=5 -> three on the preferred (+) row, two on the other."""
    pts = slot_points((3.0, 1.0), NO_PADDING, 5, 0.5, 0.8, "+")
    expected = [[0.8, 0.25], [0.0, 0.25], [-0.8, 0.25], [0.4, -0.25], [-0.4, -0.25]]
    assert pts == pytest.approx(np.array(expected))


def test_slots_long_axis_y_preferred_minus():
    """Reference 14: 1 x 3 (long axis y), N=3, side - -> (-0.25, +-0.4), (0.25, 0)."""
    pts = slot_points((1.0, 3.0), NO_PADDING, 3, 0.5, 0.8, "-")
    assert pts == pytest.approx(np.array([[-0.25, 0.4], [-0.25, -0.4], [0.25, 0.0]]))


def test_slots_capped_to_n_max():
    """Reference 14: 1.2 x 0.8, paddings 0.03 x 4, N=20 -> capped to 4: (+-0.285, +-0.12)."""
    pts = slot_points((1.2, 0.8), (0.03,) * 4, 20, 0.5, 0.8)
    assert pts.shape == (4, 2)
    assert _as_set(pts) == _as_set([(0.285, 0.12), (-0.285, 0.12), (0.285, -0.12), (-0.285, -0.12)])
    assert max_slot_count((1.2, 0.8), (0.03,) * 4, 0.5) == 4


def test_absurd_counts_are_capped():
    pts = slot_points((3.0, 1.0), NO_PADDING, 10**12, 0.5, 0.8)
    assert pts.shape == (12, 2)  # 2 * floor(3.0 / 0.5)


def test_floor_of_the_slot_count_is_guarded_against_round_off():
    """1.14 - 2 * 0.07 is 0.9999999999999999: still 2 slots of 0.5 per row, not 1."""
    assert (1.14 - 0.07 - 0.07) / 0.5 < 2.0  # the round-off this guards against
    assert max_slot_count((1.14, 1.0), (0.07, 0.07, 0.0, 0.0), 0.5) == 4
    assert max_slot_count((1.5, 1.0), NO_PADDING, 0.5) == 6


def test_asymmetric_paddings_shift_the_slots():
    """Slots are centred on the padded region, not on the support (x+ padding 0.2 -> -0.1)."""
    plain = slot_points((3.0, 1.0), NO_PADDING, 4, 0.5, 0.8)
    padded = slot_points((3.2, 1.0), (0.2, 0.0, 0.0, 0.0), 4, 0.5, 0.8)
    assert padded == pytest.approx(plain - [0.1, 0.0])


def test_our_kitchen_island_fits_four_plates():
    """The default knowledge: 0.8 x 2.45 island, 0.03 paddings -> plates at (+-0.195, +-0.4)."""
    ts = Knowledge.default().table_setting("kitchen_island_surface", "plate")
    pts = slot_points(
        (0.8, 2.45), ts.paddings, 4, ts.min_slot_size_m, ts.max_slot_size_m, ts.preferred_side
    )
    expected = [(0.195, 0.4), (0.195, -0.4), (-0.195, 0.4), (-0.195, -0.4)]
    assert _as_set(pts) == _as_set(expected)
    assert max_slot_count((0.8, 2.45), ts.paddings, ts.min_slot_size_m) == 12
    # plate discs stay on the island (|x| + plate radius < 0.4) and rows do not overlap
    assert np.all(np.abs(pts[:, 0]) + 0.13 < 0.4)
    assert np.all(2 * np.abs(pts[:, 0]) > 0.26 + 0.1)


def test_slot_points_are_read_only():
    pts = slot_points((3.0, 1.0), NO_PADDING, 2, 0.5, 0.8)
    with pytest.raises(ValueError):
        pts[0, 0] = 1.0


def test_slot_points_input_errors():
    with pytest.raises(InvalidInputError, match=">= 1"):
        slot_points((3.0, 1.0), NO_PADDING, 0, 0.5, 0.8)
    with pytest.raises(InvalidInputError):
        slot_points((3.0, 1.0), NO_PADDING, 2.5, 0.5, 0.8)
    with pytest.raises(InvalidInputError):
        slot_points((3.0, 1.0), NO_PADDING, True, 0.5, 0.8)
    with pytest.raises(UnknownNameError):
        slot_points((3.0, 1.0), NO_PADDING, 2, 0.5, 0.8, "left")
    with pytest.raises(InvalidInputError, match="no room"):
        slot_points((1.0, 1.0), (0.5, 0.5, 0.0, 0.0), 2, 0.5, 0.8)
    with pytest.raises(InvalidInputError, match="no slot"):
        slot_points((0.4, 0.3), NO_PADDING, 2, 0.5, 0.8)
    with pytest.raises(InvalidInputError, match="narrower"):
        slot_points((3.0, 0.4), NO_PADDING, 2, 0.5, 0.8)
    with pytest.raises(InvalidInputError):
        slot_points((3.0, 1.0), (0.0, 0.0, 0.0), 2, 0.5, 0.8)
    with pytest.raises(InvalidInputError):
        slot_points((3.0, 1.0), (0.0, -0.1, 0.0, 0.0), 2, 0.5, 0.8)


@given(
    st.floats(0.6, 4.0),
    st.floats(0.6, 4.0),
    st.integers(1, 40),
    st.sampled_from(["+", "-"]),
)
def test_slot_invariants(sx, sy, n, side):
    """Slots lie inside the support, count = min(N, N_max), rows split ceil / floor."""
    pts = slot_points((sx, sy), NO_PADDING, n, 0.5, 0.8, side)
    n_max = max_slot_count((sx, sy), NO_PADDING, 0.5)
    assert len(pts) == min(n, n_max)
    assert np.all(np.abs(pts[:, 0]) <= sx / 2 + 1e-9) and np.all(np.abs(pts[:, 1]) <= sy / 2 + 1e-9)
    short = 1 if sx >= sy else 0
    preferred = pts[:, short] > 0 if side == "+" else pts[:, short] < 0
    assert preferred.sum() == math.ceil(len(pts) / 2)


def test_support_points_to_world():
    pts = np.array([[1.0, 0.0], [0.0, 2.0]])
    world = support_points_to_world(pts, (5.0, 3.0), math.pi / 2)
    assert world == pytest.approx(np.array([[5.0, 4.0], [3.0, 3.0]]))


# --- slot field ------------------------------------------------------------------------------


def _grid(res=0.01, lo=-1.0, hi=1.0):
    c = np.arange(lo + res / 2, hi, res)
    return c[None, :], c[:, None]


def test_slot_field_discs_on_a_grid():
    xs, ys = _grid()
    pts = np.array([[0.4, 0.25], [-0.4, -0.25]])
    f = slot_field(xs, ys, pts, 0.03)
    assert f.shape == (ys.shape[0], xs.shape[1])
    assert set(np.unique(f)) == {0.0, 1.0}
    # each disc of radius 3 cells holds about pi * 9 cells
    assert 2 * 24 <= f.sum() <= 2 * 36
    col = np.argmin(np.abs(xs[0] - 0.405))
    row = np.argmin(np.abs(ys[:, 0] - 0.255))
    assert f[row, col] == 1.0
    assert f[np.argmin(np.abs(ys[:, 0] - 0.0)), np.argmin(np.abs(xs[0] - 0.0))] == 0.0


def test_slot_field_boundary_is_inclusive():
    f = slot_field(np.array([[0.0, 0.03, 0.031]]), np.array([[0.0]]), [[0.0, 0.0]], 0.03)
    assert f.tolist() == [[1.0, 1.0, 0.0]]


@settings(max_examples=40)
@given(
    st.lists(st.tuples(st.floats(-1.2, 1.2), st.floats(-1.2, 1.2)), min_size=0, max_size=6),
    st.floats(0.0, 0.3),
)
def test_slot_field_open_mesh_matches_the_dense_path(points, radius):
    """The bounding-box fast path gives exactly the all-cells computation."""
    xs, ys = _grid(0.05)
    fast = slot_field(xs, ys, points, radius)
    dense = slot_field(
        np.broadcast_to(xs, fast.shape), np.broadcast_to(ys, fast.shape), points, radius
    )
    assert np.array_equal(fast, dense)
    flat = slot_field(
        np.broadcast_to(xs, fast.shape).ravel(),
        np.broadcast_to(ys, fast.shape).ravel(),
        points,
        radius,
    )
    assert np.array_equal(flat, fast.ravel())


def test_slot_field_input_errors():
    xs, ys = _grid(0.1)
    with pytest.raises(InvalidInputError):
        slot_field(xs, ys, [[0.0, 0.0, 0.0]], 0.03)
    with pytest.raises(InvalidInputError):
        slot_field(xs, ys, [[0.0, 0.0]], -0.1)
    with pytest.raises(InvalidInputError):
        slot_field(np.zeros(3), np.zeros(4), [[0.0, 0.0]], 0.1)
