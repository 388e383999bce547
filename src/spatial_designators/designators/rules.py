"""Designator predicates and the rule-based grounding generators.

Installed into every :class:`~spatial_designators.designators.Resolver`'s rule base:

* ``(desig-prop ?d (?key ?value))``: enumerates the properties of designator ``?d``;
* ``(loc-desig? ?d)``, ``(obj-desig? ?d)``, ``(action-desig? ?d)``, ``(desig-equal ?a ?b)``;
* ``(location-grounding ?d ?pose)`` clauses for ``(pose P)`` (unless a ``(to GOAL)`` makes ``P``
  a robot's target) and ``(of OBJ)``, where ``P`` is
  ``(x y z)`` or ``((x y z) (qx qy qz qw))`` and ``OBJ`` is an object designator with an
  ``(at LOC)`` property (``LOC`` a location designator or a pose term);
* the generators ``location-grounding`` (priority 10, also ``object-grounding`` and
  ``action-grounding`` for the other kinds) and the validator ``location-grounding`` (priority
  10) that accepts a candidate equal to a grounding (within 2.5 cm and 5 degrees) and
  rejects others: a given pose is honoured, the relations only validate it.
"""

from __future__ import annotations

import math
import threading
import weakref
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError
from ..logic import HostPredicate, RuleBase, Substitution, Symbol, Var, unify, walk
from ..pose import Pose
from ..typing import DESIGNATOR_KINDS, DesignatorKind
from .designator import Designator
from .verdicts import Verdict

if TYPE_CHECKING:
    from .resolver import Resolver

MODULE = "designators"

#: Keys of location designators understood somewhere in the library (CRAM section 1).
LOCATION_KEYS = (
    "pose",
    "of",
    "location",
    "name",
    "type",
)
OBJECT_KEYS = ("name", "type", "at", "on", "pose", "color", "part-of", "urdf-name")
ACTION_KEYS = ("type", "to", "obj", "object", "location", "arm", "target")

_GROUNDING_RULES = """
(<- (location-grounding ?d ?pose)
    (desig-prop ?d (pose ?p))
    (not (desig-prop ?d (to ?_)))
    (py-fun pose-from-term ?p ?pose))
(<- (location-grounding ?d ?pose)
    (desig-prop ?d (of ?obj))
    (obj-desig? ?obj)
    (desig-prop ?obj (at ?loc))
    (py-fun pose-from-term ?loc ?pose))
(<- (location-grounding ?d ?pose) (desig-prop ?d (location ?loc)) (loc-desig? ?loc)
    (py-fun pose-from-term ?loc ?pose))
(<- (object-grounding ?d ?o) (fail))
(<- (action-grounding ?d ?a) (fail))
"""

#: Poses closer than this are "equal" for the grounding validator (cram-reference 9.4).
POSE_EQUAL_DISTANCE_M = 0.025
POSE_EQUAL_ANGLE_RAD = math.radians(5.0)


def pose_from_term(value: Any) -> Pose:
    """Turn a pose-like value into a :class:`Pose`.

    Accepts a :class:`Pose`, ``(x y z)``, ``((x y z) (qx qy qz qw))``, or a location designator
    (it is referenced and must ground to one of those).

    Raises:
        InvalidInputError: the value is none of those forms, or holds non-finite numbers.
    """
    if isinstance(value, Designator):
        value = value.reference()
    if isinstance(value, Pose):
        return value
    if isinstance(value, tuple) and len(value) == 3 and all(_is_number(v) for v in value):
        return Pose(value)
    if (
        isinstance(value, tuple)
        and len(value) == 2
        and isinstance(value[0], tuple)
        and isinstance(value[1], tuple)
    ):
        return Pose(value[0], value[1])
    raise InvalidInputError(f"not a pose: {value!r}; expected (x y z) or ((x y z) (qx qy qz qw))")


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _desig_prop(rb: RuleBase, args: tuple[Any, ...], subst: Substitution) -> Iterator[Substitution]:
    """``(desig-prop ?d (KEY ?value))``: a bound KEY reads only that key's properties."""
    if len(args) != 2:
        return
    designator = walk(args[0], subst)
    if not isinstance(designator, Designator):
        return
    pattern = walk(args[1], subst)
    key: str | None = None
    if type(pattern) is tuple:
        if len(pattern) != 2:
            return
        head = walk(pattern[0], subst)
        if type(head) is Symbol:
            key = head.name
        elif not isinstance(head, Var):
            return  # keys are symbols: nothing else matches
    elif not isinstance(pattern, Var):
        return
    for term in designator.property_terms(key):
        s = unify(pattern, term, subst)
        if s is not None:
            yield s


def _kind_test(kind: DesignatorKind) -> HostPredicate:
    def test(rb: RuleBase, args: tuple[Any, ...], subst: Substitution) -> Iterator[Substitution]:
        if len(args) == 1:
            d = walk(args[0], subst)
            if isinstance(d, Designator) and d.kind == kind:
                yield subst

    return test


def _desig_equal(
    rb: RuleBase, args: tuple[Any, ...], subst: Substitution
) -> Iterator[Substitution]:
    if len(args) == 2:
        a, b = walk(args[0], subst), walk(args[1], subst)
        if isinstance(a, Designator) and a.equal(b):
            yield subst


def grounding_solutions(rb: RuleBase, predicate: str, designator: Designator) -> Iterator[Any]:
    """Lazily yield the solutions of ``(PREDICATE designator ?solution)``."""
    for solution in rb.query(f"({predicate} ?d ?solution)", {"?d": designator}):
        yield solution["?solution"]


def _grounding_generator(
    rb: RuleBase, predicate: str, solutions: Callable[[Designator], Iterable[Any]] | None = None
) -> Callable[[Designator], Iterator[Any]]:
    """The generator of the solutions of ``(PREDICATE designator ?solution)``.

    ``solutions``: where they come from instead of a query of their own (the location
    groundings the validator reuses).
    """

    def generate(designator: Designator) -> Iterator[Any]:
        if designator.kind == "location":
            for value in designator.get_all("location"):
                if not (isinstance(value, Designator) and value.kind == "location"):
                    raise InvalidInputError(
                        f"(location L) needs a location designator, got {value!r:.80} in "
                        f"{designator.description_text()}"
                    )
        if solutions is not None:
            return _lazily(solutions, designator)
        return grounding_solutions(rb, predicate, designator)

    return generate


def _lazily(
    solutions: Callable[[Designator], Iterable[Any]], designator: Designator
) -> Iterator[Any]:
    """Yield ``solutions(designator)``, computed when the first one is asked for."""
    yield from solutions(designator)


def install_designator_rules(resolver: Resolver) -> None:
    """Install the designator predicates, grounding rules, generators and validator."""
    rb = resolver.rule_base
    rb.define("desig-prop", _desig_prop)
    rb.define("loc-desig?", _kind_test("location"))
    rb.define("obj-desig?", _kind_test("object"))
    rb.define("action-desig?", _kind_test("action"))
    rb.define("desig-equal", _desig_equal)
    rb.register("pose-from-term", pose_from_term)
    rb.add(_GROUNDING_RULES, module=MODULE)
    resolver.register_keys("location", LOCATION_KEYS)
    resolver.register_keys("object", OBJECT_KEYS)
    resolver.register_keys("action", ACTION_KEYS)

    # A designator's groundings, per designator and rule-base revision: the validator judges
    # every candidate of a stream against the same ones (a rule query each was ~7 % of a
    # simple resolution, bench/resolve.py).
    known: weakref.WeakKeyDictionary[Designator, tuple[int, list[Any]]] = (
        weakref.WeakKeyDictionary()
    )
    lock = threading.Lock()

    def groundings_of(designator: Designator) -> list[Any]:
        with lock:
            kept = known.get(designator)
        if kept is not None and kept[0] == rb.revision:
            return kept[1]
        revision = rb.revision
        found = list(grounding_solutions(rb, "location-grounding", designator))
        with lock:
            known[designator] = (revision, found)
        return found

    for kind in DESIGNATOR_KINDS:
        predicate = f"{kind}-grounding"
        generate = _grounding_generator(
            rb, predicate, groundings_of if kind == "location" else None
        )
        resolver.register_generator(predicate, generate, priority=10, kinds=(kind,))

    def grounding_validator(designator: Designator, candidate: Any) -> Verdict:
        if not isinstance(candidate, Pose):
            return Verdict.UNKNOWN
        groundings = groundings_of(designator)
        if not groundings:
            return Verdict.UNKNOWN
        for g in groundings:
            if (
                isinstance(g, Pose)
                and g.distance_to(candidate) < POSE_EQUAL_DISTANCE_M
                and g.angle_to(candidate) < POSE_EQUAL_ANGLE_RAD
            ):
                return Verdict.ACCEPT
        # a given pose is honoured: other generators' candidates (a relation's costmap) do not
        # replace it; the relations then only validate the given pose
        return Verdict.REJECT

    resolver.register_validator("location-grounding", grounding_validator, priority=10)
