"""Costmaps in the rule engine: predicates, the costmap generator and the costmap validator.

Installed into every :class:`~spatial_designators.designators.Resolver` (cram-reference 2.5,
9.1, 10.1, 12):

* ``(costmap ?cm)``: a new empty costmap from the facts ``(costmap-size W H)``,
  ``(costmap-origin X Y)`` and ``(costmap-resolution R)`` (metres; defaults 7 x 7 m at
  (-3.5, -3.5), 0.01 m, module ``costmap-defaults``, which a knowledge base may replace);
* ``(costmap-add-function NAME (FACTORY ARG...) ?cm)``: calls the Python factory registered
  with ``rule_base.register(FACTORY, f)``, which returns a
  :class:`~spatial_designators.costmaps.CostFunction`; a bound symbol ``NAME`` renames it
  (names deduplicate: one function per name). A ``CostFunction`` object may stand in place of
  the factory call;
* ``(costmap-add-height-generator (FACTORY ARG...) ?cm)`` and
  ``(costmap-add-orientation-generator (FACTORY ARG...) ?cm)``: likewise, factories returning
  a height generator ``h(x, y) -> [z...]`` or an orientation generator ``o(x, y, prev)``;
* ``(desig-costmap ?d ?cm)``: extensible; rule modules add clauses (none by default);
* ``(merged-desig-costmap ?d ?cm)``: all ``desig-costmap`` solutions merged into one.

The **costmap generator** (priority 20) samples the merged costmap of a designator: a
designator with no ``desig-costmap`` solution yields no candidates (not an error); a product
that vanishes ends the generator with a note that names the functions. The sampler is the
designator's ``(sampler random|priority)`` property, else the resolver's sampler policy
(:attr:`CostmapSupport.sampler`: ``"auto"`` asks the rule set installed with
:meth:`CostmapSupport.set_auto_sampler`, random without one; ``"random"`` or ``"priority"``
force that sampler).
The **costmap validator** (priority 20) accepts a pose whose cell value divided by the
maximum exceeds :attr:`CostmapSupport.threshold` (0.20, the thesis value) and whose z is
within 1 mm of a candidate height (when the costmap has height generators).
"""

from __future__ import annotations

import dataclasses
import threading
import weakref
from collections import OrderedDict
from collections.abc import Callable, Hashable, Iterable, Iterator
from typing import TYPE_CHECKING, Any, cast

from ..costmaps import (
    CostFunction,
    Grid,
    LocationCostmap,
    PrioritySampler,
    RandomSampler,
    Sampler,
    Workspace,
    merge,
)
from ..errors import (
    CostmapError,
    InvalidDistributionError,
    InvalidInputError,
    NoCandidatesError,
    UnknownNameError,
)
from ..logic import HostPredicate, RuleBase, Substitution, Symbol, substitute, to_python, walk
from ..pose import Pose
from ..typing import SAMPLER_POLICIES, SAMPLERS, AutoSampler, SamplerName, SamplerPolicy
from .designator import Designator
from .verdicts import Verdict

if TYPE_CHECKING:
    from .resolver import Resolver


#: The thesis's costmap validator threshold on value / max (later CRAM: 0.10).
DEFAULT_COSTMAP_THRESHOLD = 0.20
#: Merged costmaps kept for designators of the same plan key (:meth:`CostmapSupport.set_plan_key`).
MAX_PLANS = 64
#: A plan key not in the store (a stored plan may be None: no rule applies).
_NO_PLAN = object()
#: Height tolerance of the costmap validator, m.
HEIGHT_TOLERANCE_M = 1e-3

_DEFAULT_FACTS = """
(costmap-size 7.0 7.0)
(costmap-origin -3.5 -3.5)
(costmap-resolution 0.01)
"""

_RULES = """
(<- (costmap ?cm)
    (costmap-size ?w ?h) (costmap-origin ?x ?y) (costmap-resolution ?r)
    (py-fun make-costmap ?w ?h ?x ?y ?r ?cm))
(<- (desig-costmap ?d ?cm) (fail))
(<- (merged-desig-costmap ?d ?cm)
    (bagof ?c (desig-costmap ?d ?c) ?cms)
    (py-fun merge-costmaps ?cms ?cm))
"""


class CostmapSupport:
    """The costmap machinery one resolver owns: cache, work buffers, sampler policy, threshold.

    Args:
        resolver: The resolver it serves.
        sampler: The sampler policy for designators without a ``(sampler ...)`` property
            (see :attr:`sampler`).

    Attributes:
        threshold: The costmap validator's threshold on ``value / max`` (0 to 1).

    Raises:
        UnknownNameError: ``sampler`` is not a sampler policy
            (:data:`~spatial_designators.typing.SAMPLER_POLICIES`).
    """

    def __init__(self, resolver: Resolver, *, sampler: SamplerPolicy = "auto") -> None:
        if sampler not in SAMPLER_POLICIES:
            raise UnknownNameError("sampler policy", sampler, SAMPLER_POLICIES)
        self._resolver = resolver
        self._workspace = Workspace()
        self._cache: weakref.WeakKeyDictionary[Designator, LocationCostmap | None] = (
            weakref.WeakKeyDictionary()
        )
        self.threshold = DEFAULT_COSTMAP_THRESHOLD
        self._sampler: SamplerPolicy = sampler
        self._auto: AutoSampler | None = None
        self._explain: Callable[[Designator, LocationCostmap], str | None] | None = None
        self._plan_key: Callable[[Designator], Hashable | None] | None = None
        self._plans: OrderedDict[Hashable, LocationCostmap | None] = OrderedDict()
        self._plans_lock = threading.Lock()

    @property
    def sampler(self) -> SamplerPolicy:
        """The sampler policy: ``"auto"``, ``"random"`` or ``"priority"`` (fixed at construction).

        ``"auto"`` asks the automatic choice (:meth:`set_auto_sampler`; the relation rules
        install one: priority for directional relations and table settings), random when none
        is installed; the others force that sampler. A designator's own ``(sampler ...)``
        property wins over every policy.
        """
        return self._sampler

    def set_auto_sampler(self, choose: AutoSampler | None) -> None:
        """Install the automatic sampler choice the ``"auto"`` policy asks (None: random).

        A rule module calls this when it is installed; it does not change a forced policy.
        """
        if choose is not None and not callable(choose):
            raise InvalidInputError(
                f"the automatic sampler choice must be callable, got {choose!r}"
            )
        self._auto = choose

    def set_explainer(
        self, explain: Callable[[Designator, LocationCostmap], str | None] | None
    ) -> None:
        """Install what names the cause of a vanished product (None removes it).

        The relation rules install one that names the relations that contradict each other.
        """
        self._explain = explain

    def set_plan_key(self, key: Callable[[Designator], Hashable | None] | None) -> None:
        """Install what says when two designators have the same merged costmap (None: never).

        ``key(designator)`` returns a hashable value equal for designators whose derivation
        gives equal costmaps in the world as it is (the relation rules install one: the
        properties with a new object's name replaced by its type, the world's and the rule
        base's revisions, the knowledge), or None to derive anew. Equal keys share one
        derivation: the rule engine's proof, the cost functions, the computed window and its
        sampler tables are reused; each designator gets its own
        :meth:`~spatial_designators.costmaps.LocationCostmap.shared_copy`.

        Thread safety: the store is locked; designators sharing a plan also share its sampler
        tables, so continue their chains while holding the world's lock (as
        :class:`~spatial_designators.SpatialReasoner` does).
        """
        with self._plans_lock:
            self._plan_key = key
            self._plans.clear()

    def choose_sampler(self, designator: Designator) -> SamplerName:
        """The sampler the policy picks for ``designator`` (its ``(sampler ...)`` aside)."""
        if self._sampler != "auto":
            return self._sampler
        if self._auto is None:
            return "random"
        name = self._auto(designator)
        if name not in SAMPLERS:
            raise UnknownNameError("sampler", name, SAMPLERS)
        return name

    @property
    def rule_base(self) -> RuleBase:
        """The resolver's rule base."""
        return self._resolver.rule_base

    def make_costmap(
        self, width_m: float, height_m: float, x_m: float, y_m: float, resolution_m: float
    ) -> LocationCostmap:
        """A new empty costmap over the given extent (m) sharing this support's buffers."""
        grid = Grid.from_size(width_m, height_m, resolution_m, origin_xy_m=(x_m, y_m))
        return LocationCostmap(grid, workspace=self._workspace)

    def costmap(self, designator: Designator) -> LocationCostmap | None:
        """The merged costmap of ``designator``'s chain (cached), or None if no rule applies.

        Raises:
            NoCandidatesError: a rule found the designator impossible (a surface too small).
        """
        first = designator.first()
        if first in self._cache:
            return self._cache[first]
        plan = None if self._plan_key is None else self._plan_key(first)
        if plan is not None:
            with self._plans_lock:
                shared = self._plans.get(plan, _NO_PLAN)
                if shared is not _NO_PLAN:
                    self._plans.move_to_end(plan)
            if shared is not _NO_PLAN:
                stored = cast("LocationCostmap | None", shared)
                cm = None if stored is None else stored.shared_copy()
                self._cache[first] = cm
                return cm
        solution = self.rule_base.first("(merged-desig-costmap ?d ?cm)", {"?d": first})
        cm = None if solution is None else _costmap_arg(solution["?cm"], "merged-desig-costmap")
        if plan is not None and cm is not None:
            # the plan keeps the computed original; every designator gets a copy sharing its
            # matrix (what one caller registers on its costmap stays its own)
            try:
                cm.window_matrix  # noqa: B018 - computed once for every designator of the plan
            except CostmapError:
                plan = None  # e.g. the product vanishes: raised to each caller as before
        if plan is not None:
            with self._plans_lock:
                self._plans[plan] = cm
                while len(self._plans) > MAX_PLANS:
                    self._plans.popitem(last=False)
            cm = None if cm is None else cm.shared_copy()
        self._cache[first] = cm
        return cm

    def computed_costmap(self, designator: Designator) -> LocationCostmap | None:
        """:meth:`costmap` with its matrix computed, or None if no rule applies.

        Raises:
            NoCandidatesError: a rule found the designator impossible, or the product of its
                cost functions vanishes (the message names them).
        """
        cm = self.costmap(designator)
        if cm is not None:
            try:
                cm.window_matrix  # noqa: B018 - computed here so a vanished product is reported
            except InvalidDistributionError as e:
                cause = self._explain(designator.first(), cm) if self._explain else None
                text = f"{cause}; {e}" if cause else str(e)
                raise NoCandidatesError(f"costmap: {text}") from e
        return cm

    def sampler_for(self, designator: Designator) -> Sampler:
        """The sampler for ``designator``: its ``(sampler ...)`` property or the policy."""
        name = designator.get("sampler")
        if name is None:
            name = self.choose_sampler(designator)
        if name == "random":
            return RandomSampler()
        if name == "priority":
            return PrioritySampler()
        raise UnknownNameError("sampler", name, SAMPLERS)

    def generate(self, designator: Designator) -> Iterator[Pose]:
        """Poses sampled from the designator's merged costmap (none without a costmap)."""
        cm = self.computed_costmap(designator)
        if cm is None:
            return iter(())
        return cm.poses(self.sampler_for(designator), self._resolver.rng)

    def validate(self, designator: Designator, candidate: Any) -> Verdict:
        """The costmap validator (cram-reference 9.1)."""
        if not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        try:
            cm = self.costmap(designator)
        except NoCandidatesError:  # a candidate of another generator, in an impossible region
            return Verdict.REJECT
        if cm is None:
            return Verdict.UNKNOWN
        try:
            peak = cm.max_value
            ratio = cm.value(candidate.x, candidate.y) / peak if peak > 0 else 0.0
        except InvalidDistributionError:
            return Verdict.MAYBE_REJECT
        if ratio <= self.threshold:
            return Verdict.REJECT
        if not cm.height_generators:
            return Verdict.ACCEPT
        heights = cm.heights(candidate.x, candidate.y)
        if any(abs(h - candidate.z) < HEIGHT_TOLERANCE_M for h in heights):
            return Verdict.ACCEPT
        return Verdict.REJECT


# --- predicates ------------------------------------------------------------------------------


def _call_factory(rb: RuleBase, spec: Any, what: str) -> Any:
    """Evaluate ``(FACTORY ARG...)`` (or return an object given directly)."""
    if isinstance(spec, tuple) and spec and isinstance(spec[0], Symbol):
        factory = rb.function(spec[0].name)
        args = [to_python(a) for a in spec[1:]]
        try:
            return factory(*args)
        except (CostmapError, InvalidInputError, NoCandidatesError):
            raise
        except Exception as e:
            raise InvalidInputError(
                f"{what} factory '{spec[0].name}' failed on {args!r}: {type(e).__name__}: {e}"
            ) from e
    if isinstance(spec, tuple):
        raise InvalidInputError(f"{what}: expected (FACTORY ARG...), got {to_python(spec)!r}")
    return spec


def _costmap_arg(value: Any, predicate: str) -> LocationCostmap:
    if not isinstance(value, LocationCostmap):
        raise InvalidInputError(f"{predicate}: the last argument must be a costmap, got {value!r}")
    return value


def _add_function(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Substitution | None:
    name, spec, cm = (walk(a, s) for a in args)
    fn = _call_factory(rb, substitute(spec, s), "cost function")
    if not isinstance(fn, CostFunction):
        raise InvalidInputError(f"costmap-add-function: not a CostFunction: {fn!r}")
    label = name.name if isinstance(name, Symbol) else name if isinstance(name, str) else None
    if label is not None and label != fn.name:
        # cost functions are frozen dataclasses with a ``name`` field (CostFunction's contract)
        fn = dataclasses.replace(cast(Any, fn), name=label)
    _costmap_arg(cm, "costmap-add-function").add_function(fn)
    return s


def _adder(method: str, what: str) -> HostPredicate:
    def handler(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Substitution | None:
        spec, cm = (walk(a, s) for a in args)
        generator = _call_factory(rb, substitute(spec, s), what)
        if not callable(generator):
            raise InvalidInputError(f"{what}: not callable: {generator!r}")
        getattr(_costmap_arg(cm, f"costmap-add-{what}"), method)(generator)
        return s

    return handler


def _merge(costmaps: Iterable[Any]) -> LocationCostmap:
    return merge(*[_costmap_arg(c, "merged-desig-costmap") for c in costmaps])


def install_costmap_rules(resolver: Resolver, *, sampler: SamplerPolicy = "auto") -> CostmapSupport:
    """Install the costmap predicates, generator (20) and validator (20); return the support.

    ``sampler`` is the support's sampler policy (:attr:`CostmapSupport.sampler`).
    """
    support = CostmapSupport(resolver, sampler=sampler)
    rb = resolver.rule_base
    rb.register("make-costmap", support.make_costmap)
    rb.register("merge-costmaps", _merge)
    rb.define("costmap-add-function", _add_function, arity=3, deterministic=True)
    rb.define(
        "costmap-add-height-generator",
        _adder("add_height_generator", "height-generator"),
        arity=2,
        deterministic=True,
    )
    rb.define(
        "costmap-add-orientation-generator",
        _adder("add_orientation_generator", "orientation-generator"),
        arity=2,
        deterministic=True,
    )
    rb.add(_DEFAULT_FACTS, module="costmap-defaults")
    rb.add(_RULES, module="costmaps")
    resolver.register_keys("location", ("sampler",))
    resolver.register_generator("location-costmap", support.generate, priority=20)
    resolver.register_validator("location-costmap", support.validate, priority=20)
    return support
