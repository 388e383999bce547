"""Environments and their support surfaces: fixed furniture loaded from URDF semantic maps.

An environment is one fixed body at the world origin (furniture, walls, floor) with a
:class:`~.semantic_map.SemanticMap` that names its links and its support surfaces (table tops,
counters: the links whose names end in ``_surface`` by default). Surface names are unique over
all environments of a world. World frame, metres.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import pybullet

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

#: Rays that first hit a household object or the robot are cast again from just below its
#: bounding box, at most this many times (objects stacked over the spot).
RAY_RECASTS = 4


GROUND_BAND_M = 0.05
"""Rays for an object's resting height start and end this far above and below the top, m."""
GROUND_SNAP_M = 0.0015
"""Ground this close to a surface's top is the top itself, m: pybullet's rays meet a mesh's
collision shape up to its 1 mm margin above the mesh."""


@dataclass(frozen=True)
class GroundHit:
    """What a vertical ray meets first among the environments' links.

    Attributes:
        x_m, y_m: The ray's (x, y) in the world, m.
        z_m: The height of the hit, m, or None when the ray met no environment link.
        environment: The environment's name, or None.
        link: The link's name, or None.
    """

    x_m: float
    y_m: float
    z_m: float | None
    environment: str | None
    link: str | None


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
    def ground_hits(
        self, points_xy_in_world: np.ndarray, from_z_m: float, to_z_m: float
    ) -> list[GroundHit]:
        """Cast vertical rays down from ``from_z_m`` to ``to_z_m`` at each (x, y), m.

        pybullet ray tests against the real collision shapes (a static mesh's triangles, not
        its hull); household objects and the robot are looked through (a ray that hits one is
        cast again from just below that link's bounding box, :data:`RAY_RECASTS` times).
        """
        self._client.check_open()
        cid = self._client.fresh_broadphase()
        book = self._client.book
        pts = np.asarray(points_xy_in_world, dtype=float).reshape(-1, 2)
        start = np.full(len(pts), float(from_z_m))
        found: list[GroundHit | None] = [None] * len(pts)
        todo = list(range(len(pts)))
        for _ in range(RAY_RECASTS + 1):
            if not todo:
                break
            froms = [(pts[i, 0], pts[i, 1], start[i]) for i in todo]
            tos = [(pts[i, 0], pts[i, 1], float(to_z_m)) for i in todo]
            again = []
            for i, hit in zip(
                todo, pybullet.rayTestBatch(froms, tos, physicsClientId=cid), strict=True
            ):
                body, link_index, z = hit[0], hit[1], float(hit[3][2])
                entry = book.bodies.get(body) if body >= 0 else None
                if body < 0:
                    found[i] = GroundHit(pts[i, 0], pts[i, 1], None, None, None)
                elif entry is not None and entry.category == "environment":
                    name = entry.link_names[link_index + 1]
                    found[i] = GroundHit(pts[i, 0], pts[i, 1], z, entry.name, name)
                else:  # through the object: on from just below its bounding box
                    low = pybullet.getAABB(body, link_index, physicsClientId=cid)[0][2]
                    start[i] = min(z, float(low)) - 1e-4
                    again.append(i)
            todo = again
        return [
            h if h is not None else GroundHit(pts[i, 0], pts[i, 1], None, None, None)
            for i, h in enumerate(found)
        ]

    @synchronized
    def surface_under(self, footprint_xy: Any, below_z_m: float = math.inf) -> Surface | None:
        """The highest surface under a footprint (see :meth:`SemanticMap.surface_under`)."""
        best: Surface | None = None
        for record in self._client.book.environments.values():
            s = record.semantic_map.surface_under(footprint_xy, below_z_m)
            if s is not None and (best is None or s.top_z_m > best.top_z_m):
                best = s
        return best

    def ground_top(self, surface: Surface, points_xy_in_world: np.ndarray) -> float:
        """The height an object with these footprint points rests at on ``surface``, m.

        The highest environment geometry the rays at the points meet within
        :data:`GROUND_BAND_M` of the surface top (a union of tops at several heights, a mesh
        top, a cabinet mesh over its surface box), or the surface top when they meet nothing
        there; within :data:`GROUND_SNAP_M` of the top, the top itself.
        """
        top = surface.top_z_m
        hits = self.ground_hits(points_xy_in_world, top + GROUND_BAND_M, top - GROUND_BAND_M)
        heights = [h.z_m for h in hits if h.z_m is not None]
        highest = max(heights) if heights else top
        return top if abs(highest - top) <= GROUND_SNAP_M else highest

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
    def surface_below(self, x: float, y: float, below_z_m: float = math.inf) -> Surface | None:
        """The highest surface holding world (x, y) with its top at most ``below_z_m``, m."""
        best: Surface | None = None
        for record in self._client.book.environments.values():
            s = record.semantic_map.surface_below(x, y, below_z_m)
            if s is not None and (best is None or s.top_z_m > best.top_z_m):
                best = s
        return best
