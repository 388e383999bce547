"""The search behind :func:`~spatial_designators.arrangements.arrange`.

State: the world with the objects placed so far (the *depth* is how many), a stack of
*levels* (one per placed object: its designator chain and the poses tried), and per object that
is *ready* (every arrangement object it refers to is placed) and not placed, a *witness*: a node
of its designator chain whose solution is valid in the current world.

Each step:

1. **Forward check.** Every ready object needs a witness valid now. One kept from an earlier
   step is judged again by its validators (:meth:`~.designators.stream.SolutionStream.judge`);
   if the world's new objects made it invalid, its chain is continued in the current world
   (placing objects only takes room away, so a chain opened earlier on this path misses no
   solution); an object without one gets a fresh designator. Objects that failed before are
   checked first. An object with no valid solution is a failure: go to 3.
2. **Choose and place.** Among the ready objects, the most constrained: the fewest non-zero
   cells in its merged costmap (one for a designator without a costmap), then the most
   relation properties, then input order. Its witness becomes a new level, and the object is
   added to the world at the witness pose (so collisions and relations of the others see it).
3. **Backtrack.** A failure whose designator produced no candidate at all (its costmap
   vanished) depends only on the poses of the objects it refers to: the search jumps back to
   the deepest of them (none placed: the arrangement is impossible). Any other failure goes
   back to the last level. That level's object is taken out of the world, witnesses made in
   deeper worlds are dropped, and its chain gives the next pose not tried yet (at most
   ``max_alternatives`` per level); a level without one is popped and the search backtracks
   past it.

It ends when every object is placed, when the root level has no alternative left, or when
``max_candidates`` candidates were judged (one chain step may overshoot by the resolver's
``max_consecutive_rejections``). The chains are CRAM's :meth:`~.designators.Designator.
next_solution`: a chain is only continued in the world it was opened in or in one with more
objects, so each solution it gives is valid where it is used.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .designators import LocationDesignator
from .errors import DesignatorResolutionError, NoCandidatesError

if TYPE_CHECKING:
    from .arrangements import Failure, Item
    from .pose import Pose
    from .reasoner import Placement, SpatialReasoner

#: Poses already tried in a row after which a level's chain counts as exhausted (random
#: sampling draws with replacement).
MAX_REPEATS = 200


@dataclass
class Witness:
    """A node of a ready object's chain whose solution is valid in the world of ``checked``.

    Attributes:
        node: The chain node (resolved).
        depth: The depth at which its chain was opened or last continued; dropped when the
            search backtracks above it.
        checked: The state in which its solution was last judged valid.
    """

    node: LocationDesignator
    depth: int
    checked: int


@dataclass
class Level:
    """A placed object: its chain node (the pose used), the poses tried, alternatives used."""

    item: Item
    node: LocationDesignator
    tried: set[Pose] = field(default_factory=set)
    alternatives: int = 0


class Search:
    """One arrangement search over a reasoner's world (which the caller restores afterwards).

    Attributes:
        candidates: Candidates judged so far.
        backtracks: Alternatives tried after failures.
        reason: Why the search failed, once it has.
    """

    def __init__(
        self,
        reasoner: SpatialReasoner,
        items: list[Item],
        *,
        max_candidates: int,
        max_alternatives: int,
        interrupted: Callable[[], bool],
    ) -> None:
        self._reasoner = reasoner
        self._world = reasoner.world
        self._items = items
        self._max_candidates = max_candidates
        self._max_alternatives = max_alternatives
        self._interrupted = interrupted
        self._levels: list[Level] = []
        self._witnesses: dict[str, Witness] = {}
        self._states = [0]  # the state of each depth; a new number for every new world
        self._next_state = 1
        self._failed: dict[str, str] = {}  # object -> its last failure's message
        self._current = items[0].name
        self.candidates = 0
        self.backtracks = 0
        self.reason: str | None = None
        self._bound_hit = False

    # --- the loop ----------------------------------------------------------------------------

    def run(self) -> bool:
        """Search; True when every object is placed (the world then holds them all)."""
        while self.reason is None:
            if len(self._levels) == len(self._items):
                return True
            ready = self._ready()
            failed = self._check(ready)
            if self.reason is not None:
                break
            if failed is None:
                self._place(min(ready, key=self._constrained))
            else:
                self._backtrack(*failed)
        return False

    def _ready(self) -> list[Item]:
        placed = {level.item.name for level in self._levels}
        ready = [i for i in self._items if i.name not in placed and i.references <= placed]
        return sorted(ready, key=lambda i: (-i.failures, i.index))

    def _spent(self) -> bool:
        if self._interrupted():
            self.reason = "interrupted"
        elif self.candidates >= self._max_candidates:
            self._bound_hit = True
            self.reason = f"the search reached its bound of {self._max_candidates} candidates"
        return self.reason is not None

    @property
    def _depth(self) -> int:
        return len(self._states) - 1

    # --- forward checking --------------------------------------------------------------------

    def _check(self, ready: list[Item]) -> tuple[Item, bool] | None:
        """Give every ready object a witness valid now.

        Returns the first object that has none, and whether its designator produced no
        candidate at all; None when all have one (or the search stopped).
        """
        state = self._states[-1]
        for item in ready:
            if self._spent():
                return None
            self._current = item.name
            witness = self._witnesses.get(item.name)
            if witness is None:
                node = self._reasoner.location(item.properties)
                try:
                    self._first(node)
                except DesignatorResolutionError as e:
                    self._fail(item, str(e))
                    return item, e.candidates == 0
                self._witnesses[item.name] = Witness(node, self._depth, state)
            elif witness.checked != state:
                if self._judge(witness.node):
                    witness.checked = state
                    continue
                nxt = self._next(witness.node)
                if nxt is None:
                    del self._witnesses[item.name]
                    stream = witness.node.stream
                    message = str(stream.error()) if stream is not None else "no solution"
                    self._fail(item, message)
                    return item, False
                witness.node, witness.depth, witness.checked = nxt, self._depth, state
        return None

    def _constrained(self, item: Item) -> tuple[int, int, int]:
        """The ordering key: non-zero costmap cells, minus relation properties, input order."""
        node = self._witnesses[item.name].node
        try:
            cm = self._reasoner.resolver.costmaps.costmap(node)
        except NoCandidatesError:
            cm = None
        cells = 1
        if cm is not None and cm.computed:
            cells = cm.derived(
                "arrangements/non-zero-cells", lambda c: int(np.count_nonzero(c.window_matrix))
            )
        return (cells, -item.relations, item.index)

    # --- chains ------------------------------------------------------------------------------

    def _first(self, node: LocationDesignator) -> None:
        try:
            node.reference()
        except DesignatorResolutionError as e:
            self.candidates += max(e.candidates, 1)
            raise
        stream = node.stream
        self.candidates += stream.stats.candidates if stream is not None else 1

    def _next(self, node: LocationDesignator) -> LocationDesignator | None:
        stream = node.stream
        before = stream.stats.candidates if stream is not None else 0
        nxt = node.next_solution()
        self.candidates += (stream.stats.candidates if stream is not None else 0) - before
        return nxt if isinstance(nxt, LocationDesignator) else None

    def _judge(self, node: LocationDesignator) -> bool:
        stream = node.stream
        self.candidates += 1
        return stream is not None and stream.judge(node.reference())

    def _fail(self, item: Item, message: str) -> None:
        item.failures += 1
        self._failed.pop(item.name, None)  # the latest failure goes last
        self._failed[item.name] = message

    # --- placing and backtracking ------------------------------------------------------------

    def _place(self, item: Item) -> None:
        node = self._witnesses.pop(item.name).node
        level = Level(item, node, {node.reference()})
        self._levels.append(level)
        self._put(level)

    def _put(self, level: Level) -> None:
        self._current = level.item.name
        self._world.add_object(level.item.name, level.item.type, level.node.reference())
        self._states.append(self._next_state)
        self._next_state += 1

    def _take(self, level: Level) -> None:
        self._world.remove_object(level.item.name)
        self._states.pop()
        depth = self._depth
        for name in [n for n, w in self._witnesses.items() if w.depth > depth]:
            del self._witnesses[name]

    def _backtrack(self, failed: Item, no_candidates: bool) -> None:
        target = len(self._levels) - 1
        if no_candidates:  # only the poses of its references matter
            refs = [i for i, lv in enumerate(self._levels) if lv.item.name in failed.references]
            if not refs:
                self.reason = f"'{failed.name}' cannot be placed wherever the others are"
                return
            target = refs[-1]
        while self._levels:
            while len(self._levels) - 1 > target:
                self._take(self._levels.pop())
            level = self._levels[-1]
            self._take(level)
            if self._alternative(level):
                self.backtracks += 1
                self._put(level)
                return
            if self.reason is not None:
                return
            self._levels.pop()
            target = len(self._levels) - 1
        self.reason = "no arrangement meets every designator: each object's alternatives were tried"

    def _alternative(self, level: Level) -> bool:
        """Move ``level`` to the next pose of its chain not tried yet, within the bounds."""
        repeats = 0
        while level.alternatives < self._max_alternatives and not self._spent():
            nxt = self._next(level.node)
            if nxt is None:
                return False
            level.node = nxt
            pose = nxt.reference()
            if pose not in level.tried:
                level.tried.add(pose)
                level.alternatives += 1
                return True
            repeats += 1
            if repeats > MAX_REPEATS:
                return False
        return False

    # --- results -----------------------------------------------------------------------------

    def placements(self) -> dict[str, Placement]:
        """Every placed object's placement (call when :meth:`run` succeeded)."""
        return {
            level.item.name: self._reasoner.placement(level.node.reference(), level.node)
            for level in self._levels
        }

    def diagnosis(self) -> tuple[Failure, ...]:
        """The failures, the most frequent first, after the bound's entry when it stopped."""
        from .arrangements import Failure

        by_name = {i.name: i for i in self._items}
        order = sorted(self._failed, key=lambda n: -by_name[n].failures)
        out = [Failure(n, self._failed[n]) for n in order]
        if self._bound_hit:
            note = (
                f"the search stopped at max_candidates={self._max_candidates} "
                f"({self.candidates} candidates judged) while placing '{self._current}'"
            )
            out.insert(0, Failure(self._current, note))
        elif not out:
            out.append(Failure(self._current, self.reason or "not placed"))
        return tuple(out)
