"""Setting up the table-setting scenario: objects laid out at random reachable spots.

Plates go side by side in rows along the counter (the far row first with a robot: plates are
grasped at the near rim), then the other objects at random collision-free spots; with a robot,
every spot must be reachable (``(reachable-by TYPE)``, the world robot's type) and must leave
every plate already laid reachable. Setup is not part of the scenario's timings.

Staging spreads out: random spots may cover :data:`STAGING_FILL` of a surface while another
one has room. Two shortcuts keep a crowded setup (8 sets: 32 objects) cheap. A plate's grasp
found once is kept while every object laid after it leaves its base and arm collision-free
(exact, since setup only adds objects: a box test, then a 1 ms check, instead of a base search of
tens of ms per plate per object). A place (a surface, or one half of it) where a random search
found no collision-free spot (the resolver's 200 rejections in a row) counts as full for
objects at least as large in both directions and is not searched again, so such a failure is
searched and reported once; a heuristic (random sampling proves nothing), made safe by the
other places being tried and by the failure naming the place.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..designators import LocationDesignator
from ..errors import DesignatorResolutionError
from ..relations.footprint import placed_footprint
from ..relations.support_check import ground_under, probe_points
from .limits import lowered
from .report import Failure

if TYPE_CHECKING:
    from ..pose import Pose
    from ..reasoner import SpatialReasoner
    from ..robot.reachability import ArmSolution
    from ..world import World

LAY_OUT_TRIES = 10
"""Spots tried per object at setup before it counts as blocking every waiting plate."""
STAGING_FILL = 0.5
"""Share of a staging surface's area that objects laid at random may cover before the next
surface is preferred. Random sequential placement jams near 0.55 (discs: the random sequential
adsorption limit 0.547): beyond about half, each spot costs many rejected draws, and the robot
can hardly reach between the objects."""
BOX_MARGIN_M = 0.01
"""Margin of the box test of a kept grasp, m (beyond pybullet's own collision margins)."""
STAGING_BASE_CANDIDATES = 4
"""Base poses fully checked (IK) per staging spot's reachability, instead of the robot's 12."""


def no_room(error: DesignatorResolutionError) -> bool:
    """Whether a staging search failed for want of room: every candidate collided (or hung off).

    Not when reachability or a waiting plate's grasp rejected spots (another object, or the
    same one later, may still find room there).
    """
    return bool(error.rejections) and set(error.rejections) <= {"collision", "support"}


def robot_type(world: World) -> str:
    """The world robot's type for ``(reachable-by TYPE)`` (``none`` without a robot)."""
    robot = world.robot
    return "none" if robot is None else robot.type


class Layout:
    """Lays objects out on surfaces of ``world`` with ``reasoner``'s designators.

    Not thread-safe: one layout per thread. It changes the world, keeps caches of it, and
    lowers the reasoner's robot plug-in's ``max_base_candidates`` while it lays objects out
    (restored afterwards): the reasoner must not be used by other threads meanwhile.
    """

    def __init__(self, world: World, reasoner: SpatialReasoner) -> None:
        self.world = world
        self.reasoner = reasoner
        #: The grasp found for each plate laid (None: no robot); kept while it stays free.
        self._grasps: dict[str, ArmSolution | None] = {}
        #: The robot's link boxes in each kept grasp (see :meth:`_still_reachable`).
        self._grasp_boxes: dict[str, np.ndarray] = {}
        #: Per place tried (surface, half or ""), the footprints (short, long side, m) that
        #: found no spot there: the place is full for anything at least as large.
        self._full: dict[tuple[str, str], list[tuple[float, float]]] = {}

    def lay_out(
        self,
        names_types: list[tuple[str, str]],
        surface: str,
        counter: str,
        spill_over: Sequence[str] = (),
    ) -> list[Failure]:
        """Put objects on a surface at random collision-free spots (setup, not the scenario).

        Plates go side by side first; then the biggest footprints first, so the small ones
        fill the gaps (with a robot: the reverse order of picking, each spot checked
        reachable). An object that finds no spot there goes to the first of ``spill_over``
        (other surfaces) that has one: 32 items do not fit the sink counter. A place already
        full for a footprint at most as large is skipped (see the module docstring); an object
        no place takes is one :class:`Failure`.
        """
        robot = self.reasoner.robot if self.world.robot is not None else None
        if robot is None:
            return self._lay_out(names_types, surface, counter, spill_over)
        # a staging spot only needs some easy grasp: one that takes more base poses than
        # STAGING_BASE_CANDIDATES is skipped for another spot (a failing full search costs
        # ~100 ms; the robot's own put-down searches keep their limit)
        with lowered(robot, "max_base_candidates", STAGING_BASE_CANDIDATES):
            return self._lay_out(names_types, surface, counter, spill_over)

    def _lay_out(
        self,
        names_types: list[tuple[str, str]],
        surface: str,
        counter: str,
        spill_over: Sequence[str],
    ) -> list[Failure]:
        failures = []

        def area(item: tuple[str, str]) -> float:
            sx, sy, _ = self.world.object_types.size_m(item[1])
            return -sx * sy

        plates = [n for n, t in names_types if t == "plate" and n not in self.world.object_names]
        self._row_of_plates(plates, surface)
        robot_picks = self.world.robot is not None and surface == counter
        # With a robot, lay in the reverse order of picking: when an object is checked for
        # reachability here, the objects around it are exactly those still there at its pick.
        order = names_types[::-1] if robot_picks else sorted(names_types, key=area)
        budgets = self._budgets([surface, *spill_over])
        for name, item_type in order:
            if name in self.world.object_names:
                continue
            d = self.reasoner.location(f"((on {surface}) (for {name}) (sampler random))")
            tries = [((surface, ""), d)]
            reachable = ("reachable-by", robot_type(self.world))
            if robot_picks:
                # the robot must be able to pick it up: plates (grasped at the near rim) on the
                # far half of the counter, the small things on the half facing the robot; when
                # that half is full, anywhere on the counter the robot reaches
                near, far = self._sides_facing_robot(surface)
                half = far if item_type == "plate" else near
                tries = [
                    ((surface, half), d.with_properties(("side", half), reachable)),
                    ((surface, ""), d.with_properties(reachable)),
                ]
            for other in spill_over:
                spilled = self.reasoner.location(f"((on {other}) (for {name}) (sampler random))")
                if robot_picks:
                    spilled = spilled.with_properties(reachable)
                tries.append(((other, ""), spilled))
            extent = self._extent(item_type)
            footprint = extent[0] * extent[1]
            first = tries[0][1].description_text()
            # the surfaces with room in their budget first (in order), then the others
            tries.sort(key=lambda t: budgets.get(t[0][0], 0.0) < footprint)
            open_tries = [(place, t) for place, t in tries if not self._is_full(place, extent)]
            error: str | None = None
            for place, description in open_tries:
                try:
                    self._lay_one(name, item_type, description, check_plates=robot_picks)
                    budgets[place[0]] = budgets.get(place[0], 0.0) - footprint
                    break
                except DesignatorResolutionError as e:
                    if no_room(e):
                        self._full.setdefault(place, []).append(extent)
                    error = str(e)
            else:
                if error is None:
                    places = ", ".join(p[0] + (f" ({p[1]} half)" if p[1] else "") for p, _ in tries)
                    error = (
                        f"no staging place has room for a {item_type}: {places} found no spot "
                        "for an object at most as large"
                    )
                failures.append(Failure(name, item_type, first, "setup", error))
        return failures

    def _budgets(self, surfaces: Sequence[str]) -> dict[str, float]:
        """Per staging surface, the footprint area it may still take at random, m^2.

        :data:`STAGING_FILL` of its area, minus the footprints (their types' rectangles, as
        the objects laid are charged) of the objects standing on it (the row of plates,
        clutter).
        """
        out = {}
        for name in surfaces:
            surface = self.world.surface(name)
            used = 0.0
            for other in self.world.object_names:
                box = self.world.object(other).aabb_in_world
                x, y, _ = box.center_m
                below = self.world.surface_below(x, y, box.min_m[2] + 0.01)
                if below is not None and below.name == name:
                    a, b = self._extent(self.world.object_type(other))
                    used += a * b
            out[name] = STAGING_FILL * surface.region.area_m2 - used
        return out

    def _extent(self, item_type: str) -> tuple[float, float]:
        """The footprint's short and long side, m."""
        sx, sy, _ = self.world.object_types.size_m(item_type)
        return (min(sx, sy), max(sx, sy))

    def _is_full(self, place: tuple[str, str], extent: tuple[float, float]) -> bool:
        """Whether ``place`` found no spot for a footprint at most as large as ``extent``."""
        return any(
            a <= extent[0] + 1e-9 and b <= extent[1] + 1e-9 for a, b in self._full.get(place, ())
        )

    def _lay_one(
        self, name: str, item_type: str, d: LocationDesignator, *, check_plates: bool
    ) -> None:
        """Add ``name`` at the first solution of ``d`` that blocks no waiting plate's grasp.

        With ``check_plates`` a spot is taken only if every plate already laid stays reachable
        (a cup dropped just in front of a plate's rim would make that plate unpickable);
        at most :data:`LAY_OUT_TRIES` solutions of the chain are tried.

        Raises:
            DesignatorResolutionError: no spot, or every spot tried blocks a plate.
        """
        current = d
        for _ in range(LAY_OUT_TRIES):
            pose = self.reasoner.resolve(current).solutions[0].pose_in_world
            self.world.add_object(name, item_type, pose)
            if not check_plates:
                return
            plates = [
                n
                for n in self.world.object_names
                if n != name and self.world.object_type(n) == "plate"
            ]
            if all(self._still_reachable(p, name) for p in plates):
                return
            self.world.remove_object(name)  # it would block a plate's grasp
            nxt = current.next_solution()
            if not isinstance(nxt, LocationDesignator):
                break
            current = nxt
        raise DesignatorResolutionError(
            d.description_text(), LAY_OUT_TRIES, {}, "every spot tried blocks a plate"
        )

    def _still_reachable(self, plate: str, added: str) -> bool:
        """Whether the robot can still grasp ``plate`` now that ``added`` was laid.

        Its kept grasp holds when ``added``'s bounding box meets none of the robot's link boxes
        in it (the only change since the grasp was last found free), or when it is checked
        free again; else a new grasp is searched.
        """
        grasp = self._grasps.get(plate)
        if grasp is not None:
            checker = self.reasoner.robot.checker
            boxes = self._grasp_boxes.get(plate)
            if boxes is None:
                boxes = checker.solution_boxes(grasp.base, grasp.joint_map())
                self._grasp_boxes[plate] = boxes
            box = self.world.object(added).aabb_in_world
            lo = np.asarray(box.min_m) - BOX_MARGIN_M
            hi = np.asarray(box.max_m) + BOX_MARGIN_M
            apart = np.any((boxes[:, 0] > hi) | (boxes[:, 1] < lo), axis=1)
            if bool(np.all(apart)):
                return True
            if checker.still_free(grasp.base, grasp.arm, grasp.joint_map(), (plate,)):
                return True
        return self._reachable(plate, self.world.object_pose(plate))

    def _row_of_plates(self, names: list[str], surface_name: str) -> None:
        """Plates side by side in rows along the long axis of the counter.

        Candidate spots are 2 cm apart along two rows (with a robot, the row on the far half
        first: plates are grasped at the near rim); each plate takes the first spot that rests
        flat on the counter itself (not on a sink insert: :mod:`..relations.support_check`),
        collides with nothing (another object) and that the robot can reach.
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
        ctx = self.reasoner.context
        shape = placed_footprint(ctx, ctx.placed(self.reasoner.location("((type plate))")))
        laid: list[str] = []
        for name in names:
            while spots:
                x, y = spots.pop(0)
                if ground_under(ctx, surface, probe_points(shape, x, y, 0.0)).reason is not None:
                    continue  # over a sink insert, a hole, uneven ground
                pose = self.world.resting_pose("plate", x, y, 0.0, surface)
                report = self.world.probe_contacts("plate", pose)
                # real semantic maps have hulls a few mm above their surface boxes: only a
                # deep overlap with the environment (a sink basin) rules a spot out
                deep = any(c.distance_m < -0.01 for c in report.environment)
                if not report.collides("object") and not deep and self._reachable(name, pose):
                    self.world.add_object(name, "plate", pose)
                    if self.world.robot is None or all(
                        self._still_reachable(p, name) for p in laid
                    ):
                        laid.append(name)
                        break
                    self.world.remove_object(name)  # it blocks an earlier plate's grasp

    def _reachable(self, name: str, pose: Pose) -> bool:
        """Whether the robot (if any) could put object ``name`` at ``pose`` (so pick it).

        The solution found is kept as the object's grasp (see :meth:`_still_reachable`).
        """
        if self.world.robot is None:
            return True
        designator = LocationDesignator([("for", name)], resolver=self.reasoner.resolver)
        solution = self.reasoner.robot.put_down_solution(designator, pose)
        self._grasps[name] = solution
        self._grasp_boxes.pop(name, None)
        return solution is not None

    def _sides_facing_robot(self, surface_name: str) -> tuple[str, str]:
        """The halves of a surface, across its short axis, near and far from the robot."""
        surface = self.world.surface(surface_name)
        x, y, _ = self.world.robot_base
        local = surface.to_surface_xy(x, y)
        if surface.size_xy_m[0] <= surface.size_xy_m[1]:
            return ("back", "front") if local[0] > 0 else ("front", "back")
        return ("left", "right") if local[1] > 0 else ("right", "left")
