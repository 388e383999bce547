"""A precomputed reachability map of one arm: the wrist positions it reaches, as voxels.

Built once per arm from the forward kinematics of random joint configurations within the
limits (:data:`MAP_SAMPLES`, seeded), at torso height 0 in the base frame: the torso lift moves
the whole arm along :attr:`ArmReach.torso_axis <.arm_reach.ArmReach.torso_axis>`, so one map
serves every torso height. The occupied voxels are grown by :data:`GROW_VOXELS` voxels, and
the reachable wrist heights by :data:`HEIGHT_MARGIN_M`, so that the map is a necessary
condition: a wrist position outside it is out of reach (sampling approaches the boundary of the
workspace from inside; the tests check it against IK solutions).

Used before any IK: a put-down whose wrist height no arm reaches at any torso height fails at
once (no base pose can help: the base moves in the floor plane), instead of after a base search
with IK (40 ms per candidate before). The map is cached in memory (per kinematics model) and on
disk under the user cache folder (:func:`cache_folder`), keyed by a hash of the arm's model
(joint placements and limits, tool frame) and the map's settings; a missing, unreadable or
unwritable cache only means a rebuild (about 0.2 s per arm).

Reproducibility: a put-down rejected by the map draws nothing from the resolver's generator
(the futile base search it replaces drew base poses and IK restarts), so a seeded run that
meets such a put-down continues with other draws than before the map existed; runs that never
meet one (the recorded table settings) give the same poses.
"""

from __future__ import annotations

import hashlib
import io
import os
import re
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .arm_chain import ArmChain
from .arm_reach import ArmReach

#: Random configurations per map.
MAP_SAMPLES = 40_000
#: Voxel edge, m.
MAP_RESOLUTION_M = 0.04
#: Voxels the sampled ones are grown by (of 284 boundary IK solutions, 3 fall outside with one).
GROW_VOXELS = 2
#: Margin added to the reachable wrist heights, m (beyond the one-voxel growth).
HEIGHT_MARGIN_M = 0.02
#: Seed of the configurations (the map is the same on every machine).
MAP_SEED = 20_121_016
#: Bumped when the map's construction changes (old cache files are then ignored).
MAP_VERSION = 2
#: Wrist positions of fixed configurations hashed into the cache key, and their seed.
KEY_PROBES = 16
KEY_PROBE_SEED = 7
#: The most voxels a map read from the disk may have (a 4 cm map of a 2 m arm has ~60,000).
MAX_STORED_VOXELS = 4_000_000
#: Environment variable naming the cache folder (default: the user cache folder).
CACHE_ENV = "SPATIAL_DESIGNATORS_CACHE"


def cache_folder() -> Path:
    """The folder of the on-disk caches.

    ``$SPATIAL_DESIGNATORS_CACHE``, else the user cache folder (``$XDG_CACHE_HOME`` or
    ``~/.cache``) / ``spatial-designators``.
    """
    explicit = os.environ.get(CACHE_ENV)
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "spatial-designators"


@dataclass(frozen=True)
class ReachMap:
    """The wrist positions of one arm, in the base frame at torso height 0.

    Thread safety: immutable, safe to share.

    Attributes:
        origin_m: The corner of voxel ``(0, 0, 0)``, m.
        resolution_m: The voxel edge, m.
        occupied: ``(nx, ny, nz)`` booleans, read-only: some sampled wrist position lies within
            :data:`GROW_VOXELS` voxels (:meth:`admits`; the put-down check uses the heights
            only, see the module docstring on per-base pruning and the generator).
        height_range_m: The lowest and highest wrist height reached, with the margin, m.
        torso_axis: The direction the torso lift moves the arm (unit, base frame).
    """

    origin_m: tuple[float, float, float]
    resolution_m: float
    occupied: np.ndarray
    height_range_m: tuple[float, float]
    torso_axis: tuple[float, float, float]

    def admits_height(self, wrist_z_m: float, torso_height_m: float) -> bool:
        """Whether a wrist at height ``wrist_z_m`` (base frame, m) is reachable at that torso."""
        return self.admits_heights(wrist_z_m, wrist_z_m, torso_height_m)

    def admits_heights(self, low_m: float, high_m: float, torso_height_m: float) -> bool:
        """Whether some wrist height in ``[low_m, high_m]`` (base frame, m) is reachable there."""
        low, high = self.height_range_m
        shift = self.torso_axis[2] * torso_height_m
        return low_m <= high + shift and high_m >= low + shift

    def admits(self, wrist_in_base_m: np.ndarray, torso_height_m: float) -> bool:
        """Whether the map holds a wrist position (base frame, m) at that torso height."""
        p = np.asarray(wrist_in_base_m, dtype=float) - np.asarray(self.torso_axis) * torso_height_m
        cell = np.floor((p - np.asarray(self.origin_m)) / self.resolution_m).astype(int)
        if np.any(cell < 0) or np.any(cell >= np.asarray(self.occupied.shape)):
            return False
        return bool(self.occupied[tuple(cell)])


def model_key(chain: ArmChain, reach: ArmReach) -> str:
    """A hash of what the map depends on: the arm's model and the map's settings."""
    h = hashlib.sha256()
    settings = (MAP_VERSION, MAP_SAMPLES, MAP_RESOLUTION_M, GROW_VOXELS, HEIGHT_MARGIN_M, MAP_SEED)
    h.update(repr(settings).encode())
    h.update(repr((chain.spec.joint_names, chain.spec.tool_frame)).encode())
    model = chain.model
    for placement in model.jointPlacements:
        h.update(np.asarray(placement.homogeneous, dtype=np.float64).round(9).tobytes())
    for array in (model.lowerPositionLimit, model.upperPositionLimit, chain.wrist_in_tool):
        h.update(np.asarray(array, dtype=np.float64).round(9).tobytes())
    h.update(np.asarray(reach.torso_axis).round(9).tobytes())
    tool = model.frames[chain.tool_frame_id].placement
    h.update(np.asarray(tool.homogeneous, dtype=np.float64).round(9).tobytes())
    h.update(repr([j.shortname() for j in model.joints]).encode())
    # what the map is made of: the wrist at fixed configurations (any change of an axis, a
    # length or a joint type moves it)
    data = model.createData()
    wrist_joint = model.frames[chain.tool_frame_id].parentJoint
    probe = np.random.default_rng(KEY_PROBE_SEED)
    for _ in range(KEY_PROBES):
        angles = probe.uniform(chain.sample_lower, chain.sample_upper)
        pin.forwardKinematics(model, data, chain.configuration(angles, 0.1))
        h.update(np.asarray(data.oMi[wrist_joint].translation).round(7).tobytes())
    return h.hexdigest()[:24]


def build_reach_map(chain: ArmChain, reach: ArmReach) -> ReachMap:
    """Sample the arm's wrist positions and voxelise them (see the module docstring)."""
    rng = np.random.default_rng(MAP_SEED)
    lower, upper = chain.sample_lower, chain.sample_upper
    model, data = chain.model, chain.model.createData()
    wrist_joint = model.frames[chain.tool_frame_id].parentJoint
    angles = rng.uniform(lower, upper, size=(MAP_SAMPLES, 7))
    points = np.empty((MAP_SAMPLES, 3))
    for i in range(MAP_SAMPLES):  # ~5 us each: 0.2-0.3 s per arm, once per machine
        pin.forwardKinematics(model, data, chain.configuration(angles[i], 0.0))
        points[i] = data.oMi[wrist_joint].translation
    res = MAP_RESOLUTION_M
    pad = GROW_VOXELS + 1  # the grown voxels stay inside the grid (np.roll wraps around)
    origin = points.min(axis=0) - pad * res
    cells = np.floor((points - origin) / res).astype(int)
    shape = tuple(int(n) for n in cells.max(axis=0) + pad + 1)
    grid = np.zeros(shape, dtype=bool)
    grid[cells[:, 0], cells[:, 1], cells[:, 2]] = True
    grown = grid
    for _ in range(GROW_VOXELS):  # one voxel in each of the 26 directions, each time
        step = grown.copy()
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    step |= np.roll(grown, (dx, dy, dz), axis=(0, 1, 2))
        grown = step
    grown.flags.writeable = False
    low = float(points[:, 2].min()) - res - HEIGHT_MARGIN_M
    high = float(points[:, 2].max()) + res + HEIGHT_MARGIN_M
    return ReachMap(
        (float(origin[0]), float(origin[1]), float(origin[2])),
        res,
        grown,
        (low, high),
        reach.torso_axis,
    )


def load_or_build(chain: ArmChain, reach: ArmReach, folder: Path | None = None) -> ReachMap:
    """The arm's map from the disk cache, else built and written there (atomically).

    Any problem with the cache (no home folder, a missing, truncated, damaged, stale, hostile or
    unwritable file) means a rebuild; it is never an error.
    """
    key = model_key(chain, reach)
    try:
        folder = cache_folder() if folder is None else folder
        path: Path | None = folder / f"reach-map-{_safe(chain.spec.arm)}-{key}.npz"
    except (OSError, RuntimeError, KeyError):  # no home folder: the map stays in memory
        path = None
    if path is not None:
        stored = _read(path, key, reach)
        if stored is not None:
            return stored
    built = build_reach_map(chain, reach)
    if path is not None:
        _write(path, built, key)
    return built


def _safe(name: str) -> str:
    """``name`` with anything but letters, digits, ``-`` and ``_`` replaced (a file name part)."""
    return re.sub(r"[^A-Za-z0-9_-]", "_", name)[:40]


def _read(path: Path, key: str, reach: ArmReach) -> ReachMap | None:
    """The map stored at ``path`` if it is whole, finite, of this key and settings; else None."""
    try:
        with np.load(path, allow_pickle=False) as stored:
            if str(stored["key"]) != key:
                return None
            shape = stored["occupied"].shape
            if len(shape) != 3 or int(np.prod(shape)) > MAX_STORED_VOXELS:
                return None
            occupied = np.array(stored["occupied"], dtype=bool)
            origin = np.asarray(stored["origin_m"], dtype=float)
            resolution = float(stored["resolution_m"])
            heights = np.asarray(stored["height_range_m"], dtype=float)
    except (OSError, EOFError, KeyError, ValueError, TypeError, zipfile.BadZipFile, zlib.error):
        return None
    if (
        origin.shape != (3,)
        or heights.shape != (2,)
        or not np.all(np.isfinite(origin))
        or not np.all(np.isfinite(heights))
        or resolution != MAP_RESOLUTION_M
        or not heights[0] < heights[1]
    ):
        return None
    occupied.flags.writeable = False
    return ReachMap(
        (float(origin[0]), float(origin[1]), float(origin[2])),
        resolution,
        occupied,
        (float(heights[0]), float(heights[1])),
        reach.torso_axis,
    )


def _write(path: Path, reach_map: ReachMap, key: str) -> None:
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer,
        key=np.asarray(key),
        occupied=reach_map.occupied,
        origin_m=np.asarray(reach_map.origin_m),
        resolution_m=np.asarray(reach_map.resolution_m),
        height_range_m=np.asarray(reach_map.height_range_m),
    )
    from ..errors import SpatialDesignatorError
    from ..outputs import write_atomic

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, buffer.getvalue())
    except (OSError, SpatialDesignatorError):
        pass  # a read-only home: the map stays in memory
