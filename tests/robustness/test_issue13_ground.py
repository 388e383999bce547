"""Issue 13: what a placed object really rests on (a hob in a counter, a step), and seats.

Scenes (``tests/data/issue13/``), every expected answer computed here from their geometry:

* ``counter_with_hob.urdf``: ``counter_surface`` is ONE box standing on the floor over
  x [0, 1.6] m, y [0, 0.6] m, top at 0.90 m. ``counter_hob`` (not a surface: its name does not
  end in ``_surface``) is a 0.6 x 0.5 x 0.004 m box over x [1.0, 1.6] m, y [0.05, 0.55] m,
  top at 0.903 m, 3 mm above the counter's. The counter's region is its whole box, hob
  included; a cup (disc of radius 0.04 m) clear of the hob has its centre at x <= 0.96 m
  (the strips beside the hob, 5 cm wide, are narrower than the cup).
* ``uneven_counter.urdf``: ONE link ``counter_surface`` with two boxes: x [0, 0.8] m, top at
  0.90 m, and x [0.8, 1.6] m, top at 0.908 m, both y [0, 0.6] m. The tops differ by 8 mm, less
  than the 1 cm band that makes one surface, so the region is the 1.6 x 0.6 m union with a step
  at x = 0.8 m: a cup whose footprint straddles the step would rest on the step's edge, tilted.
* ``round_table.urdf``: the disc of radius 0.45 m around (0.3, -0.2) m, top at 0.72 m.
* ``l_counter.urdf``: the L of box A (x [0, 2.0], y [0, 0.6] m) and box B (x [0, 0.6],
  y [0.6, 2.0] m), top at 0.90 m; its bounding square [0, 2]^2 less the corner x, y > 0.6 m.

The support check casts rays :data:`PROBE_INSET_M` inside a footprint's outline: a footprint
reaching less than that over the step may go unseen, so the checks below allow that much.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.errors import DesignatorResolutionError
from spatial_designators.world import load_scene
from spatial_designators.world.regions import SURFACE_BAND_M

DATA = Path(__file__).resolve().parent.parent / "data" / "issue13"

#: cup.urdf: a cylinder of radius 0.04 m and height 0.1 m, its frame at the centre.
CUP_RADIUS_M = 0.04
CUP_HALF_HEIGHT_M = 0.05
#: plate.urdf: a cylinder of radius 0.13 m and height 0.02 m, its frame at the centre.
PLATE_RADIUS_M = 0.13
PLATE_HALF_HEIGHT_M = 0.01

REST_TOLERANCE_M = 0.005
EXACT_REST_M = 1e-3
INSIDE_TOLERANCE_M = 1e-3
#: The support check's rays lie 2 mm inside the footprint; 1 mm more for round-off.
PROBE_INSET_M = 0.003

COUNTER = (0.0, 0.0, 1.6, 0.6)  # xmin, ymin, xmax, ymax, m
COUNTER_TOP_M = 0.90
HOB = (1.0, 0.05, 1.6, 0.55)
HOB_TOP_M = 0.903

STEP_X_M = 0.8
LOW_TOP_M = 0.90
HIGH_TOP_M = 0.908

TABLE_CENTER_XY = (0.3, -0.2)
TABLE_RADIUS_M = 0.45
TABLE_TOP_M = 0.72
L_SQUARE = (0.0, 0.0, 2.0, 2.0)
L_NOTCH_CORNER_XY = (0.6, 0.6)  # the missing corner is x > 0.6 and y > 0.6
L_TOP_M = 0.90


def distance_to_box(x: float, y: float, box: tuple[float, float, float, float]) -> float:
    """Distance (m) from (x, y) to the axis-aligned box; 0 inside it."""
    xmin, ymin, xmax, ymax = box
    return math.hypot(max(xmin - x, 0.0, x - xmax), max(ymin - y, 0.0, y - ymax))


def disc_in_box(x: float, y: float, r: float, box: tuple[float, float, float, float]) -> bool:
    """Whether the disc of radius r at (x, y) lies in the box (within 1 mm), m."""
    xmin, ymin, xmax, ymax = box
    tol = INSIDE_TOLERANCE_M
    return xmin + r - tol <= x <= xmax - r + tol and ymin + r - tol <= y <= ymax - r + tol


def disc_on_l(x: float, y: float, r: float) -> bool:
    """Whether the disc lies on the L: in its bounding square, r from the missing corner, m."""
    cx, cy = L_NOTCH_CORNER_XY
    to_notch = math.hypot(max(cx - x, 0.0), max(cy - y, 0.0))  # distance to x, y >= 0.6
    return disc_in_box(x, y, r, L_SQUARE) and to_notch >= r - INSIDE_TOLERANCE_M


def disc_on_table(x: float, y: float, r: float) -> bool:
    """Whether the disc lies on the round table's disc (within 1 mm), m."""
    reach = math.hypot(x - TABLE_CENTER_XY[0], y - TABLE_CENTER_XY[1]) + r
    return reach <= TABLE_RADIUS_M + INSIDE_TOLERANCE_M


def straddles_step(x: float) -> bool:
    """Whether a cup centred at x (m) reaches over the step by more than the probe inset."""
    left, right = x - CUP_RADIUS_M, x + CUP_RADIUS_M
    return left < STEP_X_M - PROBE_INSET_M and right > STEP_X_M + PROBE_INSET_M


def rejection_reasons(description: str, reasoner: SpatialReasoner) -> tuple[dict[str, int], str]:
    """The reasons counted by the error of an unresolvable designator, and its message."""
    with pytest.raises(DesignatorResolutionError) as caught:
        reasoner.resolve(description)
    return caught.value.rejection_reasons, str(caught.value)


# --- the hob: no cup rests on a link that is not a surface --------------------------------------


@pytest.fixture(scope="module")
def hob_world():
    scene = {"environment": str(DATA / "counter_with_hob.urdf")}
    with load_scene(scene, visual_shapes=False) as world:
        assert set(world.surfaces) == {"counter_surface"}  # the scene: the hob is no surface
        yield world


def test_cups_on_the_counter_stay_off_the_hob(hob_world):
    """30 cups: none overlaps the hob's rectangle, each on the counter, resting at 0.90 m."""
    result = SpatialReasoner(hob_world, seed=0).resolve("((on counter_surface) (for cup-1))", n=30)
    assert len(result.solutions) == 30
    for placement in result.solutions:
        pose = placement.pose_in_world
        assert placement.support == "counter_surface", (pose, placement.support)
        gap = distance_to_box(pose.x, pose.y, HOB)
        assert gap >= CUP_RADIUS_M - INSIDE_TOLERANCE_M, (pose, f"{gap:.4f} m from the hob")
        assert disc_in_box(pose.x, pose.y, CUP_RADIUS_M, COUNTER), (pose, "off the counter")
        bottom = pose.z - CUP_HALF_HEIGHT_M
        assert abs(bottom - COUNTER_TOP_M) <= REST_TOLERANCE_M, (pose, bottom)


@pytest.mark.parametrize(
    "xy",
    [(1.3, 0.3), (0.98, 0.3), (1.55, 0.5)],
    ids=["over-the-hob", "half-on-the-hob", "hob-corner"],
)
def test_a_given_pose_over_the_hob_is_rejected_as_not_a_surface(hob_world, xy):
    """(pose P) with the cup's footprint on the hob: 'rests on counter_hob, not a surface'."""
    x, y = xy
    assert distance_to_box(x, y, HOB) < CUP_RADIUS_M - PROBE_INSET_M  # the scene: on the hob
    z = COUNTER_TOP_M + CUP_HALF_HEIGHT_M
    reasoner = SpatialReasoner(hob_world, seed=0)
    reasons, message = rejection_reasons(
        f"((pose ({x} {y} {z:.3f})) (on counter_surface) (for cup-1))", reasoner
    )
    assert any("counter_hob" in k and "not a surface" in k for k in reasons), reasons
    assert "counter_hob" in message, message


def test_a_given_pose_beside_the_hob_is_honoured(hob_world):
    """The control: the same designator at (0.4, 0.3) m, clear of the hob, is that pose."""
    z = COUNTER_TOP_M + CUP_HALF_HEIGHT_M
    reasoner = SpatialReasoner(hob_world, seed=0)
    placement = reasoner.resolve(f"((pose (0.4 0.3 {z:.3f})) (on counter_surface) (for cup-1))")
    assert placement.solutions[0].pose_in_world.position == pytest.approx((0.4, 0.3, z), abs=1e-6)


# --- the step: not flat across it, each half at its own height ----------------------------------


@pytest.fixture(scope="module")
def uneven_world():
    with load_scene({"environment": str(DATA / "uneven_counter.urdf")}, visual_shapes=False) as w:
        assert HIGH_TOP_M - LOW_TOP_M < SURFACE_BAND_M  # the scene: one surface of two boxes
        surface = w.surfaces["counter_surface"]
        assert surface.shape == "union" and len(surface.region.polygons) == 1
        assert surface.region.area_m2 == pytest.approx(1.6 * 0.6, rel=1e-6)
        yield w


@pytest.fixture(scope="module")
def uneven_cups(uneven_world):
    result = SpatialReasoner(uneven_world, seed=0).resolve(
        "((on counter_surface) (for cup-1))", n=30
    )
    assert len(result.solutions) == 30
    return [p.pose_in_world for p in result.solutions]


@pytest.mark.parametrize("x", [0.8, 0.79, 0.82])
def test_a_given_pose_across_the_step_is_rejected_as_not_flat(uneven_world, x):
    """A cup straddling x = 0.8 m stands on heights 8 mm apart: 'not flat', whatever its z."""
    assert straddles_step(x)
    z = HIGH_TOP_M + CUP_HALF_HEIGHT_M
    reasoner = SpatialReasoner(uneven_world, seed=0)
    reasons, message = rejection_reasons(
        f"((pose ({x} 0.3 {z:.3f})) (on counter_surface) (for cup-1))", reasoner
    )
    assert any("not flat" in k for k in reasons), reasons
    assert "not flat" in message, message


def test_no_cup_on_the_uneven_counter_straddles_the_step(uneven_cups):
    """30 cups: each footprint lies on one side of x = 0.8 m (up to the probe inset)."""
    across = [p for p in uneven_cups if straddles_step(p.x)]
    assert not across, across
    for pose in uneven_cups:
        assert disc_in_box(pose.x, pose.y, CUP_RADIUS_M, COUNTER), (pose, "off the counter")
    # both halves are used: the checks below are not vacuous
    assert any(p.x >= STEP_X_M for p in uneven_cups) and any(p.x < STEP_X_M for p in uneven_cups)


def test_cups_on_the_higher_half_rest_on_its_top(uneven_cups):
    """On x [0.8, 1.6] m the cup's bottom is at the real top, 0.908 m (1 mm)."""
    higher = [p for p in uneven_cups if p.x - CUP_RADIUS_M >= STEP_X_M - PROBE_INSET_M]
    assert higher
    for pose in higher:
        bottom = pose.z - CUP_HALF_HEIGHT_M
        assert abs(bottom - HIGH_TOP_M) <= EXACT_REST_M, (pose, bottom)


def test_cups_on_the_lower_half_rest_on_its_top(uneven_cups):
    """On x [0, 0.8] m the cup's bottom is at the real top there, 0.90 m (1 mm), not 8 mm up."""
    lower = [p for p in uneven_cups if p.x + CUP_RADIUS_M <= STEP_X_M + PROBE_INSET_M]
    assert lower
    floating = [
        (round(p.x, 3), round(p.z - CUP_HALF_HEIGHT_M, 4))
        for p in lower
        if abs(p.z - CUP_HALF_HEIGHT_M - LOW_TOP_M) > EXACT_REST_M
    ]
    assert not floating, (f"{len(floating)} of {len(lower)} bottoms (x, z) not at 0.90", floating)


def test_a_given_pose_on_the_lower_half_is_honoured(uneven_world):
    """(pose (0.4 0.3 0.95)): the cup's bottom on the real top 0.90 m is the answer, as given.

    The grounding accepts candidates within 2.5 cm of the given pose; the answer must rest on
    the lower top as the given pose does.
    """
    z = LOW_TOP_M + CUP_HALF_HEIGHT_M
    reasoner = SpatialReasoner(uneven_world, seed=0)
    description = f"((pose (0.4 0.3 {z:.3f})) (on counter_surface) (for cup-1))"
    pose = reasoner.resolve(description).solutions[0].pose_in_world
    assert math.hypot(pose.x - 0.4, pose.y - 0.3) < 0.025, pose
    assert abs(pose.z - z) <= EXACT_REST_M, (pose, f"given z {z}")


# --- table setting on a round table and an L: seats on the region ---------------------------------

SEATINGS = {
    "round_table": ("round_table_surface", TABLE_TOP_M, disc_on_table),
    "l_counter": ("l_counter_surface", L_TOP_M, disc_on_l),
}


@pytest.mark.parametrize("scene", list(SEATINGS))
def test_four_plates_set_one_by_one_lie_on_the_region_apart(scene):
    """Plates 1..4, each added where it was put: on the region, at its top, not overlapping."""
    surface, top, on_region = SEATINGS[scene]
    with load_scene({"environment": str(DATA / f"{scene}.urdf")}, visual_shapes=False) as world:
        reasoner = SpatialReasoner(world, seed=0)
        poses = []
        for n in range(1, 5):
            placement = reasoner.resolve(
                f"((on {surface}) (context table-setting) (object-count 4) (for plate-{n}))"
            ).solutions[0]
            pose = placement.pose_in_world
            assert placement.support == surface, (n, pose, placement.support)
            world.add_object(f"plate-{n}", "plate", pose)
            poses.append(pose)
    for n, pose in enumerate(poses, start=1):
        assert on_region(pose.x, pose.y, PLATE_RADIUS_M), (n, pose, f"plate-{n} off {surface}")
        bottom = pose.z - PLATE_HALF_HEIGHT_M
        assert abs(bottom - top) <= EXACT_REST_M, (n, pose, bottom)
    for (i, a), (j, b) in itertools.combinations(enumerate(poses, start=1), 2):
        gap = math.hypot(a.x - b.x, a.y - b.y)
        assert gap >= 2 * PLATE_RADIUS_M - INSIDE_TOLERANCE_M, (i, j, a, b, gap)
