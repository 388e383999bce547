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

import logging
import time
import weakref
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from . import rounding
from .designators import Designator, LocationDesignator, Resolver
from .designators.description import DescriptionLike
from .errors import DesignatorResolutionError, InvalidInputError, NoCandidatesError
from .knowledge import Knowledge, install_knowledge, knowledge_for_world
from .plugins import PluginContext, ReasonerPlugin, check_plugins, default_plugins
from .pose import Pose
from .relations.context import RelationContext
from .relations.contract import Relation
from .relations.describe import Described, describe
from .relations.rules import install_relation, install_relation_rules
from .typing import CostmapExtent

if TYPE_CHECKING:
    from .arrangements import Arrangement
    from .costmaps import LocationCostmap
    from .typing import SamplerPolicy
    from .world import World


_log = logging.getLogger(__name__)

#: The most solutions :meth:`SpatialReasoner.resolve` returns at once.
MAX_SOLUTIONS = 10_000


@dataclass(frozen=True)
class Placement:
    """One solution of a placement designator.

    Attributes:
        pose_in_world: Where the placed object's frame goes, m / quaternion (x, y, z, w).
        support: The surface under the pose, the object it is stacked on (``(on OBJECT)``),
            the container it is in (``(in C)``: an object or a link), or None.
        base: When reachability was checked: the robot base pose ``(x, y, yaw)`` (m, rad)
            from which the pose is reached.
        arm: When reachability was checked: the arm's name in the robot's spec (the PR2:
            ``"left"`` or ``"right"``; TIAGo: ``"arm"``).
        joint_positions: When an arm was solved: the torso and arm joint values by the
            robot's URDF joint names (m, rad), read-only; with the base pose they give the
            gripper pose by forward kinematics.
    """

    pose_in_world: Pose
    support: str | None
    base: tuple[float, float, float] | None = None
    arm: str | None = None
    joint_positions: Mapping[str, float] | None = None
    # the world it was found in, weakly (for _repr_png_'s top view); None: drawn without one
    _world: weakref.ref[World] | None = field(default=None, kw_only=True, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.joint_positions is not None:
            frozen = MappingProxyType({str(k): float(v) for k, v in self.joint_positions.items()})
            object.__setattr__(self, "joint_positions", frozen)

    @property
    def yaw(self) -> float:
        """The pose's rotation about z, radians."""
        return self.pose_in_world.yaw

    def _repr_png_(self) -> bytes | None:
        """A PNG figure for Jupyter; None when its world is closed or nothing can be drawn.

        The top view of the pose's support with the pose marked (its yaw), the support as
        caption (:func:`~spatial_designators.scenarios.figures.figure`); the world is not
        changed.
        """
        from .scenarios import figures

        caption = f"on {self.support}" if self.support is not None else "no support"
        if self.base is not None:
            caption += f", robot base ({self.base[0]:.3f}, {self.base[1]:.3f}) m"
        return figures.display_png(
            self._world,
            lambda world: figures.figure(world, poses=[self.pose_in_world], caption=caption),
        )

    def joint_values(self, joint_names: Iterable[str]) -> tuple[float, ...]:
        """The values of ``joint_names`` (e.g. an arm's 7 joints) in :attr:`joint_positions`.

        Raises:
            InvalidInputError: no joint positions, or a name is not among them.
        """
        joints = self.joint_positions
        if joints is None:
            raise InvalidInputError("this placement carries no joint positions")
        try:
            return tuple(joints[n] for n in joint_names)
        except KeyError as e:
            raise InvalidInputError(f"joint {e} is not in {sorted(joints)}") from e

    def to_json(self) -> dict[str, Any]:
        """The JSON form; ``base``, ``arm`` and ``joint_positions`` when reach was checked.

        ``joint_positions`` maps the robot's URDF joint names (torso and arm) to m / rad.
        """
        out: dict[str, Any] = {
            "position": rounding.lengths(self.pose_in_world.position),
            "orientation": rounding.quaternion(self.pose_in_world.orientation),
            "yaw": rounding.radians(self.yaw),
            "support": self.support,
        }
        if self.base is not None:
            out["base"] = rounding.base_pose(self.base)
        if self.arm is not None:
            out["arm"] = self.arm
        if self.joint_positions is not None:
            out["joint_positions"] = {
                name: rounding.radians(v) for name, v in self.joint_positions.items()
            }
        return out

    def __repr__(self) -> str:
        """Position (1 mm), yaw (1 mrad), support; base and arm when reach was checked."""

        def mm(v: float) -> str:
            return f"{round(v, 3) + 0.0:.3f}"  # + 0.0: no "-0.000"

        x, y, z = self.pose_in_world.position
        text = f"<Placement: ({mm(x)}, {mm(y)}, {mm(z)}) m, yaw {mm(self.yaw)} rad"
        text += f", on {self.support}" if self.support is not None else ", no support"
        if self.base is not None:
            text += f", base ({', '.join(mm(v) for v in self.base)})"
        if self.arm is not None:
            text += f", arm {self.arm}"
        return text + ">"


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
    # the world resolved in, weakly (for _repr_png_'s top view); None: drawn without one
    _world: weakref.ref[World] | None = field(default=None, kw_only=True, repr=False, compare=False)

    def to_json(self) -> dict[str, Any]:
        """The JSON shape of ``spatial-designators resolve --json``."""
        return {
            "designator": self.designator.description_text(),
            "solutions": [s.to_json() for s in self.solutions],
            "candidates": self.candidates,
            "rejections": dict(self.rejections),
            "seconds": rounding.seconds(self.seconds),
        }

    def __repr__(self) -> str:
        """Designator text (~80 chars), solution and candidate counts, the first solution."""

        def mm(v: float) -> str:
            return f"{round(v, 3) + 0.0:.3f}"  # + 0.0: no "-0.000"

        text = self.designator.description_text()
        if len(text) > 80:
            text = f"{text[:76]} ..."
        n = len(self.solutions)
        out = f"<Resolution: {text!r}, {n} solution{'' if n == 1 else 's'}"
        out += f", {self.candidates} candidate{'' if self.candidates == 1 else 's'}"
        if self.solutions:
            first = self.solutions[0]
            x, y, z = first.pose_in_world.position
            out += f", first ({mm(x)}, {mm(y)}, {mm(z)}) m, yaw {mm(first.yaw)} rad"
            out += f", on {first.support}" if first.support is not None else ", no support"
        return out + ">"

    def _repr_png_(self) -> bytes | None:
        """A PNG figure for Jupyter; None when the world is closed or nothing can be drawn.

        The top view of the solutions' support, the designator's merged costmap, every
        solution's pose numbered in chain order, the designator as caption
        (:func:`~spatial_designators.scenarios.figures.figure`); the world is not changed.
        """
        from .scenarios import figures

        def draw(world: World | None) -> np.ndarray:
            resolver = self.designator.resolver
            try:
                cm = (
                    None
                    if resolver is None
                    else resolver.costmaps.computed_costmap(self.designator)
                )
            except Exception:  # the poses are still worth drawing
                logging.getLogger(__name__).debug("no costmap in the figure", exc_info=True)
                cm = None
            poses = [s.pose_in_world for s in self.solutions]
            caption = self.designator.description_text()
            return figures.figure(world, costmap=cm, poses=poses, caption=caption)

        return figures.display_png(self._world, draw)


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
        sampler: The sampler of costmap designators without ``(sampler ...)``: ``"auto"``
            (the rules' choice), ``"random"`` or ``"priority"``.
        plugins: Plug-ins to install (default: :func:`.plugins.default_plugins`); an empty
            list installs none.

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
        plugins: The installed plug-ins by name, in installation order.
        robot: The plug-in named ``"robot"`` (the robot designators ``(to reach)``,
            ``(to see)`` and the ``(reachable-by ROBOT)`` check,
            :class:`~spatial_designators.robot.designators.RobotReasoning`; the robot's
            model loads on the first robot query), or None when it is not installed.

    Plug-ins (``plugins=``; default :func:`~spatial_designators.plugins.default_plugins`, the
    robot reasoning) are installed after the relation rules, in order, each with a
    :class:`~spatial_designators.plugins.PluginContext`: the reasoner imports no plug-in.
    """

    def __init__(
        self,
        world: World,
        knowledge: Knowledge | None = None,
        *,
        seed: int | np.random.Generator | None = 0,
        costmap_extent: CostmapExtent = "world",
        sampler: SamplerPolicy = "auto",
        plugins: Iterable[ReasonerPlugin] | None = None,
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
            sampler=sampler,
        )
        rb = self.resolver.rule_base
        if costmap_extent not in ("world", "knowledge"):
            raise InvalidInputError(
                f"costmap_extent must be 'world' or 'knowledge', got {costmap_extent!r}"
            )
        size_m, origin_m = (
            self._world_extent(settings.costmap_resolution_m)
            if costmap_extent == "world"
            else (None, None)
        )
        install_knowledge(rb, self.knowledge, costmap_size_m=size_m, costmap_origin_m=origin_m)
        self.resolver.costmaps.threshold = settings.costmap_validator_threshold
        self.context = RelationContext(world, self.knowledge)
        from .relations.world_predicates import install_world_predicates

        install_world_predicates(rb, world)
        install_relation_rules(self.resolver, self.context)
        self._notes: weakref.WeakKeyDictionary[Designator, dict[Pose, dict[str, Any]]] = (
            weakref.WeakKeyDictionary()
        )
        chosen = check_plugins(default_plugins() if plugins is None else plugins)
        ctx = PluginContext(
            resolver=self.resolver,
            knowledge=self.knowledge,
            relations=self.context,
            world=world,
            annotate=self.annotate,
            rng=lambda: self.resolver.rng,
        )
        self.plugins: Mapping[str, ReasonerPlugin] = MappingProxyType({p.name: p for p in chosen})
        for plugin in chosen:
            plugin.install(ctx)

    def __repr__(self) -> str:
        """The world's summary, the sampler policy, the relations and plug-ins."""
        relations = sum(1 for _ in self.context.relations)
        return (
            f"<SpatialReasoner: {self.world!r}, sampler {self.resolver.costmaps.sampler}, "
            f"{relations} relations, plugins {list(self.plugins)}>"
        )

    @property
    def robot(self) -> Any:
        """The ``"robot"`` plug-in (robot designators, reachability), or None."""
        return self.plugins.get("robot")

    def annotate(self, designator: Designator, pose: Pose, **info: Any) -> None:
        """Attach facts a validator found about a candidate (e.g. ``base=..., arm=...``).

        :meth:`placement` copies them into the :class:`Placement` of that solution; keys
        must be :class:`Placement` fields.
        """
        self._notes.setdefault(designator.first(), {}).setdefault(pose, {}).update(info)

    def notes(self, designator: Designator, pose: Pose) -> dict[str, Any]:
        """What validators attached to ``pose`` as a candidate of ``designator``'s chain."""
        return dict(self._notes.get(designator.first(), {}).get(pose, {}))

    def _world_extent(self, resolution_m: float) -> tuple[tuple[float, float], tuple[float, float]]:
        """The costmap size and origin (m): :func:`.world.extent.costmap_frame_m` of the world.

        The floor plan plus 0.1 m, and on every side no wall closes, floor for a robot beside
        the furniture (reach ring plus base clearance), so a lone desk has base poses.
        """
        from .world.extent import costmap_frame_m

        s = self.knowledge.settings
        padding_m = max(s.manipulation_padding_m, s.costmap_padding_m)
        return costmap_frame_m(self.world, resolution_m, s.in_reach_distance_m, padding_m)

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

        The support is the highest surface whose region holds the pose's (x, y) and whose top
        is at most 1 cm above the placed object's lowest point (the pose itself without a known
        type): a pose on a shelf's lower board names that board, one on the floor under a
        table names none. A pose ``(on OBJECT)`` names that object, one ``(in C)`` the container.
        """
        notes = self.notes(designator, pose) if designator is not None else {}
        for key in ("on", "in"):  # stacked on an object, in a container
            holder = designator.get(key) if designator is not None else None
            if isinstance(holder, str) and holder not in self.world.surfaces:
                return Placement(pose, holder, **notes, _world=weakref.ref(self.world))
        bottom = pose.z
        if designator is not None:
            bottom = self.context.bottom_z(self.context.placed(designator), pose)
        surface = self.world.surface_below(pose.x, pose.y, bottom + 0.01)
        support = None if surface is None else surface.name
        return Placement(pose, support, **notes, _world=weakref.ref(self.world))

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
                result = self._resolve(description, n)
            except DesignatorResolutionError as e:
                _log.debug("resolve: %s", e)
                raise
            finally:
                self.resolver.rng = shared
        if _log.isEnabledFor(logging.DEBUG):
            _log.debug(
                "resolved %s: %d solution(s) of %d, %d candidate(s), %.1f ms",
                result.designator.description_text(),
                len(result.solutions),
                n,
                result.candidates,
                1000.0 * result.seconds,
            )
        return result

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
                nxt = current.next_solution()
                # a location designator's chain holds location designators only
                current = nxt if isinstance(nxt, LocationDesignator) else None
        stats = designator.stream.stats if designator.stream is not None else None
        return Resolution(
            designator,
            tuple(solutions),
            stats.candidates if stats else 0,
            dict(stats.rejections) if stats else {},
            time.perf_counter() - start,
            _world=weakref.ref(self.world),
        )

    def arrange(
        self,
        designators: Mapping[str, DescriptionLike | LocationDesignator],
        *,
        seed: int | None = None,
        max_candidates: int | None = None,
        max_alternatives: int | None = None,
    ) -> Arrangement:
        """Place several objects jointly: :func:`.arrangements.arrange` with this reasoner.

        ``designators`` maps object names to location designators, which may refer to each
        other's objects (``fork-1`` left of a new ``plate-1``). The result holds every pose or
        a diagnosis; the world is unchanged until :meth:`Arrangement.apply
        <.arrangements.Arrangement.apply>` commits it. ``seed`` as for :meth:`resolve`; the
        bounds default to :data:`.arrangements.DEFAULT_MAX_CANDIDATES` and
        :data:`.arrangements.DEFAULT_MAX_ALTERNATIVES`.

        Thread safety: holds the world's lock for the whole search.
        """
        from . import arrangements

        return arrangements.arrange(
            self,
            designators,
            seed=seed,
            max_candidates=arrangements.DEFAULT_MAX_CANDIDATES
            if max_candidates is None
            else max_candidates,
            max_alternatives=arrangements.DEFAULT_MAX_ALTERNATIVES
            if max_alternatives is None
            else max_alternatives,
        )

    def register_relation(self, relation: Relation) -> None:
        """Add a relation (:class:`~.relations.contract.Relation`) to this reasoner.

        Designators may use its key at once, and :meth:`describe` reports it.
        """
        install_relation(self.resolver, self.context, relation)

    def describe(self, a: str, b: str, *more: str, viewpoint: object = None) -> Described:
        """The relations that hold for ``a`` relative to ``b`` (and ``more``).

        This reasoner's relations, custom ones too; see :func:`~.relations.describe.describe`.
        """
        return describe(
            self.world,
            a,
            b,
            *more,
            knowledge=self.knowledge,
            viewpoint=viewpoint,
            relations=self.context.relations,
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
            _log.debug("costmap of %s: none (%s)", designator.description_text(), e)
            raise DesignatorResolutionError(
                designator.description_text(), 0, {}, "no costmap", notes=[str(e)]
            ) from e
        if cm is None:
            _log.debug("costmap of %s: no costmap rule applies", designator.description_text())
            raise DesignatorResolutionError(
                designator.description_text(), 0, {}, "no costmap rule applies"
            )
        return cm
