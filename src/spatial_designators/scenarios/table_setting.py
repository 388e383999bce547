"""Setting a table for N in projection: the thesis's evaluation scenario (sections 10.3, 11).

Start: tableware for N sets (plates, cups or mugs, forks, knives) on a counter
(``sink_area_surface``), the PR2 in the kitchen. For each object, in projection (teleported
motions, no dynamics): find it with an object designator, resolve a base pose to reach it, pick
it (IK, attach to the gripper), resolve the put-down location with the thesis's designator
(``(reachable-by pr2)`` added when there is a robot), resolve the base pose from which it can be
put there (the ``reachable-by`` check does both at once and reports base and arm), place it
(detach), and check that it is stable: a short physics simulation in a robot-free mirror must
move it less than 1 cm. Without a robot in the scene the objects are moved directly.

A failure of one placement is recorded with the designator's diagnostics; the scenario goes on
(or stops, with ``stop_on_failure``) and never raises for it.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from ..designators import LocationDesignator
from ..errors import DesignatorResolutionError, InvalidInputError, SpatialDesignatorError
from ..pose import Pose
from ..reasoner import Placement, SpatialReasoner
from ..world.stability import STABLE_DISPLACEMENT_M, StabilityChecker
from .report import Failure, PlacementRecord, TableSettingReport

if TYPE_CHECKING:
    from ..world import World

SamplerChoice = Literal["auto", "random", "priority"]
Progress = Callable[[str], None]

TABLE = "kitchen_island_surface"
COUNTER = "sink_area_surface"
#: Where the PR2 starts in the built-in kitchen: between the island and the sink, facing it.
DEFAULT_ROBOT_BASE = (0.45, 0.6, 0.0)
CLUTTER_TYPES = ("cereal", "bottle")


@dataclass(frozen=True)
class TableSettingConfig:
    """Options of a table-setting run.

    Attributes:
        sets: Place settings to lay (1 to 8): each a plate, a cup (or mug), a fork, a knife.
        seed: Seed of every random choice.
        sampler: ``auto`` (the library's rule), ``random`` or ``priority`` for every designator.
        clutter: Non-tableware objects (cereal boxes, bottles) put on the table first.
        table: The surface to set.
        counter: The surface the tableware starts on.
        cup_type: ``"cup"`` or ``"mug"``.
        stop_on_failure: Stop at the first failed placement instead of going on.
        stability_duration_s: Simulated time of each stability check, s.
    """

    sets: int = 4
    seed: int = 0
    sampler: SamplerChoice = "auto"
    clutter: int = 0
    table: str = TABLE
    counter: str = COUNTER
    cup_type: Literal["cup", "mug"] = "cup"
    stop_on_failure: bool = False
    stability_duration_s: float = 0.1

    def __post_init__(self) -> None:
        if isinstance(self.sets, bool) or not isinstance(self.sets, int) or not 1 <= self.sets <= 8:
            raise InvalidInputError(f"sets must be a whole number from 1 to 8, got {self.sets!r}")
        if (
            isinstance(self.clutter, bool)
            or not isinstance(self.clutter, int)
            or not 0 <= self.clutter <= 50
        ):
            raise InvalidInputError(
                f"clutter must be a whole number from 0 to 50, got {self.clutter!r}"
            )
        if self.sampler not in ("auto", "random", "priority"):
            raise InvalidInputError(
                f"sampler must be auto, random or priority, got {self.sampler!r}"
            )
        if self.cup_type not in ("cup", "mug"):
            raise InvalidInputError(f"cup_type must be cup or mug, got {self.cup_type!r}")


@dataclass
class _Item:
    name: str
    type: str
    designator: str
    plate: str | None = None


def put_down_designator(item_type: str, name: str, k: int, sets: int, table: str) -> str:
    """The thesis's put-down designator of object ``name`` of set ``k``."""
    plate = f"plate-{k}"
    if item_type == "plate":
        return f"((on {table}) (context table-setting) (object-count {sets}) (for {name}))"
    if item_type in ("cup", "mug"):
        return f"((right-of {plate}) (behind {plate}) (near {plate}) (for {name}) (on {table}))"
    if item_type == "fork":
        return f"((left-of {plate}) (near {plate}) (for {name}) (on {table}))"
    if item_type == "knife":
        return f"((right-of {plate}) (near {plate}) (for {name}) (on {table}))"
    raise InvalidInputError(f"no put-down designator for type '{item_type}'")


def cutlery_items(config: TableSettingConfig, forks: int = 3, knives: int = 3) -> list[_Item]:
    """One plate with several forks and knives around it (thesis Figure 11.1)."""
    items = [_Item("plate-1", "plate", put_down_designator("plate", "plate-1", 1, 1, config.table))]
    for kind, count in (("fork", forks), ("knife", knives)):
        for i in range(1, count + 1):
            name = f"{kind}-{i}"
            items.append(
                _Item(name, kind, put_down_designator(kind, name, 1, 1, config.table), "plate-1")
            )
    return items


def set_items(config: TableSettingConfig) -> list[_Item]:
    """The objects of ``config.sets`` place settings, in the order they are laid."""
    items = []
    for k in range(1, config.sets + 1):
        for item_type in ("plate", config.cup_type, "fork", "knife"):
            name = f"{item_type}-{k}"
            d = put_down_designator(item_type, name, k, config.sets, config.table)
            items.append(_Item(name, item_type, d, None if item_type == "plate" else f"plate-{k}"))
    return items


class TableSetting:
    """One table-setting run on a world (which it changes: objects end up on the table).

    Args:
        world: The scene; it must have the ``config.table`` surface, and the
            ``config.counter`` surface unless the tableware is already in the world.
        config: The options.
        progress: Called with one line per step (e.g. ``print``).
        items: The objects to lay (default: :func:`set_items`, ``config.sets`` place settings;
            :func:`cutlery_items` gives the forks-and-knives variant).
        pictures_dir: If given, the costmap of every stage is drawn there as it is resolved
            (``costmap_NN_<object>.png``, like thesis Figure 10.11); not counted in the timings.
    """

    def __init__(
        self,
        world: World,
        config: TableSettingConfig | None = None,
        *,
        progress: Progress | None = None,
        pictures_dir: str | Path | None = None,
        items: list[_Item] | None = None,
    ) -> None:
        self.items = items if items is not None else set_items(config or TableSettingConfig())
        self.pictures_dir = None if pictures_dir is None else Path(pictures_dir)
        self.pictures: list[Path] = []
        self.world = world
        self.config = config or TableSettingConfig()
        self.reasoner = SpatialReasoner(world, seed=self.config.seed)
        if self.config.sampler != "auto":
            choice = self.config.sampler
            self.reasoner.resolver.costmaps.choose_sampler = lambda d: choice
        self._progress = progress or (lambda line: None)
        self.stages: list[tuple[str, str]] = []  # (object, designator) of each resolved stage
        self._tucked: dict[str, float] | None = None

    # --- setup -------------------------------------------------------------------------------

    def _lay_out(self, names_types: list[tuple[str, str]], surface: str) -> list[Failure]:
        """Put objects on a surface at random collision-free spots (setup, not the scenario).

        Plates go side by side first; then the biggest footprints first, so the small ones
        fill the gaps (with a robot: the reverse order of picking, each spot checked
        reachable).
        """
        failures = []

        def area(item: tuple[str, str]) -> float:
            sx, sy, _ = self.world.object_types.size_m(item[1])
            return -sx * sy

        plates = [n for n, t in names_types if t == "plate" and n not in self.world.object_names]
        self._row_of_plates(plates, surface)
        robot_picks = self.world.robot is not None and surface == self.config.counter
        # With a robot, lay in the reverse order of picking: when an object is checked for
        # reachability here, the objects around it are exactly those still there at its pick.
        order = names_types[::-1] if robot_picks else sorted(names_types, key=area)
        for name, item_type in order:
            if name in self.world.object_names:
                continue
            d = f"((on {surface}) (for {name}) (sampler random))"
            if robot_picks:
                # the robot must be able to pick it up: plates (grasped at the near rim) on the
                # far half of the counter, the small things on the half facing the robot
                near, far = self._sides_facing_robot(surface)
                half = far if item_type == "plate" else near
                d = d[:-1] + f" (side {half}) (reachable-by pr2))"
            try:
                pose = self.reasoner.resolve(d).solutions[0].pose_in_world
            except DesignatorResolutionError as e:
                failures.append(Failure(name, item_type, d, "setup", str(e)))
                continue
            self.world.add_object(name, item_type, pose)
        return failures

    def _row_of_plates(self, names: list[str], surface_name: str) -> None:
        """Plates side by side in rows along the long axis of the counter.

        Candidate spots are 2 cm apart along two rows (with a robot, the row on the far half
        first: plates are grasped at the near rim); each plate takes the first spot that
        collides with nothing (a sink basin, another object) and that the robot can reach.
        Plates without a spot are left to random placement.
        """
        if not names:
            return
        surface = self.world.surface(surface_name)
        sx, sy = surface.size_xy_m
        long_is_x = sx >= sy
        length, depth = (sx, sy) if long_is_x else (sy, sx)
        diameter = max(self.world.object_types.size_m("plate")[:2])
        if length < diameter or depth < diameter:
            return
        rows = [0.0]
        if depth >= 2 * diameter:
            rows = [0.25 * depth, -0.25 * depth]
            if self.world.robot is not None:
                _, far = self._sides_facing_robot(surface_name)
                if far in ("front", "right"):
                    rows.reverse()
        step = diameter + 0.02
        count = int((length - diameter) // step) + 1
        c, s = math.cos(surface.yaw_rad), math.sin(surface.yaw_rad)
        cx, cy = surface.center_xy_in_world
        spots = []
        for offset in rows:
            for k in range(count):
                along = -0.5 * (count - 1) * step + k * step
                lx, ly = (along, offset) if long_is_x else (offset, along)
                spots.append((cx + c * lx - s * ly, cy + s * lx + c * ly))
        for name in names:
            while spots:
                x, y = spots.pop(0)
                pose = self.world.resting_pose("plate", x, y, 0.0, surface)
                report = self.world.probe_contacts("plate", pose)
                # real semantic maps have hulls a few mm above their surface boxes: only a
                # deep overlap with the environment (a sink basin) rules a spot out
                deep = any(c.distance_m < -0.01 for c in report.environment)
                if not report.collides("object") and not deep and self._reachable(name, pose):
                    self.world.add_object(name, "plate", pose)
                    break

    def _reachable(self, name: str, pose: Pose) -> bool:
        """Whether the robot (if any) could put object ``name`` at ``pose`` (so pick it)."""
        if self.world.robot is None:
            return True
        designator = LocationDesignator([("for", name)], resolver=self.reasoner.resolver)
        return self.reasoner.robot.put_down_solution(designator, pose) is not None

    def _sides_facing_robot(self, surface_name: str) -> tuple[str, str]:
        """The halves of a surface, across its short axis, near and far from the robot."""
        surface = self.world.surface(surface_name)
        x, y, _ = self.world.robot_base
        local = surface.to_surface_xy(x, y)
        if surface.size_xy_m[0] <= surface.size_xy_m[1]:
            return ("back", "front") if local[0] > 0 else ("front", "back")
        return ("left", "right") if local[1] > 0 else ("right", "left")

    def prepare(self) -> list[Failure]:
        """Put the clutter on the table and the tableware on the counter (when missing)."""
        self.world.surface(self.config.table)  # UnknownNameError lists the surfaces
        clutter = [
            (f"{CLUTTER_TYPES[i % 2]}-{i + 1}", CLUTTER_TYPES[i % 2])
            for i in range(self.config.clutter)
        ]
        failures = self._lay_out(clutter, self.config.table)
        missing = [(i.name, i.type) for i in self.items if i.name not in self.world.object_names]
        if missing:
            self.world.surface(self.config.counter)
            failures += self._lay_out(missing, self.config.counter)
        if self.world.robot is not None:
            self._tucked = self.world.joint_positions()
        return failures

    # --- one placement -----------------------------------------------------------------------

    def _resolve(self, description: str) -> tuple[Placement, int, dict[str, int]]:
        result = self.reasoner.resolve(description)
        return result.solutions[0], result.candidates, dict(result.rejections)

    def _set_arm(self, arm: str, joints: tuple[float, ...]) -> None:
        names = self.reasoner.robot.kinematics.arm_joint_names(arm)
        self.world.set_joint_positions(dict(zip(names, joints, strict=True)))

    def _tuck(self) -> None:
        if self._tucked is not None:
            self.world.set_joint_positions(self._tucked)

    def _pick(self, item: _Item) -> tuple[int, dict[str, int], float]:
        """Find, reach and grasp the object; return (candidates, rejections, resolution s)."""
        start = time.perf_counter()
        found = self.reasoner.resolver.object(
            f"((name {item.name}) (type {item.type}))"
        ).reference()
        # the closest free floor first (priority), then, if that corner fails, random draws
        # over the whole reach ring
        try:
            reach, candidates, rejections = self._resolve(
                f"((to reach) (obj {found}) (sampler priority))"
            )
        except DesignatorResolutionError:
            reach, candidates, rejections = self._resolve(f"((to reach) (obj {found}))")
        seconds = time.perf_counter() - start
        if reach.base is None or reach.arm is None or reach.joint_positions is None:
            raise DesignatorResolutionError(
                f"((to reach) (obj {found}))", candidates, rejections, "no arm solution reported"
            )
        self.world.set_robot_base(reach.base)
        self._set_arm(reach.arm, reach.joint_positions)
        self.world.attach(found, self.reasoner.robot.kinematics.tool_frame_name(reach.arm))
        return candidates, rejections, seconds

    def place(self, item: _Item, checker: StabilityChecker) -> PlacementRecord:
        """Lay one object; raises SpatialDesignatorError (with diagnostics) on failure."""
        start = time.perf_counter()
        robot = self.world.robot is not None
        resolution_s = 0.0
        pick_candidates, pick_rejections = 0, {}
        if robot:
            pick_candidates, pick_rejections, resolution_s = self._pick(item)
        description = item.designator
        if robot and item.type != "plate":
            description = description[:-1] + " (reachable-by pr2))"
        try:
            t = time.perf_counter()
            placement, candidates, rejections = self._resolve(description)
            resolution_s += time.perf_counter() - t
        except SpatialDesignatorError:
            if robot:  # put it back where it was picked from
                pose = self.world.object_pose(item.name)
                self.world.detach(item.name)
                self.world.move_object(item.name, pose)
                self._tuck()
            raise
        self.stages.append((item.name, description))
        picture_s = self._draw_stage(item.name, description)
        if robot:
            if placement.base is not None and placement.arm is not None:
                self.world.set_robot_base(placement.base)
                self._set_arm(placement.arm, placement.joint_positions or ())
            self.world.detach(item.name)
        self.world.move_object(item.name, placement.pose_in_world)
        self._tuck()
        moved = checker.displacements([item.name], self.config.stability_duration_s)[item.name]
        merged = dict(pick_rejections)
        for k, v in rejections.items():
            merged[k] = merged.get(k, 0) + v
        return PlacementRecord(
            object=item.name,
            type=item.type,
            designator=description,
            placement=placement,
            candidates=candidates + pick_candidates,
            rejections=merged,
            ms=1000.0 * (time.perf_counter() - start - picture_s),
            resolution_ms=1000.0 * resolution_s,
            displacement_m=moved,
            stable=moved < STABLE_DISPLACEMENT_M,
        )

    def _draw_stage(self, name: str, description: str) -> float:
        """Draw the stage's costmap over the current scene; return the seconds it took."""
        if self.pictures_dir is None:
            return 0.0
        from .pictures import costmap_picture, surface_bounds

        start = time.perf_counter()
        bounds = surface_bounds(self.world.surface(self.config.table))
        path = self.pictures_dir / f"costmap_{len(self.stages):02d}_{name}.png"
        cm = self.reasoner.costmap(description)
        self.pictures.append(
            costmap_picture(cm, self.world, path, bounds=bounds, caption=description)
        )
        return time.perf_counter() - start

    # --- the run -----------------------------------------------------------------------------

    def run(self) -> TableSettingReport:
        """Prepare, lay every set, and return the report."""
        start = time.perf_counter()
        report = TableSettingReport(config=self.config, expected=len(self.items))
        report.failures.extend(self.prepare())
        items = self.items
        with StabilityChecker(self.world) as checker:
            placed: set[str] = set()
            for index, item in enumerate(items, 1):
                if item.plate is not None and item.plate not in placed:
                    message = f"skipped: its plate {item.plate} was not placed"
                    report.failures.append(
                        Failure(item.name, item.type, item.designator, "placement", message)
                    )
                    self._progress(f"[{index:2}/{len(items)}] {item.name:8} {message}")
                    continue
                try:
                    record = self.place(item, checker)
                except SpatialDesignatorError as e:
                    report.failures.append(
                        Failure(item.name, item.type, item.designator, "placement", str(e))
                    )
                    self._progress(f"[{index:2}/{len(items)}] {item.name:8} FAILED: {e}")
                    if self.config.stop_on_failure:
                        break
                    continue
                report.placements.append(record)
                placed.add(item.name)
                x, y, z = record.placement.pose_in_world.position
                self._progress(
                    f"[{index:2}/{len(items)}] {item.name:8} at ({x:+.3f}, {y:+.3f}, {z:.3f}) "
                    f"{record.candidates:3} candidates {record.ms:6.1f} ms"
                    + ("" if record.stable else "  UNSTABLE")
                )
        report.seconds = time.perf_counter() - start
        return report


def run_table_setting(
    world: World, config: TableSettingConfig | None = None, *, progress: Progress | None = None
) -> TableSettingReport:
    """Run the table-setting scenario on ``world`` (see :class:`TableSetting`)."""
    return TableSetting(world, config, progress=progress).run()


def kitchen_scene(
    robot_base: tuple[float, float, float] | None = DEFAULT_ROBOT_BASE,
) -> dict[str, Any]:
    """The built-in kitchen scene with the PR2 at ``robot_base`` (None: no robot)."""
    scene: dict[str, Any] = {"environment": "kitchen"}
    if robot_base is not None:
        scene["robot"] = {"type": "pr2", "base": list(robot_base)}
    return scene


def write_outputs(
    table_setting: TableSetting, report: TableSettingReport, out_dir: str | Path
) -> list[Path]:
    """Write report.json, the final top view and a 3D view (stage costmaps: ``pictures_dir``)."""
    from .pictures import render_3d, surface_bounds, top_view_picture

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = [report.write_json(out / "report.json"), *table_setting.pictures]
    world = table_setting.world
    table = world.surface(table_setting.config.table)
    bounds = surface_bounds(table)
    grid = table_setting.reasoner.costmap(f"((on {table.name}))").grid
    written.append(top_view_picture(world, out / "table_top_view.png", grid, bounds=bounds))
    x, y = table.center_xy_in_world
    written.append(render_3d(world, out / "table_3d.png", target_in_world=(x, y, table.top_z_m)))
    return written
