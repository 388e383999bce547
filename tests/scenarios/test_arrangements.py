"""Issue 15 section 1: arrangements, several objects placed jointly by backtracking.

Scenes, every expected answer computed here from their numbers:

* the built-in kitchen's island (``kitchen_island_surface``: x [-1.4675, -0.6675] m,
  y [0.4942, 2.9442] m, a rectangle 0.8 m x 2.45 m, yaw 0). The viewer of a directional relation
  stands at the island edge closest to the reference (cram-reference 5.1: the long edges are
  preferred, the distances to the short ones scaled by 2.45 / 0.8), facing into the island:
  behind is that facing direction, in front of its opposite, left of it turned +90 deg, right of
  it turned -90 deg; a directional relation holds within 60 deg of its axis (the knowledge's
  cone);
* ``tests/data/issue15/side_table.urdf``: a rectangle x [0.15, 0.85] m, y [-0.15, 0.15] m, top
  0.72 m. Plate centres fit in x [0.28, 0.72] (radius 0.13 m) and y [-0.02, 0.02]; two plates
  need 0.26 m between their centres, and a bottle (radius 0.035 m) standing on the table keeps
  plate centres up to 0.165 m away from it along x. Both plates fit beside a bottle near an end,
  at x in [0.185, 0.295] or [0.705, 0.815] m, but only when the first plate goes to one end of
  the free stretch (x within 0.095 m of the bottle's side or of the table's far end): placed
  greedily, the first plate leaves no room for the second for about half the seeds, and the
  arrangement has to backtrack.

Footprints (x, y) from the URDFs in ``src/spatial_designators/data/urdf``, every frame at its
body's centre: plate a disc of radius 0.13 m, height 0.02 m; cup radius 0.04 m, height 0.1 m;
bottle radius 0.035 m, height 0.25 m; fork a 0.2 x 0.027 m box, height 0.016 m; knife
0.215 x 0.021 m, height 0.02 m; cereal 0.19 x 0.07 m, height 0.28 m; the saucer of
``tests/data/issue15/saucer.urdf`` radius 0.075 m, height 0.012 m.
"""

from __future__ import annotations

import json
import math
import signal
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import pytest
import shapely

from spatial_designators import SpatialReasoner
from spatial_designators.arrangements import (
    Arrangement,
    CircularReferenceError,
    TypeClashError,
    arrange,
)
from spatial_designators.cli import main
from spatial_designators.designators import ObjectDesignator
from spatial_designators.errors import (
    DesignatorResolutionError,
    InvalidInputError,
    UnknownNameError,
)
from spatial_designators.world import World, load_scene

if TYPE_CHECKING:
    from spatial_designators import Pose
    from spatial_designators.arrangements import Item
    from spatial_designators.relations.describe import Described

Files = Callable[[str, str | bytes], str]

DATA = Path(__file__).resolve().parent.parent / "data" / "issue15"
ISLAND = "kitchen_island_surface"
ISLAND_X = (-1.4675, -0.6675)
ISLAND_Y = (0.4942, 2.9442)
TABLE = "side_table_surface"
TABLE_X = (0.15, 0.85)
TABLE_Y = (-0.15, 0.15)
TABLE_TOP_M = 0.72
#: Bottle positions along the side table that leave room for two plates (module docstring).
BOTTLE_X_RANGES = ((0.195, 0.285), (0.715, 0.805))
RADII_M = {"plate": 0.13, "cup": 0.04, "bottle": 0.035, "saucer": 0.075}
BOXES_M = {"fork": (0.2, 0.027), "knife": (0.215, 0.021), "cereal": (0.19, 0.07)}
HEIGHTS_M = {
    "plate": 0.02,
    "cup": 0.1,
    "bottle": 0.25,
    "saucer": 0.012,
    "fork": 0.016,
    "knife": 0.02,
    "cereal": 0.28,
}
CONE_COS = math.cos(math.radians(60.0))
#: Touching footprints are fine; overlapping ones are not, m^2 (a disc is a 64-gon here).
OVERLAP_AREA_M2 = 1e-6
REST_TOLERANCE_M = 2e-3

PLATE = f"((on {ISLAND}) (for plate-1))"
FORK = f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))"
KNIFE = f"((right-of plate-1) (near plate-1) (for knife-1) (on {ISLAND}))"
CUP = f"((right-of plate-1) (behind plate-1) (near plate-1) (for cup-1) (on {ISLAND}))"
SET = {"plate-1": PLATE, "fork-1": FORK, "knife-1": KNIFE, "cup-1": CUP}
TWO_PLATES = {
    "plate-1": f"((on {TABLE}) (for plate-1))",
    "plate-2": f"((on {TABLE}) (for plate-2))",
}

#: The keys of ``arrange --json`` (issue 15's contract).
ARRANGE_JSON_KEYS = {"success", "placements", "candidates", "backtracks", "seconds", "failures"}


@pytest.fixture(scope="module")
def island() -> Iterator[World]:
    scene = {
        "environment": "kitchen",
        "object_types": {"saucer": {"urdf": str(DATA / "saucer.urdf")}},
    }
    with load_scene(scene, visual_shapes=False) as world:
        yield world


@pytest.fixture(scope="module")
def side_table() -> Iterator[World]:
    with load_scene({"environment": str(DATA / "side_table.urdf")}, visual_shapes=False) as world:
        yield world


# --- geometry, by hand -----------------------------------------------------------------------


def type_of(name: str) -> str:
    return name.rsplit("-", 1)[0]


def footprint(kind: str, pose: Pose) -> Any:
    """The (x, y) outline of an object of ``kind`` with its frame at ``pose``."""
    if kind in RADII_M:
        return shapely.Point(pose.x, pose.y).buffer(RADII_M[kind], quad_segs=16)
    length, width = BOXES_M[kind]
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    half = (length / 2, width / 2)
    signs = ((1, 1), (-1, 1), (-1, -1), (1, -1))
    corners = [
        (pose.x + c * u - s * v, pose.y + s * u + c * v)
        for u, v in ((a * half[0], b * half[1]) for a, b in signs)
    ]
    return shapely.Polygon(corners)


def island_facing(xy: tuple[float, float]) -> tuple[float, float]:
    """The viewer's facing direction at the island edge closest to ``xy`` (cram-reference 5.1)."""
    cx, cy = sum(ISLAND_X) / 2, sum(ISLAND_Y) / 2
    dx, dy = (ISLAND_X[1] - ISLAND_X[0]) / 2, (ISLAND_Y[1] - ISLAND_Y[0]) / 2
    x, y = xy[0] - cx, xy[1] - cy
    rx, ry = (1.0, dy / dx)  # dx < dy: distances to the short edges count dy / dx times
    x_edge = "back" if x > 0 else "front"
    y_edge = "left" if y > 0 else "right"
    x_dist = (dx - x if x > 0 else dx + x) * rx
    y_dist = (dy - y if y > 0 else dy + y) * ry
    edge = x_edge if x_dist < y_dist else y_edge
    return {"back": (-1.0, 0.0), "front": (1.0, 0.0), "left": (0.0, -1.0), "right": (0.0, 1.0)}[
        edge
    ]


def direction(relation: str, facing: tuple[float, float]) -> tuple[float, float]:
    fx, fy = facing
    return {
        "behind": (fx, fy),
        "in-front-of": (-fx, -fy),
        "left-of": (-fy, fx),
        "right-of": (fy, -fx),
    }[relation]


def holds(relation: str, pose: Pose, ref_pose: Pose) -> bool:
    """Whether ``pose`` lies in ``relation``'s 60-degree cone from ``ref_pose`` on the island."""
    ux, uy = direction(relation, island_facing((ref_pose.x, ref_pose.y)))
    ox, oy = pose.x - ref_pose.x, pose.y - ref_pose.y
    return (ox * ux + oy * uy) / math.hypot(ox, oy) >= CONE_COS - 1e-9


def check_on_surface(
    kind: str,
    pose: Pose,
    x_range: tuple[float, float],
    y_range: tuple[float, float],
    top_m: float,
) -> None:
    region = shapely.box(x_range[0], y_range[0], x_range[1], y_range[1]).buffer(1e-3)
    assert region.contains(footprint(kind, pose)), (kind, pose)
    assert pose.z - HEIGHTS_M[kind] / 2 == pytest.approx(top_m, abs=REST_TOLERANCE_M), (kind, pose)


def check_apart(outlines: dict[str, Any]) -> None:
    """No two footprints overlap (touching allowed)."""
    names = list(outlines)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            area = outlines[a].intersection(outlines[b]).area
            assert area < OVERLAP_AREA_M2, (a, b, area)


def state(world: World) -> dict[str, tuple[str, Pose]]:
    """Every object's type and pose: what must not change until an arrangement is applied."""
    return {n: (world.object_type(n), world.object_pose(n)) for n in world.object_names}


def described(
    world: World, reasoner: SpatialReasoner, result: Arrangement, a: str, b: str
) -> Described:
    """The relations ``describe`` finds for ``a`` relative to ``b`` once the result is applied."""
    snapshot = world.snapshot()
    try:
        result.apply(world)
        return reasoner.describe(a, b)
    finally:
        world.restore(snapshot)


# --- cross references ------------------------------------------------------------------------


def test_a_fork_left_of_a_new_plate(island: World) -> None:
    """Both new: the plate on the island, the fork in its left cone, apart, on the island."""
    top = island.surface(ISLAND).top_z_m
    reasoner = SpatialReasoner(island, seed=0)
    for seed in range(5):
        result = reasoner.arrange({"plate-1": PLATE, "fork-1": FORK}, seed=seed)
        assert result.success and result.failures == () and result.reason is None, result
        assert list(result.placements) == ["plate-1", "fork-1"]
        assert dict(result.types) == {"plate-1": "plate", "fork-1": "fork"}
        plate, fork = (result.placements[n].pose_in_world for n in ("plate-1", "fork-1"))
        assert holds("left-of", fork, plate), (seed, plate, fork)
        assert not holds("right-of", fork, plate), (seed, plate, fork)
        for kind, pose in (("plate", plate), ("fork", fork)):
            check_on_surface(kind, pose, ISLAND_X, ISLAND_Y, top)
        check_apart({"plate-1": footprint("plate", plate), "fork-1": footprint("fork", fork)})
        assert all(p.support == ISLAND for p in result.placements.values())
        assert {"left-of", "near"} <= described(island, reasoner, result, "fork-1", "plate-1")
        assert island.object_names == ()


def test_a_whole_set_among_random_clutter(island: World) -> None:
    """Plate, fork, knife and cup, all new, among 1-3 random boxes and bottles: 10 seeds."""
    top = island.surface(ISLAND).top_z_m
    reasoner = SpatialReasoner(island, seed=0)
    for seed in range(10):
        rng = np.random.default_rng(100 + seed)
        snapshot = island.snapshot()
        try:
            clutter: dict[str, tuple[str, Pose]] = {}
            while len(clutter) < 1 + seed % 3:
                kind = ("cereal", "bottle")[int(rng.integers(2))]
                x = rng.uniform(ISLAND_X[0] + 0.15, ISLAND_X[1] - 0.15)
                y = rng.uniform(ISLAND_Y[0] + 0.15, ISLAND_Y[1] - 0.15)
                if all(math.hypot(x - p.x, y - p.y) > 0.3 for _, p in clutter.values()):
                    name = f"{kind}-{len(clutter) + 1}"
                    clutter[name] = (kind, island.add_object(name, kind, (x, y)).pose_in_world)
            before = state(island)
            result = reasoner.arrange(SET, seed=seed)
            assert state(island) == before
            assert result.success, (seed, result.failures)
            poses = {n: p.pose_in_world for n, p in result.placements.items()}
            plate = poses["plate-1"]
            for name, relations in (
                ("fork-1", ("left-of",)),
                ("knife-1", ("right-of",)),
                ("cup-1", ("right-of", "behind")),
            ):
                for relation in relations:
                    assert holds(relation, poses[name], plate), (seed, name, relation, poses)
            for name, pose in poses.items():
                check_on_surface(type_of(name), pose, ISLAND_X, ISLAND_Y, top)
            outlines = {n: footprint(type_of(n), p) for n, p in poses.items()}
            outlines.update({n: footprint(k, p) for n, (k, p) in clutter.items()})
            check_apart(outlines)
            result.apply(island)
            assert {"right-of", "behind", "near"} <= reasoner.describe("cup-1", "plate-1")
            assert {"right-of", "near"} <= reasoner.describe("knife-1", "plate-1")
        finally:
            island.restore(snapshot)


def test_a_cup_on_a_new_saucer(island: World) -> None:
    """``(on saucer-1)`` with the saucer new: the cup stands on its top, the support names it."""
    top = island.surface(ISLAND).top_z_m
    reasoner = SpatialReasoner(island, seed=0)
    result = reasoner.arrange(
        {
            "cup-1": "((on saucer-1) (for cup-1))",
            "saucer-1": f"((on {ISLAND}) (for saucer-1))",
        },
        seed=3,
    )
    assert result.success, result.failures
    saucer, cup = (result.placements[n] for n in ("saucer-1", "cup-1"))
    check_on_surface("saucer", saucer.pose_in_world, ISLAND_X, ISLAND_Y, top)
    saucer_top = top + HEIGHTS_M["saucer"]
    assert cup.pose_in_world.z - HEIGHTS_M["cup"] / 2 == pytest.approx(saucer_top, abs=2e-3)
    offset = math.dist(cup.pose_in_world.position[:2], saucer.pose_in_world.position[:2])
    assert offset <= RADII_M["saucer"] - RADII_M["cup"] + 1e-3
    assert (saucer.support, cup.support) == (ISLAND, "saucer-1")


# --- diagnosis and bounds ----------------------------------------------------------------------


def test_a_contradiction_names_the_object_and_its_relations(island: World) -> None:
    """A fork left of AND right of a new plate: a failure naming fork-1 and both relations."""
    before = state(island)
    fork = f"((left-of plate-1) (right-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))"
    result = SpatialReasoner(island, seed=0).arrange({"plate-1": PLATE, "fork-1": fork}, seed=0)
    assert not result.success and result.placements == {}
    first = result.failures[0]
    assert first.object == "fork-1"
    assert "(left-of plate-1) and (right-of plate-1) contradict" in first.message
    assert [f.object for f in result.failures] == ["fork-1"]
    assert result.reason is not None and "alternatives" in result.reason
    assert state(island) == before
    with pytest.raises(InvalidInputError, match="failed"):
        result.apply(island)
    assert json.loads(json.dumps(result.to_json()))["failures"][0]["object"] == "fork-1"


def test_an_impossible_object_fails_at_once(island: World) -> None:
    """A designator referring to no object of the arrangement, impossible: no backtracking."""
    fork = f"((left-of plate-1) (right-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))"
    island.add_object("plate-1", "plate", (-1.0, 1.5))
    try:
        result = arrange(SpatialReasoner(island), {"fork-1": fork, "cup-1": CUP}, seed=0)
    finally:
        island.remove_object("plate-1")
    assert not result.success and result.backtracks == 0
    assert result.failures[0].object == "fork-1" and "contradict" in result.failures[0].message


def test_the_candidate_bound_ends_the_search_with_a_failure(side_table: World) -> None:
    """A tiny max_candidates: a failure saying so, not a hang; a bigger one succeeds."""
    reasoner = SpatialReasoner(side_table, seed=0)
    bottle = side_table.add_object("bottle-1", "bottle", (0.5, 0.0))
    try:
        assert bottle.pose_in_world.z > TABLE_TOP_M
        result = reasoner.arrange(TWO_PLATES, seed=0, max_candidates=1)  # 2 objects need 2
        assert not result.success and result.placements == {}
        assert "max_candidates=1" in result.failures[0].message
        assert result.reason is not None and "bound of 1 candidates" in result.reason
        # a chain step may overshoot by the consecutive-rejection limit (200), no more
        assert 1 <= result.candidates <= 1 + 201
        assert reasoner.arrange(TWO_PLATES, seed=0, max_candidates=10_000).success
    finally:
        side_table.remove_object("bottle-1")


# --- backtracking ------------------------------------------------------------------------------


def greedy_fails(reasoner: SpatialReasoner, world: World, seed: int) -> bool:
    """Whether placing plate-1 then plate-2, each at its first solution, fails."""
    pose = reasoner.resolve(TWO_PLATES["plate-1"], seed=seed).solutions[0].pose_in_world
    world.add_object("plate-1", "plate", pose)
    try:
        reasoner.resolve(TWO_PLATES["plate-2"], seed=seed)
    except DesignatorResolutionError:
        return True
    finally:
        world.remove_object("plate-1")
    return False


def test_backtracking_finds_room_for_two_plates_beside_a_random_bottle(
    side_table: World,
) -> None:
    """12 random bottles on a small table: greedy fails for several; arranging never does."""
    reasoner = SpatialReasoner(side_table, seed=0)
    rng = np.random.default_rng(15)
    needed = 0
    for seed in range(12):
        low, high = BOTTLE_X_RANGES[seed % 2]
        bottle_xy = (rng.uniform(low, high), rng.uniform(-0.03, 0.03))
        bottle = side_table.add_object("bottle-1", "bottle", bottle_xy).pose_in_world
        try:
            greedy = greedy_fails(reasoner, side_table, seed)
            before = state(side_table)
            result = reasoner.arrange(TWO_PLATES, seed=seed)
            assert state(side_table) == before
        finally:
            side_table.remove_object("bottle-1")
        assert result.success, (seed, bottle_xy, result.failures)
        if greedy:
            needed += 1
            assert result.backtracks > 0, (seed, result)
        poses = {n: p.pose_in_world for n, p in result.placements.items()}
        for pose in poses.values():
            check_on_surface("plate", pose, TABLE_X, TABLE_Y, TABLE_TOP_M)
        outlines = {n: footprint("plate", p) for n, p in poses.items()}
        outlines["bottle-1"] = footprint("bottle", bottle)
        check_apart(outlines)
    assert needed >= 5


# --- determinism and the world -----------------------------------------------------------------


def test_the_same_seed_gives_the_same_poses(island: World) -> None:
    reasoner = SpatialReasoner(island, seed=0)
    runs = [reasoner.arrange(SET, seed=seed) for seed in (4, 4, 5, 6, 7)]
    poses = [{n: p.pose_in_world for n, p in r.placements.items()} for r in runs]
    assert poses[0] == poses[1]
    assert (runs[0].candidates, runs[0].backtracks) == (runs[1].candidates, runs[1].backtracks)
    assert any(p != poses[0] for p in poses[2:])  # other seeds may differ; here one does
    other = SpatialReasoner(island, seed=99).arrange(SET, seed=4)  # the reasoner's seed aside
    assert {n: p.pose_in_world for n, p in other.placements.items()} == poses[0]


def test_the_world_changes_only_when_the_arrangement_is_applied(island: World) -> None:
    """An existing plate is moved, new objects are added, and only by ``apply``."""
    reasoner = SpatialReasoner(island, seed=0)
    snapshot = island.snapshot()
    try:
        island.add_object("plate-1", "plate", (-1.2, 0.8))
        island.add_object("cup-9", "cup", (-1.0, 2.6))
        before = state(island)
        result = reasoner.arrange({"plate-1": PLATE, "fork-1": FORK, "knife-1": KNIFE}, seed=1)
        assert result.success
        assert state(island) == before
        island.apply(result)  # World.apply: the same as result.apply(island)
        after = state(island)
        assert set(after) == {"plate-1", "cup-9", "fork-1", "knife-1"}
        assert after["cup-9"] == before["cup-9"]
        for name, placement in result.placements.items():
            assert after[name] == (type_of(name), placement.pose_in_world)
        assert after["plate-1"] != before["plate-1"]
    finally:
        island.restore(snapshot)


def test_an_interrupted_search_leaves_the_world_restored(
    island: World, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A KeyboardInterrupt in the middle of the search: the world is as before."""
    from spatial_designators import arrangement_search

    calls = {"n": 0}
    place = arrangement_search.Search._place

    def interrupting(self: arrangement_search.Search, item: Item) -> None:
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt
        place(self, item)

    monkeypatch.setattr(arrangement_search.Search, "_place", interrupting)
    before = state(island)
    with pytest.raises(KeyboardInterrupt):
        SpatialReasoner(island, seed=0).arrange(SET, seed=0)
    assert state(island) == before and calls["n"] == 2


def test_ctrl_c_stops_the_search_and_is_raised_once_the_world_is_restored(
    island: World, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A SIGINT during the search is held back: the search stops, the world is restored, then
    KeyboardInterrupt is raised (no object placed after the signal)."""
    from spatial_designators import arrangement_search

    placed: list[str] = []
    place = arrangement_search.Search._place

    def signalling(self: arrangement_search.Search, item: Item) -> None:
        place(self, item)
        placed.append(item.name)
        if len(placed) == 1:
            signal.raise_signal(signal.SIGINT)

    monkeypatch.setattr(arrangement_search.Search, "_place", signalling)
    before = state(island)
    with pytest.raises(KeyboardInterrupt):
        SpatialReasoner(island, seed=0).arrange(SET, seed=0)
    assert state(island) == before and placed == ["plate-1"]


# --- input errors ------------------------------------------------------------------------------


def test_bad_input_is_refused_with_typed_errors(island: World) -> None:
    reasoner = SpatialReasoner(island, seed=0)
    with pytest.raises(InvalidInputError, match="at least one object"):
        reasoner.arrange({})
    with pytest.raises(InvalidInputError, match=r"at least one \(key value\) property"):
        reasoner.arrange({"plate-1": ""})
    with pytest.raises(InvalidInputError, match="location designators"):
        reasoner.arrange({"plate-1": cast(Any, ObjectDesignator("((name plate-1))"))})
    with pytest.raises(UnknownNameError, match="lft-of"):
        reasoner.arrange({"plate-1": PLATE, "fork-1": "((lft-of plate-1))"})
    with pytest.raises(CircularReferenceError, match="plate-1 -> fork-1 -> plate-1"):
        reasoner.arrange(
            {"plate-1": "((near fork-1))", "fork-1": "((left-of plate-1))"},
        )
    with pytest.raises(InvalidInputError, match="is for 'fork-2'"):
        reasoner.arrange({"fork-1": "((on kitchen_island_surface) (for fork-2))"})
    with pytest.raises(UnknownNameError, match="object type"):
        reasoner.arrange({"teapot-1": f"((on {ISLAND}))"})
    with pytest.raises(InvalidInputError, match="max_candidates"):
        reasoner.arrange({"plate-1": PLATE}, max_candidates=0)
    with pytest.raises(InvalidInputError, match="seed"):
        reasoner.arrange({"plate-1": PLATE}, seed=-1)
    island.add_object("plate-1", "plate", (-1.0, 1.5))
    try:
        with pytest.raises(TypeClashError, match="'plate-1' is a plate"):
            reasoner.arrange({"plate-1": f"((on {ISLAND}) (type cup))"})
    finally:
        island.remove_object("plate-1")
    assert island.object_names == ()


def test_a_location_designator_object_is_accepted_and_left_unresolved(island: World) -> None:
    reasoner = SpatialReasoner(island, seed=0)
    plate = reasoner.location(f"((on {ISLAND}))")
    result = reasoner.arrange({"plate-1": plate, "fork-1": FORK}, seed=2)
    assert result.success and not plate.is_resolved
    assert isinstance(result, Arrangement)


# --- the command line --------------------------------------------------------------------------


@pytest.fixture
def files(tmp_path: Path) -> Callable[[str, str | bytes], str]:
    def write(name: str, data: str | bytes) -> str:
        path = tmp_path / name
        path.write_bytes(data if isinstance(data, bytes) else data.encode("utf-8"))
        return str(path)

    return write


def test_cli_json_contract(files: Files, capsys: pytest.CaptureFixture[str]) -> None:
    path = files("set.json", json.dumps({"objects": {"plate-1": PLATE, "fork-1": FORK}}))
    assert main(["arrange", "kitchen", path, "--json", "--seed", "2"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == ARRANGE_JSON_KEYS
    assert data["success"] is True and data["failures"] == []
    assert list(data["placements"]) == ["plate-1", "fork-1"]
    for placement in data["placements"].values():
        assert set(placement) == {"position", "orientation", "yaw", "support"}
        assert placement["support"] == ISLAND
    # bounded work: two objects, each at least one candidate, none backtracked in this scene
    assert isinstance(data["candidates"], int) and 2 <= data["candidates"] <= 2 * 201
    assert data["backtracks"] == 0


def test_cli_text_output_has_one_line_per_object(
    files: Files, capsys: pytest.CaptureFixture[str]
) -> None:
    path = files("set.json", json.dumps({"objects": SET}))
    assert main(["arrange", "kitchen", path]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(":")[0] for line in lines[:4]] == list(SET)
    assert all(ISLAND in line for line in lines[:4]) and len(lines) == 5


def test_cli_exit_code_3_when_the_arrangement_cannot_be_met(
    files: Files, capsys: pytest.CaptureFixture[str]
) -> None:
    fork = "((left-of plate-1) (right-of plate-1) (for fork-1) (on kitchen_island_surface))"
    path = files("bad.json", json.dumps({"objects": {"plate-1": PLATE, "fork-1": fork}}))
    assert main(["arrange", "kitchen", path, "--json"]) == 3
    data = json.loads(capsys.readouterr().out)
    assert data["success"] is False and data["placements"] == {}
    assert data["failures"][0]["object"] == "fork-1"
    assert main(["arrange", "kitchen", path]) == 3
    assert "contradict" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        (None, "cannot read"),
        ("{", "invalid JSON"),
        ("[]", "must be a JSON object"),
        (json.dumps({"objects": {"plate-1": PLATE}, "extra": 1}), "extra: unknown key"),
        (json.dumps({"object": {"plate-1": PLATE}}), "object: unknown key"),
        (json.dumps({}), "objects: must be a non-empty object"),
        (json.dumps({"objects": {}}), "objects: must be a non-empty object"),
        (json.dumps({"objects": ["plate-1"]}), "objects: must be a non-empty object"),
        (json.dumps({"objects": {"plate-1": 3}}), "objects.plate-1: must be designator text"),
        ('{"objects": {"plate-1": "((on x))", "plate-1": "((on y))"}}', "given twice"),
        ('{"objects": ' + "[" * 30 + "]" * 30 + "}", "nested deeper than 20 levels"),
        ("{}".encode("utf-16-le"), "not UTF-8 text"),
        (b'{"objects": {"plate-1": "\xe9"}}', "not UTF-8 text"),
        (json.dumps({"objects": {"plate-1": "((on kitchen_island_surface)"}}), "line 1"),
        (json.dumps({"objects": {"fork-1": "((left-of plate-7))"}}), "plate-7"),
    ],
)
def test_cli_bad_files_exit_2(
    files: Files, capsys: pytest.CaptureFixture[str], content: str | bytes | None, expected: str
) -> None:
    path = "/nonexistent/arrangement.json" if content is None else files("a.json", content)
    assert main(["arrange", "kitchen", path]) == 2
    captured = capsys.readouterr()
    assert expected in captured.err and captured.out == ""
