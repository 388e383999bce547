"""Support-aligned orientations and their samples (reference 8.2, 3.5, 14)."""

from __future__ import annotations

import math

import pytest

from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.knowledge import Knowledge
from spatial_designators.relations.orientation import (
    edge_yaw,
    placed_object_yaws,
    support_aligned_yaw,
    yaw_offsets,
)

TEN_DEG = math.pi / 18


def test_edge_yaws():
    """front 0, back pi, left 1.5 pi, right pi/2: the x axis points from the edge inwards."""
    assert edge_yaw("front") == 0.0
    assert edge_yaw("back") == pytest.approx(math.pi)
    assert edge_yaw("left") == pytest.approx(1.5 * math.pi)
    assert edge_yaw("right") == pytest.approx(0.5 * math.pi)
    with pytest.raises(UnknownNameError, match="front"):
        edge_yaw("top")


@pytest.mark.parametrize(
    ("samples", "expected"),
    [
        (1, [0.0]),
        (2, [0.0]),
        (3, [0.0, TEN_DEG, -TEN_DEG]),
        (4, [0.0, TEN_DEG, -TEN_DEG]),
        (5, [0.0, TEN_DEG, -TEN_DEG, 2 * TEN_DEG, -2 * TEN_DEG]),
    ],
)
def test_yaw_offsets_counts(samples, expected):
    """Reference 3.5 / 14: samples 1->1, 2->1, 3->3, 4->3, 5->5 offsets [0, +s, -s, ...]."""
    assert yaw_offsets(samples, TEN_DEG) == pytest.approx(expected)


def test_support_aligned_yaw_from_the_reference_objects_edge():
    """A plate near the front edge of an unrotated 2 x 1 support: yaw 0; near the back: pi."""
    support = ((0.0, 0.0), 0.0, (2.0, 1.0))
    assert support_aligned_yaw((-0.9, 0.0), *support) == pytest.approx(0.0)
    assert abs(support_aligned_yaw((0.9, 0.1), *support)) == pytest.approx(math.pi)
    assert support_aligned_yaw((0.2, -0.4), *support) == pytest.approx(math.pi / 2)
    assert support_aligned_yaw((0.2, 0.4), *support) == pytest.approx(-math.pi / 2)  # 1.5 pi


def test_support_aligned_yaw_adds_the_support_yaw():
    """A support turned by 30 degrees: the right-edge yaw is 30 + 90 degrees."""
    yaw = math.radians(30)
    c, s = math.cos(yaw), math.sin(yaw)
    ref = (c * 0.2 - s * (-0.4), s * 0.2 + c * (-0.4))  # support point (0.2, -0.4)
    assert support_aligned_yaw(ref, (0.0, 0.0), yaw, (2.0, 1.0)) == pytest.approx(math.radians(120))


def test_fork_yaws_with_the_thesis_knowledge():
    """Fork: orientation matters -> base, +10, -10 degrees (samples 4, step pi/18)."""
    kb = Knowledge.default()
    fork = kb.object_type("fork")
    s = kb.settings
    yaws = placed_object_yaws(
        math.pi / 2,
        s.relation_orientation_samples,
        s.relation_orientation_step_rad,
        orientation_matters=fork.orientation_matters,
        rotationally_symmetric=fork.rotationally_symmetric,
    )
    assert yaws == pytest.approx([math.pi / 2, math.pi / 2 + TEN_DEG, math.pi / 2 - TEN_DEG])


def test_symmetric_or_indifferent_objects_keep_yaw_zero():
    kb = Knowledge.default()
    for name in ("plate", "mug", "cup", "bowl", "spoon"):
        info = kb.object_type(name)
        yaws = placed_object_yaws(
            1.0,
            4,
            TEN_DEG,
            orientation_matters=info.orientation_matters,
            rotationally_symmetric=info.rotationally_symmetric,
        )
        assert yaws == [0.0], name
    assert placed_object_yaws(
        1.0, 4, TEN_DEG, orientation_matters=True, rotationally_symmetric=True
    ) == [0.0]


def test_yaws_are_wrapped():
    yaws = placed_object_yaws(math.pi, 4, TEN_DEG, orientation_matters=True)
    assert all(-math.pi < y <= math.pi for y in yaws)
    assert yaws[0] == pytest.approx(math.pi)
    assert yaws[1] == pytest.approx(-math.pi + TEN_DEG)


def test_yaws_validate_their_inputs():
    with pytest.raises(InvalidInputError):
        placed_object_yaws(0.0, 0, TEN_DEG, orientation_matters=True)
    with pytest.raises(InvalidInputError):
        placed_object_yaws(float("nan"), 4, TEN_DEG, orientation_matters=True)
