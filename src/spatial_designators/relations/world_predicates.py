"""World queries for the rule engine: host predicates bound to one projection world.

They live beside the rules that read them (the world itself imports no logic engine).
Installed by :func:`install_world_predicates` (the spatial reasoner does it). Names are symbols;
poses are terms ``((x y z) (qx qy qz qw))`` in the world frame (m). Each predicate enumerates
its unbound arguments lazily:

* ``(object ?name)``, ``(object-type ?name ?type)``, ``(object-pose ?name ?pose)``;
* ``(surface ?name)``: the support surfaces of the environments;
* ``(supported-by ?obj ?surface)``: ``?obj`` rests on ``?surface`` (its bounding box centre is
  over the surface rectangle and its lowest point within 1 cm of the surface top; objects held
  by the robot rest on nothing); ``(supporting-surface ?obj ?surface)`` is the same relation;
* ``(contact ?a ?b)``: household objects ``?a`` and ``?b`` touch or penetrate;
* ``(above ?a ?b)``: ``?a``'s lowest point is at or above ``?b``'s highest (1 cm tolerance)
  and their footprints (world AABBs) overlap in x and y.

Object designators are grounded in the world by ``object-grounding`` clauses
(:data:`OBJECT_GROUNDING_RULES`): the solutions of ``((type plate) (on sink_area_surface))`` are
the names of the objects that match every property (``name``, ``type``, ``on``), in the
world's order.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any

from ..logic import RuleBase, Substitution, Symbol, unify, walk
from .context import footprint_of_box

if TYPE_CHECKING:
    from ..pose import Pose
    from ..world import World

Solutions = Iterator[Substitution | None]
"""What a host predicate yields: extended substitutions (None: that candidate failed)."""

#: Gap (m) between an object's lowest point and a surface top still counted as resting on it.
SUPPORT_TOLERANCE_M = 0.01
#: Height tolerance (m) of ``above``.
ABOVE_TOLERANCE_M = 0.01


OBJECT_GROUNDING_RULES = """
(<- (object-grounding ?d ?name)
    (object ?name)
    (forall (desig-prop ?d (name ?n)) (== ?n ?name))
    (forall (desig-prop ?d (type ?t)) (object-type ?name ?t))
    (forall (desig-prop ?d (on ?s)) (supported-by ?name ?s)))
"""


def _pose_term(pose: Pose) -> tuple[Any, ...]:
    return (tuple(pose.position), tuple(pose.orientation))


def _names(value: Any, candidates: Iterable[str]) -> Iterable[str]:
    """The candidates an argument can be: itself if bound to a symbol, else all of them."""
    if isinstance(value, Symbol):
        return [value.name] if value.name in candidates else []
    return candidates


def supporting_surface_name(world: World, name: str) -> str | None:
    """The surface object ``name`` rests on (see the module docstring), or None."""
    obj = world.object(name)
    if obj.attached_to is not None:
        return None
    bottom = obj.aabb_in_world.min_m[2]
    # under its footprint (not only its centre), not a board above it
    surface = world.surface_under(footprint_of_box(obj.box_in_world), bottom + SUPPORT_TOLERANCE_M)
    if surface is None:
        return None
    if abs(obj.aabb_in_world.min_m[2] - surface.top_z_m) > SUPPORT_TOLERANCE_M:
        return None
    return surface.name


def is_above(world: World, a: str, b: str) -> bool:
    """Whether object ``a`` is above object ``b`` (see the module docstring)."""
    if a == b:
        return False
    box_a, box_b = world.object(a).aabb_in_world, world.object(b).aabb_in_world
    overlap = all(
        box_a.min_m[i] < box_b.max_m[i] and box_b.min_m[i] < box_a.max_m[i] for i in (0, 1)
    )
    return overlap and box_a.min_m[2] >= box_b.max_m[2] - ABOVE_TOLERANCE_M


def install_world_predicates(rb: RuleBase, world: World) -> None:
    """Define the world predicates on ``rb``, bound to ``world``."""

    def objects(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Solutions:
        for name in _names(walk(args[0], s), world.object_names):
            yield unify(args[0], Symbol(name), s)

    Handler = Callable[[RuleBase, tuple[Any, ...], Substitution], Solutions]

    def object_attribute(attribute: Callable[[str], Any]) -> Handler:
        def handler(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Solutions:
            for name in _names(walk(args[0], s), world.object_names):
                s2 = unify(args[0], Symbol(name), s)
                if s2 is not None:
                    yield unify(args[1], attribute(name), s2)

        return handler

    def surfaces(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Solutions:
        for name in _names(walk(args[0], s), world.surfaces):
            yield unify(args[0], Symbol(name), s)

    def supported_by(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Solutions:
        for name in _names(walk(args[0], s), world.object_names):
            surface = supporting_surface_name(world, name)
            if surface is not None:
                s2 = unify(args[0], Symbol(name), s)
                if s2 is not None:
                    yield unify(args[1], Symbol(surface), s2)

    def pairs(test: Callable[[str, str], bool]) -> Handler:
        def handler(rb: RuleBase, args: tuple[Any, ...], s: Substitution) -> Solutions:
            names = world.object_names
            for a in _names(walk(args[0], s), names):
                for b in _names(walk(args[1], s), names):
                    if a != b and test(a, b):
                        s2 = unify(args[0], Symbol(a), s)
                        if s2 is not None:
                            yield unify(args[1], Symbol(b), s2)

        return handler

    def in_contact(a: str, b: str) -> bool:
        return b in world.contacts(a).names("object")

    rb.define("object", objects, arity=1)
    rb.define("object-type", object_attribute(lambda n: Symbol(world.object_type(n))), arity=2)
    rb.define("object-pose", object_attribute(lambda n: _pose_term(world.object_pose(n))), arity=2)
    rb.define("surface", surfaces, arity=1)
    rb.define("supported-by", supported_by, arity=2)
    rb.define("supporting-surface", supported_by, arity=2)
    rb.define("contact", pairs(in_contact), arity=2)
    rb.define("above", pairs(lambda a, b: is_above(world, a, b)), arity=2)
    rb.remove_module("world-objects")
    rb.add(OBJECT_GROUNDING_RULES, module="world-objects")
