"""Reasoner plug-ins: what a plug-in gets (:class:`PluginContext`) and the default ones.

A plug-in adds keys, rules, generators or validators to a
:class:`~spatial_designators.SpatialReasoner`'s resolver. It sees only what its
:class:`PluginContext` carries, never the reasoner itself, so plug-ins and the reasoner do not
import each other:

>>> from spatial_designators.designators import Verdict
>>> class NotNearTheOrigin:
...     name = "not-near-the-origin"
...     def install(self, ctx):
...         def validate(designator, pose):
...             return Verdict.REJECT if abs(pose.x) + abs(pose.y) < 0.5 else Verdict.UNKNOWN
...         ctx.resolver.register_validator(self.name, validate, priority=3)

``SpatialReasoner(world, plugins=[*default_plugins(), NotNearTheOrigin()])`` installs it after
the defaults (``plugins=[...]`` alone replaces them).

The default plug-ins are named by :data:`DEFAULT_PLUGINS` entries (``"module:attribute"`` of a
factory that takes no arguments, like a package entry point): the robot reasoning of
:mod:`spatial_designators.robot.designators`. :func:`default_plugins` imports them when a
reasoner is made without ``plugins=``; importing this module imports nothing heavy.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from .errors import InvalidInputError

if TYPE_CHECKING:
    import numpy as np

    from .designators import Designator, Resolver
    from .knowledge import Knowledge
    from .pose import Pose
    from .relations.context import RelationContext
    from .world import World


class Annotate(Protocol):
    """``annotate(designator, pose, **info)``: facts a validator found about a candidate.

    The reasoner copies them into the :class:`~spatial_designators.reasoner.Placement` of that
    solution, so the keys must be Placement fields (``base``, ``arm``, ``joint_positions``).
    """

    def __call__(self, designator: Designator, pose: Pose, **info: Any) -> None:
        """Record ``info`` for ``pose`` as a candidate of ``designator``'s chain."""
        ...


@dataclass(frozen=True)
class PluginContext:
    """What a plug-in may use: exactly the reasoner's parts it needs.

    Attributes:
        resolver: The reasoner's resolver: register keys, rules (``resolver.rule_base``),
            generators and validators on it.
        knowledge: The knowledge base (settings such as distances and paddings).
        relations: Object and surface queries (the relation rules' context).
        world: The projection world (never changed by resolving).
        annotate: Attach facts to a candidate (see :class:`Annotate`).
        rng: Returns the random generator of the resolution running now (``resolve(seed=...)``
            swaps it in for one call, so fetch it at each use rather than keeping it).
    """

    resolver: Resolver
    knowledge: Knowledge
    relations: RelationContext
    world: World
    annotate: Annotate
    rng: Callable[[], np.random.Generator]


@runtime_checkable
class ReasonerPlugin(Protocol):
    """A plug-in: a name (unique per reasoner) and ``install(ctx)``, called once."""

    name: str

    def install(self, ctx: PluginContext) -> None:
        """Register what the plug-in adds on ``ctx.resolver``."""
        ...


@dataclass(frozen=True)
class PluginEntry:
    """A plug-in named by where its factory lives, imported only when it is used.

    Attributes:
        name: The plug-in's name.
        target: ``"package.module:attribute"``, a callable with no arguments returning the
            plug-in.
    """

    name: str
    target: str

    def load(self) -> ReasonerPlugin:
        """Import the factory and make the plug-in.

        Raises:
            InvalidInputError: the target is not ``module:attribute`` or is no plug-in factory.
        """
        module, _, attribute = self.target.partition(":")
        if not module or not attribute:
            raise InvalidInputError(
                f"plug-in entry '{self.name}': target must be 'module:attribute', "
                f"got {self.target!r}"
            )
        factory = getattr(importlib.import_module(module), attribute)
        plugin = factory()
        if not isinstance(plugin, ReasonerPlugin):
            raise InvalidInputError(
                f"plug-in entry '{self.name}': {self.target} made {type(plugin).__name__}, "
                "which has no name and install(ctx)"
            )
        return plugin


DEFAULT_PLUGINS: tuple[PluginEntry, ...] = (
    PluginEntry("robot", "spatial_designators.robot.designators:RobotReasoning"),
)
"""The plug-ins a reasoner installs when it is given no ``plugins=``."""


def default_plugins() -> list[ReasonerPlugin]:
    """New instances of the :data:`DEFAULT_PLUGINS` (each reasoner needs its own)."""
    return [entry.load() for entry in DEFAULT_PLUGINS]


def check_plugins(plugins: object) -> list[ReasonerPlugin]:
    """Return ``plugins`` as a list after checking each is a plug-in and names are unique.

    Raises:
        InvalidInputError: not an iterable of plug-ins, or two share a name.
    """
    if isinstance(plugins, str | bytes) or not isinstance(plugins, Iterable):
        raise InvalidInputError(f"plugins must be a list of plug-ins, got {plugins!r}")
    items: list[ReasonerPlugin] = []
    names: set[str] = set()
    for p in plugins:
        if not isinstance(p, ReasonerPlugin) or not isinstance(getattr(p, "name", None), str):
            raise InvalidInputError(
                f"a plug-in needs a name (str) and install(ctx), got {type(p).__name__}"
            )
        if p.name in names:
            raise InvalidInputError(f"two plug-ins are named '{p.name}'")
        names.add(p.name)
        items.append(p)
    return items
