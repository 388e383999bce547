"""Environments and their support surfaces: fixed furniture loaded from URDF semantic maps.

An environment is one fixed body at the world origin (furniture, walls, floor) with a
:class:`~.semantic_map.SemanticMap` that names its links and its support surfaces (table tops,
counters: the links whose names end in ``_surface`` by default). Surface names are unique over
all environments of a world. World frame, metres.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from types import MappingProxyType

from ..errors import UnknownNameError
from .bodies import link_names, load_urdf_file
from .client import WorldClient
from .collisions import BodyEntry
from .errors import DuplicateNameError
from .interrupts import atomic, synchronized
from .object_types import default_kitchen_path
from .semantic_map import SemanticMap, Surface
from .snapshot import EnvironmentRecord
from .urdf import PackageMap


class Environments:
    """The environments of one world and their surfaces (see :class:`World` for the API)."""

    def __init__(self, client: WorldClient) -> None:
        """Work on ``client``'s bookkeeping, under its lock."""
        self._client = client
        self._lock = client.lock

    @atomic
    def add(
        self,
        urdf: str | os.PathLike[str] | SemanticMap = "kitchen",
        packages: PackageMap | None = None,
        *,
        name: str | None = None,
        surface_links: Iterable[str] | None = None,
    ) -> SemanticMap:
        """Load an environment at the world origin; see :meth:`World.add_environment`."""
        client = self._client
        cid = client.id
        if isinstance(urdf, SemanticMap):
            semantic_map = urdf
        else:
            path = default_kitchen_path() if urdf == "kitchen" else Path(urdf)
            default_name = "kitchen" if urdf == "kitchen" else Path(urdf).stem
            semantic_map = SemanticMap.from_urdf(
                path, packages, name=name or default_name, surface_links=surface_links
            )
        env_name = name or semantic_map.name
        if env_name in client.book.environments:
            raise DuplicateNameError("environment", env_name)
        for surface in semantic_map.surfaces:
            if surface in self.surfaces():
                raise DuplicateNameError("surface", surface)
        body = load_urdf_file(
            cid,
            client.urdf_file(semantic_map.model),
            fixed_base=True,
            visual_shapes=client.visual_shapes,
            what=f"environment '{env_name}'",
        )
        book = client.book
        book.environments[env_name] = EnvironmentRecord(env_name, semantic_map, body)
        book.bodies[body] = BodyEntry("environment", env_name, link_names(cid, body))
        return semantic_map

    @synchronized
    def get(self, name: str) -> SemanticMap:
        """The semantic map of environment ``name``; :class:`UnknownNameError` lists them."""
        self._client.check_open()
        record = self._client.book.environments.get(name)
        if record is None:
            raise UnknownNameError("environment", name, self._client.book.environments)
        return record.semantic_map

    @synchronized
    def names(self) -> tuple[str, ...]:
        """Names of the loaded environments, in the order they were added."""
        self._client.check_open()
        return tuple(self._client.book.environments)

    @synchronized
    def surfaces(self) -> Mapping[str, Surface]:
        """All support surfaces of all environments, by link name (read-only)."""
        self._client.check_open()
        out: dict[str, Surface] = {}
        for record in self._client.book.environments.values():
            out.update(record.semantic_map.surfaces)
        return MappingProxyType(out)

    @synchronized
    def surface(self, name: str) -> Surface:
        """The surface called ``name``; :class:`UnknownNameError` lists the known ones."""
        surfaces = self.surfaces()
        if name not in surfaces:
            raise UnknownNameError("surface", name, surfaces)
        return surfaces[name]

    @synchronized
    def surface_below(self, x: float, y: float) -> Surface | None:
        """The highest surface whose rectangle contains world (x, y), m, or None."""
        best: Surface | None = None
        for record in self._client.book.environments.values():
            s = record.semantic_map.surface_below(x, y)
            if s is not None and (best is None or s.top_z_m > best.top_z_m):
                best = s
        return best
