"""``(between A B)``: in the corridor between the centres of A and B, clear of both.

The **corridor** is measured from A's centre along the unit axis ``u`` towards B's centre
(``|AB|`` apart; centres of the bounding boxes, m). A point ``p`` has an along coordinate
``t = (p - A) . u`` and a lateral offset ``n = |(p - A) x u|``; it is in the corridor when

* ``clearance_A <= t <= |AB| - clearance_B``, with ``clearance_X = s_X/2 + p_X + s_F/2``:
  the placed object F (size ``s_F``) stays clear of X (size ``s_X``) by X's padding ``p_X``
  (sizes and paddings of :mod:`.sizes` and the knowledge base). F's own padding is not
  added: "clear of both by their paddings" names the references' paddings, and a cup's
  0.1 m padding would need plates 0.55 m apart before a cup fits between them;
* ``n <= w`` with the half-width ``w = min(s_A, s_B) / 2``: the strip the smaller reference
  sweeps towards the other. It does not depend on F (a fork's 0.027 m size would make the
  corridor a line, a tray's a field wider than the plates it lies between).

**Score**: the product of two soft steps (:func:`~.contract.soft_at_most`), one on the distance
``|t - t_mid|`` from the corridor's middle (limit: its half-length ``h``) and one on ``n``
(limit ``w``). It is 0.5 at the middle of each side of the corridor, more inside, less outside;
at the corners the two steps multiply, so the holding region is the corridor with its corners
rounded off (on the diagonal at 0.90 of both half-sizes). It holds at the knowledge base's
``relation_holds_threshold`` (0.5).

**Costmap**: one :class:`~spatial_designators.costmaps.FunctionCost`, 0 where the score is below
the threshold (so generation and the ``relations-hold`` validator agree) and inside a gentle
linear preference for the middle: ``(1 - 0.1 a) (1 - 0.1 b)`` with ``a = |t - t_mid| / h`` and
``b = n / w`` in [0, 1]. The priority sampler (the relation's hint) takes the middle first, and
every holding cell stays above 0.81 of the peak, so the thesis's relation-threshold validator
(0.8 for tableware) accepts the whole corridor. The placed object stands on A's support.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..costmaps import FunctionCost
from ..errors import InvalidInputError, NoCandidatesError
from ..typing import Bounds
from .contract import SOFT_POWER, Relation, Subject, refuse_itself
from .footprint import placed_footprint

if TYPE_CHECKING:
    from ..costmaps import CostFunction
    from ..designators import Designator
    from .context import PlacedInfo, RelationContext

#: Evaluation order of the corridor function (like the directional fields').
BETWEEN_SCORE = 7.0
#: How much the preference falls from the middle to each side of the corridor (fraction).
MIDDLE_FALLOFF = 0.1


def soft_at_most_array(value_m: np.ndarray, limit_m: float) -> np.ndarray:
    """:func:`~.contract.soft_at_most` elementwise: ``1 / (1 + (value / limit) ** 8)``.

    ``limit_m`` must be > 0; values (any shape) in the same unit.
    """
    ratio = np.minimum(np.maximum(value_m, 0.0) / limit_m, 1e3)
    return 1.0 / (1.0 + ratio**SOFT_POWER)


@dataclass(frozen=True)
class Corridor:
    """The corridor of ``(between A B)`` for one placed object (see the module docstring).

    Attributes:
        start_xy_in_world: A's centre, m.
        axis_xy: The unit vector from A's centre towards B's.
        length_m: ``|AB|``, m.
        clearance_a_m: ``s_A/2 + p_A + s_F/2``, m.
        clearance_b_m: ``s_B/2 + p_B + s_F/2``, m.
        half_width_m: ``min(s_A, s_B) / 2``, m.
    """

    start_xy_in_world: tuple[float, float]
    axis_xy: tuple[float, float]
    length_m: float
    clearance_a_m: float
    clearance_b_m: float
    half_width_m: float

    @property
    def along_min_m(self) -> float:
        """The smallest along coordinate in the corridor, m."""
        return self.clearance_a_m

    @property
    def along_max_m(self) -> float:
        """The largest along coordinate in the corridor, m."""
        return self.length_m - self.clearance_b_m

    @property
    def middle_m(self) -> float:
        """The along coordinate of the corridor's middle, m."""
        return 0.5 * (self.along_min_m + self.along_max_m)

    @property
    def half_length_m(self) -> float:
        """Half the corridor's length along the axis, m (<= 0: no room)."""
        return 0.5 * (self.along_max_m - self.along_min_m)

    @property
    def empty(self) -> bool:
        """Whether no point is in the corridor (clearances exceed ``|AB|``, or no width)."""
        return self.half_length_m <= 0.0 or self.half_width_m <= 0.0 or self.length_m <= 0.0

    def coordinates(self, x_m: np.ndarray, y_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(t, n)`` of world points: along coordinate from A and lateral offset, m."""
        ax, ay = self.start_xy_in_world
        ux, uy = self.axis_xy
        dx, dy = x_m - ax, y_m - ay
        return dx * ux + dy * uy, np.abs(dy * ux - dx * uy)

    def score_at(self, t_m: np.ndarray, n_m: np.ndarray) -> np.ndarray:
        """The graded membership at along / lateral coordinates (0 for an empty corridor)."""
        if self.empty:
            return np.zeros(np.broadcast_shapes(np.shape(t_m), np.shape(n_m)))
        along = soft_at_most_array(np.abs(t_m - self.middle_m), self.half_length_m)
        return along * soft_at_most_array(n_m, self.half_width_m)

    def preference_at(self, t_m: np.ndarray, n_m: np.ndarray) -> np.ndarray:
        """The linear preference for the middle, in [0.81, 1] over the corridor."""
        a = np.minimum(np.abs(t_m - self.middle_m) / self.half_length_m, 1.0)
        b = np.minimum(n_m / self.half_width_m, 1.0)
        return (1.0 - MIDDLE_FALLOFF * a) * (1.0 - MIDDLE_FALLOFF * b)

    def bounds(self) -> Bounds:
        """The world rectangle ``(xmin, ymin, xmax, ymax)`` (m) around the corridor."""
        ax, ay = self.start_xy_in_world
        ux, uy = self.axis_xy
        w = self.half_width_m
        xs, ys = [], []
        for t in (self.along_min_m, self.along_max_m):
            for n in (-w, w):
                xs.append(ax + t * ux - n * uy)
                ys.append(ay + t * uy + n * ux)
        return (min(xs), min(ys), max(xs), max(ys))


def corridor(ctx: RelationContext, refs: tuple[Any, ...], placed: PlacedInfo) -> Corridor:
    """The corridor between ``refs = (A, B)`` for ``placed`` (possibly empty).

    Raises:
        UnknownObjectError: A or B is not in the world (the message lists its objects).
    """
    a, b = ctx.reference(refs[0]), ctx.reference(refs[1])
    (ax, ay), (bx, by) = a.center_xy_in_world, b.center_xy_in_world
    length = math.hypot(bx - ax, by - ay)
    axis = ((bx - ax) / length, (by - ay) / length) if length > 0.0 else (1.0, 0.0)
    # how far the placed object reaches from its centre at any yaw (half a fork's length: a
    # fork takes its edge's yaw, often along the corridor); half the size of a round object
    half_placed = max(0.5 * placed.size_m, placed_footprint(ctx, placed).reach_m)
    return Corridor(
        start_xy_in_world=(ax, ay),
        axis_xy=axis,
        length_m=length,
        clearance_a_m=0.5 * a.size_m + a.padding_m + half_placed,
        clearance_b_m=0.5 * b.size_m + b.padding_m + half_placed,
        half_width_m=0.5 * min(a.size_m, b.size_m),
    )


def _no_room(refs: tuple[Any, ...], placed: PlacedInfo, c: Corridor) -> NoCandidatesError:
    what = placed.name or placed.type or "the placed object"
    a, b = refs
    if c.half_width_m <= 0.0:
        detail = f"the corridor has no width (half-width {c.half_width_m:.3f} m)"
    else:
        total = c.clearance_a_m + c.clearance_b_m
        detail = (
            f"the centres of '{a}' and '{b}' are {c.length_m:.3f} m apart, less than the"
            f" clearances {c.clearance_a_m:.3f} m ('{a}') + {c.clearance_b_m:.3f} m ('{b}')"
            f" = {total:.3f} m"
        )
    return NoCandidatesError(f"(between {a} {b}) has no room for {what}: {detail}")


class Between(Relation):
    """``(between A B)``: the corridor between two references (see the module docstring)."""

    key = "between"
    arity = 2
    sampler = "priority"

    def references(self, value: Any) -> tuple[Any, ...]:
        """``(A, B)``, two different object names.

        Raises:
            InvalidInputError: not two names, or A and B are the same object.
        """
        refs = super().references(value)
        if refs[0] == refs[1]:
            raise InvalidInputError(f"(between {refs[0]} {refs[1]}) needs two different references")
        return refs

    def functions(
        self, ctx: RelationContext, refs: tuple[Any, ...], designator: Designator, costmap: Any
    ) -> Sequence[CostFunction]:
        """The corridor, 0 where the score is below the threshold, preferring its middle.

        Raises:
            InvalidInputError: the placed object is A or B.
            UnknownObjectError: A or B is not in the world.
            OutsideCostmapError: A or B lies off the costmap's grid.
            NoCandidatesError: the clearances leave no room between A and B.
        """
        refuse_itself(self.key, refs, designator)
        for ref in refs:
            ctx.reference_on(ref, costmap)
        placed = ctx.placed(designator)
        c = corridor(ctx, refs, placed)
        if c.empty:
            raise _no_room(refs, placed, c)
        threshold = self.threshold(ctx) - 1e-12

        def values(x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
            t, n = c.coordinates(x_m, y_m)
            return np.where(c.score_at(t, n) >= threshold, c.preference_at(t, n), 0.0)

        return (FunctionCost(f"between-{refs[0]}-{refs[1]}", BETWEEN_SCORE, values, c.bounds()),)

    def score(self, ctx: RelationContext, refs: tuple[Any, ...], subject: Subject) -> float:
        """The product of the soft steps along and across the corridor at the subject's centre."""
        c = corridor(ctx, refs, subject.placed)
        x, y = subject.centre_xy_in_world
        t, n = c.coordinates(np.array([x]), np.array([y]))
        return float(c.score_at(t, n)[0])
