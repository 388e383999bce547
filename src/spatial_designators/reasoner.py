"""The spatial reasoner: a projection world, a knowledge base and a resolver, wired together.

>>> from spatial_designators.world import load_scene
>>> from spatial_designators import SpatialReasoner
>>> world = load_scene({"environment": "kitchen", "objects": [
...     {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]}]})
>>> reasoner = SpatialReasoner(world, seed=0)
>>> result = reasoner.resolve("((left-of plate-1) (near plate-1) (for fork-1))")
>>> result.solutions[0].support
'kitchen_island_surface'
"""

from __future__ import annotations

import math
import time
import weakref
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from .designators import Designator, LocationDesignator, Resolver
from .designators.description import DescriptionLike
from .errors import DesignatorResolutionError, InvalidInputError, NoCandidatesError
from .knowledge import Knowledge, knowledge_facts, knowledge_for_world
from .pose import Pose
from .relations.context import RelationContext
from .relations.rules import install_relation_rules

if TYPE_CHECKING:
    from .costmaps import LocationCostmap
    from .world import World


#: The most solutions :meth:`SpatialReasoner.resolve` returns at once.
MAX_SOLUTIONS = 10_000


@dataclass(frozen=True)
class Placement:
    """One solution of a placement designator.

    Attributes:
        pose_in_world: Where the placed object's frame goes, m / quaternion (x, y, z, w).
        support: The surface under the pose, or None.
        base: When reachability was checked: the robot base pose ``(x, y, yaw)`` (m, rad)
            from which the pose is reached.
        arm: When reachability was checked: ``"left"`` or ``"right"``.
        joint_positions: When reachability was checked: the arm's joint values, rad.
    """

    pose_in_world: Pose
    support: str | None
    base: tuple[float, float, float] | None = None
    arm: Literal["left", "right"] | None = None
    joint_positions: tuple[float, ...] | None = None

    @property
    def yaw(self) -> float:
        """The pose's rotation about z, radians."""
        return self.pose_in_world.yaw

    def to_json(self) -> dict[str, Any]:
        """The JSON form; ``"base"`` and ``"arm"`` appear when reachability was checked."""
        out: dict[str, Any] = {
            "position": list(self.pose_in_world.position),
            "orientation": list(self.pose_in_world.orientation),
            "yaw": self.yaw,
            "support": self.support,
        }
        if self.base is not None:
            out["base"] = list(self.base)
        if self.arm is not None:
            out["arm"] = self.arm
        return out


@dataclass(frozen=True)
class Resolution:
    """The first solutions of a designator's chain and what finding them cost.

    Attributes:
        designator: The designator (its chain holds the solutions).
        solutions: The solutions found, in chain order.
        candidates: Candidates generated.
        rejections: Per validator, candidates rejected.
        seconds: Wall time, s.
    """

    designator: LocationDesignator
    solutions: tuple[Placement, ...]
    candidates: int
    rejections: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0

    def to_json(self) -> dict[str, Any]:
        """The JSON shape of ``spatial-designators resolve --json``."""
        return {
            "designator": self.designator.description_text(),
            "solutions": [s.to_json() for s in self.solutions],
            "candidates": self.candidates,
            "rejections": dict(self.rejections),
            "seconds": self.seconds,
        }


class SpatialReasoner:
    """Resolves location designators against one projection world.

    Args:
        world: The projection world the relations refer to (never changed by resolving).
        knowledge: The knowledge base (default: :meth:`Knowledge.default`).
        seed: Seed (or generator) of every random choice.
        costmap_extent: ``"world"`` (default): costmaps cover the floor plan of the world's
            environments (plus 0.1 m), at the knowledge base's resolution; ``"knowledge"``:
            the knowledge base's ``costmap_size_m`` / ``costmap_origin_m`` (7 x 7 m at
            (-3.5, -3.5) in the thesis).

    Thread safety: a reasoner (and its world) may be shared by threads. :meth:`resolve` and
    :meth:`costmap` hold the world's re-entrant lock (:attr:`World.lock
    <spatial_designators.world.World.lock>`) for the whole call, so concurrent calls run one
    after the other, each sees a world no other thread changes meanwhile, and the world is
    unchanged afterwards. Which call draws first from the shared random generator depends on
    the threads' timing; give each call its own ``seed`` for results that do not. Continue a
    designator's chain (``next_solution``) from one thread at a time, or inside
    ``with reasoner.world.lock:``.

    Attributes:
        resolver: The underlying resolver: register more generators, validators, rules.
        context: Object and surface queries the rules use.
        robot: The robot designators (``(to reach)``, ``(to see)``) and the
            ``(reachable-by ROBOT)`` check
            (:class:`~spatial_designators.robot.designators.RobotReasoning`); its PR2 model
            loads on the first robot query.
    """

    def __init__(
        self,
        world: World,
        knowledge: Knowledge | None = None,
        *,
        seed: int | np.random.Generator | None = 0,
        costmap_extent: Literal["world", "knowledge"] = "world",
    ) -> None:
        from .world import World

        if not isinstance(world, World):
            raise InvalidInputError(f"world must be a World, got {type(world).__name__}")
        if knowledge is not None and not isinstance(knowledge, Knowledge):
            raise InvalidInputError(
                f"knowledge must be a Knowledge (or None), got {type(knowledge).__name__}"
            )
        self.world = world
        # types the world declares (scene ``object_types``) get entries from their geometry
        self.knowledge = knowledge_for_world(
            knowledge if knowledge is not None else Knowledge.default(), world
        )
        settings = self.knowledge.settings
        self.resolver = Resolver(
            rng=seed,
            max_consecutive_rejections=settings.max_consecutive_rejections,
            refuse_empty=True,  # a spatial description must say something
        )
        rb = self.resolver.rule_base
        rb.remove_module("costmap-defaults")
        facts = knowledge_facts(self.knowledge)
        if costmap_extent == "world":
            facts = [f for f in facts if not f.startswith(("(costmap-size ", "(costmap-origin "))]
            facts += self._world_extent_facts(settings.costmap_resolution_m)
        elif costmap_extent != "knowledge":
            raise InvalidInputError(
                f"costmap_extent must be 'world' or 'knowledge', got {costmap_extent!r}"
            )
        rb.add("\n".join(facts), module="knowledge")
        self.resolver.costmaps.threshold = settings.costmap_validator_threshold
        self.context = RelationContext(world, self.knowledge)
        from .world.predicates import install_world_predicates

        install_world_predicates(rb, world)
        install_relation_rules(self.resolver, self.context)
        self._notes: weakref.WeakKeyDictionary[Designator, dict[Pose, dict[str, Any]]] = (
            weakref.WeakKeyDictionary()
        )
        from .robot.designators import install_robot_reasoning

        self.robot = install_robot_reasoning(self)

    def annotate(self, designator: Designator, pose: Pose, **info: Any) -> None:
        """Attach facts a validator found about a candidate (e.g. ``base=..., arm=...``).

        :meth:`placement` copies them into the :class:`Placement` of that solution; keys
        must be :class:`Placement` fields.
        """
        self._notes.setdefault(designator.first(), {}).setdefault(pose, {}).update(info)

    def notes(self, designator: Designator, pose: Pose) -> dict[str, Any]:
        """What validators attached to ``pose`` as a candidate of ``designator``'s chain."""
        return dict(self._notes.get(designator.first(), {}).get(pose, {}))

    def _world_extent_facts(self, resolution_m: float) -> list[str]:
        from .world.extent import environment_extent_xy

        xmin, ymin, xmax, ymax = environment_extent_xy(self.world, margin_m=0.1)
        ox = math.floor(xmin / resolution_m) * resolution_m
        oy = math.floor(ymin / resolution_m) * resolution_m
        width = math.ceil((xmax - ox) / resolution_m) * resolution_m
        height = math.ceil((ymax - oy) / resolution_m) * resolution_m
        return [f"(costmap-size {width!r} {height!r})", f"(costmap-origin {ox!r} {oy!r})"]

    def _as_designator(
        self, description: DescriptionLike | LocationDesignator
    ) -> LocationDesignator:
        if isinstance(description, LocationDesignator):
            return description
        return self.location(description)

    def location(self, description: DescriptionLike) -> LocationDesignator:
        """A new location designator resolved by this reasoner."""
        return LocationDesignator(description, resolver=self.resolver)

    def placement(self, pose: Pose, designator: Designator | None = None) -> Placement:
        """Wrap a solution pose with its support and the validators' notes.

        The support is the highest surface under the pose's (x, y) whose top is at most 1 cm
        above the pose (a pose on the floor under a table has no support).
        """
        surface = self.world.surface_below(pose.x, pose.y)
        if surface is not None and pose.z < surface.top_z_m - 0.01:
            surface = None
        notes = self.notes(designator, pose) if designator is not None else {}
        return Placement(pose, None if surface is None else surface.name, **notes)

    def resolve(
        self,
        description: DescriptionLike | LocationDesignator,
        n: int = 1,
        *,
        seed: int | None = None,
    ) -> Resolution:
        """Resolve and return the first ``n`` distinct solutions of the designator's chain.

        A solution equal to an earlier one (random sampling draws with replacement) is skipped;
        after ``10 * n + 200`` such repeats in a row the chain counts as exhausted, so fewer
        than ``n`` solutions may come back. ``n`` is at most :data:`MAX_SOLUTIONS`.

        ``seed`` (an integer >= 0) makes this call draw from its own generator seeded so, and
        leaves the reasoner's generator untouched: the same call with the same seed gives the
        same solutions whatever ran before it or runs in other threads. Samplers opened by this
        call keep drawing from that generator when the chain is continued later.

        Thread safety: holds the world's lock for the whole call (see the class).

        Raises:
            DesignatorResolutionError: not even one solution (diagnostics in the message).
            InvalidInputError: ``n`` is not a whole number in 1..MAX_SOLUTIONS, ``seed`` is
                not None or an integer >= 0, or the description is malformed.
        """
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_SOLUTIONS:
            raise InvalidInputError(
                f"n must be a whole number from 1 to {MAX_SOLUTIONS}, got {n!r}"
            )
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
            raise InvalidInputError(f"seed must be None or an integer >= 0, got {seed!r}")
        with self.world.lock:
            shared = self.resolver.rng
            if seed is not None:
                self.resolver.rng = np.random.default_rng(seed)
            try:
                return self._resolve(description, n)
            finally:
                self.resolver.rng = shared

    def _resolve(self, description: DescriptionLike | LocationDesignator, n: int) -> Resolution:
        start = time.perf_counter()
        designator = self._as_designator(description)
        solutions: list[Placement] = []
        seen: set[Any] = set()
        repeats = 0
        current: LocationDesignator | None = designator
        while current is not None and len(solutions) < n and repeats <= 10 * n + 200:
            solution = current.reference()
            if solution in seen:
                repeats += 1
            else:
                repeats = 0
                seen.add(solution)
                solutions.append(self.placement(solution, current))
            if len(solutions) < n:
                current = current.next_solution()  # type: ignore[assignment]
        stats = designator.stream.stats if designator.stream is not None else None
        return Resolution(
            designator,
            tuple(solutions),
            stats.candidates if stats else 0,
            dict(stats.rejections) if stats else {},
            time.perf_counter() - start,
        )

    def costmap(self, description: DescriptionLike | LocationDesignator) -> LocationCostmap:
        """The merged costmap of a designator (computed holding the world's lock).

        Raises:
            DesignatorResolutionError: no rule gives the designator a costmap, or the product
                of its cost functions is zero everywhere.
        """
        designator = self._as_designator(description)
        self.resolver.check_keys(designator)
        try:
            with self.world.lock:
                cm = self.resolver.costmaps.computed_costmap(designator)
        except NoCandidatesError as e:
            raise DesignatorResolutionError(
                designator.description_text(), 0, {}, "no costmap", notes=[str(e)]
            ) from e
        if cm is None:
            raise DesignatorResolutionError(
                designator.description_text(), 0, {}, "no costmap rule applies"
            )
        return cm
