"""Mesh files: hull points (trimesh) and extreme points of STL files read with numpy."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from spatial_designators.errors import ModelLoadError
from spatial_designators.world.meshes import mesh_extreme_points, mesh_hull_points

#: A wedge: a unit square base, a ridge 0.5 high along y at x = 0.25 (plus an inner point).
CORNERS = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 2, 0], [0, 2, 0], [0.25, 0, 0.5], [0.25, 2, 0.5], [0.5, 1, 0.1]]
)
TRIANGLES = [(0, 1, 2), (0, 2, 3), (0, 1, 4), (2, 3, 5), (1, 2, 5), (1, 5, 4), (0, 4, 5), (0, 5, 3)]
TRIANGLES += [(6, 0, 1)]  # a face through the inner point


def binary_stl(triangles: np.ndarray) -> bytes:
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
    data = np.zeros(len(triangles), dtype=record)
    data["corners"] = triangles
    return b"\0" * 80 + len(triangles).to_bytes(4, "little") + data.tobytes()


def ascii_stl(triangles: np.ndarray) -> bytes:
    lines = ["solid wedge"]
    for t in triangles:
        lines += ["  facet normal 0 0 0", "    outer loop"]
        lines += [f"      vertex {x:.6f} {y:.6f} {z:.6f}" for x, y, z in t]
        lines += ["    endloop", "  endfacet"]
    return ("\n".join([*lines, "endsolid wedge", ""])).encode("ascii")


@pytest.mark.parametrize("writer", [binary_stl, ascii_stl])
def test_stl_extremes_match_the_hull_in_every_direction(tmp_path, writer):
    path = tmp_path / "wedge.stl"
    triangles = CORNERS[np.array(TRIANGLES)]
    path.write_bytes(writer(triangles))
    scale = (2.0, 1.0, 3.0)
    points = mesh_extreme_points(path, scale)
    hull = mesh_hull_points(path, scale)
    scaled = CORNERS * np.array(scale)
    assert points.min(axis=0) == pytest.approx(scaled.min(axis=0), abs=1e-6)
    assert points.max(axis=0) == pytest.approx(scaled.max(axis=0), abs=1e-6)
    for angle in np.linspace(0.0, 2 * np.pi, 13):  # the support function in 13 directions
        d = np.array([np.cos(angle), np.sin(angle), 0.3])
        assert (points @ d).max() == pytest.approx((hull @ d).max(), abs=1e-6)
    assert not points.flags.writeable


def test_bad_stl_files_are_model_load_errors(tmp_path):
    cut = tmp_path / "cut.stl"
    cut.write_bytes(binary_stl(CORNERS[np.array(TRIANGLES)])[:-7])  # truncated binary
    with pytest.raises(ModelLoadError, match=r"cut\.stl"):
        mesh_extreme_points(cut)
    longer = tmp_path / "longer.stl"
    longer.write_bytes(binary_stl(CORNERS[np.array(TRIANGLES)]) + b"\0\0")
    with pytest.raises(ModelLoadError, match="9 triangles need 534 bytes, the file has 536"):
        mesh_extreme_points(longer)
    text = tmp_path / "text.stl"
    text.write_bytes(b"solid x\n vertex 1 2\nendsolid\n")
    with pytest.raises(ModelLoadError, match="three coordinates"):
        mesh_extreme_points(text)
    odd = tmp_path / "odd.stl"
    odd.write_bytes("solid ü\n".encode())
    with pytest.raises(ModelLoadError):
        mesh_extreme_points(odd)
    huge = tmp_path / "huge.stl"
    huge.write_bytes(binary_stl(CORNERS[np.array(TRIANGLES)] * 1e9))
    with pytest.raises(ModelLoadError, match="beyond"):
        mesh_extreme_points(huge)
    with pytest.raises(ModelLoadError, match="does not exist"):
        mesh_extreme_points(tmp_path / "missing.stl")


def test_the_pr2_main_job_does_not_import_trimesh():
    """Bounding the PR2's base reads its STL with numpy: no trimesh (nor scipy) at start-up."""
    code = (
        "import sys\n"
        "from spatial_designators import SpatialReasoner\n"
        "from spatial_designators.scenarios.table_setting import kitchen_scene\n"
        "from spatial_designators.world import load_scene\n"
        "with load_scene(kitchen_scene()) as w:\n"
        "    SpatialReasoner(w)\n"
        "print('trimesh' in sys.modules, 'scipy' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split()[-2:] == ["False", "False"]
