"""Mesh files (STL, OBJ, ...) read with trimesh: convex hull points in the mesh frame, metres.

pybullet turns a mesh collision shape into its convex hull, so the hull's vertices describe
exactly the shape it collides with: their lowest point is the resting height, their extremes
the bounding box. The mesh frame is kept as it is (YCB scans are not centred on their origin).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..errors import ModelLoadError
from .geometry import MAX_MODEL_LENGTH_M, read_only


def mesh_hull_points(
    path: str | os.PathLike[str], scale: Sequence[float] = (1.0, 1.0, 1.0)
) -> np.ndarray:
    """Return the convex hull vertices of a mesh file, scaled, in the mesh frame: ``(N, 3)``, m.

    Raises:
        ModelLoadError: the file is missing, unreadable or holds no 3-D geometry, or a scaled
            vertex is not finite or lies beyond :data:`~.geometry.MAX_MODEL_LENGTH_M`.
    """
    mesh_path = Path(path)
    if not mesh_path.is_file():
        raise ModelLoadError(f"mesh file '{mesh_path}' does not exist")
    try:
        import trimesh

        mesh = trimesh.load(str(mesh_path), force="mesh", process=False)
        if not isinstance(mesh, trimesh.Trimesh):  # force="mesh" gives one, or raises
            raise ValueError(f"not a triangle mesh ({type(mesh).__name__})")
        vertices = np.asarray(mesh.vertices, dtype=np.float64) * np.asarray(scale, dtype=float)
        _check_vertices(vertices)
        hull = trimesh.convex.convex_hull(vertices)
        return read_only(np.asarray(hull.vertices, dtype=np.float64))
    except ModelLoadError:
        raise
    except Exception as e:  # trimesh raises many types for bad files
        raise ModelLoadError(f"cannot read mesh '{mesh_path}': {e}") from e


def _check_vertices(vertices: np.ndarray) -> None:
    """Raise ValueError unless there are 4 vertices or more, all finite and within bounds."""
    if len(vertices) < 4:
        raise ValueError(f"only {len(vertices)} vertices")
    if not np.all(np.isfinite(vertices)):
        raise ValueError("a vertex coordinate is not finite")
    if np.abs(vertices).max() > MAX_MODEL_LENGTH_M:
        raise ValueError(f"a vertex lies beyond +-{MAX_MODEL_LENGTH_M:g} m")


def mesh_triangles(
    path: str | os.PathLike[str], scale: Sequence[float] = (1.0, 1.0, 1.0)
) -> np.ndarray:
    """Return a mesh file's triangles, scaled, in the mesh frame: ``(T, 3, 3)``, m.

    For the upward faces of a support surface (:mod:`.regions`): unlike the convex hull, the
    real faces keep an L-shaped top L-shaped and a sink's cut-out open.

    Raises:
        ModelLoadError: as :func:`mesh_hull_points`.
    """
    mesh_path = Path(path)
    if not mesh_path.is_file():
        raise ModelLoadError(f"mesh file '{mesh_path}' does not exist")
    try:
        import trimesh

        mesh = trimesh.load(str(mesh_path), force="mesh", process=False)
        if not isinstance(mesh, trimesh.Trimesh):
            raise ValueError(f"not a triangle mesh ({type(mesh).__name__})")
        triangles = np.asarray(mesh.triangles, dtype=np.float64) * np.asarray(scale, dtype=float)
        if len(triangles) == 0:
            raise ValueError("no triangles")
        if not np.all(np.isfinite(triangles)):
            raise ValueError("a vertex coordinate is not finite")
        if triangles.size and np.abs(triangles).max() > MAX_MODEL_LENGTH_M:
            raise ValueError(f"a vertex lies beyond +-{MAX_MODEL_LENGTH_M:g} m")
        return read_only(triangles)
    except ModelLoadError:
        raise
    except Exception as e:  # trimesh raises many types for bad files
        raise ModelLoadError(f"cannot read mesh '{mesh_path}': {e}") from e


#: Largest STL file read without trimesh, bytes (a robot base link is well under 1 MB).
MAX_STL_BYTES = 64 * 1024 * 1024


def mesh_extreme_points(
    path: str | os.PathLike[str], scale: Sequence[float] = (1.0, 1.0, 1.0)
) -> np.ndarray:
    """Points with the same extremes in every direction as a mesh's hull, scaled: ``(N, 3)``, m.

    For bounding boxes and footprints (the support function of a point set is its hull's).
    An STL file is read with numpy: importing trimesh (and scipy through it) takes 0.5-1.0 s,
    a third of the main command's wall time, only to bound the PR2's base (``base_L.stl``);
    other formats go through :func:`mesh_hull_points`.

    Raises:
        ModelLoadError: as :func:`mesh_hull_points`.
    """
    mesh_path = Path(path)
    if mesh_path.suffix.lower() != ".stl":
        return mesh_hull_points(mesh_path, scale)
    if not mesh_path.is_file():
        raise ModelLoadError(f"mesh file '{mesh_path}' does not exist")
    try:
        size = mesh_path.stat().st_size
        if size > MAX_STL_BYTES:
            return mesh_hull_points(mesh_path, scale)
        data = mesh_path.read_bytes()
        vertices = _stl_vertices(data) * np.asarray(scale, dtype=float)
        _check_vertices(vertices)
        return read_only(np.unique(vertices, axis=0))
    except ModelLoadError:
        raise
    except (ValueError, OSError, UnicodeDecodeError) as e:
        raise ModelLoadError(f"cannot read mesh '{mesh_path}': {e}") from e


def _stl_vertices(data: bytes) -> np.ndarray:
    """The triangle corners of a binary or ASCII STL file, ``(3 T, 3)`` (file units).

    Binary: an 80-byte header, a little-endian uint32 triangle count, then 50 bytes per
    triangle (normal, three corners as float32, a 2-byte attribute); its size gives it away.
    ASCII: ``vertex x y z`` lines.
    """
    if len(data) >= 84:
        count = int.from_bytes(data[80:84], "little")
        if len(data) == 84 + 50 * count:
            record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
            triangles = np.frombuffer(data, dtype=record, count=count, offset=84)
            return triangles["corners"].reshape(-1, 3).astype(np.float64)
    if not data.lstrip().startswith(b"solid"):
        if len(data) >= 84:
            count = int.from_bytes(data[80:84], "little")
            raise ValueError(
                f"binary STL: {count} triangles need {84 + 50 * count} bytes, the file has "
                f"{len(data)}"
            )
        raise ValueError("neither a binary STL nor an ASCII one ('solid ...')")
    text = data.decode("ascii")
    rows = [line.split()[1:4] for line in text.splitlines() if line.strip().startswith("vertex")]
    if any(len(r) != 3 for r in rows):
        raise ValueError("an ASCII STL 'vertex' line without three coordinates")
    return np.asarray(rows, dtype=np.float64).reshape(-1, 3)
