"""Support regions (world/regions.py) from hand-made collision elements, m and rad.

Every expected region is written here from the elements' own numbers:

* a 0.8 x 0.4 x 0.05 m box whose link frame stands at (1.0, 2.0, 0.5) m yawed 20 deg and whose
  collision origin is offset by (0.2, -0.1, 0.3) m and yawed 10 deg more: its centre lies at
  the link position plus the offset turned by 20 deg, its sides turned by 30 deg, its top at
  0.5 + 0.3 + 0.025 m;
* the same box tilted 45 deg about x, and a cylinder lying on its side: no upward face;
* an upright cylinder of radius 0.25 m and length 0.1 m centred at (0.4, -0.3, 0.7) m: the
  disc of area pi r^2 at 0.75 m;
* the L of ``tests/data/issue13/l_counter.urdf``: box A over x [0, 2.0] y [0, 0.6] m (centre y
  0.3 + 0.3 = 0.6 at its top edge) and box B over x [0, 0.6] y [0.6, 2.0] m (centre y 1.3 - 0.7
  = 0.6000000000000001 at its bottom edge: the shared edge rounds differently), tops at 0.9 m;
  an L of 2.04 m^2 with six corners;
* two 0.5 x 0.5 m boxes 5 cm apart; four boxes framing the square hole x, y [0.3, 0.7] m in
  the unit square; a table (a 1.2 x 0.8 x 0.04 m top at 0.74 m over four 0.7 m legs);
* STL meshes written here: a 0.5 x 0.4 x 0.1 m box, and a flat square frame (the unit square
  less x, y [0.3, 0.7] m) with a bottom face.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from spatial_designators.costmaps import Grid, PolygonCost, Workspace
from spatial_designators.pose import Pose
from spatial_designators.world.regions import allowed_region, inward_yaw_rad, link_region
from spatial_designators.world.urdf import Geometry

IDENTITY = (0.0, 0.0, 0.0, 1.0)
ORIGIN = Pose((0.0, 0.0, 0.0), IDENTITY)


def about_z(angle_rad: float) -> tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of a turn by ``angle_rad`` about +z."""
    return (0.0, 0.0, math.sin(0.5 * angle_rad), math.cos(0.5 * angle_rad))


def about_x(angle_rad: float) -> tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of a turn by ``angle_rad`` about +x."""
    return (math.sin(0.5 * angle_rad), 0.0, 0.0, math.cos(0.5 * angle_rad))


def box(center_xyz: tuple[float, float, float], size_m: tuple[float, float, float]) -> Geometry:
    """An axis-aligned box collision element centred at ``center_xyz`` in the link frame."""
    return Geometry("box", Pose(center_xyz, IDENTITY), size_m)


def same_vertices(ring: np.ndarray, expected: list[tuple[float, float]], tol: float) -> bool:
    """Whether the ring's vertices are exactly the expected points (any order), within tol."""
    if len(ring) != len(expected):
        return False
    return all(np.hypot(*(ring - p).T).min() <= tol for p in expected)


def turned(xy: tuple[float, float], angle_rad: float) -> tuple[float, float]:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return (c * xy[0] - s * xy[1], s * xy[0] + c * xy[1])


# --- the L counter and friends ----------------------------------------------------------------

L_BOX_A = (0.0, 0.0, 2.0, 0.6)  # xmin, ymin, xmax, ymax, m
L_BOX_B = (0.0, 0.6, 0.6, 2.0)
L_TOP_M = 0.9
L_CORNERS = [(0.0, 0.0), (2.0, 0.0), (2.0, 0.6), (0.6, 0.6), (0.6, 2.0), (0.0, 2.0)]
L_AREA_M2 = 2.0 * 0.6 + 0.6 * 1.4


def l_elements() -> list[Geometry]:
    """The two boxes of the L (module docstring), 0.9 m tall standing on z = 0."""
    return [
        box((1.0, 0.3, 0.45), (2.0, 0.6, 0.9)),
        box((0.3, 1.3, 0.45), (0.6, 1.4, 0.9)),
    ]


def in_box(x: float, y: float, b: tuple[float, float, float, float], tol: float) -> bool:
    xmin, ymin, xmax, ymax = b
    return xmin - tol <= x <= xmax + tol and ymin - tol <= y <= ymax + tol


def inside_l(x: float, y: float, tol: float = 0.0) -> bool:
    """Whether (x, y), m, lies on the L (box A or box B), the boxes grown by ``tol``."""
    return in_box(x, y, L_BOX_A, tol) or in_box(x, y, L_BOX_B, tol)


@pytest.fixture(scope="module")
def l_region():
    region = link_region(ORIGIN, l_elements())
    assert region is not None
    return region


# --- one element --------------------------------------------------------------------------------


def test_a_yawed_box_with_an_offset_origin_is_its_turned_rectangle() -> None:
    """Link yaw 20 deg, origin offset (0.2, -0.1) yawed 10 deg: corners turned by 30 deg."""
    link = Pose((1.0, 2.0, 0.5), about_z(math.radians(20.0)))
    offset = (0.2, -0.1, 0.3)
    element = Geometry("box", Pose(offset, about_z(math.radians(10.0))), (0.8, 0.4, 0.05))
    region = link_region(link, [element])
    assert region is not None
    ox, oy = turned(offset[:2], math.radians(20.0))
    centre = (1.0 + ox, 2.0 + oy)
    expected = []
    for hx, hy in ((0.4, 0.2), (-0.4, 0.2), (-0.4, -0.2), (0.4, -0.2)):
        dx, dy = turned((hx, hy), math.radians(30.0))
        expected.append((centre[0] + dx, centre[1] + dy))
    assert region.kind == "box"
    assert region.top_z_m == pytest.approx(0.5 + 0.3 + 0.025, abs=1e-12)
    assert region.area_m2 == pytest.approx(0.8 * 0.4, rel=1e-9)
    (ring,) = region.exteriors_xy()
    assert same_vertices(ring, expected, 1e-9), (ring.tolist(), expected)
    assert region.holes_xy() == []


def test_a_box_tilted_45_degrees_has_no_region() -> None:
    """No face of a box tilted 45 deg about x is within 10 deg of +z."""
    element = Geometry("box", Pose((0.0, 0.0, 0.5), about_x(math.radians(45.0))), (0.4, 0.4, 0.4))
    assert link_region(ORIGIN, [element]) is None


def test_an_upright_cylinder_is_a_disc_inscribed_in_its_rim() -> None:
    """Area within 0.2 % of pi r^2, every vertex on the rim, the top at centre z + length / 2."""
    r, length, centre = 0.25, 0.1, (0.4, -0.3, 0.7)
    element = Geometry("cylinder", Pose(centre, IDENTITY), (2 * r, 2 * r, length))
    region = link_region(ORIGIN, [element])
    assert region is not None
    assert region.kind == "disc"
    assert region.top_z_m == pytest.approx(centre[2] + 0.5 * length, abs=1e-12)
    assert region.area_m2 == pytest.approx(math.pi * r**2, rel=2e-3)
    assert region.area_m2 <= math.pi * r**2  # inscribed: never more than the disc
    (ring,) = region.exteriors_xy()
    radii = np.hypot(ring[:, 0] - centre[0], ring[:, 1] - centre[1])
    np.testing.assert_allclose(radii, r, atol=1e-9)


def test_a_lying_cylinder_has_no_region() -> None:
    """A cylinder turned 90 deg about x has its axis horizontal: no flat top."""
    element = Geometry(
        "cylinder", Pose((0.0, 0.0, 0.2), about_x(math.radians(90.0))), (0.2, 0.2, 0.6)
    )
    assert link_region(ORIGIN, [element]) is None


# --- several elements ---------------------------------------------------------------------------


def test_two_boxes_sharing_an_edge_are_one_l_polygon(l_region) -> None:
    """0.6 and 0.6000000000000001 meet: ONE polygon, the L's six corners, 2.04 m^2."""
    assert 0.3 + 0.3 != 1.3 - 0.7  # the scene: the shared edge rounds differently
    assert l_region.kind == "union"
    assert l_region.top_z_m == pytest.approx(L_TOP_M, abs=1e-12)
    assert len(l_region.polygons) == 1
    (ring,) = l_region.exteriors_xy()
    assert same_vertices(ring, L_CORNERS, 1e-6), ring.tolist()
    assert l_region.vertex_count == 6
    assert l_region.area_m2 == pytest.approx(L_AREA_M2, rel=1e-6)
    assert l_region.holes_xy() == []


def test_two_boxes_5_cm_apart_are_two_polygons() -> None:
    """x [0, 0.5] and x [0.55, 1.05]: two squares of 0.25 m^2, the gap not part of it."""
    region = link_region(
        ORIGIN,
        [box((0.25, 0.25, 0.45), (0.5, 0.5, 0.9)), box((0.8, 0.25, 0.45), (0.5, 0.5, 0.9))],
    )
    assert region is not None
    assert region.kind == "union"
    assert len(region.polygons) == 2
    assert region.area_m2 == pytest.approx(2 * 0.25, rel=1e-6)
    assert not region.contains_xy(0.525, 0.25)  # in the gap
    assert region.contains_xy(0.25, 0.25) and region.contains_xy(0.8, 0.25)


def test_four_boxes_framing_a_hole_are_one_polygon_with_one_hole() -> None:
    """The unit square less x, y [0.3, 0.7]: one outline, one hole, 1 - 0.16 m^2."""
    region = link_region(
        ORIGIN,
        [
            box((0.5, 0.15, 0.45), (1.0, 0.3, 0.9)),  # y [0, 0.3]
            box((0.5, 0.85, 0.45), (1.0, 0.3, 0.9)),  # y [0.7, 1.0]
            box((0.15, 0.5, 0.45), (0.3, 0.4, 0.9)),  # x [0, 0.3], y [0.3, 0.7]
            box((0.85, 0.5, 0.45), (0.3, 0.4, 0.9)),  # x [0.7, 1.0], y [0.3, 0.7]
        ],
    )
    assert region is not None
    assert region.kind == "union"
    assert len(region.polygons) == 1
    (outline,) = region.exteriors_xy()
    assert same_vertices(outline, [(0, 0), (1, 0), (1, 1), (0, 1)], 1e-6), outline.tolist()
    (hole,) = region.holes_xy()
    square = [(0.3, 0.3), (0.7, 0.3), (0.7, 0.7), (0.3, 0.7)]
    assert same_vertices(hole, square, 1e-6), hole.tolist()
    assert region.area_m2 == pytest.approx(1.0 - 0.4 * 0.4, rel=1e-6)
    assert not region.contains_xy(0.5, 0.5)


def test_a_table_link_is_its_top_only() -> None:
    """Legs topping out at 0.70 m, 4 cm under the top at 0.74 m, are not part of the surface."""
    top = box((0.0, 0.0, 0.72), (1.2, 0.8, 0.04))
    legs = [
        box((sx * 0.55, sy * 0.35, 0.35), (0.05, 0.05, 0.7)) for sx in (-1, 1) for sy in (-1, 1)
    ]
    region = link_region(ORIGIN, [*legs, top])
    assert region is not None
    assert region.kind == "box"
    assert region.top_z_m == pytest.approx(0.74, abs=1e-12)
    assert region.area_m2 == pytest.approx(1.2 * 0.8, rel=1e-9)


# --- meshes -------------------------------------------------------------------------------------


def test_a_box_mesh_is_its_top_face(tmp_path) -> None:
    """A 0.5 x 0.4 x 0.1 m STL box centred at (0.1, 0.2, 0.3) in its file: 0.2 m^2 at 0.35 m."""
    trimesh = pytest.importorskip("trimesh")
    mesh = trimesh.creation.box(extents=(0.5, 0.4, 0.1))
    mesh.apply_translation((0.1, 0.2, 0.3))
    path = tmp_path / "box.stl"
    mesh.export(path)
    link = Pose((1.0, 0.0, 0.5), IDENTITY)
    region = link_region(link, [Geometry("mesh", ORIGIN, (1.0, 1.0, 1.0), mesh_path=path)])
    assert region is not None
    assert region.kind == "mesh"
    assert region.top_z_m == pytest.approx(0.5 + 0.3 + 0.05, abs=1e-6)
    assert region.area_m2 == pytest.approx(0.5 * 0.4, rel=1e-6)
    (ring,) = region.exteriors_xy()
    corners = [(1.1 + sx * 0.25, 0.2 + sy * 0.2) for sx in (-1, 1) for sy in (-1, 1)]
    assert same_vertices(ring, corners, 1e-6), ring.tolist()


def test_a_frame_mesh_keeps_its_hole(tmp_path) -> None:
    """Up-facing triangles of the unit square less [0.3, 0.7]^2 at z 0; a bottom at -0.05 m."""
    trimesh = pytest.importorskip("trimesh")
    outer = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    inner = [(0.3, 0.3), (0.7, 0.3), (0.7, 0.7), (0.3, 0.7)]
    vertices = [(x, y, 0.0) for x, y in outer + inner]
    faces = []
    for k in range(4):  # the trapezoid between outer edge k and inner edge k, counter-clockwise
        a, b, c, d = k, (k + 1) % 4, 4 + (k + 1) % 4, 4 + k
        faces += [(a, b, c), (a, c, d)]
    vertices += [(x, y, -0.05) for x, y in outer]  # the bottom, facing down
    faces += [(8, 10, 9), (8, 11, 10)]
    path = tmp_path / "frame.stl"
    trimesh.Trimesh(vertices=vertices, faces=faces, process=False).export(path)
    region = link_region(ORIGIN, [Geometry("mesh", ORIGIN, (1.0, 1.0, 1.0), mesh_path=path)])
    assert region is not None
    assert region.kind == "mesh"
    assert region.top_z_m == pytest.approx(0.0, abs=1e-9)
    assert len(region.polygons) == 1 and len(region.holes_xy()) == 1
    assert region.area_m2 == pytest.approx(1.0 - 0.4 * 0.4, rel=1e-6)
    assert same_vertices(region.holes_xy()[0], inner, 1e-6), region.holes_xy()[0].tolist()


# --- allowed_region -----------------------------------------------------------------------------


def rectangle_corners(size_xy_m: tuple[float, float], yaw_rad: float) -> np.ndarray:
    """The corners ``(4, 2)`` of a rectangle centred on its frame, turned by ``yaw_rad``, m."""
    hx, hy = 0.5 * size_xy_m[0], 0.5 * size_xy_m[1]
    return np.array([turned(p, yaw_rad) for p in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))])


def footprint_fits_l(x: float, y: float, corners: np.ndarray, grow_m: float) -> bool:
    """Whether a footprint (corners and 5 samples per edge) at (x, y) lies on the L.

    ``grow_m`` > 0 also accepts footprints up to that far off the L; < 0 asks them to stay
    that far inside it (the footprint's points pushed outwards from its centre by that much).
    """
    ends = np.roll(corners, -1, axis=0)
    t = np.linspace(0.0, 1.0, 6)[:-1, None, None]
    points = (corners + t * (ends - corners)).reshape(-1, 2)
    norms = np.hypot(points[:, 0], points[:, 1])
    points = points * ((norms - grow_m) / norms)[:, None] if grow_m < 0 else points
    tol = max(grow_m, 0.0)
    return all(inside_l(x + px, y + py, tol) for px, py in points)


LATTICE = np.arange(-0.0375, 2.05, 0.025)  # 0.0125 m off every multiple of 0.025


def lattice_points() -> tuple[np.ndarray, np.ndarray]:
    xx, yy = np.meshgrid(LATTICE, LATTICE)
    return xx.ravel(), yy.ravel()


def test_a_disc_footprint_shrinks_a_rectangle_by_its_radius() -> None:
    """A 1.0 x 0.5 m rectangle and a disc of 0.1 m: x [0.1, 0.9], y [0.1, 0.4]; off-centre too."""
    region = link_region(ORIGIN, [box((0.5, 0.25, 0.45), (1.0, 0.5, 0.9))])
    assert region is not None
    centred = allowed_region(region, np.array([[0.0, 0.0]]), 0.1)
    assert centred.bounds == pytest.approx((0.1, 0.1, 0.9, 0.4), abs=1e-9)
    assert centred.area == pytest.approx(0.8 * 0.3, rel=1e-9)
    # a disc centred 0.05 m along +x of the frame: the frame may go 0.05 m less far in +x
    shifted = allowed_region(region, np.array([[0.05, 0.0]]), 0.1)
    assert shifted.bounds == pytest.approx((0.05, 0.1, 0.85, 0.4), abs=1e-9)


@pytest.mark.parametrize("yaw_rad", [0.0, 0.5 * math.pi])
def test_a_rectangle_footprint_is_allowed_where_it_fits_on_the_l(l_region, yaw_rad) -> None:
    """0.2 x 0.02 m at one yaw: a lattice point is allowed iff the footprint there is on the L.

    Points within 1 mm of fitting or not are not judged (the boundary itself).
    """
    corners = rectangle_corners((0.2, 0.02), yaw_rad)
    allowed = allowed_region(l_region, corners)
    xs, ys = lattice_points()
    inside = shapely.intersects_xy(allowed, xs, ys)
    wrong = []
    for x, y, got in zip(xs, ys, inside, strict=True):
        if footprint_fits_l(x, y, corners, -1e-3) and not got:
            wrong.append(("fits but refused", round(x, 4), round(y, 4)))
        if not footprint_fits_l(x, y, corners, 1e-3) and got:
            wrong.append(("off the L but allowed", round(x, 4), round(y, 4)))
    assert not wrong, (len(wrong), wrong[:6])
    assert inside.sum() > 100  # the lattice does test the allowed set's interior


def test_a_rectangle_footprint_at_two_yaws_is_allowed_where_both_are(l_region) -> None:
    """Yaws {0, pi/2}: every allowed point is in both single-yaw sets (1 mm slack)."""
    single = [allowed_region(l_region, rectangle_corners((0.2, 0.02), a)) for a in (0, math.pi / 2)]
    both_offsets = np.vstack([rectangle_corners((0.2, 0.02), a) for a in (0, math.pi / 2)])
    both = allowed_region(l_region, both_offsets)
    xs, ys = lattice_points()
    inside = shapely.intersects_xy(both, xs, ys)
    assert inside.sum() > 100
    for one in single:
        grown = one.buffer(1e-3)
        outside = inside & ~shapely.intersects_xy(grown, xs, ys)
        assert not outside.any(), list(zip(xs[outside][:6], ys[outside][:6], strict=True))


# --- inward_yaw_rad -----------------------------------------------------------------------------

#: Points 2 cm inside each edge of the L (module docstring), with the edge's inward normal.
L_EDGE_POINTS = [
    ((1.3, 0.02), (0.0, 1.0)),  # y = 0, x [0, 2]
    ((1.98, 0.3), (-1.0, 0.0)),  # x = 2, y [0, 0.6]
    ((1.3, 0.58), (0.0, -1.0)),  # y = 0.6, x [0.6, 2]: inner corner edge
    ((0.58, 1.3), (-1.0, 0.0)),  # x = 0.6, y [0.6, 2]: inner corner edge
    ((0.3, 1.98), (0.0, -1.0)),  # y = 2, x [0, 0.6]
    ((0.02, 1.0), (1.0, 0.0)),  # x = 0, y [0, 2]
]


def same_angle(a_rad: float, b_rad: float, tol: float = 1e-9) -> bool:
    return abs(math.remainder(a_rad - b_rad, 2.0 * math.pi)) <= tol


@pytest.mark.parametrize(("point", "normal"), L_EDGE_POINTS)
def test_the_viewer_at_each_l_edge_faces_its_inward_normal(l_region, point, normal) -> None:
    """With no long-edge preference (aspect 1) the closest edge wins, inner corners included."""
    yaw = inward_yaw_rad(l_region, point, 0.0, 1.0)
    expected = math.atan2(normal[1], normal[0])
    assert same_angle(yaw, expected), (point, math.degrees(yaw), math.degrees(expected))


@pytest.mark.parametrize("angle_deg", [0.0, 37.0, 90.0, 200.0, 315.0])
def test_the_viewer_on_a_disc_faces_its_centre(angle_deg) -> None:
    """A point 0.2 m from the centre of a 0.25 m disc: the viewer faces the centre."""
    centre = (0.4, -0.3)
    element = Geometry("cylinder", Pose((*centre, 0.7), IDENTITY), (0.5, 0.5, 0.1))
    region = link_region(ORIGIN, [element])
    assert region is not None
    a = math.radians(angle_deg)
    point = (centre[0] + 0.2 * math.cos(a), centre[1] + 0.2 * math.sin(a))
    yaw = inward_yaw_rad(region, point, 0.0, 1.0)
    assert same_angle(yaw, a + math.pi, 1e-6), (angle_deg, math.degrees(yaw))


# --- PolygonCost with a hole ---------------------------------------------------------------------

OUTER = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))
HOLE = ((0.3, 0.3), (0.7, 0.3), (0.7, 0.7), (0.3, 0.7))


def in_ring_square(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """1 in the unit square outside the hole [0.3, 0.7]^2, else 0 (no point on an edge)."""
    outer = (x > 0.0) & (x < 1.0) & (y > 0.0) & (y < 1.0)
    hole = (x > 0.3) & (x < 0.7) & (y > 0.3) & (y < 0.7)
    return (outer & ~hole).astype(float)


@pytest.mark.parametrize("hole", [HOLE, HOLE[::-1]], ids=["same-turn", "opposite-turn"])
def test_polygon_cost_from_rings_is_zero_in_the_hole(hole) -> None:
    """Even-odd over both rings (either turning): 0 in the hole, 1 in the ring, 0 outside."""
    cost = PolygonCost.from_rings([OUTER, hole])
    x = np.array([0.5, 0.15, 0.85, 0.5, 0.5, 1.5, -0.2, 0.5])
    y = np.array([0.5, 0.5, 0.5, 0.15, 0.9, 0.5, -0.2, 1.2])
    assert cost.values(x, y).tolist() == [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    np.testing.assert_array_equal(cost.values(x, y), in_ring_square(x, y))


@pytest.mark.parametrize("hole", [HOLE, HOLE[::-1]], ids=["same-turn", "opposite-turn"])
def test_polygon_cost_from_rings_grid_agrees_with_values(hole) -> None:
    """multiply_into on a 5 cm grid over [-0.2, 1.2]^2 equals values() at the cell centres."""
    cost = PolygonCost.from_rings([OUTER, hole])
    grid = Grid((-0.2, -0.2), 0.05, (28, 28))
    out = np.ones(grid.shape, np.float32)
    cost.multiply_into(grid, out, Workspace())
    x, y = np.meshgrid(grid.xs, grid.ys)
    np.testing.assert_array_equal(out, cost.values(x, y))
    np.testing.assert_array_equal(out, in_ring_square(x, y))
