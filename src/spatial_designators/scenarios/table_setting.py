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

Each set (a plate and the objects that go with it) is first solved as an arrangement
(:meth:`SpatialReasoner.arrange <spatial_designators.reasoner.SpatialReasoner.arrange>`) on the
table as it is, with the sets already laid and the clutter: the plate, cup, fork and knife are
placed jointly, so a plate whose slot leaves no room for its cutlery (a cereal box beside it,
the robot's arm blocked) moves to another pose of its slot, or to another slot, instead of the
fork failing after it. When a set has no arrangement, its plate's layout shifts along the edge
(``(object-count N + 1)`` .. ``N + 3``: other slot points), then the cutlery is sampled at
random rather than best cells first. The robot then lays the set object by object at the
arranged poses (each put-down solution checked again in the world as it is then; when one no
longer holds, that object's designator is resolved anew). A set without any arrangement is laid
object by object as the thesis does.

A failure of one placement is recorded with the designator's diagnostics; the scenario goes on
(or stops, with ``stop_on_failure``) and never raises for it.
"""

from __future__ import annotations

import contextlib
import logging
import re
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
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
from .limits import lowered
from .report import Failure, PlacementRecord, SetRecord, TableSettingReport
from .run_outputs import output_folder, picture_name, write_interrupted
from .run_outputs import write_outputs as write_outputs

if TYPE_CHECKING:
    from ..arrangements import Arrangement
    from ..outputs import OutputFolder
    from ..pose import Pose
    from ..world import World

Progress = Callable[[str], None]

_log = logging.getLogger(__name__)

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
#: Candidates in a row a pick's closest-corner (priority) search may reject before the pick
#: draws over the whole reach ring instead.
PICK_CORNER_TRIES = 10
#: Bounds of one set's arrangement search: candidates judged, and alternative poses per object
#: (a plate's next poses are the other free slot points, then cells beside its own).
SET_MAX_CANDIDATES = 3000
SET_MAX_ALTERNATIVES = 1
#: Put-downs the robot cannot do in a row after which an object fails in one set attempt.
SET_UNREACHABLE_IN_A_ROW = 5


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
        _log.debug(
            "prepared: %d clutter object(s) on %s, %d object(s) staged on %s, %d failure(s)",
            len(clutter),
            self.config.table,
            len(missing),
            self.config.counter,
            len(failures),
        )
        for failure in failures:
            _log.info("set-up failed: %s (%s): %s", failure.object, failure.type, failure.message)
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
        # over the whole reach ring. The corner's cells are neighbours: when PICK_CORNER_TRIES
        # in a row fail there, the rest of it fails too (a cup beside the plate blocks the arm
        # from that side), so it is given up early instead of after the resolver's 200.
        try:
            with lowered(self.reasoner.resolver, "max_consecutive_rejections", PICK_CORNER_TRIES):
                reach, candidates, rejections = self._resolve(
                    f"((to reach) (obj {found}) (sampler priority))"
                )
        except DesignatorResolutionError as e:
            reach, candidates, rejections = self._resolve(f"((to reach) (obj {found}))")
            candidates += e.candidates
            for key, count in e.rejections.items():
                rejections[key] = rejections.get(key, 0) + count
        seconds = time.perf_counter() - start
        if reach.base is None or reach.arm is None or reach.joint_positions is None:
            raise DesignatorResolutionError(
                f"((to reach) (obj {found}))", candidates, rejections, "no arm solution reported"
            )
        self.world.set_robot_base(reach.base)
        self._set_joints(reach.joint_positions)
        self.world.attach(found, self.reasoner.robot.kinematics.tool_frame_name(reach.arm))
        return candidates, rejections, seconds

    def place(
        self,
        item: TableItem,
        checker: StabilityChecker,
        planned: Placement | None = None,
        planned_designator: str | None = None,
    ) -> PlacementRecord:
        """Lay one object; raises SpatialDesignatorError (with diagnostics) on failure.

        ``planned``: its pose from the set's arrangement (``planned_designator`` the
        designator it was arranged with), used when the put-down can still be done there in
        the world as it is now; else (or without) the object's designator is resolved.
        """
        start = time.perf_counter()
        robot = self.world.robot is not None
        resolution_s = 0.0
        pick_candidates, pick_rejections = 0, dict[str, int]()
        if robot:
            pick_candidates, pick_rejections, resolution_s = self._pick(item)
        designator = self._designator(item)
        description = designator.description_text()
        try:
            t = time.perf_counter()
            found = None
            if planned is not None:
                found = self._at_planned(item, designator, planned)
            if found is not None:
                placement, candidates, rejections = found
                description = planned_designator or description
            else:
                placement, candidates, rejections, description = self._resolve_alone(
                    item, designator, description
                )
            resolution_s += time.perf_counter() - t
        except SpatialDesignatorError:
            if robot:  # put it back where it was picked from
                pose = self.world.object_pose(item.name)
                self.world.detach(item.name)
                self.world.move_object(item.name, pose)
                self._tuck()
            raise
        self.stages.append((item.name, description))
        picture_s = self._draw_stage(item.name, description, placement.pose_in_world)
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

    def _designator(self, item: TableItem) -> LocationDesignator:
        """The item's put-down designator, with ``(reachable-by TYPE)`` when there is a robot.

        Plates are checked reachable by their ``(context table-setting)`` anyway.
        """
        designator = self.reasoner.location(item.designator)
        if self.world.robot is None or item.type == "plate":
            return designator
        return designator.with_properties(("reachable-by", robot_type(self.world)))

    def _designator_text(self, item: TableItem) -> str:
        """:meth:`_designator` as text (what a set's arrangement is given)."""
        return self._designator(item).description_text()

    def _resolve_alone(
        self, item: TableItem, designator: LocationDesignator, description: str
    ) -> tuple[Placement, int, dict[str, int], str]:
        """Resolve the object's own designator, then its alternatives (:meth:`_layouts`)."""
        layouts = self._layouts(item, description)
        for attempt, text in enumerate(layouts):
            try:  # a plate whose slot clutter blocks: the slots shift along the edge
                placement, candidates, rejections = self._resolve(
                    designator if attempt == 0 else text
                )
                return placement, candidates, rejections, text
            except SpatialDesignatorError:
                if attempt == len(layouts) - 1:
                    raise
        raise AssertionError("unreachable: _layouts returns at least the designator")

    def _at_planned(
        self, item: TableItem, designator: LocationDesignator, planned: Placement
    ) -> tuple[Placement, int, dict[str, int]] | None:
        """The arranged placement if the robot can still put the object there, else None.

        The arranged base and arm are kept when they are still collision-free (objects laid
        after the arrangement was judged may be in the way); else a new base and arm are
        searched for the same pose.
        """
        robot = self.world.robot
        if robot is None or planned.base is None:
            return planned, 1, {}
        reasoning = self.reasoner.robot
        if (
            planned.arm is not None
            and planned.joint_positions is not None
            and reasoning.checker.still_free(
                planned.base, planned.arm, planned.joint_positions, (item.name,)
            )
        ):
            return planned, 1, {}
        solution = reasoning.put_down_solution(designator, planned.pose_in_world)
        if solution is None:
            return None
        moved = Placement(
            planned.pose_in_world,
            planned.support,
            base=solution.base,
            arm=solution.arm,
            joint_positions=solution.joint_map(),
        )
        return moved, 1, {}

    # --- one set -----------------------------------------------------------------------------

    def _arrange_set(self, group: list[TableItem]) -> SetPlan:
        """Arrange a set: the attempts in turn until one succeeds (or none does).

        The designators as they are; then, for each of the plate's shifted layouts
        (:meth:`_layouts`), the others also with ``(sampler random)``. Every attempt but the
        last gives an object up after :data:`SET_UNREACHABLE_IN_A_ROW` put-downs the robot
        cannot do (each costs a base search of ~0.1 s): the next attempt (random cells,
        another layout) is likelier to succeed than more cells beside the blocked ones.
        """
        texts = {item.name: self._designator_text(item) for item in group}
        plate = group[0]
        plate_layouts = [texts[plate.name]]
        if plate.type == "plate":
            plate_layouts = self._layouts(plate, texts[plate.name])
        variants: list[dict[str, str]] = []
        for plate_text in plate_layouts:
            for random_rest in (False, True):
                chosen = dict(texts)
                chosen[plate.name] = plate_text
                if random_rest:
                    rest = [i for i in group[1:] if "(sampler " not in chosen[i.name]]
                    if not rest:
                        continue
                    for i in rest:
                        chosen[i.name] = self._sampled_at_random(chosen[i.name])
                variants.append(chosen)
        plan = SetPlan()
        robot = self.reasoner.robot if self.world.robot is not None else None
        for k, chosen in enumerate(variants):
            limit: contextlib.AbstractContextManager[None] = contextlib.nullcontext()
            if robot is not None and k < len(variants) - 1:
                limit = lowered(robot, "max_unreachable_in_a_row", SET_UNREACHABLE_IN_A_ROW)
            try:
                with limit:
                    arrangement = self.reasoner.arrange(
                        chosen,
                        max_candidates=SET_MAX_CANDIDATES,
                        max_alternatives=SET_MAX_ALTERNATIVES,
                    )
            except SpatialDesignatorError as e:  # e.g. a designator the world cannot ground
                plan.attempts += 1
                plan.failures = (f"{plate.name}'s set: {e}",)
                return plan
            plan.attempts += 1
            plan.candidates += arrangement.candidates
            plan.backtracks += arrangement.backtracks
            if arrangement.success:
                plan.arrangement, plan.designators, plan.failures = arrangement, chosen, ()
                return plan
            plan.failures = tuple(f"{f.object}: {f.message}" for f in arrangement.failures)
            plan.reason = arrangement.reason
        return plan

    def _sampled_at_random(self, text: str) -> str:
        """The designator ``text`` with ``(sampler random)`` added."""
        designator = self.reasoner.location(text)
        return designator.with_properties(("sampler", "random")).description_text()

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
            return [description, self._sampled_at_random(description)]
        if found is None:
            return [description]
        n = int(found.group(1))
        return [description] + [
            description.replace(found.group(0), f"(object-count {n + k})")
            for k in range(1, SHIFTED_LAYOUTS + 1)
        ]

    def _draw_stage(self, name: str, description: str, pose: Pose) -> float:
        """Draw the stage's costmap over the current scene, ``pose`` marked; its seconds."""
        if self.output is None:
            return 0.0
        from .pictures import costmap_image, surface_bounds

        start = time.perf_counter()
        bounds = surface_bounds(self.world.surface(self.config.table))
        cm = self.reasoner.costmap(description)
        image = costmap_image(cm, self.world, bounds=bounds, caption=description, poses=[pose])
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
        _log.info(
            "table setting: %d object(s) on %s, seed %s, sampler %s",
            len(self.items),
            self.config.table,
            self.config.seed,
            self.config.sampler,
        )
        try:
            self._run(report)
        except KeyboardInterrupt:
            report.seconds = time.perf_counter() - start
            _log.info("table setting interrupted after %d placement(s)", len(report.placements))
            write_interrupted(self.output, report)
            raise
        report.seconds = time.perf_counter() - start
        _log.info(
            "table setting %s: %d of %d placed, %d failure(s), %.1f s",
            "succeeded" if report.success else "failed",
            len(report.placements),
            report.expected,
            len(report.failures),
            report.seconds,
        )
        return report

    def _run(self, report: TableSettingReport) -> None:
        report.failures.extend(self.prepare())
        index = 0
        with StabilityChecker(self.world) as checker:
            placed: set[str] = set()
            for group in self._groups():
                plan = self._plan(group, report)
                for item in group:
                    index += 1
                    if not self._lay(item, index, checker, placed, plan, report):
                        return

    def _groups(self) -> list[list[TableItem]]:
        """The items in sets, in order: each plate with the items that go with it."""
        names = {i.name for i in self.items}
        groups: dict[str, list[TableItem]] = {}
        for item in self.items:
            key = item.plate if item.plate in names else item.name
            groups.setdefault(key, []).append(item)
        return list(groups.values())

    def _plan(self, group: list[TableItem], report: TableSettingReport) -> SetPlan | None:
        """Arrange a set of several staged objects (see the module docstring); report it.

        None (laid object by object) when fewer than two of its objects were staged, or when
        its plate was not: the others are then skipped.
        """
        staged = [i for i in group if i.name in self.world.object_names]
        if len(staged) < 2 or staged[0] is not group[0]:
            return None
        start = time.perf_counter()
        plan = self._arrange_set(staged)
        plan.seconds = time.perf_counter() - start
        report.arrangements.append(
            SetRecord(
                objects=tuple(i.name for i in staged),
                arranged=plan.arrangement is not None,
                designators=dict(plan.designators),
                candidates=plan.candidates,
                backtracks=plan.backtracks,
                ms=1000.0 * plan.seconds,
                failures=plan.failures,
                attempts=plan.attempts,
            )
        )
        if plan.arrangement is None:
            _log.info(
                "set of %s: no joint arrangement in %d attempt(s) (%s); laid object by object",
                group[0].name,
                plan.attempts,
                plan.reason or plan.failures[0],
            )
            self._progress(
                f"      set of {group[0].name}: no joint arrangement "
                f"({plan.reason or plan.failures[0]}); laying it object by object"
            )
            return None
        _log.debug(
            "set of %s arranged: attempt %d, %d candidate(s), %d backtrack(s), %.1f ms",
            group[0].name,
            plan.attempts,
            plan.candidates,
            plan.backtracks,
            1000.0 * plan.seconds,
        )
        return plan

    def _lay(
        self,
        item: TableItem,
        index: int,
        checker: StabilityChecker,
        placed: set[str],
        plan: SetPlan | None,
        report: TableSettingReport,
    ) -> bool:
        """Lay one item and record it; False when the run stops here (``stop_on_failure``).

        Once an object of the set did not end at its arranged pose, the arrangement no longer
        holds for the others (they were arranged around it): they are resolved on their own.
        """
        total = len(self.items)
        if item.plate is not None and item.plate not in placed:
            message = f"skipped: its plate {item.plate} was not placed"
            report.failures.append(
                Failure(item.name, item.type, item.designator, "placement", message)
            )
            _log.info("%s %s", item.name, message)
            self._progress(f"[{index:2}/{total}] {item.name:8} {message}")
            return True
        planned = None
        if plan is not None and plan.arrangement is not None:
            planned = plan.arrangement.placements.get(item.name)
        text = None if plan is None else plan.designators.get(item.name)
        try:
            record = self.place(item, checker, planned, text)
        except SpatialDesignatorError as e:
            if plan is not None:
                plan.arrangement = None
            report.failures.append(
                Failure(item.name, item.type, item.designator, "placement", str(e))
            )
            _log.info("%s not placed: %s", item.name, e)
            self._progress(f"[{index:2}/{total}] {item.name:8} FAILED: {e}")
            return not self.config.stop_on_failure
        if plan is not None and (
            planned is None or record.placement.pose_in_world != planned.pose_in_world
        ):
            plan.arrangement = None
        report.placements.append(record)
        placed.add(item.name)
        x, y, z = record.placement.pose_in_world.position
        _log.debug(
            "%s placed at (%.3f, %.3f, %.3f) on %s by %s: %d candidate(s), %s",
            item.name,
            x,
            y,
            z,
            record.placement.support,
            record.designator,
            record.candidates,
            "stable" if record.stable else f"UNSTABLE (moved {record.displacement_m:.3f} m)",
        )
        self._progress(
            f"[{index:2}/{total}] {item.name:8} at ({x:+.3f}, {y:+.3f}, {z:.3f}) "
            f"{record.candidates:3} candidates {record.ms:6.1f} ms"
            + ("" if record.stable else "  UNSTABLE")
        )
        return True


@dataclass
class SetPlan:
    """A set's arrangement search: the arrangement (None: none found, or no longer valid).

    Thread safety: one run's working state; not shared.

    Attributes:
        arrangement: The successful arrangement, while the set's objects are laid at it.
        designators: Per object, the designator of the successful attempt.
        attempts: Arrangement searches run.
        candidates: Candidates judged over all attempts.
        backtracks: Backtracks over all attempts.
        seconds: Wall time of all attempts, s.
        failures: The last failed attempt's diagnosis (``"object: message"``).
        reason: Why the last failed attempt failed.
    """

    arrangement: Arrangement | None = None
    designators: dict[str, str] = field(default_factory=dict)
    attempts: int = 0
    candidates: int = 0
    backtracks: int = 0
    seconds: float = 0.0
    failures: tuple[str, ...] = ()
    reason: str | None = None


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
