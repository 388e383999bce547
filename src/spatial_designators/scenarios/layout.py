"""Setting up the table-setting scenario: objects laid out at random reachable spots.

Plates go side by side in rows along the counter (the far row first with a robot: plates are
grasped at the near rim), then the other objects at random collision-free spots; with a robot,
every spot must be reachable (``(reachable-by TYPE)``, the world robot's type) and must leave
every plate already laid reachable. Setup is not part of the scenario's timings.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..designators import LocationDesignator
from ..errors import DesignatorResolutionError
from ..relations.footprint import placed_footprint
from ..relations.support_check import ground_under, probe_points
from .report import Failure

if TYPE_CHECKING:
    from ..pose import Pose
    from ..reasoner import SpatialReasoner
    from ..world import World

LAY_OUT_TRIES = 10
"""Spots tried per object at setup before it counts as blocking every waiting plate."""


def robot_type(world: World) -> str:
    """The world robot's type for ``(reachable-by TYPE)`` (``none`` without a robot)."""
    robot = world.robot
    return "none" if robot is None else robot.type


class Layout:
    """Lays objects out on surfaces of ``world`` with ``reasoner``'s designators."""

    def __init__(self, world: World, reasoner: SpatialReasoner) -> None:
        self.world = world
        self.reasoner = reasoner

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
        (other surfaces) that has one: 32 items do not fit the sink counter.
        """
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
        for name, item_type in order:
            if name in self.world.object_names:
                continue
            d = self.reasoner.location(f"((on {surface}) (for {name}) (sampler random))")
            tries = [d]
            if robot_picks:
                # the robot must be able to pick it up: plates (grasped at the near rim) on the
                # far half of the counter, the small things on the half facing the robot; when
                # that half is full, anywhere on the counter the robot reaches
                near, far = self._sides_facing_robot(surface)
                half = far if item_type == "plate" else near
                reachable = ("reachable-by", robot_type(self.world))
                tries = [d.with_properties(("side", half), reachable), d.with_properties(reachable)]
            for other in spill_over:
                spilled = self.reasoner.location(f"((on {other}) (for {name}) (sampler random))")
                if robot_picks:
                    spilled = spilled.with_properties(("reachable-by", robot_type(self.world)))
                tries.append(spilled)
            for k, description in enumerate(tries):
                try:
                    self._lay_one(name, item_type, description, check_plates=robot_picks)
                    break
                except DesignatorResolutionError as e:
                    if k == len(tries) - 1:
                        first = tries[0].description_text()
                        failures.append(Failure(name, item_type, first, "setup", str(e)))
        return failures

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
            if not check_plates or item_type == "plate":
                return
            plates = [
                n
                for n in self.world.object_names
                if n != name and self.world.object_type(n) == "plate"
            ]
            if all(self._reachable(p, self.world.object_pose(p)) for p in plates):
                return
            self.world.remove_object(name)  # it would block a plate's grasp
            nxt = current.next_solution()
            if not isinstance(nxt, LocationDesignator):
                break
            current = nxt
        raise DesignatorResolutionError(
            d.description_text(), LAY_OUT_TRIES, {}, "every spot tried blocks a plate"
        )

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
