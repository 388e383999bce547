"""Describing a scene: which relations hold between two objects (the inverse of resolving).

:func:`describe` uses the same definitions as the rules, with object ``a`` as the placed object
and ``b`` as the reference:

* ``left-of`` / ``right-of`` / ``in-front-of`` / ``behind``: the directional field of ``b``
  (its support's closest edge, or the given viewpoint) is above the knowledge base's
  directional threshold at ``a``'s bounding-box centre. Exactly one of each opposite pair
  holds unless ``a`` lies on the axis;
* ``near``: the centres are at most the near annulus's outer radius apart (closer is near too:
  the resolver only samples the annulus because closer would collide);
* ``far-from``: the centres are at least the far-from annulus's inner radius apart;
* ``on``: ``a`` rests on the same surface as ``b``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..designators import LocationDesignator
from ..errors import InvalidInputError
from ..knowledge import Knowledge, knowledge_for_world
from .context import RelationContext
from .geometry import directional_field
from .rules_directional import DIRECTIONS, field_frame
from .sizes import far_radii, near_radii

if TYPE_CHECKING:
    from ..world import World


def describe(
    world: World,
    a: str,
    b: str,
    *,
    knowledge: Knowledge | None = None,
    viewpoint: object | None = None,
) -> frozenset[str]:
    """Return the relations that hold for object ``a`` relative to object ``b``.

    Args:
        world: The world both objects are in.
        a: The object described (the "placed" object).
        b: The reference object.
        knowledge: Sizes, paddings and thresholds (default knowledge base).
        viewpoint: Optional viewer (object name, ``"robot"`` or ``(x, y)``) for the
            directional relations, as in ``(viewpoint V)``.
    """
    if a == b:
        raise InvalidInputError(f"describe: '{a}' cannot be related to itself")
    base = knowledge if knowledge is not None else Knowledge.default()
    ctx = RelationContext(world, knowledge_for_world(base, world))
    props: list[tuple[str, object]] = [("for", a)]
    if viewpoint is not None:
        props.append(("viewpoint", viewpoint))
    designator = LocationDesignator(props)
    ref = ctx.reference(b)
    obj = ctx.reference(a)
    placed = ctx.placed(designator)
    ax, ay = obj.center_xy_in_world
    holds: set[str] = set()
    threshold = ctx.knowledge.settings.directional_field_threshold
    for relation in DIRECTIONS:
        ref_xy, yaw, axis, predicate = field_frame(ctx, relation, b, designator)
        value = directional_field(
            np.array([ax]), np.array([ay]), ref_xy, yaw, axis, predicate, threshold
        )
        if float(value[0]) > threshold:
            holds.add(relation)
    s = ctx.knowledge.settings
    distance = math.dist(obj.center_xy_in_world, ref.center_xy_in_world)
    near = near_radii(
        ref.size_m, ref.padding_m, placed.size_m, placed.padding_m, s.near_width_factor
    )
    far = far_radii(ref.size_m, ref.padding_m, placed.size_m, placed.padding_m, s.far_width_factor)
    if distance <= near.max_m + 1e-9:
        holds.add("near")
    if distance >= far.min_m - 1e-9:
        holds.add("far-from")
    if ref.support is not None and obj.support is not None and ref.support.name == obj.support.name:
        holds.add("on")
    return frozenset(holds)
