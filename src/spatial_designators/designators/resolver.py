"""The generate-then-validate resolution loop (cram-reference sections 9.5 and 10).

A :class:`Resolver` holds, per designator kind, *generators* (callables yielding candidate
solutions) and *validators* (callables judging one candidate), each with a name and a priority
(lower runs first). Referencing a designator checks its description (:mod:`.keys`) and opens a
:class:`~.stream.SolutionStream`: the generators' outputs concatenated lazily in priority
order, filtered by the validators in priority order. At most ``max_consecutive_rejections``
candidates in a row may be rejected; one more ends the stream, as does the end of every
generator, or ``max_seconds`` of work when set.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from ..errors import InvalidInputError, UnknownNameError
from ..logic import RuleBase
from ..typing import DesignatorKind, SamplerPolicy
from .description import DescriptionLike
from .designator import DESIGNATOR_CLASSES, Designator
from .keys import KeyTable
from .stream import Entry
from .stream import ResolutionStats as ResolutionStats
from .stream import SolutionStream as SolutionStream

Generator = Callable[[Designator], Iterable[Any]]
Validator = Callable[[Designator, Any], Any]

#: CRAM 2012's limit of consecutive rejections (the thesis value; later CRAM used 30).
DEFAULT_MAX_CONSECUTIVE_REJECTIONS = 200


def _seeded(seed: Any) -> np.random.Generator:
    """A generator from a seed numpy accepts (None, an integer >= 0, ...); never a bool."""
    message = f"the seed must be None, an integer >= 0 or a numpy Generator, got {seed!r}"
    if isinstance(seed, bool):
        raise InvalidInputError(message)
    try:
        return np.random.default_rng(seed)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(message) from e


class Resolver:
    """Generators and validators per designator kind, the rule base, and the known keys.

    Args:
        rule_base: The logic engine the rule-based generators query; a fresh one by default.
            The designator predicates (``desig-prop`` ...) and grounding rules are installed.
        max_consecutive_rejections: Rejections in a row tolerated before a stream ends
            (default 200, CRAM 2012).
        max_seconds: Optional bound on the work (s) spent finding one solution.
        rng: The random generator every sampler draws from, or a seed for one (default seed
            0: resolution is reproducible unless the caller asks otherwise).
        refuse_empty: Refuse designators without properties
            (:class:`~.keys.EmptyDescriptionError`, an ``InvalidInputError``) when they are
            referenced. Off by default, as generators of your own may need no description;
            a resolver of spatial descriptions (the :class:`SpatialReasoner`'s) turns it on.
        sampler: The sampler policy of costmap designators without a ``(sampler ...)``
            property: ``"auto"`` (default: the installed rule modules choose, see
            :attr:`CostmapSupport.sampler <.costmap_rules.CostmapSupport.sampler>`),
            ``"random"`` or ``"priority"``.

    Attributes:
        costmaps: The costmap machinery (:class:`CostmapSupport`): the sampler policy, the
            validator threshold and the per-designator costmap cache.
    """

    def __init__(
        self,
        rule_base: RuleBase | None = None,
        *,
        max_consecutive_rejections: int = DEFAULT_MAX_CONSECUTIVE_REJECTIONS,
        max_seconds: float | None = None,
        rng: np.random.Generator | int | None = 0,
        refuse_empty: bool = False,
        sampler: SamplerPolicy = "auto",
    ) -> None:
        from .costmap_rules import install_costmap_rules
        from .rules import install_designator_rules

        self.max_consecutive_rejections = max_consecutive_rejections
        self.max_seconds = max_seconds
        self.rule_base = rule_base if rule_base is not None else RuleBase()
        self._generators: dict[str, Entry] = {}
        self._validators: dict[str, Entry] = {}
        self._keys = KeyTable(DESIGNATOR_CLASSES)
        self.refuse_empty = refuse_empty
        self.rng = rng if isinstance(rng, np.random.Generator) else _seeded(rng)
        install_designator_rules(self)
        self.costmaps = install_costmap_rules(self, sampler=sampler)

    # --- settings ----------------------------------------------------------------------------

    @property
    def max_consecutive_rejections(self) -> int:
        """Rejections in a row tolerated before a stream ends."""
        return self._max_rejections

    @max_consecutive_rejections.setter
    def max_consecutive_rejections(self, value: int) -> None:
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise InvalidInputError(
                f"max_consecutive_rejections must be an integer >= 0, got {value!r}"
            )
        self._max_rejections = value

    @property
    def refuse_empty(self) -> bool:
        """Whether designators without properties are refused when referenced."""
        return self._refuse_empty

    @refuse_empty.setter
    def refuse_empty(self, value: bool) -> None:
        if not isinstance(value, bool):
            raise InvalidInputError(f"refuse_empty must be True or False, got {value!r}")
        self._refuse_empty = value

    @property
    def max_seconds(self) -> float | None:
        """Optional time bound (s) on finding one solution."""
        return self._max_seconds

    @max_seconds.setter
    def max_seconds(self, value: float | None) -> None:
        if value is not None and not (isinstance(value, (int, float)) and value > 0):
            raise InvalidInputError(f"max_seconds must be None or > 0, got {value!r}")
        self._max_seconds = None if value is None else float(value)

    # --- registries --------------------------------------------------------------------------

    def _register(
        self,
        table: dict[str, Entry],
        name: str,
        function: Callable[..., Any],
        priority: float,
        kinds: Iterable[DesignatorKind],
    ) -> None:
        if not callable(function):
            raise InvalidInputError(f"'{name}' must be callable, got {function!r}")
        kinds = frozenset(kinds)
        unknown = kinds - DESIGNATOR_CLASSES.keys()
        if unknown:
            raise UnknownNameError("designator kind", sorted(unknown)[0], DESIGNATOR_CLASSES)
        table[name] = Entry(name, function, float(priority), kinds)

    def register_generator(
        self,
        name: str,
        generator: Generator,
        priority: float = 10,
        kinds: Iterable[DesignatorKind] = ("location",),
    ) -> None:
        """Register (or replace) generator ``name``: ``generator(designator) -> iterable``."""
        self._register(self._generators, name, generator, priority, kinds)

    def register_validator(
        self,
        name: str,
        validator: Validator,
        priority: float = 10,
        kinds: Iterable[DesignatorKind] = ("location",),
    ) -> None:
        """Register (or replace) validator ``name``: ``validator(designator, candidate)``.

        It returns a :class:`Verdict`; ``True`` counts as accept, anything else as reject.
        """
        self._register(self._validators, name, validator, priority, kinds)

    def _entry(self, name: str) -> Entry:
        entry = self._generators.get(name) or self._validators.get(name)
        if entry is None:
            raise UnknownNameError(
                "generator or validator", name, [*self._generators, *self._validators]
            )
        return entry

    def remove(self, name: str) -> None:
        """Delete generator or validator ``name``."""
        self._entry(name)
        self._generators.pop(name, None)
        self._validators.pop(name, None)

    def enable(self, name: str) -> None:
        """Enable generator or validator ``name``."""
        self._entry(name).enabled = True

    def disable(self, name: str) -> None:
        """Disable generator or validator ``name`` (kept registered)."""
        self._entry(name).enabled = False

    def generators(self, kind: DesignatorKind = "location") -> list[str]:
        """Names of the enabled generators for ``kind``, in running order."""
        return [e.name for e in self._active(self._generators, kind)]

    def validators(self, kind: DesignatorKind = "location") -> list[str]:
        """Names of the enabled validators for ``kind``, in running order."""
        return [e.name for e in self._active(self._validators, kind)]

    @staticmethod
    def _active(table: dict[str, Entry], kind: str) -> list[Entry]:
        entries = [e for e in table.values() if e.enabled and kind in e.kinds]
        return sorted(entries, key=lambda e: e.priority)  # stable: registration order on ties

    # --- keys --------------------------------------------------------------------------------

    def register_keys(
        self, kind: DesignatorKind, keys: Iterable[str], *, single_valued: bool = False
    ) -> None:
        """Declare property keys that designators of ``kind`` may use.

        ``single_valued``: each key takes one value (repeats of one value allowed); a
        designator giving one of them different values is refused (see :mod:`.keys`, whose
        :data:`~.keys.SINGLE_VALUED_KEYS` lists the library's own).
        """
        self._keys.declare(kind, keys, single_valued=single_valued)

    def register_exclusive_keys(
        self, kind: DesignatorKind, first: Iterable[str], second: Iterable[str], reason: str
    ) -> None:
        """Refuse designators of ``kind`` using a key of ``first`` together with one of ``second``.

        Raises :class:`~.keys.ConflictingKeysError` (an ``InvalidInputError``) naming both keys
        and ``reason`` when such a designator is resolved: for combinations no rule honours
        together, which would otherwise drop one of them without a word.
        """
        self._keys.declare_exclusive(kind, first, second, reason)

    def known_keys(self, kind: DesignatorKind = "location") -> frozenset[str]:
        """The property keys designators of ``kind`` may use."""
        return self._keys.known(kind)

    def single_valued_keys(self, kind: DesignatorKind = "location") -> frozenset[str]:
        """The property keys of ``kind`` that take one value."""
        return self._keys.single_valued(kind)

    def check_keys(self, designator: Designator) -> None:
        """Check a designator's description before it is resolved.

        Raises:
            EmptyDescriptionError: it has no properties and :attr:`refuse_empty` is on.
            UnknownNameError: a key no rule module declared.
            ConflictingValuesError: a single-valued key has different values (in the
                designator or a designator nested in it); the message names the key.
        """
        self._keys.check(designator, refuse_empty=self._refuse_empty)

    # --- designators -------------------------------------------------------------------------

    def location(self, description: DescriptionLike = ()) -> Designator:
        """A new location designator resolved by this resolver."""
        return DESIGNATOR_CLASSES["location"](description, resolver=self)

    def object(self, description: DescriptionLike = ()) -> Designator:
        """A new object designator resolved by this resolver."""
        return DESIGNATOR_CLASSES["object"](description, resolver=self)

    def action(self, description: DescriptionLike = ()) -> Designator:
        """A new action designator resolved by this resolver."""
        return DESIGNATOR_CLASSES["action"](description, resolver=self)

    def stream(self, designator: Designator) -> SolutionStream:
        """Open the candidate stream of ``designator`` (generators snapshotted now)."""
        self.check_keys(designator)
        return SolutionStream(
            designator,
            self._active(self._generators, designator.kind),
            self._active(self._validators, designator.kind),
            self._max_rejections,
            self._max_seconds,
        )

    def resolve(self, description: DescriptionLike, kind: DesignatorKind = "location") -> Any:
        """Build a designator of ``kind`` and return its first solution."""
        cls = DESIGNATOR_CLASSES.get(kind)
        if cls is None:
            raise UnknownNameError("designator kind", kind, DESIGNATOR_CLASSES)
        return cls(description, resolver=self).reference()
