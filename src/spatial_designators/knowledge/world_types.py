"""Knowledge entries for object types the world knows but the knowledge base does not.

A scene's ``object_types`` (a YCB mug mesh, a tray URDF) register types in the world's
registry only; the relation rules look every type up in the knowledge base, so such a type
was "unknown" to every designator. :func:`knowledge_for_world` returns the knowledge with one
derived entry per such type, built from the type's geometry:

- ``nominal_extents_m``: the extents of the type's bounding box along its own x, y, z, m;
- ``shape``: ``"circle"`` when the footprint is round (extents within
  :data:`ROUND_ASPECT_RATIO` of each other and the footprint's convex hull covers at most
  :data:`ROUND_FILL_RATIO` of its bounding rectangle: a disc covers pi / 4 = 0.785, a square
  1), else the shape of the knowledge base's ``default`` entry (``rectangle``: size = the
  smaller extent);
- ``rotationally_symmetric``: a round footprint;
- ``padding_m``, ``relation_threshold``, ``handle_size_m``, ``orientation_matters``: the
  ``default`` entry's values (0.01 m, 0.2, 0, false in ``default.toml``), or 0.01 m, no
  threshold, 0, false without a ``default`` entry.

Entries the knowledge base already has are kept as they are (give a world type its own entry
with :meth:`Knowledge.with_type` to override the derived one). Type names that are not valid
knowledge entry names (a letter, then letters, digits, ``_`` and ``-``), and types whose model
cannot be read, get no entry: using them still raises the unknown-type error.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from ..errors import SpatialDesignatorError
from ..typing import TypeShape, WorldWithTypes
from .base import Knowledge
from .model import DEFAULT_ENTRY

ROUND_ASPECT_RATIO = 1.1
"""A round footprint's larger extent is at most this times its smaller one."""

ROUND_FILL_RATIO = 0.85
"""A round footprint's convex hull covers at most this fraction of its bounding rectangle."""

FALLBACK_PADDING_M = 0.01
"""Padding (m) of a derived entry when the knowledge base has no ``default`` type."""

_ENTRY_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")


def footprint_area_m2(points_xy: np.ndarray) -> float:
    """Area (m^2) of the convex hull of points ``(N, 2)`` (0 for fewer than 3 distinct points)."""
    pts = sorted({(float(x), float(y)) for x, y in np.asarray(points_xy, dtype=float)})
    if len(pts) < 3:
        return 0.0

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(points: Iterable[tuple[float, float]]) -> list[tuple[float, float]]:
        chain: list[tuple[float, float]] = []
        for p in points:
            while len(chain) >= 2 and cross(chain[-2], chain[-1], p) <= 0.0:
                chain.pop()
            chain.append(p)
        return chain

    hull = half(pts)[:-1] + half(reversed(pts))[:-1]
    area = 0.0
    for (x0, y0), (x1, y1) in zip(hull, hull[1:] + hull[:1], strict=True):
        area += x0 * y1 - x1 * y0
    return abs(area) / 2.0


def is_round_footprint(points_in_object: np.ndarray) -> bool:
    """Whether the footprint (x, y of points ``(N, 3)``, m) is round (see the module)."""
    xy = np.asarray(points_in_object, dtype=float)[:, :2]
    ex, ey = (float(v) for v in np.ptp(xy, axis=0))
    small, big = min(ex, ey), max(ex, ey)
    if not small > 0.0 or big > ROUND_ASPECT_RATIO * small:
        return False
    return bool(footprint_area_m2(xy) <= ROUND_FILL_RATIO * ex * ey)


def derived_type_entry(knowledge: Knowledge, shape: TypeShape) -> dict[str, Any]:
    """The ``types.<name>`` table (see the module) for a type of geometry ``shape``."""
    default = knowledge.types.get(DEFAULT_ENTRY)
    round_footprint = is_round_footprint(shape.points_in_object)
    entry: dict[str, Any] = {
        "shape": "circle" if round_footprint else (default.shape if default else "rectangle"),
        "padding_m": default.padding_m if default else FALLBACK_PADDING_M,
        "rotationally_symmetric": round_footprint,
        "orientation_matters": bool(default and default.orientation_matters),
        "nominal_extents_m": [float(v) for v in shape.size_m],
    }
    if default is not None and default.relation_threshold is not None:
        entry["relation_threshold"] = default.relation_threshold
    if entry["shape"] == "complex":
        handle = default.handle_size_m if default else 0.0
        entry["handle_size_m"] = min(handle, entry["nominal_extents_m"][0])
    return entry


def knowledge_for_world(knowledge: Knowledge, world: WorldWithTypes) -> Knowledge:
    """Return ``knowledge`` with a derived entry for each world type it does not know.

    Args:
        knowledge: The knowledge base; its own entries always win.
        world: A :class:`~spatial_designators.world.World` (anything with an
            ``object_types`` registry): the types registered there now. Types registered
            later are not included; call again.

    Returns:
        ``knowledge`` itself when nothing is missing, else a new :class:`Knowledge`.
    """
    registry = world.object_types
    missing: dict[str, Mapping[str, Any]] = {}
    for name in registry.names:
        if name in knowledge.types or name == DEFAULT_ENTRY or not _ENTRY_NAME.match(name):
            continue
        try:
            shape = registry.shape(name)
        except SpatialDesignatorError:
            continue  # an unreadable model: using the type reports the model's error
        if not all(math.isfinite(v) for v in shape.size_m):
            continue
        missing[name] = derived_type_entry(knowledge, shape)
    if not missing:
        return knowledge
    return knowledge.merged_with({"types": missing})
