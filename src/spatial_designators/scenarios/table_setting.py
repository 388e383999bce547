"""Setting a table for N in projection: the thesis's evaluation scenario (sections 10.3, 11).

Start: tableware for N sets (plates, cups or mugs, forks, knives) on a counter
(``sink_area_surface``, laid out by :mod:`.layout`), the robot (the PR2, or TIAGo) in the
kitchen. For each object, in projection (teleported motions, no dynamics): find it with an
object designator, resolve a base pose to reach it, pick it (IK, attach to the gripper),
resolve the put-down location with the thesis's designator (``(reachable-by TYPE)``, the world
robot's type, added when there is a robot), resolve the base pose from which it can be put
there (the ``reachable-by`` check does both at once and reports base, arm and joints), place it
(detach), and check that it is stable: a short physics simulation in a robot-free mirror must
move it less than 1 cm. Without a robot in the scene the objects are moved directly.

A failure of one placement is recorded with the designator's diagnostics; the scenario goes on
(or stops, with ``stop_on_failure``) and never raises for it.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..designators import LocationDesignator
from ..errors import DesignatorResolutionError, SpatialDesignatorError
from ..reasoner import Placement, SpatialReasoner
from ..world.stability import STABLE_DISPLACEMENT_M, StabilityChecker
from .items import COUNTER as COUNTER
from .items import TABLE as TABLE
from .items import SamplerChoice as SamplerChoice
from .items import TableItem as TableItem
from .items import TableSettingConfig as TableSettingConfig
from .items import cutlery_items as cutlery_items
from .items import put_down_designator as put_down_designator
from .items import set_items as set_items
from .layout import Layout, robot_type
from .report import Failure, PlacementRecord, TableSettingReport
from .run_outputs import output_folder, picture_name, write_interrupted
from .run_outputs import write_outputs as write_outputs

if TYPE_CHECKING:
    from ..outputs import OutputFolder
    from ..world import World

Progress = Callable[[str], None]

#: Where the PR2 starts in the built-in kitchen: between the island and the sink, facing it.
DEFAULT_ROBOT_BASE = (0.45, 0.6, 0.0)
#: Where each robot type starts in the built-in kitchen (x, y, yaw), m, m, rad.
ROBOT_START_BASES: dict[str, tuple[float, float, float]] = {
    "pr2": DEFAULT_ROBOT_BASE,
    "tiago": DEFAULT_ROBOT_BASE,
}
CLUTTER_TYPES = ("cereal", "bottle")
#: Layouts with more slots a plate tries when its own slot is blocked (clutter on the table).
SHIFTED_LAYOUTS = 3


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
            (``costmap_NN_<object>.png``, like thesis Figure 10.11, each file atomic); not
            counted in the timings. An :class:`~spatial_designators.outputs.OutputFolder`
            refuses a folder holding files the library did not write (unless ``force``); a
            plain path is opened with ``force`` (see :func:`.run_outputs.output_folder`).
            :func:`write_outputs` adds the final views and report.json. On KeyboardInterrupt
            after the first picture, report.json is written marked interrupted.

    Attributes:
        output: The output folder, or None.
        pictures: The stage pictures written, in order.
        report: The report of the current (or last) :meth:`run`, complete or not.
    """

    def __init__(
        self,
        world: World,
        config: TableSettingConfig | None = None,
        *,
        progress: Progress | None = None,
        pictures_dir: str | Path | OutputFolder | None = None,
        items: list[TableItem] | None = None,
    ) -> None:
        self.items = items if items is not None else set_items(config or TableSettingConfig())
        self.output = output_folder(pictures_dir)
        self.pictures_dir = None if self.output is None else self.output.path
        self.pictures: list[Path] = []
        self.report: TableSettingReport | None = None
        self.world = world
        self.config = config or TableSettingConfig()
        self.reasoner = SpatialReasoner(world, seed=self.config.seed, sampler=self.config.sampler)
        self._progress = progress or (lambda line: None)
        self.stages: list[tuple[str, str]] = []  # (object, designator) of each resolved stage
        self._tucked: dict[str, float] | None = None

    # --- setup -------------------------------------------------------------------------------

    def prepare(self) -> list[Failure]:
        """Put the clutter on the table and the tableware on the counter (when missing)."""
        self.world.surface(self.config.table)  # UnknownNameError lists the surfaces
        clutter = [
            (f"{CLUTTER_TYPES[i % 2]}-{i + 1}", CLUTTER_TYPES[i % 2])
            for i in range(self.config.clutter)
        ]
        layout = Layout(self.world, self.reasoner)
        failures = layout.lay_out(clutter, self.config.table, self.config.counter)
        missing = [(i.name, i.type) for i in self.items if i.name not in self.world.object_names]
        if missing:
            self.world.surface(self.config.counter)
            others = [
                n for n in self.world.surfaces if n not in (self.config.table, self.config.counter)
            ]
            failures += layout.lay_out(
                missing, self.config.counter, self.config.counter, spill_over=others
            )
        if self.world.robot is not None:
            self._tucked = self.world.joint_positions()
        return failures

    # --- one placement -----------------------------------------------------------------------

    def _resolve(
        self, description: str | LocationDesignator
    ) -> tuple[Placement, int, dict[str, int]]:
        result = self.reasoner.resolve(description)
        return result.solutions[0], result.candidates, dict(result.rejections)

    def _set_joints(self, joints: Mapping[str, float]) -> None:
        """Set the solution's torso and arm joints (by URDF name)."""
        self.world.set_joint_positions(joints)

    def _tuck(self) -> None:
        if self._tucked is not None:
            self.world.set_joint_positions(self._tucked)

    def _pick(self, item: TableItem) -> tuple[int, dict[str, int], float]:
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
        self._set_joints(reach.joint_positions)
        self.world.attach(found, self.reasoner.robot.kinematics.tool_frame_name(reach.arm))
        return candidates, rejections, seconds

    def place(self, item: TableItem, checker: StabilityChecker) -> PlacementRecord:
        """Lay one object; raises SpatialDesignatorError (with diagnostics) on failure."""
        start = time.perf_counter()
        robot = self.world.robot is not None
        resolution_s = 0.0
        pick_candidates, pick_rejections = 0, dict[str, int]()
        if robot:
            pick_candidates, pick_rejections, resolution_s = self._pick(item)
        designator = self.reasoner.location(item.designator)
        if robot and item.type != "plate":
            designator = designator.with_properties(("reachable-by", robot_type(self.world)))
        description = designator.description_text()
        try:
            t = time.perf_counter()
            layouts = self._layouts(item, description)
            for attempt, text in enumerate(layouts):
                try:  # a plate whose slot clutter blocks: the slots shift along the edge
                    placement, candidates, rejections = self._resolve(
                        designator if attempt == 0 else text
                    )
                    description = text
                    break
                except SpatialDesignatorError:
                    if attempt == len(layouts) - 1:
                        raise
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
            if placement.base is not None and placement.joint_positions is not None:
                self.world.set_robot_base(placement.base)
                self._set_joints(placement.joint_positions)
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

    def _layouts(self, item: TableItem, description: str) -> list[str]:
        """The designator, then the alternatives when clutter blocks it.

        A plate: :data:`SHIFTED_LAYOUTS` layouts with more slots. ``(object-count N)`` spreads
        N slots along the table's long edges; N + 1, N + 2, ... slots sit at other places along
        the same edges, so a plate whose slot is blocked (a cereal box on the table) takes a
        shifted one instead of failing. Anything else: the same relations sampled at random
        (the priority sampler's best cells may all be crowded, and the robot's put-down check
        gives up after 15 of them in a row).
        """
        found = re.search(r"\(object-count (\d+)\)", description)
        if item.type != "plate" and "(sampler " not in description:
            # cutlery or a cup crowded by clutter: the best cells first, then anywhere it holds
            return [description, description[:-1] + " (sampler random))"]
        if found is None:
            return [description]
        n = int(found.group(1))
        return [description] + [
            description.replace(found.group(0), f"(object-count {n + k})")
            for k in range(1, SHIFTED_LAYOUTS + 1)
        ]

    def _draw_stage(self, name: str, description: str) -> float:
        """Draw the stage's costmap over the current scene; return the seconds it took."""
        if self.output is None:
            return 0.0
        from .pictures import costmap_image, surface_bounds

        start = time.perf_counter()
        bounds = surface_bounds(self.world.surface(self.config.table))
        cm = self.reasoner.costmap(description)
        image = costmap_image(cm, self.world, bounds=bounds, caption=description)
        self.pictures.append(self.output.write_image(picture_name(len(self.stages), name), image))
        return time.perf_counter() - start

    # --- the run -----------------------------------------------------------------------------

    def run(self) -> TableSettingReport:
        """Prepare, lay every set, and return the report.

        On KeyboardInterrupt the report so far (:attr:`report`) is marked interrupted, written
        to the output folder if it holds pictures of this run, and the interrupt goes on.
        """
        start = time.perf_counter()
        report = self.report = TableSettingReport(config=self.config, expected=len(self.items))
        try:
            self._run(report)
        except KeyboardInterrupt:
            report.seconds = time.perf_counter() - start
            write_interrupted(self.output, report)
            raise
        report.seconds = time.perf_counter() - start
        return report

    def _run(self, report: TableSettingReport) -> None:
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


def run_table_setting(
    world: World, config: TableSettingConfig | None = None, *, progress: Progress | None = None
) -> TableSettingReport:
    """Run the table-setting scenario on ``world`` (see :class:`TableSetting`)."""
    return TableSetting(world, config, progress=progress).run()


def kitchen_scene(
    robot_base: tuple[float, float, float] | None = DEFAULT_ROBOT_BASE,
    robot_type: str = "pr2",
) -> dict[str, Any]:
    """The built-in kitchen scene with a robot at ``robot_base`` (None: no robot).

    ``robot_type`` is a robot spec's type (``"pr2"``, ``"tiago"``); the default base is that
    type's start in :data:`ROBOT_START_BASES` when ``robot_base`` is the PR2's default.
    """
    scene: dict[str, Any] = {"environment": "kitchen"}
    if robot_base is not None:
        if robot_base == DEFAULT_ROBOT_BASE:
            robot_base = ROBOT_START_BASES.get(robot_type, DEFAULT_ROBOT_BASE)
        scene["robot"] = {"type": robot_type, "base": list(robot_base)}
    return scene
