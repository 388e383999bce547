"""Random scenes and designators over the built-in kitchen, the checks of a resolved pose, and
the world-state helpers of the robustness tests.

Shared by the robustness tests and ``bench/soak.py``. Every case is drawn from one integer
seed, so a failure names a reproducible case: ``random_case(seed)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pybullet

from spatial_designators import describe
from spatial_designators.world import World, load_scene

SURFACES = ("kitchen_island_surface", "sink_area_surface", "table_surface")
REFERENCE_TYPES = ("plate", "cup", "bowl", "mug")
PLACED_TYPES = ("fork", "knife", "spoon", "cup", "mug", "plate", "bowl")
DIRECTIONS = ("left-of", "right-of", "in-front-of", "behind")
DISTANCES = ("near", "far-from")
COUNTS = (1, 2, 3, 4, 6, 0, -1, 10**6)


ISLAND = "kitchen_island_surface"


def world_state(world: World) -> tuple:
    """Everything an error must not change: objects, poses, surfaces and every pybullet body."""
    cid = world.client_id
    bodies = []
    for i in range(pybullet.getNumBodies(physicsClientId=cid)):
        body = pybullet.getBodyUniqueId(i, physicsClientId=cid)
        bodies.append((body, pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)))
    objects = tuple((n, world.object_type(n), world.object_pose(n)) for n in world.object_names)
    return objects, tuple(world.surfaces), tuple(bodies)


def connected_clients(limit: int = 256) -> int:
    """How many pybullet clients of this process are connected (ids 0 .. limit - 1)."""
    return sum(pybullet.getConnectionInfo(i)["isConnected"] for i in range(limit))


@dataclass(frozen=True)
class Case:
    """A random scene (object list) and a designator on it.

    Attributes:
        seed: The seed the case was drawn from.
        objects: The scene's objects, as scene-file entries.
        description: The designator as text.
        placed: The ``(for OBJ)`` name.
        placed_type: Its type.
        relations: ``(relation, reference)`` pairs of the description.
        surface: The ``(on SURFACE)`` value, or None.
        viewpoint: The ``(viewpoint (x y))`` value, or None.
        n: How many solutions to ask for.
    """

    seed: int
    objects: tuple[dict[str, Any], ...]
    description: str
    placed: str
    placed_type: str
    relations: tuple[tuple[str, str], ...] = ()
    surface: str | None = None
    viewpoint: tuple[float, float] | None = None
    n: int = 1
    table_setting: bool = False
    extras: tuple[str, ...] = field(default=())

    def scene(self) -> dict[str, Any]:
        """The case's scene-file dict."""
        return {"environment": "kitchen", "objects": [dict(o) for o in self.objects]}

    def add_objects(self, world: World) -> None:
        """Add the case's objects to an empty kitchen (as :meth:`scene` would place them)."""
        for o in self.objects:
            world.add_object(o["name"], o["type"], o["position"])

    def remove_objects(self, world: World) -> None:
        """Remove the case's objects again."""
        for o in self.objects:
            world.remove_object(o["name"])


def _surface_point(world: World, rng: np.random.Generator, surface: str) -> tuple[float, float]:
    s = world.surface(surface)
    u = (rng.random(2) - 0.5) * 0.8 * np.asarray(s.size_xy_m)
    c, si = math.cos(s.yaw_rad), math.sin(s.yaw_rad)
    x = s.center_xy_in_world[0] + c * u[0] - si * u[1]
    y = s.center_xy_in_world[1] + si * u[0] + c * u[1]
    return (round(float(x), 3), round(float(y), 3))


def _floor_point(world: World, rng: np.random.Generator) -> tuple[float, float] | None:
    """A random point of the kitchen floor with no surface above it, or None."""
    for _ in range(20):
        x, y = float(rng.uniform(-3.6, 1.6)), float(rng.uniform(-2.1, 3.1))
        if world.surface_below(x, y) is None:
            return (round(x, 3), round(y, 3))
    return None


def random_objects(world: World, rng: np.random.Generator) -> list[dict[str, Any]]:
    """Up to four collision-free reference objects (added to ``world``).

    Mostly on the surfaces; about one in seven stands on the floor (relations to it rest the
    placed object on the floor).
    """
    objects: list[dict[str, Any]] = []
    wanted = int(rng.integers(1, 5))
    for i in range(40):
        if len(objects) >= wanted or (i >= 4 and objects):
            break
        type_name = str(rng.choice(REFERENCE_TYPES))
        name = f"{type_name}-{i + 1}"
        point = _floor_point(world, rng) if rng.random() < 0.15 else None
        if point is None:
            surface = str(rng.choice(SURFACES, p=(0.6, 0.2, 0.2)))
            point = _surface_point(world, rng, surface)
        x, y = point
        world.add_object(name, type_name, (x, y))
        report = world.contacts(name)
        if report.collides("object") or any(c.distance_m < -0.01 for c in report.environment):
            world.remove_object(name)
            continue
        objects.append({"name": name, "type": type_name, "position": [x, y]})
    return objects


def support_of(world: World, name: str) -> str | None:
    """The surface object ``name`` rests on, or None (the floor)."""
    obj = world.object(name)
    x, y = obj.box_in_world.center.position[:2]
    surface = world.surface_below(x, y)
    if surface is None or abs(obj.aabb_in_world.min_m[2] - surface.top_z_m) > 0.01:
        return None
    return surface.name


def random_case(seed: int, kitchen: World | None = None) -> Case:
    """Draw a scene and a designator from ``seed`` (a few cases are meant to be invalid).

    ``kitchen``: an empty built-in kitchen to draw the scene in (it is left empty again);
    default: a new one.
    """
    rng = np.random.default_rng(seed)
    if kitchen is None:
        with load_scene({"environment": "kitchen"}) as world:
            objects = random_objects(world, rng)
    else:
        objects = random_objects(kitchen, rng)
        for o in objects:
            kitchen.remove_object(o["name"])
    names = [o["name"] for o in objects]
    placed_type = str(rng.choice(PLACED_TYPES))
    placed = f"{placed_type}-9"  # a new object; its type read from its name
    if rng.random() < 0.1:  # move an object of the scene instead
        placed = str(rng.choice(names))
        placed_type = next(o["type"] for o in objects if o["name"] == placed)
    props: list[str] = []
    relations: list[tuple[str, str]] = []
    surface = None
    viewpoint = None
    table_setting = False
    if rng.random() < 0.15:
        table_setting = True
        surface = str(rng.choice(SURFACES))
        count = int(rng.choice(COUNTS))
        props += [f"(on {surface})", "(context table-setting)", f"(object-count {count})"]
    else:
        for _ in range(int(rng.integers(0, 4))):
            relation = str(rng.choice(DIRECTIONS + DISTANCES))
            roll = rng.random()
            if roll < 0.04:
                reference = "nothing-1"  # unknown reference
            elif roll < 0.08:
                reference = placed  # related to itself
            else:
                reference = str(rng.choice(names))
            relations.append((relation, reference))
            props.append(f"({relation} {reference})")
        if not relations or rng.random() < 0.4:
            surface = str(rng.choice(SURFACES))
            if rng.random() < 0.03:
                surface = "kitchen_isle"  # unknown surface
            props.append(f"(on {surface})")
        if relations and rng.random() < 0.15:
            vx, vy = (float(v) for v in np.round(rng.uniform(-3.0, 2.0, size=2), 2))
            viewpoint = (vx, vy)
            props.append(f"(viewpoint ({vx} {vy}))")
    extras: list[str] = []
    if rng.random() < 0.2:
        extras.append(f"(sampler {rng.choice(['random', 'priority'])})")
    props += extras
    props.append(f"(for {placed})")
    order = rng.permutation(len(props))
    description = "(" + " ".join(props[i] for i in order) + ")"
    return Case(
        seed=seed,
        objects=tuple(objects),
        description=description,
        placed=placed,
        placed_type=placed_type,
        relations=tuple(relations),
        surface=surface,
        viewpoint=viewpoint,
        n=int(rng.integers(1, 4)),
        table_setting=table_setting,
        extras=tuple(extras),
    )


def pose_problems(world: World, case: Case, placement: Any) -> list[str]:
    """What is wrong with ``placement`` as a solution of ``case`` (empty: nothing).

    The placed object is put at the pose (moved there if it exists, added otherwise), checked
    for its support, collisions and relations by :func:`describe`, then put back.
    """
    name = case.placed
    pose = placement.pose_in_world
    existed = name in world.object_names
    old_pose = world.object_pose(name) if existed else None
    if existed:
        world.move_object(name, pose)
    else:
        world.add_object(name, case.placed_type, pose)
    problems: list[str] = []
    try:
        obj = world.object(name)
        expected = {case.surface}
        if case.surface is None and case.relations:
            # references on different supports: the object goes on one of them
            expected = {support_of(world, reference) for _, reference in case.relations}
        expected_support = placement.support
        if placement.support not in expected:
            problems.append(
                f"support {placement.support!r}, expected one of {sorted(map(str, expected))}"
            )
        elif expected_support is None:  # on the floor, not inside furniture
            if abs(obj.aabb_in_world.min_m[2]) > 2e-3:
                problems.append(f"lowest point at z {obj.aabb_in_world.min_m[2]:.4f} m, floor 0")
            if any(c.distance_m < -0.01 for c in world.contacts(name).environment):
                problems.append("inside furniture")
        else:
            surface = world.surface(expected_support)
            if abs(obj.aabb_in_world.min_m[2] - surface.top_z_m) > 2e-3:
                problems.append(
                    f"lowest point at z {obj.aabb_in_world.min_m[2]:.4f} m, "
                    f"surface top {surface.top_z_m:.4f} m"
                )
            for x, y, _ in obj.box_in_world.corners():
                if not surface.contains_xy(x, y):
                    problems.append(f"corner ({x:.3f}, {y:.3f}) off {surface.name}")
                    break
        report = world.contacts(name)
        if report.collides("object"):
            problems.append(f"collides: {report}")
        for relation, reference in case.relations:
            holds = describe(world, name, reference, viewpoint=case.viewpoint)
            if relation not in holds:
                problems.append(f"({relation} {reference}) does not hold; holds: {sorted(holds)}")
    finally:
        if existed:
            world.move_object(name, old_pose)
        else:
            world.remove_object(name)
    return problems


def check_case(kitchen: World, case: Case) -> tuple[str, list[str]]:
    """Resolve ``case`` in an empty built-in kitchen; return its outcome and the problems found.

    The outcome is ``"resolved"`` or the name of the :class:`SpatialDesignatorError` subclass
    raised. Problems: any other exception, a changed world, a wrong pose (see
    :func:`pose_problems`). The kitchen is left empty.
    """
    from spatial_designators import SpatialReasoner
    from spatial_designators.errors import SpatialDesignatorError

    case.add_objects(kitchen)
    try:
        before = world_state(kitchen)
        problems: list[str] = []
        try:
            result = SpatialReasoner(kitchen, seed=case.seed).resolve(case.description, n=case.n)
        except SpatialDesignatorError as e:
            outcome, solutions = type(e).__name__, ()
        except Exception as e:
            return "crash", [f"{type(e).__name__}: {e}"]
        else:
            outcome, solutions = "resolved", result.solutions
        if world_state(kitchen) != before:
            problems.append("resolving changed the world")
        for placement in solutions:
            problems += [
                f"{placement.pose_in_world}: {p}" for p in pose_problems(kitchen, case, placement)
            ]
        return outcome, problems
    finally:
        case.remove_objects(kitchen)


def resolve_all(
    scene: dict[str, Any], designators: list[str], seed: int
) -> list[list[list[float]]]:
    """Resolve each designator (3 solutions) in a new world of ``scene``; return the poses.

    Each first solution is placed as a cup before the next designator, so later results
    depend on earlier ones. A pose is ``[x, y, z, qx, qy, qz, qw]``.
    """
    from spatial_designators import SpatialReasoner

    out = []
    with load_scene(scene) as world:
        reasoner = SpatialReasoner(world, seed=seed)
        for i, description in enumerate(designators):
            result = reasoner.resolve(description, n=3)
            out.append(
                [
                    [*p.pose_in_world.position, *p.pose_in_world.orientation]
                    for p in result.solutions
                ]
            )
            world.add_object(f"placed-{i}", "cup", result.solutions[0].pose_in_world)
    return out
