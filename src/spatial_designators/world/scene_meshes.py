"""The world's bodies as triangle meshes, for viewers: every link's shapes where they are now.

:func:`scene_meshes` reads what the pybullet client holds: each environment, object and the
robot (in its current joint positions), link by link, the visual shapes (or, for a world built
without visual shapes, the collision shapes) as triangle meshes in the shape's own frame, with
the shape's pose in the world and its colour. A link without visual shapes shows its
collision shapes (in grey): what the library collides with is never invisible. Boxes,
cylinders, capsules and spheres are triangulated with trimesh; mesh files are read with trimesh
and scaled.

Frames: pybullet gives a visual shape's frame in its link's URDF frame, and a collision shape's
in the link's inertial frame (checked against a URDF with offset inertial origins). The link
frames come from ``getLinkState`` (``worldLinkFramePosition``) and, for the base link, from
the base's inertial pose and its inertial frame in the link (``getDynamicsInfo``).

The world is read, never changed, holding its lock (``World.lock``): safe from any thread.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pybullet

from ..errors import UnknownNameError
from ..pose import Pose
from ..typing import ContactCategory
from .bodies import BaseFrame

if TYPE_CHECKING:
    from .world import World

log = logging.getLogger(__name__)


_BOX, _SPHERE, _CYLINDER, _MESH, _CAPSULE = (
    pybullet.GEOM_BOX,
    pybullet.GEOM_SPHERE,
    pybullet.GEOM_CYLINDER,
    pybullet.GEOM_MESH,
    pybullet.GEOM_CAPSULE,
)

#: Segments round a cylinder or capsule (a 0.13 m plate: 2 cm edges).
ROUND_SECTIONS = 32


@dataclass(frozen=True, eq=False)
class BodyMesh:
    """One shape of one link, as a triangle mesh.

    Attributes:
        name: ``"<category>/<body>/<link>/<k>"``, unique in a scene (k counts the link's
            shapes from 0).
        category: ``"environment"``, ``"object"`` or ``"robot"``.
        body: The environment's, object's or robot's name.
        link: The URDF link name.
        vertices_in_shape: ``(V, 3)`` float32 vertex positions in the shape's frame, m.
        faces: ``(F, 3)`` uint32 vertex indices, counter-clockwise seen from outside.
        pose_in_world: The shape's frame in the world.
        rgba: Colour, red, green, blue, alpha in [0, 1].

    Compared by identity (it holds arrays).
    """

    name: str
    category: ContactCategory
    body: str
    link: str
    vertices_in_shape: np.ndarray
    faces: np.ndarray
    pose_in_world: Pose
    rgba: tuple[float, float, float, float]

    def vertices_in_world(self) -> np.ndarray:
        """The vertices moved to :attr:`pose_in_world`: ``(V, 3)`` float64, m."""
        rotation = np.asarray(
            pybullet.getMatrixFromQuaternion(self.pose_in_world.orientation), dtype=float
        ).reshape(3, 3)
        return self.vertices_in_shape.astype(float) @ rotation.T + np.asarray(
            self.pose_in_world.position
        )


def scene_meshes(world: World, *, names: Iterable[str] | None = None) -> list[BodyMesh]:
    """Every shape of every body of ``world`` as a :class:`BodyMesh`, in a stable order.

    Environments first, then objects (in the world's order), then the robot. A mesh file that
    cannot be read is left out with a warning in the log (the world loaded it, so this is rare:
    a file changed since); every other shape is always there.

    Args:
        world: The world to read (not changed).
        names: Only these bodies (environment, object or robot names); default all.

    Raises:
        UnknownNameError: a name in ``names`` is no body of the world.
        WorldClosedError: the world is closed.
    """
    wanted = None if names is None else set(names)
    cid = world.client_id
    files: dict[tuple[str, tuple[float, ...]], tuple[np.ndarray, np.ndarray] | None] = {}
    out: list[BodyMesh] = []
    with world.lock:
        entries = sorted(
            world._client.book.bodies.items(),  # the world's own record of its bodies
            key=lambda item: (_ORDER[item[1].category], item[0]),
        )
        if wanted is not None:
            known = {entry.name for _, entry in entries}
            for name in sorted(wanted - known):
                raise UnknownNameError("body", name, known)
        for body, entry in entries:
            if wanted is not None and entry.name not in wanted:
                continue
            frames = _link_frames(cid, body, len(entry.link_names))
            shapes = _shapes(cid, body, world._client.visual_shapes, len(entry.link_names))
            count: dict[int, int] = {}
            for link_index, shape in shapes:
                mesh = _triangulate(shape, files, cid, body, link_index)
                if mesh is None:
                    continue
                k = count.get(link_index, 0)
                count[link_index] = k + 1
                link = entry.link_names[link_index + 1]
                out.append(
                    BodyMesh(
                        name=f"{entry.category}/{entry.name}/{link}/{k}",
                        category=entry.category,
                        body=entry.name,
                        link=link,
                        vertices_in_shape=mesh[0],
                        faces=mesh[1],
                        pose_in_world=frames[link_index] @ shape.pose_in_frame,
                        rgba=shape.rgba,
                    )
                )
    return out


_ORDER: Mapping[str, int] = {"environment": 0, "object": 1, "robot": 2}


@dataclass(frozen=True)
class _Shape:
    geometry: int
    dimensions: tuple[float, ...]
    mesh_file: str
    pose_in_frame: Pose  # in the link frame (visual) or the inertial frame (collision)
    rgba: tuple[float, float, float, float]


def _pose(position: Iterable[float], orientation: Iterable[float]) -> Pose:
    px, py, pz = (float(v) for v in position)
    qx, qy, qz, qw = (float(v) for v in orientation)
    return Pose((px, py, pz), (qx, qy, qz, qw))


def _link_frames(cid: int, body: int, n_links: int) -> dict[int, Pose]:
    """The URDF frame of every link (index -1: the base link) in the world."""
    base = BaseFrame.of(cid, body)
    p, q = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
    inertial_in_link = _pose(base.position_in_link, base.orientation_in_link)
    frames = {-1: _pose(p, q) @ inertial_in_link.inverse()}
    if n_links > 1:
        states = pybullet.getLinkStates(
            body, list(range(n_links - 1)), computeForwardKinematics=True, physicsClientId=cid
        )
        for i, state in enumerate(states):
            frames[i] = _pose(state[4], state[5])
    return frames


def _shapes(cid: int, body: int, visual: bool, n_links: int) -> list[tuple[int, _Shape]]:
    """``(link index, shape)`` pairs: a link's visual shapes, else its collision shapes."""
    out: list[tuple[int, _Shape]] = []
    seen: set[int] = set()
    if visual:
        for v in pybullet.getVisualShapeData(body, physicsClientId=cid):
            rgba = (float(v[7][0]), float(v[7][1]), float(v[7][2]), float(v[7][3]))
            shape = _Shape(int(v[2]), tuple(v[3]), _text(v[4]), _pose(v[5], v[6]), rgba)
            out.append((int(v[1]), shape))
            seen.add(int(v[1]))
    grey = (0.7, 0.7, 0.7, 1.0)
    for link in range(-1, n_links - 1):
        if link in seen:
            continue
        # collision frames are in the inertial frame: move them into the link frame
        inertial = pybullet.getDynamicsInfo(body, link, physicsClientId=cid)
        inertial_in_link = _pose(inertial[3], inertial[4])
        for c in pybullet.getCollisionShapeData(body, link, physicsClientId=cid):
            pose = inertial_in_link @ _pose(c[5], c[6])
            out.append((link, _Shape(int(c[2]), tuple(c[3]), _text(c[4]), pose, grey)))
    out.sort(key=lambda item: item[0])
    return out


def _text(value: bytes | str) -> str:
    return value.decode("utf-8", "replace") if isinstance(value, bytes) else str(value)


def _triangulate(
    shape: _Shape,
    files: dict[tuple[str, tuple[float, ...]], tuple[np.ndarray, np.ndarray] | None],
    cid: int,
    body: int,
    link: int,
) -> tuple[np.ndarray, np.ndarray] | None:
    """The shape's triangles in its own frame; None for a shape without area or file."""
    import trimesh

    d = shape.dimensions
    if shape.geometry == _BOX:
        mesh = trimesh.creation.box(extents=(d[0], d[1], d[2]))
    elif shape.geometry == _SPHERE:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=d[0])
    elif shape.geometry == _CYLINDER:  # pybullet: (length, radius, ...)
        mesh = trimesh.creation.cylinder(radius=d[1], height=d[0], sections=ROUND_SECTIONS)
    elif shape.geometry == _CAPSULE:
        mesh = trimesh.creation.capsule(height=d[0], radius=d[1], count=(ROUND_SECTIONS, 8))
    elif shape.geometry == _MESH:
        if not Path(shape.mesh_file).is_absolute():  # a shape made from vertices (a mesh
            return _hull_of_vertices(cid, body, link)  # type's hull): no file to read
        key = (shape.mesh_file, tuple(float(s) for s in d[:3]))
        if key not in files:
            files[key] = _mesh_file(shape.mesh_file, key[1])
        return files[key]
    else:  # a plane or a heightfield: nothing a viewer of furniture needs
        return None
    return _arrays(mesh.vertices, mesh.faces)


def _hull_of_vertices(cid: int, body: int, link: int) -> tuple[np.ndarray, np.ndarray] | None:
    """The convex hull of a link's collision vertices (pybullet made them from a point list)."""
    import trimesh

    _, vertices = pybullet.getMeshData(body, link, physicsClientId=cid)
    points = np.asarray(vertices, dtype=float).reshape(-1, 3)
    if len(points) < 4:
        return None
    try:
        hull = trimesh.convex.convex_hull(points)
    except Exception as e:  # a flat or degenerate point set
        log.warning("a shape of body %d link %d is left out of the viewer: %s", body, link, e)
        return None
    return _arrays(hull.vertices, hull.faces)


def _arrays(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Read-only float32 vertices and uint32 faces (what a viewer sends)."""
    v = np.array(vertices, dtype=np.float32)
    f = np.array(faces, dtype=np.uint32)
    v.setflags(write=False)
    f.setflags(write=False)
    return v, f


def _mesh_file(path: str, scale: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray] | None:
    import trimesh

    try:
        mesh = trimesh.load(Path(path), force="mesh", process=False)
    except Exception as e:  # trimesh raises many types for a bad file
        log.warning("mesh %s is left out of the viewer: %s", path, e)
        return None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        log.warning("mesh %s is left out of the viewer: no triangles", path)
        return None
    faces = np.asarray(mesh.faces)
    if np.prod(scale) < 0.0:  # a mirroring scale turns the triangles inside out: turn them back
        faces = faces[:, ::-1]
    vertices = np.asarray(mesh.vertices, dtype=float) * np.asarray(scale, dtype=float)
    if not np.all(np.isfinite(vertices)):
        log.warning("mesh %s is left out of the viewer: a vertex is not finite", path)
        return None
    return _arrays(vertices, faces)
