"""Describing a scene: which relations hold between objects (the inverse of resolving).

:func:`describe` asks every relation of the registry (:mod:`.contract`: the same objects that
generate and validate poses) whether it holds for object ``a`` where it stands, relative to
the references: with one reference the relations of arity 1 (``left-of``, ``near``, ``on``,
...), with two the relations of arity 2 (``between``). The result is a frozenset that iterates
(and prints) in the registry's order, so it reads the same every time:
``Described(['left-of', 'near'])``.

The directional relations hold inside a cone of ``directional_cone_rad`` (60 deg) around their
axis, so a fork left of a plate and 5 mm farther from the viewer is ``left-of`` and not also
``behind``; a cup right of and behind a plate at 45 deg is both.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError
from ..knowledge import Knowledge, knowledge_for_world
from .context import RelationContext
from .contract import RelationRegistry, subject_of

if TYPE_CHECKING:
    from ..world import World


class Described(frozenset[str]):
    """The relations that hold, iterating in the registry's order (a frozenset otherwise)."""

    _order: tuple[str, ...]

    def __new__(cls, held: Iterable[str]) -> Described:
        """The relations ``held``, in that order (repeats dropped)."""
        items = list(dict.fromkeys(held))
        out = super().__new__(cls, items)
        out._order = tuple(items)
        return out

    def __iter__(self) -> Iterator[str]:
        return iter(self._order)

    def __repr__(self) -> str:
        return f"Described({list(self._order)!r})"


def describe(
    world: World,
    a: str,
    b: str | tuple[float, float],
    *more: str,
    knowledge: Knowledge | None = None,
    viewpoint: object | None = None,
    relations: RelationRegistry | None = None,
) -> Described:
    """Return the relations that hold for object ``a`` relative to ``b`` (and ``more``).

    Args:
        world: The world the objects are in.
        a: The object described (as if it were the placed object).
        b: The (first) reference object (``"robot"`` or a point ``(x, y)`` for ``facing``).
        *more: Further references, for relations of higher arity (``between``: one more).
        knowledge: Sizes, paddings and thresholds (default knowledge base).
        viewpoint: Optional viewer (object name, ``"robot"`` or ``(x, y)``) for the
            directional relations, as in ``(viewpoint V)``.
        relations: The relations to ask (default: the built-in ones; a reasoner's
            :meth:`~spatial_designators.reasoner.SpatialReasoner.describe` passes its own).

    Raises:
        InvalidInputError: ``a`` is one of the references.
        UnknownObjectError: an object does not exist (the message lists the world's objects).
    """
    refs = (b, *more)
    if a in refs:
        raise InvalidInputError(f"describe: '{a}' cannot be related to itself")
    base = knowledge if knowledge is not None else Knowledge.default()
    ctx = RelationContext(world, knowledge_for_world(base, world))
    if relations is None:
        from .builtin import default_relations

        relations = RelationRegistry(default_relations())
    ctx.relations = relations
    objects_only = True
    for name in refs:
        if name == "robot" and world.robot is None:
            raise InvalidInputError("describe: the world has no robot")
        if name == "robot" or isinstance(name, tuple):  # (facing robot), (facing (x y))
            objects_only = False
            continue
        ctx.reference(name)  # exists, or the error lists the objects
    ctx.reference(a)
    subject = subject_of(ctx, a, viewpoint)
    held: list[str] = []
    args: Any = refs[0] if len(refs) == 1 else refs
    asked, refused = 0, None
    for relation in relations:
        if relation.arity != len(refs) or relation.key in held:
            continue
        if not relation.applies(ctx, args):
            continue
        try:
            parsed = relation.references(args)
            holds = relation.holds(ctx, parsed, subject)
        except InvalidInputError as e:
            if objects_only:
                raise
            refused = refused or e  # a relation of objects only, asked about a robot / point
            continue
        asked += 1
        if holds:
            held.append(relation.key)
    if asked == 0:
        if refused is not None:  # (facing robot) without a robot, say
            raise refused
        raise InvalidInputError(f"describe: no relation takes {len(refs)} reference(s)")
    return Described(held)
