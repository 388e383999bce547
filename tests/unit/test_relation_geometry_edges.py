"""Closest edge (5.1), the relation-axis table (5.2), the directional field (5.3), viewpoints."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.relations.geometry import (
    closest_edge,
    directional_field,
    relation_axis,
    to_support_frame,
)
from spatial_designators.relations.viewpoint import viewpoint_axis

SUPPORT_2X1 = ((0.0, 0.0), 0.0, (2.0, 1.0))


def _field_at(x, y, **kw):
    args = {"ref_xy": (0.0, 0.0), "frame_yaw_rad": 0.0, "axis": "y", "predicate": ">"}
    args.update(kw)
    return float(directional_field(np.array(x), np.array(y), **args))


# --- closest edge ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("point", "edge"),
    [
        ((0.9, 0.1), "back"),
        ((0.5, 0.3), "left"),
        ((-0.9, -0.1), "front"),
        ((-0.5, -0.3), "right"),
        ((0.0, 0.0), "right"),
        ((0.6, 0.4), "left"),
    ],
)
def test_closest_edge_worked_examples(point, edge):
    """Reference 14: a 2 x 1 support at identity (dx=1, dy=0.5, rx=2, ry=1)."""
    assert closest_edge(point, *SUPPORT_2X1) == edge


def test_closest_edge_ties_go_to_left_right():
    """(dx - x) rx == (dy - y) ry picks the left/right edge (strict <)."""
    # back-left: (1 - 0.75) * 2 = 0.5 == (0.5 - 0.0) * 1 would need y=0; use y=0.25 ->
    # (1 - x) * 2 == 0.25  <=> x = 0.875
    assert closest_edge((0.875, 0.25), *SUPPORT_2X1) == "left"
    assert closest_edge((0.876, 0.25), *SUPPORT_2X1) == "back"
    assert closest_edge((-0.875, -0.25), *SUPPORT_2X1) == "right"
    assert closest_edge((-0.876, -0.25), *SUPPORT_2X1) == "front"


def test_closest_edge_zero_counts_as_front_right():
    """x = 0 is on the front side, y = 0 on the right side."""
    assert closest_edge((0.0, -0.49), *SUPPORT_2X1) == "right"
    # y = 0, x close to the front: front wins against the right edge
    assert closest_edge((-0.9, 0.0), *SUPPORT_2X1) == "front"
    assert closest_edge((0.9, 0.0), *SUPPORT_2X1) == "back"


def test_closest_edge_prefers_long_edges_of_tall_support():
    """With the support long along y, the ratio inflates the distance to the short (y) edges."""
    tall = ((0.0, 0.0), 0.0, (1.0, 2.0))
    assert closest_edge((0.1, 0.9), *tall) == "left"
    assert closest_edge((0.1, 0.6), *tall) == "back"  # (0.5-0.1)*1 < (1-0.6)*2


def test_closest_edge_square_support():
    """Equal dims: plain nearest edge."""
    sq = ((0.0, 0.0), 0.0, (1.0, 1.0))
    assert closest_edge((0.4, 0.1), *sq) == "back"
    assert closest_edge((0.1, 0.4), *sq) == "left"


def test_closest_edge_in_a_rotated_and_shifted_support():
    """Edges are named in the support frame: a support turned by 90 degrees at (5, 3)."""
    centre, yaw, size = (5.0, 3.0), math.pi / 2, (2.0, 1.0)
    # support x (its back) points along world +y
    assert closest_edge((5.0, 3.9), centre, yaw, size) == "back"
    assert closest_edge((5.0, 2.1), centre, yaw, size) == "front"
    # support y (its left) points along world -x
    assert closest_edge((4.6, 3.1), centre, yaw, size) == "left"
    assert closest_edge((5.4, 3.1), centre, yaw, size) == "right"


@given(
    st.floats(-0.99, 0.99),
    st.floats(-0.49, 0.49),
    st.floats(-math.pi, math.pi),
    st.floats(-5, 5),
    st.floats(-5, 5),
)
def test_closest_edge_is_invariant_under_moving_the_support(x, y, yaw, cx, cy):
    """Moving support and point together (rigidly) never changes the edge (up to round-off)."""
    # stay away from the decision boundaries, where round-off may flip the answer
    rx_dist = (1 - abs(x)) * 2
    ry_dist = 0.5 - abs(y)
    if abs(rx_dist - ry_dist) < 1e-6 or abs(x) < 1e-6 or abs(y) < 1e-6:
        return
    expected = closest_edge((x, y), *SUPPORT_2X1)
    c, s = math.cos(yaw), math.sin(yaw)
    world = (cx + c * x - s * y, cy + s * x + c * y)
    assert closest_edge(world, (cx, cy), yaw, (2.0, 1.0)) == expected
    u, v = to_support_frame(world, (cx, cy), yaw)
    assert (u, v) == pytest.approx((x, y), abs=1e-9)


def test_closest_edge_rejects_bad_input():
    with pytest.raises(InvalidInputError):
        closest_edge((0, 0), (0, 0), 0.0, (0.0, 1.0))
    with pytest.raises(InvalidInputError):
        closest_edge((float("nan"), 0), (0, 0), 0.0, (1.0, 1.0))
    with pytest.raises(InvalidInputError):
        closest_edge((0, 0), (0, 0), float("inf"), (1.0, 1.0))


# --- relation axes ---------------------------------------------------------------------------

TABLE_5_2 = {
    "front": {
        "left-of": ("y", ">"),
        "right-of": ("y", "<"),
        "behind": ("x", ">"),
        "in-front-of": ("x", "<"),
    },
    "back": {
        "left-of": ("y", "<"),
        "right-of": ("y", ">"),
        "behind": ("x", "<"),
        "in-front-of": ("x", ">"),
    },
    "right": {
        "left-of": ("x", "<"),
        "right-of": ("x", ">"),
        "behind": ("y", ">"),
        "in-front-of": ("y", "<"),
    },
    "left": {
        "left-of": ("x", ">"),
        "right-of": ("x", "<"),
        "behind": ("y", "<"),
        "in-front-of": ("y", ">"),
    },
}


@pytest.mark.parametrize(
    ("edge", "relation"), [(e, r) for e, row in TABLE_5_2.items() for r in row]
)
def test_relation_axis_table_5_2(edge, relation):
    """Every cell of the reference table 5.2."""
    assert relation_axis(relation, edge) == TABLE_5_2[edge][relation]


def test_relation_axis_opposites_share_an_axis_with_opposite_predicates():
    for edge in TABLE_5_2:
        for a, b in (("left-of", "right-of"), ("behind", "in-front-of")):
            (ax_a, p_a), (ax_b, p_b) = relation_axis(a, edge), relation_axis(b, edge)
            assert ax_a == ax_b and p_a != p_b


def test_relation_axis_unknown_names_list_the_valid_ones():
    with pytest.raises(UnknownNameError) as e:
        relation_axis("lft-of", "front")
    assert "left-of" in str(e.value) and "in-front-of" in str(e.value)
    assert "did you mean 'left-of'" in str(e.value)
    with pytest.raises(UnknownNameError, match="front"):
        relation_axis("left-of", "top")


# --- directional field -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("point", "value"),
    [((1, 1), 0.70711), ((0, 1), 1.0), ((0.5, 2), 0.97014), ((0, -1), 0.0), ((1, 0.1), 0.0995)],
)
def test_field_worked_examples(point, value):
    """Reference 14: ref at origin, identity frame, axis Y, predicate >, threshold 0."""
    assert _field_at(*point) == pytest.approx(value, abs=5e-5)


def test_field_threshold_cuts_shallow_angles():
    """(1, 0.1) has |cos| 0.0995: kept with threshold 0 (2012), cut with 0.2 (HEAD)."""
    assert _field_at(1, 0.1, threshold=0.0) > 0.099
    assert _field_at(1, 0.1, threshold=0.2) == 0.0
    assert _field_at(1, 1, threshold=0.2) == pytest.approx(math.sqrt(0.5))


def test_field_is_zero_at_the_reference_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert _field_at(0, 0) == 0.0
        assert _field_at(2, 3, ref_xy=(2, 3)) == 0.0


def test_field_at_subnormal_offsets_stays_in_range_without_warnings():
    """Offsets so small that their squares underflow still give values in [0, 1]."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = _field_at(0.0, 1e-200)
        assert v == 1.0
        assert 0.0 <= _field_at(1e-200, 1e-200) <= 1.0
        assert _field_at(0.0, -1e-200) == 0.0


def test_field_broadcasts_an_open_mesh():
    """xs (1, C) and ys (R, 1) give (R, C); rows are y."""
    xs = np.linspace(-1, 1, 5)[None, :]
    ys = np.linspace(-1, 1, 3)[:, None]
    f = directional_field(xs, ys, (0, 0), 0.0, "x", "<")
    assert f.shape == (3, 5)
    assert np.all(f[:, 3:] == 0) and np.all(f[:, :2] > 0)
    assert f[1, 0] == 1.0 and f[1, 2] == 0.0


def test_field_uses_the_frame_yaw():
    """A frame turned by 90 degrees: its y axis is world -x."""
    yaw = math.pi / 2
    assert _field_at(-1, 0, frame_yaw_rad=yaw) == pytest.approx(1.0)
    assert _field_at(1, 0, frame_yaw_rad=yaw) == 0.0
    # exactly on the boundary line: no round-off residue
    assert _field_at(0, 1, frame_yaw_rad=yaw) == 0.0


def test_field_keeps_float32():
    xs = np.zeros((1, 4), np.float32)
    ys = np.ones((2, 1), np.float32)
    assert directional_field(xs, ys, (0, 0), 0.0, "y", ">").dtype == np.float32
    assert directional_field(xs.astype(float), ys, (0, 0), 0.0, "y", ">").dtype == np.float64


@given(
    st.floats(-3, 3),
    st.floats(-3, 3),
    st.floats(-math.pi, math.pi),
    st.sampled_from(["x", "y"]),
)
def test_field_halves_are_complementary(x, y, yaw, axis):
    """The '>' and '<' fields are in [0, 1], never both non-zero, and sum to |cos|."""
    pos = _field_at(x, y, frame_yaw_rad=yaw, axis=axis, predicate=">")
    neg = _field_at(x, y, frame_yaw_rad=yaw, axis=axis, predicate="<")
    assert 0.0 <= pos <= 1.0 and 0.0 <= neg <= 1.0
    assert pos == 0.0 or neg == 0.0
    m = math.hypot(x, y)
    if m > 1e-9:
        c = (
            math.cos(yaw) * x + math.sin(yaw) * y
            if axis == "x"
            else -math.sin(yaw) * x + math.cos(yaw) * y
        )
        assert pos + neg == pytest.approx(abs(c) / m, abs=1e-9)


def test_field_rejects_bad_options():
    with pytest.raises(UnknownNameError):
        _field_at(1, 1, axis="z")
    with pytest.raises(UnknownNameError):
        _field_at(1, 1, predicate=">=")
    with pytest.raises(InvalidInputError):
        _field_at(1, 1, threshold=1.5)
    with pytest.raises(InvalidInputError):
        directional_field(np.zeros(3), np.zeros(4), (0, 0), 0.0, "x", ">")


# --- explicit viewpoint ----------------------------------------------------------------------


def _seen(relation, viewer, point, ref=(0.0, 0.0)):
    yaw, axis, pred = viewpoint_axis(relation, viewer, ref)
    return _field_at(*point, ref_xy=ref, frame_yaw_rad=yaw, axis=axis, predicate=pred)


# viewer position -> the world direction (unit offset from the reference) of its left, and
# of "behind" (away from the viewer)
VIEWERS = {
    "viewer at -x": ((-2.0, 0.0), (0.0, 1.0), (1.0, 0.0)),
    "viewer at +x": ((2.0, 0.0), (0.0, -1.0), (-1.0, 0.0)),
    "viewer at -y": ((0.0, -2.0), (-1.0, 0.0), (0.0, 1.0)),
    "viewer at +y": ((0.0, 2.0), (1.0, 0.0), (0.0, -1.0)),
}


@pytest.mark.parametrize("name", list(VIEWERS))
def test_viewpoint_relations_from_each_side(name):
    """The viewer faces the reference: left-of is the viewer's left, behind is away from it."""
    viewer, left, away = VIEWERS[name]
    right = (-left[0], -left[1])
    towards = (-away[0], -away[1])
    assert _seen("left-of", viewer, left) == pytest.approx(1.0)
    assert _seen("left-of", viewer, right) == 0.0
    assert _seen("right-of", viewer, right) == pytest.approx(1.0)
    assert _seen("right-of", viewer, left) == 0.0
    assert _seen("behind", viewer, away) == pytest.approx(1.0)
    assert _seen("behind", viewer, towards) == 0.0
    assert _seen("in-front-of", viewer, towards) == pytest.approx(1.0)
    assert _seen("in-front-of", viewer, away) == 0.0
    # in front of the reference means between it and the viewer
    assert _seen("in-front-of", viewer, (viewer[0] / 2, viewer[1] / 2)) == pytest.approx(1.0)


def test_viewpoint_with_a_shifted_reference():
    """Viewer at (1, 1) looking at (3, 1) (facing +x): its left is +y of the reference."""
    yaw, axis, pred = viewpoint_axis("left-of", (1.0, 1.0), (3.0, 1.0))
    assert yaw == pytest.approx(0.0)
    assert (axis, pred) == ("y", ">")
    assert _seen("left-of", (1.0, 1.0), (3.0, 2.0), ref=(3.0, 1.0)) == pytest.approx(1.0)


def test_viewpoint_matches_the_front_edge_rule():
    """A viewer in front of an unrotated support sees what the front-edge rule says."""
    for relation in ("left-of", "right-of", "behind", "in-front-of"):
        yaw, axis, pred = viewpoint_axis(relation, (-3.0, 0.0), (0.0, 0.0))
        assert yaw == 0.0
        assert (axis, pred) == relation_axis(relation, "front")


def test_viewpoint_rejects_a_viewer_on_the_reference():
    with pytest.raises(InvalidInputError, match="line of sight"):
        viewpoint_axis("left-of", (1.0, 2.0), (1.0, 2.0))
    with pytest.raises(UnknownNameError):
        viewpoint_axis("above", (0.0, 0.0), (1.0, 0.0))
