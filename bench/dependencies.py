"""Hand-written parts against the libraries that have them; prints one JSON object of medians.

Run: PYTHONPATH=src python bench/dependencies.py

Issue 17 section 4: use the field's library unless it is measured too slow for our use or lacks
the semantics we need; a part we keep carries the measured reason in a comment. All figures are
medians of repeated runs in this one process (ratios are within one run).

- ``urdf``: :func:`~spatial_designators.world.urdf.read_urdf` against
  ``yourdfpy.URDF.load(..., build_scene_graph=False, load_meshes=False)`` on the built-in kitchen,
  the IAI kitchen of ``../shared/testdata`` (when present), the PR2 and TIAGo of
  example-robot-data. yourdfpy checks none of what our hostile-file rules need (see
  ``yourdfpy_on_hostile_files``), so the route through it is our checks (the part of
  ``read_urdf`` that is not building the model) + yourdfpy's parse + building the
  :class:`~spatial_designators.world.urdf.UrdfModel` from yourdfpy's objects, ``package://``
  resolved through the ``filename_handler`` we pass (``route_ms``; ``route_same_model`` says
  that it gives read_urdf's model). Each file's figures are interleaved with its denominator,
  a warm ``load_scene`` of the built-in kitchen (with that robot for the PR2 and TIAGo); the
  first import is timed in fresh interpreters (``fresh_process``).
- ``polygon``: :class:`~spatial_designators.costmaps.PolygonCost`'s mask (cell centre inside,
  even-odd over the rings) against ``cv2.fillPoly`` (sub-pixel vertices, ``shift=8``) on the
  same 1 cm window; ``cells_differing`` counts cells where the two disagree.
- ``row_shapes``: a disc (:class:`~spatial_designators.costmaps.RangeCost`) and a yawed box
  (:class:`~spatial_designators.costmaps.OrientedBoxCost`) multiplied into a 6 m x 6 m room at
  1 cm by their row intervals (``costmaps/functions/_rows.py``) against ``cv2.circle`` /
  ``cv2.fillConvexPoly`` on a mask and one multiply.
- ``disc_dilation``: :func:`~spatial_designators.costmaps.dilate_disc` of the kitchen's
  furniture footprint (6 m x 6 m room at 1 cm) against ``cv2.distanceTransform`` (exact
  Euclidean, thresholded) and ``cv2.dilate`` with an elliptical kernel.
- ``pose``: per-call microseconds of :class:`~spatial_designators.pose.Pose` composition,
  inverse, :func:`~spatial_designators.pose.quaternion_multiply` and ``transform_point`` against
  ``pinocchio.SE3`` / ``pinocchio.Quaternion`` and ``scipy.spatial.transform.Rotation``, each
  both on the library's own objects and with the conversion from and to our ``Pose`` that
  ``pose.py`` would pay if it used them inside, and ``ours_without_numpy``: pose.py's own
  formulas on Python floats instead of 3x3 arrays (a prototype in this file); the import cost
  of each library after the core (costmaps, logic, pose) in fresh interpreters.
- ``table_setting_usage``: how often a 4-set PR2 table setting calls each part and what that
  costs against the whole scenario (``*_share``), the denominator for "too slow for our use".
"""

from __future__ import annotations

import io
import json
import logging
import math
import re
import statistics
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from spatial_designators.costmaps import Grid, PolygonCost, dilate_disc
from spatial_designators.errors import ModelLoadError
from spatial_designators.outputs import native_output_to_stderr
from spatial_designators.pose import Pose, quaternion_multiply
from spatial_designators.robot.specs import robot_body
from spatial_designators.world import World, default_kitchen_path, load_scene, read_urdf
from spatial_designators.world.floor import footprint_raster
from spatial_designators.world.urdf import (
    Geometry,
    UrdfJoint,
    UrdfLink,
    UrdfModel,
    _check_numbers,
    _geometry,
    resolve_uri,
)
from spatial_designators.world.urdf_tree import tree_root

IAI = Path(__file__).resolve().parents[2] / "shared" / "testdata" / "iai_kitchen"
NO_SCENE = {
    "build_scene_graph": False,
    "load_meshes": False,
    "build_collision_scene_graph": False,
    "load_collision_meshes": False,
}


def _median_us(fn: Callable[[], object], repeats: int, inner: int) -> float:
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        samples.append((time.perf_counter() - t0) / inner * 1e6)
    return statistics.median(samples)


def _interleaved_ms(cases: dict[str, Callable[[], object]], repeats: int) -> dict[str, float]:
    """Median ms of each case, the cases taking turns (drift hits all alike)."""
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(repeats):
        for k, fn in cases.items():
            t0 = time.perf_counter()
            fn()
            times[k].append((time.perf_counter() - t0) * 1e3)
    return {k: round(statistics.median(v), 4) for k, v in times.items()}


# --- URDF ------------------------------------------------------------------------------------


def _checks(path: Path, packages: dict[str, Path]) -> tuple[str, dict[str, Path]]:
    """What read_urdf checks besides building the model: what the yourdfpy route still needs."""
    data = path.read_bytes()
    text = data.decode("utf-8-sig")  # yourdfpy (lxml recover mode) accepts Latin-1
    robot = ET.fromstring(text)  # yourdfpy recovers silently from malformed XML
    if robot.tag != "robot":
        raise ModelLoadError("root element is not <robot>")
    where = f"URDF '{path}'"
    resolved: dict[str, Path] = {}
    for element in robot.iter():
        uri = element.get("filename")
        if uri and uri not in resolved:
            try:
                resolved[uri] = resolve_uri(uri, packages, path.parent)
            except ModelLoadError:
                if element.tag == "mesh":
                    raise
    joints = []
    for j in robot.findall("joint"):
        parent, child = j.find("parent"), j.find("child")
        if parent is None or child is None or j.get("type") is None:
            raise ModelLoadError(f"{where}: joint lacks <parent>, <child> or a type")
        joints.append(
            UrdfJoint(
                j.get("name", ""), "fixed", parent.get("link", ""), child.get("link", ""), Pose()
            )
        )
    links = robot.findall("link")
    tree_root(where, [link.get("name", "") for link in links], joints)
    for element in (*robot.findall("joint"), *links):
        _check_numbers(element, where)
    for link in links:
        for c in link.findall("collision"):
            _geometry(c, where, resolved)  # unsupported shapes, meshes without a file name
    return text, resolved


def _pose_of(matrix: np.ndarray | None) -> Pose:
    return Pose() if matrix is None else Pose.from_matrix(matrix)


def _geometry_of(collision: Any, handler: Callable[[str], str]) -> Geometry | None:
    g, origin = collision.geometry, _pose_of(collision.origin)
    if g.box is not None:
        return Geometry("box", origin, tuple(float(v) for v in g.box.size))  # type: ignore[arg-type]
    if g.sphere is not None:
        d = 2.0 * g.sphere.radius
        return Geometry("sphere", origin, (d, d, d))
    if g.cylinder is not None:
        d = 2.0 * g.cylinder.radius
        return Geometry("cylinder", origin, (d, d, g.cylinder.length))
    if g.mesh is not None:
        s = g.mesh.scale
        scale = (1.0, 1.0, 1.0) if s is None else (s, s, s) if isinstance(s, float) else tuple(s)
        return Geometry("mesh", origin, scale, Path(handler(g.mesh.filename)))
    return None


def read_urdf_via_yourdfpy(path: Path, packages: dict[str, Path]) -> UrdfModel:
    """Our checks, then yourdfpy's parse, then our UrdfModel from yourdfpy's objects."""
    import yourdfpy

    path = path.resolve()
    text, resolved = _checks(path, packages)

    def handler(fname: str) -> str:  # package:// through yourdfpy's filename handler
        return str(resolved[fname])

    urdf = yourdfpy.URDF.load(io.BytesIO(text.encode()), filename_handler=handler, **NO_SCENE)
    robot = urdf.robot
    joints = tuple(
        UrdfJoint(j.name, j.type, j.parent, j.child, _pose_of(j.origin)) for j in robot.joints
    )
    children = {j.child for j in joints}
    root = next(link.name for link in robot.links if link.name not in children)
    by_parent: dict[str, list[UrdfJoint]] = {}
    for joint in joints:
        by_parent.setdefault(joint.parent, []).append(joint)
    poses, stack = {root: Pose()}, [root]
    while stack:
        name = stack.pop()
        for joint in by_parent.get(name, ()):
            poses[joint.child] = poses[name] @ joint.origin_in_parent
            stack.append(joint.child)
    links = {}
    for link in robot.links:
        geometries = tuple(
            g for c in link.collisions if (g := _geometry_of(c, handler)) is not None
        )
        inertial = link.inertial
        mass = 0.0 if inertial is None or inertial.mass is None else float(inertial.mass)
        links[link.name] = UrdfLink(link.name, poses[link.name], geometries, mass)

    def absolute(match: re.Match[str]) -> str:
        uri = match.group(2)
        return f"filename={match.group(1)}{resolved.get(uri, uri)}{match.group(1)}"

    return UrdfModel(
        path=path,
        name=robot.name,
        root_link=root,
        links=links,
        joints=joints,
        resolved_text=re.sub(r"filename\s*=\s*([\"'])(.*?)\1", absolute, text),
    )


def _same_model(a: UrdfModel, b: UrdfModel) -> bool:
    if (a.name, a.root_link, set(a.links), a.resolved_text) != (
        b.name,
        b.root_link,
        set(b.links),
        b.resolved_text,
    ):
        return False
    for name, la in a.links.items():
        lb = b.links[name]
        if not la.pose_in_root.is_close(lb.pose_in_root, 1e-9, 1e-7) or la.mass_kg != lb.mass_kg:
            return False
        if len(la.collisions) != len(lb.collisions):
            return False
        for ga, gb in zip(la.collisions, lb.collisions, strict=True):
            same = ga.kind == gb.kind and ga.mesh_path == gb.mesh_path
            if not same or not np.allclose(ga.size_m, gb.size_m, rtol=0, atol=1e-12):
                return False
            if not ga.origin_in_link.is_close(gb.origin_in_link, 1e-9, 1e-7):
                return False
    return [(j.name, j.type, j.parent, j.child) for j in a.joints] == [
        (j.name, j.type, j.parent, j.child) for j in b.joints
    ]


def _hostile_files(folder: Path) -> dict[str, str]:
    """What yourdfpy.URDF.load does with files that read_urdf refuses."""
    import yourdfpy

    link = '<link name="{}"><collision><geometry><box size="{}"/></geometry></collision></link>'
    joint = '<joint name="{}" type="fixed"><parent link="{}"/><child link="{}"/></joint>'
    cases = {
        "link with two parents (pybullet segfaults)": link.format("r", "1 1 1")
        + link.format("a", "1 1 1")
        + link.format("c", "1 1 1")
        + joint.format("j1", "r", "c")
        + joint.format("j2", "a", "c"),
        "joint cycle": link.format("a", "1 1 1")
        + link.format("b", "1 1 1")
        + joint.format("j1", "a", "b")
        + joint.format("j2", "b", "a"),
        "two roots": link.format("a", "1 1 1") + link.format("b", "1 1 1"),
        "NaN box": link.format("a", "nan 1 1"),
        "1e308 box": link.format("a", "1e308 1 1"),
        "nameless link": '<link><visual><geometry><box size="1 1 1"/></geometry></visual></link>',
        "malformed XML": "<link name='a'>",
        "box without size": '<link name="a"><collision><geometry><box/></geometry>'
        "</collision></link>",
    }
    out = {}
    logging.disable(logging.CRITICAL)  # yourdfpy logs its XML recovery
    try:
        for label, body in cases.items():
            path = folder / "hostile.urdf"
            path.write_text(f'<robot name="x">{body}</robot>')
            out[label] = _outcome(lambda p=path: yourdfpy.URDF.load(str(p), **NO_SCENE))
        path = folder / "latin1.urdf"
        path.write_bytes('<robot name="caf\u00e9"><link name="a"/></robot>'.encode("latin-1"))
        out["Latin-1 text"] = _outcome(lambda: yourdfpy.URDF.load(str(path), **NO_SCENE))
        n = 100_000
        chain = "".join(
            f"<link name='l{i}'/><joint name='j{i}' type='fixed'><parent link='l{i - 1}'/>"
            f"<child link='l{i}'/></joint>"
            for i in range(1, n)
        )
        path = folder / "huge.urdf"
        path.write_text(f"<robot name='x'><link name='l0'/>{chain}</robot>")
        for label, fn in (
            ("yourdfpy", lambda: yourdfpy.URDF.load(str(path), **NO_SCENE)),
            ("read_urdf", lambda: read_urdf(path)),
        ):
            t0 = time.perf_counter()
            outcome = _outcome(fn)
            mb = path.stat().st_size / 1e6
            out[f"{n}-link chain, {mb:.0f} MB, {label}"] = (
                f"{outcome} in {time.perf_counter() - t0:.2f} s"
            )
    finally:
        logging.disable(logging.NOTSET)
    return out


def _outcome(fn: Callable[[], object]) -> str:
    try:
        fn()
    except ModelLoadError:
        return "ModelLoadError"
    except Exception as e:
        return f"{type(e).__name__}: {str(e)[:60]}"
    return "accepted"


_FRESH = """
import json, time
t0 = time.perf_counter()
from spatial_designators.world import load_scene
t1 = time.perf_counter()
load_scene({"environment": "kitchen"}).close()
t2 = time.perf_counter()
import yourdfpy
t3 = time.perf_counter()
print(json.dumps([t1 - t0, t2 - t1, t3 - t2]))
"""

_FRESH_CORE = """
import json, sys, time
t0 = time.perf_counter()
import spatial_designators.costmaps, spatial_designators.logic, spatial_designators.pose
t1 = time.perf_counter()
import {module}
t2 = time.perf_counter()
print(json.dumps([t1 - t0, t2 - t1]))
"""


def _fresh_medians(script: str, runs: int) -> list[float]:
    """Median ms of each figure the script prints, over fresh interpreters."""
    samples = []
    for _ in range(runs):
        done = subprocess.run(
            [sys.executable, "-c", script], capture_output=True, text=True, check=True
        )
        samples.append(json.loads(done.stdout.strip().splitlines()[-1]))
    return [1e3 * statistics.median(s[i] for s in samples) for i in range(len(samples[0]))]


def _fresh_process(runs: int) -> dict[str, float]:
    """First-call costs in fresh interpreters: import, first load_scene, then import yourdfpy."""
    import_ms, scene_ms, yourdfpy_ms = _fresh_medians(_FRESH, runs)
    return {
        "import_spatial_designators_world_ms": round(import_ms, 1),
        "first_load_scene_kitchen_ms": round(scene_ms, 1),
        "then_import_yourdfpy_ms": round(yourdfpy_ms, 1),
        "import_yourdfpy_over_first_load_scene": round(yourdfpy_ms / scene_ms, 2),
    }


def bench_urdf(tmp: Path) -> dict[str, object]:
    """read_urdf against the yourdfpy route; without yourdfpy installed, read_urdf alone."""
    try:
        import yourdfpy
    except ImportError:  # no longer a dependency (this file is why): pip install yourdfpy
        yourdfpy = None

    files: dict[str, tuple[Path, dict[str, Path]]] = {"kitchen": (default_kitchen_path(), {})}
    if (IAI / "kitchen.urdf").is_file():
        files["iai_kitchen"] = (IAI / "kitchen.urdf", {"iai_kitchen": IAI / "iai_kitchen"})
    for robot in ("pr2", "tiago"):
        body = robot_body(robot)
        files[robot] = (Path(body.urdf_path), dict(body.packages))

    kitchen: dict[str, object] = {"environment": "kitchen"}
    scenes = {  # the denominator of each file: the scene it is read for
        "kitchen": kitchen,
        "iai_kitchen": kitchen,
        "pr2": {**kitchen, "robot": {"type": "pr2", "base": [0.0, 0.0, 0.0]}},
        "tiago": {**kitchen, "robot": {"type": "tiago", "base": [0.0, 0.0, 0.0]}},
    }
    out: dict[str, object] = {}
    for name, (path, packages) in files.items():
        spec = scenes[name]
        load_scene(spec).close()
        cases: dict[str, Callable[[], object]] = {
            "load_scene_ms": lambda spec=spec: load_scene(spec).close(),
            "read_urdf_ms": lambda p=path, k=packages: read_urdf(p, k),
        }
        if yourdfpy is not None:
            cases["yourdfpy_load_ms"] = lambda p=path: yourdfpy.URDF.load(
                str(p), filename_handler=str, **NO_SCENE
            )
            cases["checks_ms"] = lambda p=path, k=packages: _checks(p, k)
            cases["route_ms"] = lambda p=path, k=packages: read_urdf_via_yourdfpy(p, k)
        ms = _interleaved_ms(cases, 21)
        row: dict[str, object] = {
            "bytes": path.stat().st_size,
            "load_scene": "kitchen" if "robot" not in spec else f"kitchen with the {name}",
            **ms,
            "read_urdf_over_load_scene": round(ms["read_urdf_ms"] / ms["load_scene_ms"], 3),
        }
        if yourdfpy is not None:
            extra = ms["route_ms"] - ms["read_urdf_ms"]
            row["route_over_read_urdf"] = round(ms["route_ms"] / ms["read_urdf_ms"], 2)
            row["route_same_model"] = _same_model(
                read_urdf(path, packages), read_urdf_via_yourdfpy(path, packages)
            )
            row["route_extra_over_load_scene"] = round(extra / ms["load_scene_ms"], 3)
        out[name] = row
    if yourdfpy is None:
        out["yourdfpy"] = "not installed: pip install yourdfpy to compare"
    else:
        out["fresh_process"] = _fresh_process(5)
        out["yourdfpy_on_hostile_files"] = _hostile_files(tmp)
    return out


# --- polygon rasterisation -------------------------------------------------------------------


def _window(rings: list[list[tuple[float, float]]], res: float = 0.01) -> Grid:
    v = np.concatenate([np.asarray(r) for r in rings])
    x0, y0 = v.min(axis=0) - 0.05
    x1, y1 = v.max(axis=0) + 0.05
    return Grid(
        (float(x0), float(y0)), res, (math.ceil((y1 - y0) / res), math.ceil((x1 - x0) / res))
    )


def _cv2_fill(rings: list[list[tuple[float, float]]], grid: Grid) -> np.ndarray:
    import cv2

    ox, oy = grid.origin_xy_m
    res = grid.resolution_m
    # pixel (r, c) is the cell of centre (xs[c], ys[r]); 8 bits of sub-pixel vertex precision
    pts = [
        np.round(((np.asarray(r) - (ox, oy)) / res - 0.5) * 256.0).astype(np.int32) for r in rings
    ]
    mask = np.zeros(grid.shape, dtype=np.uint8)
    cv2.fillPoly(mask, pts, 1, cv2.LINE_8, 8)
    return mask.view(bool)


def _ours_mask(fn: PolygonCost, grid: Grid) -> np.ndarray:
    r0, r1, inside = fn._mask(grid)
    full = np.zeros(grid.shape, dtype=bool)
    full[r0:r1] = inside
    return full


def bench_polygon() -> dict[str, object]:
    c, s = math.cos(0.3), math.sin(0.3)
    table = [
        (0.4137 + c * x - s * y, -0.2071 + s * x + c * y)
        for x, y in ((-1.0, -0.5), (1.0, -0.5), (1.0, 0.5), (-1.0, 0.5))
    ]
    l_shape = [(0.0, 0.0), (1.6, 0.0), (1.6, 0.6), (0.6, 0.6), (0.6, 1.4), (0.0, 1.4)]
    l_shape = [(x + 0.0123, y - 0.0077) for x, y in l_shape]
    sink = [(0.2123, 0.1423), (0.5523, 0.1423), (0.5523, 0.4723), (0.2123, 0.4723)]
    out: dict[str, object] = {}
    for name, rings in (
        ("table_2x1m_yawed", [table]),
        (
            "axis_aligned_kitchen_island",
            [[(-1.4675, 0.4942), (-0.6675, 0.4942), (-0.6675, 2.9442), (-1.4675, 2.9442)]],
        ),
        ("l_shape_with_hole", [l_shape, sink]),
    ):
        grid = _window(rings)
        fn = PolygonCost.from_rings(rings, name=name)
        ours, theirs = _ours_mask(fn, grid), _cv2_fill(rings, grid)
        ms = _interleaved_ms(
            {
                "ours_mask_us": lambda f=fn, g=grid: f._mask(g),
                "cv2_fillpoly_us": lambda r=rings, g=grid: _cv2_fill(r, g),
            },
            201,
        )
        out[name] = {
            "grid_rows_cols": list(grid.shape),
            **{k: round(v * 1e3, 1) for k, v in ms.items()},
            "cells_inside_ours": int(ours.sum()),
            "cells_differing": int((ours != theirs).sum()),
            "cells_only_cv2": int((theirs & ~ours).sum()),
        }
    return out


# --- discs and rotated boxes (row intervals) -------------------------------------------------


def bench_row_shapes() -> dict[str, object]:
    import cv2

    from spatial_designators.costmaps import OrientedBoxCost, RangeCost, Workspace

    grid = Grid((-3.0, -3.0), 0.01, (600, 600))
    work = Workspace()
    out_matrix = np.ones(grid.shape, dtype=np.float32)
    ox, oy = grid.origin_xy_m
    res = grid.resolution_m

    def px(x: float, y: float) -> tuple[int, int]:  # 8 fractional bits, pixel (r, c) = cell
        return round(((x - ox) / res - 0.5) * 256), round(((y - oy) / res - 0.5) * 256)

    disc = RangeCost((0.4137, -0.2071), 1.0)
    box = OrientedBoxCost((0.4137, -0.2071), 0.3, (1.0, 0.5))
    c, s = math.cos(0.3), math.sin(0.3)
    corners = np.array(
        [
            px(0.4137 + c * x - s * y, -0.2071 + s * x + c * y)
            for x, y in ((-1.0, -0.5), (1.0, -0.5), (1.0, 0.5), (-1.0, 0.5))
        ],
        dtype=np.int32,
    )

    def ours(fn: Any) -> np.ndarray:
        out_matrix[...] = 1.0
        fn.multiply_into(grid, out_matrix, work)
        return out_matrix > 0

    def cv2_disc() -> np.ndarray:
        out_matrix[...] = 1.0
        mask = np.zeros(grid.shape, dtype=np.uint8)
        cv2.circle(
            mask, px(*disc.centre_xy_m), round(disc.radius_m / res * 256), 1, -1, cv2.LINE_8, 8
        )
        np.multiply(out_matrix, mask, out=out_matrix)
        return out_matrix > 0

    def cv2_box() -> np.ndarray:
        out_matrix[...] = 1.0
        mask = np.zeros(grid.shape, dtype=np.uint8)
        cv2.fillConvexPoly(mask, corners, 1, cv2.LINE_8, 8)
        np.multiply(out_matrix, mask, out=out_matrix)
        return out_matrix > 0

    result: dict[str, object] = {"grid_rows_cols": list(grid.shape)}
    for name, fn, theirs_fn, lib in (
        ("disc_r1m", disc, cv2_disc, "cv2_circle"),
        ("box_2x1m_yawed", box, cv2_box, "cv2_fillconvexpoly"),
    ):
        mine, theirs = ours(fn).copy(), theirs_fn()
        ms = _interleaved_ms({"ours": lambda f=fn: ours(f), lib: theirs_fn}, 101)
        result[name] = {
            "ours_multiply_into_us": round(ms["ours"] * 1e3, 1),
            f"{lib}_and_multiply_us": round(ms[lib] * 1e3, 1),
            "cells_inside_ours": int(mine.sum()),
            "cells_differing": int((mine != theirs).sum()),
        }
    return result


# --- disc dilation ---------------------------------------------------------------------------


def bench_dilation() -> dict[str, object]:
    import cv2

    grid = Grid((-3.0, -3.0), 0.01, (600, 600))
    with World(visual_shapes=False) as world:
        world.add_environment("kitchen")
        occupied = footprint_raster(world, grid)
    out: dict[str, object] = {
        "grid_rows_cols": list(grid.shape),
        "occupied_cells": int(occupied.sum()),
    }
    for padding_m in (0.05, 0.38):
        r = padding_m / grid.resolution_m
        k = math.floor(r + 1e-9)
        grow = math.ceil(r - 1e-9)  # as PaddedOccupancyCost: grown first, so no disc is cut
        occ = np.pad(occupied, grow)
        free = np.ascontiguousarray(~occ, dtype=np.uint8)
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
        occ8 = occ.astype(np.uint8)

        def dist(free: np.ndarray = free, r: float = r) -> np.ndarray:
            return cv2.distanceTransform(free, cv2.DIST_L2, cv2.DIST_MASK_PRECISE) <= r + 1e-6

        def ellipse(occ8: np.ndarray = occ8, kernel: np.ndarray = kernel) -> np.ndarray:
            return cv2.dilate(occ8, kernel) > 0

        ours = dilate_disc(occ, r)
        ms = _interleaved_ms(
            {
                "ours_ms": lambda o=occ, r=r: dilate_disc(o, r),
                "cv2_distance_transform_ms": dist,
                "cv2_dilate_ellipse_ms": ellipse,
            },
            21,
        )
        out[f"padding_{padding_m:g}m"] = {
            **ms,
            "cells_set_ours": int(ours.sum()),
            "cells_differing_distance_transform": int((ours != dist()).sum()),
            "cells_differing_dilate_ellipse": int((ours != ellipse()).sum()),
        }
    return out


# --- pose math -------------------------------------------------------------------------------


def _rotate(q: tuple[float, ...], v: tuple[float, ...]) -> tuple[float, float, float]:
    """``v`` rotated by the unit quaternion ``q`` (x, y, z, w), without numpy."""
    x, y, z, w = q
    vx, vy, vz = v
    tx, ty, tz = 2.0 * (y * vz - z * vy), 2.0 * (z * vx - x * vz), 2.0 * (x * vy - y * vx)
    return (
        vx + w * tx + y * tz - z * ty,
        vy + w * ty + z * tx - x * tz,
        vz + w * tz + x * ty - y * tx,
    )


def compose_without_numpy(a: Pose, b: Pose) -> Pose:
    """``a @ b`` by our formulas on Python floats (a prototype: pose.py builds 3x3 arrays)."""
    px, py, pz = _rotate(a.orientation, b.position)
    ax, ay, az = a.position
    return Pose((px + ax, py + ay, pz + az), quaternion_multiply(a.orientation, b.orientation))


def inverse_without_numpy(a: Pose) -> Pose:
    """``a.inverse()`` by our formulas on Python floats."""
    x, y, z, w = a.orientation
    q = (-x, -y, -z, w)
    px, py, pz = _rotate(q, a.position)
    return Pose((-px, -py, -pz), q)


def transform_point_without_numpy(a: Pose, point: tuple[float, float, float]) -> np.ndarray:
    """``a.transform_point(point)`` by our formulas on Python floats (the point checked)."""
    if not all(math.isfinite(v) for v in point):
        raise ValueError("point must be finite")
    px, py, pz = _rotate(a.orientation, point)
    ax, ay, az = a.position
    return np.array((px + ax, py + ay, pz + az))


def bench_pose() -> dict[str, object]:
    import pinocchio as pin
    from scipy.spatial.transform import Rotation

    a = Pose((0.3, -1.2, 0.85), (0.1, -0.2, 0.3, 0.9))
    b = Pose((1.5, 0.25, -0.1), (-0.3, 0.1, 0.2, 0.8))
    point = (0.2, 0.1, -0.05)
    pa, pb = np.array(point), np.array(point)
    sa = pin.XYZQUATToSE3(np.array([*a.position, *a.orientation]))
    sb = pin.XYZQUATToSE3(np.array([*b.position, *b.orientation]))
    qa, qb = pin.Quaternion(np.array(a.orientation)), pin.Quaternion(np.array(b.orientation))
    ra, rb = Rotation.from_quat(a.orientation), Rotation.from_quat(b.orientation)
    ta, tb = np.array(a.position), np.array(b.position)

    def se3(p: Pose) -> Any:
        return pin.XYZQUATToSE3(np.array([*p.position, *p.orientation]))

    def pose(m: Any) -> Pose:
        v = pin.SE3ToXYZQUAT(m)
        return Pose((v[0], v[1], v[2]), (v[3], v[4], v[5], v[6]))

    def scipy_compose(x: Pose, y: Pose) -> Pose:
        rx = Rotation.from_quat(x.orientation)
        p = rx.apply(y.position) + x.position
        q = (rx * Rotation.from_quat(y.orientation)).as_quat()
        return Pose(tuple(p), tuple(q))

    def scipy_inverse(x: Pose) -> Pose:
        inv = Rotation.from_quat(x.orientation).inv()
        return Pose(tuple(-inv.apply(x.position)), tuple(inv.as_quat()))

    assert pose(se3(a) * se3(b)).is_close(a @ b) and scipy_compose(a, b).is_close(a @ b)
    assert pose(se3(a).inverse()).is_close(a.inverse()) and scipy_inverse(a).is_close(a.inverse())
    assert np.allclose(sa.act(pa), a.transform_point(point))
    assert compose_without_numpy(a, b).is_close(a @ b) and inverse_without_numpy(a).is_close(
        a.inverse()
    )
    assert np.allclose(transform_point_without_numpy(a, point), a.transform_point(point))

    cases: dict[str, dict[str, Callable[[], object]]] = {
        "compose": {
            "ours": lambda: a @ b,
            "ours_without_numpy": lambda: compose_without_numpy(a, b),
            "pinocchio_se3": lambda: sa * sb,
            "pinocchio_from_to_pose": lambda: pose(se3(a) * se3(b)),
            "scipy_rotation": lambda: (ra.apply(tb) + ta, ra * rb),
            "scipy_from_to_pose": lambda: scipy_compose(a, b),
        },
        "inverse": {
            "ours": a.inverse,
            "ours_without_numpy": lambda: inverse_without_numpy(a),
            "pinocchio_se3": sa.inverse,
            "pinocchio_from_to_pose": lambda: pose(se3(a).inverse()),
            "scipy_rotation": lambda: (ra.inv(), -ra.inv().apply(ta)),
            "scipy_from_to_pose": lambda: scipy_inverse(a),
        },
        "quaternion_multiply": {
            "ours": lambda: quaternion_multiply(a.orientation, b.orientation),
            "pinocchio_quaternion": lambda: qa * qb,
            "pinocchio_from_to_tuple": lambda: tuple(
                (
                    pin.Quaternion(np.array(a.orientation))
                    * pin.Quaternion(np.array(b.orientation))
                ).coeffs()
            ),
            "scipy_rotation": lambda: ra * rb,
            "scipy_from_to_tuple": lambda: tuple(
                (Rotation.from_quat(a.orientation) * Rotation.from_quat(b.orientation)).as_quat()
            ),
        },
        "transform_point": {
            "ours": lambda: a.transform_point(point),
            "ours_without_numpy": lambda: transform_point_without_numpy(a, point),
            "pinocchio_se3_act": lambda: sa.act(pb),
            "pinocchio_from_pose": lambda: se3(a).act(np.array(point)),
            "scipy_rotation": lambda: ra.apply(pb) + ta,
            "scipy_from_pose": lambda: Rotation.from_quat(a.orientation).apply(point) + a.position,
        },
    }
    out: dict[str, object] = {
        "construct_checked_pose_us": round(
            _median_us(lambda: Pose(a.position, a.orientation), 21, 2000), 2
        )
    }
    for op, fns in cases.items():
        out[f"{op}_us"] = {k: round(_median_us(fn, 21, 2000), 2) for k, fn in fns.items()}
    for module in ("pinocchio", "scipy.spatial.transform"):
        core_ms, module_ms = _fresh_medians(_FRESH_CORE.format(module=module), 5)
        out[f"fresh_import_{module}_after_core_ms"] = round(module_ms, 1)
    out["fresh_import_costmaps_logic_pose_ms"] = round(core_ms, 1)
    return out


# --- what a table setting uses ---------------------------------------------------------------


def bench_table_setting_usage(pose_us: dict[str, Any]) -> dict[str, object]:
    """Calls and time of each part in one 4-set PR2 table setting (after a warm-up run).

    The shape functions are timed in place (they take ms); the pose operations are counted and
    multiplied by their per-call medians (a timer around a 10 us call would distort it).
    """
    import spatial_designators.costmaps.functions.raster as raster
    from spatial_designators.scenarios.table_setting import (
        TableSetting,
        TableSettingConfig,
        kitchen_scene,
    )

    def run(seed: int) -> float:
        world = load_scene(kitchen_scene(robot_type="pr2"))
        try:
            t0 = time.perf_counter()
            TableSetting(world, TableSettingConfig(sets=4, seed=seed)).run()
            return time.perf_counter() - t0
        finally:
            world.close()

    run(100)
    scenario_s = statistics.median(run(seed) for seed in range(3))
    calls: dict[str, int] = {}
    spent: dict[str, float] = {}
    originals: list[tuple[Any, str, Any]] = []

    def count(owner: Any, name: str, key: str, timed: bool) -> None:
        original = getattr(owner, name)
        originals.append((owner, name, original))

        def wrapper(*args: Any, **kwargs: Any) -> Any:
            calls[key] = calls.get(key, 0) + 1
            if not timed:
                return original(*args, **kwargs)
            t0 = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                spent[key] = spent.get(key, 0.0) + time.perf_counter() - t0

        setattr(owner, name, wrapper)

    count(PolygonCost, "_mask", "polygon_mask", True)
    count(raster, "dilate_disc", "dilate_disc", True)
    for name in ("__matmul__", "inverse", "transform_point"):
        count(Pose, name, name, False)
    try:
        run(0)
    finally:
        for owner, name, original in reversed(originals):
            setattr(owner, name, original)
    per_call = {
        "__matmul__": pose_us["compose_us"],
        "inverse": pose_us["inverse_us"],
        "transform_point": pose_us["transform_point_us"],
    }
    library_key = {
        "__matmul__": "pinocchio_from_to_pose",
        "inverse": "pinocchio_from_to_pose",
        "transform_point": "pinocchio_from_pose",
    }
    pose_ms = {
        variant: sum(
            calls.get(op, 0) * us[library_key[op] if variant.startswith("pinocchio") else variant]
            for op, us in per_call.items()
        )
        / 1e3
        for variant in ("ours", "ours_without_numpy", "pinocchio_with_conversion")
    }
    return {
        "scenario_ms": round(scenario_s * 1e3, 1),
        "calls": calls,
        "polygon_mask_ms": round(spent.get("polygon_mask", 0.0) * 1e3, 2),
        "dilate_disc_ms": round(spent.get("dilate_disc", 0.0) * 1e3, 2),
        "pose_ops_estimated_ms": {k: round(v, 2) for k, v in pose_ms.items()},
        "pose_ops_share_ours": round(pose_ms["ours"] / (scenario_s * 1e3), 3),
        "pinocchio_saving_share": round(
            (pose_ms["ours"] - pose_ms["pinocchio_with_conversion"]) / (scenario_s * 1e3), 3
        ),
        "without_numpy_saving_share": round(
            (pose_ms["ours"] - pose_ms["ours_without_numpy"]) / (scenario_s * 1e3), 3
        ),
        "dilate_disc_share": round(spent.get("dilate_disc", 0.0) / scenario_s, 3),
        "polygon_mask_share": round(spent.get("polygon_mask", 0.0) / scenario_s, 4),
    }


def main() -> None:
    import tempfile

    # pybullet's warnings to stderr: stdout is pure JSON
    with tempfile.TemporaryDirectory() as tmp, native_output_to_stderr():
        out: dict[str, Any] = {
            "urdf": bench_urdf(Path(tmp)),
            "polygon": bench_polygon(),
            "row_shapes": bench_row_shapes(),
            "disc_dilation": bench_dilation(),
            "pose": bench_pose(),
        }
        out["table_setting_usage"] = bench_table_setting_usage(out["pose"])
        print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
