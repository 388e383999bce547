"""The placed object's true footprint and the frame positions that keep it on a support."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.relations.footprint import (
    allowed_frame_box,
    disc,
    placed_footprint,
    placed_yaws,
    rectangle,
)
from spatial_designators.world import Surface, load_scene

TABLE = Surface("t_surface", (1.0, 2.0), math.pi / 6, (1.2, 0.8), 0.75)


def test_a_disc_has_the_same_extents_at_every_yaw():
    d = disc(0.13, (0.02, 0.0))
    for yaw in np.linspace(-math.pi, math.pi, 13):
        xmin, xmax, ymin, ymax = d.extents_at(yaw)
        assert xmax - xmin == pytest.approx(0.26) and ymax - ymin == pytest.approx(0.26)
    assert d.extents_at(0.0) == pytest.approx((-0.11, 0.15, -0.13, 0.13))
    assert d.reach_m == pytest.approx(0.15)


def test_a_rectangle_turned_by_a_quarter_swaps_its_extents():
    r = rectangle((0.2, 0.04))
    assert r.extents_at(0.0) == pytest.approx((-0.1, 0.1, -0.02, 0.02))
    assert r.extents_at(math.pi / 2) == pytest.approx((-0.02, 0.02, -0.1, 0.1))
    turned = r.extents_at(math.radians(10))
    assert turned[1] == pytest.approx(0.1 * math.cos(0.1745329) + 0.02 * math.sin(0.1745329))


def test_a_plate_keeps_its_radius_from_the_edges_of_a_rotated_table():
    """Half-size (0.6 - 0.13, 0.4 - 0.13), not the old half-diagonal 0.184 m."""
    box = allowed_frame_box(TABLE, disc(0.13), [0.0, 1.0, 2.0])
    assert box.half_size_xy_m == pytest.approx((0.47, 0.27))
    assert box.centre_xy_in_world == pytest.approx(TABLE.center_xy_in_world)
    assert box.yaw_rad == TABLE.yaw_rad and not box.empty


def test_an_offset_footprint_shifts_the_allowed_box():
    box = allowed_frame_box(TABLE, disc(0.1, (0.05, 0.0)), [TABLE.yaw_rad])
    # in the table frame the disc's centre is 0.05 m ahead of the frame: frame x in
    # [-0.6 + 0.1 - 0.05, 0.6 - 0.1 - 0.05]
    assert box.half_size_xy_m == pytest.approx((0.5, 0.3))
    c, s = math.cos(TABLE.yaw_rad), math.sin(TABLE.yaw_rad)
    expected = (1.0 - 0.05 * c, 2.0 - 0.05 * s)
    assert box.centre_xy_in_world == pytest.approx(expected)


def test_an_aligned_fork_keeps_only_its_half_width_from_the_side_edges():
    fork = rectangle((0.2, 0.03))
    yaws = [TABLE.yaw_rad + d for d in (0.0, math.radians(10), -math.radians(10))]
    hx, hy = allowed_frame_box(TABLE, fork, yaws).half_size_xy_m
    ten = math.radians(10)
    assert hx == pytest.approx(0.6 - (0.1 * math.cos(ten) + 0.015 * math.sin(ten)))
    assert hy == pytest.approx(0.4 - (0.1 * math.sin(ten) + 0.015 * math.cos(ten)))
    assert hy > 0.4 - 0.5 * math.hypot(0.2, 0.03)  # tighter than the half diagonal


def test_a_surface_too_small_for_the_footprint_gives_an_empty_box():
    stool = Surface("stool_surface", (0.0, 0.0), 0.0, (0.2, 0.2), 0.5)
    assert allowed_frame_box(stool, disc(0.13), [0.0]).empty
    assert not allowed_frame_box(stool, disc(0.09), [0.0]).empty


@pytest.fixture(scope="module")
def kitchen():
    scene = {
        "environment": "kitchen",
        "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}],
    }
    with load_scene(scene, visual_shapes=False) as w:
        yield w


def test_placed_footprints_and_yaws_follow_the_knowledge(kitchen):
    reasoner = SpatialReasoner(kitchen)
    ctx = reasoner.context
    island = kitchen.surface("kitchen_island_surface")
    plate = reasoner.location("((near plate-1) (for plate-2))")
    shape = placed_footprint(ctx, ctx.placed(plate))
    assert shape.is_round and shape.radius_m == pytest.approx(0.13, abs=1e-6)
    assert placed_yaws(ctx, plate, island) == [0.0]
    fork = reasoner.location("((left-of plate-1) (for fork-1))")
    shape = placed_footprint(ctx, ctx.placed(fork))
    assert not shape.is_round
    yaws = placed_yaws(ctx, fork, island)
    assert len(yaws) == 3  # the edge's yaw and +-10 degrees
    alone = reasoner.location("((on kitchen_island_surface) (for fork-1))")
    assert len(placed_yaws(ctx, alone, island)) == 12  # four edges, three samples each
    default = reasoner.location("((near plate-1))")
    assert placed_footprint(ctx, ctx.placed(default)).radius_m == pytest.approx(0.05)
