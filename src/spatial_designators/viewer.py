"""An interactive 3D viewer in the browser, on viser (the optional extra ``[viewer]``).

:func:`viewer_scene` gathers what is shown, without viser: every body of the world as meshes
(the robot in its current joints), a designator's merged costmap as a coloured height field over
its support, and its solutions (the chain's first ``n``) as frames, each with the placed
object's shape at that pose. :class:`Viewer` sends such a scene to a viser server and adds a
slider that steps through the solution chain::

    with load_scene("scene.json") as world:
        viewer = world.show("((left-of plate-1) (near plate-1) (for fork-1))")
        print(viewer.url)  # open it in a browser
        viewer.wait()  # until Ctrl-C (or viewer.close() from another thread)

The command line does the same: ``spatial-designators view SCENE [DESIGNATOR] [--port P]``.

Node names (viser scene paths): ``/world/<category>/<body>/<link>/<k>`` for the bodies
(:func:`~spatial_designators.world.scene_meshes.scene_meshes`), ``/costmap`` for the height
field, ``/solutions/<i>`` (i from 1) for the solution frames, ``/selected/<k>`` for the placed
object's shapes at the selected solution and ``/selected/label``.

Threads: a :class:`Viewer` may be used from any thread; its slider callback runs in viser's
thread and only moves nodes of the scene it was given (the world is never touched after
:func:`viewer_scene` returns). :func:`viewer_scene` reads the world holding its lock.
"""

from __future__ import annotations

import contextlib
import logging
import math
import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import DesignatorResolutionError, InvalidInputError, SpatialDesignatorError
from .pose import Pose, rotation_matrix
from .typing import Vector3
from .world.scene_meshes import BodyMesh, scene_meshes

if TYPE_CHECKING:
    from .costmaps import LocationCostmap
    from .designators.designator import LocationDesignator
    from .reasoner import Placement, SpatialReasoner
    from .world import World

log = logging.getLogger(__name__)

#: Height of the costmap's largest value above its base, m.
HEIGHT_FIELD_M = 0.15

#: Cells of the height field along its longer side at most (coarser costmaps are kept as they
#: are; finer ones are max-pooled so a peak is never lost).
HEIGHT_FIELD_CELLS = 240

#: The costmap floats this far above the support top, m (so it is not hidden in the table).
HEIGHT_FIELD_LIFT_M = 0.005

#: Length of a solution frame's axes, m (the selected one is drawn twice as long).
FRAME_AXES_M = 0.06

#: The default port, as viser's.
DEFAULT_PORT = 8080


class ViewerUnavailableError(SpatialDesignatorError):
    """The optional viewer extra (viser) is not installed."""


@dataclass(frozen=True, eq=False)
class HeightField:
    """A costmap as a coloured triangle mesh: value -> height and colour (inferno).

    Attributes:
        vertices_in_world: ``(V, 3)`` float32, m: cell centres, z = base + value / peak *
            :data:`HEIGHT_FIELD_M`.
        faces: ``(F, 3)`` uint32: two triangles per square of four cell centres of which one
            at least has a value > 0.
        colors: ``(V, 3)`` uint8 RGB per vertex.
        peak: The costmap's largest value.
        base_z_m: The height of value 0, m.
    """

    vertices_in_world: np.ndarray
    faces: np.ndarray
    colors: np.ndarray
    peak: float
    base_z_m: float


@dataclass(frozen=True, eq=False)
class ViewerScene:
    """Everything a viewer shows (see the module docstring); plain data, no viser.

    Attributes:
        meshes: The world's bodies.
        caption: What the scene shows: the designator's text, or the world's repr.
        costmap: The designator's merged costmap, or None.
        solutions: The solutions' poses, in chain order.
        supports: Each solution's support (a surface, object or container name, or None).
        placed: The placed object's shapes in its own frame (empty when its type has no
            geometry in the world).
        note: Why there is no costmap or solution, or "".
        camera_look_at: Where the browser's camera looks first, m.
        camera_position: Where it stands first, m: beyond the solutions' support (or the
            scene) as seen from the robot, above it, so the robot is never in front.
    """

    meshes: tuple[BodyMesh, ...]
    caption: str
    costmap: HeightField | None = None
    solutions: tuple[Pose, ...] = ()
    supports: tuple[str | None, ...] = ()
    placed: tuple[BodyMesh, ...] = ()
    note: str = ""
    camera_look_at: Vector3 = (0.0, 0.0, 0.0)
    camera_position: Vector3 = (3.0, -3.0, 3.0)

    def body_names(self) -> list[str]:
        """The names of the bodies shown (environments, objects, the robot), in order."""
        return list(dict.fromkeys(m.body for m in self.meshes))


def viewer_scene(
    world: World,
    designator: str | LocationDesignator | None = None,
    *,
    n: int = 10,
    seed: int = 0,
    reasoner: SpatialReasoner | None = None,
) -> ViewerScene:
    """Gather what a viewer shows of ``world`` and, optionally, a designator (world unchanged).

    Args:
        world: The scene.
        designator: A location designator (text or object) whose costmap and solutions are
            shown, or None for the world alone.
        n: Solutions of the chain to show, 1 to the reasoner's maximum.
        seed: Seed of the resolution (a reasoner made here; ignored with ``reasoner``).
        reasoner: The reasoner to resolve with (default: a new one on ``world``).

    Raises:
        InvalidInputError: a malformed designator or bad ``n`` (as
            :meth:`SpatialReasoner.resolve <spatial_designators.reasoner.SpatialReasoner.resolve>`).
            A designator without a solution or a costmap is not an error: the scene then has
            what could be computed and :attr:`ViewerScene.note` says why the rest is missing.
    """
    with world.lock:
        meshes = tuple(scene_meshes(world))
        if designator is None:
            look_at, position = _camera(world, None)
            return ViewerScene(
                meshes, caption=repr(world), camera_look_at=look_at, camera_position=position
            )
        if reasoner is None:
            from .reasoner import SpatialReasoner

            reasoner = SpatialReasoner(world, seed=seed)
        elif reasoner.world is not world:
            raise InvalidInputError("the reasoner works on another world than the one shown")
        desig = reasoner.location(designator) if isinstance(designator, str) else designator
        notes: list[str] = []
        costmap = None
        try:
            costmap = reasoner.costmap(designator)
        except DesignatorResolutionError as e:
            notes.append(f"no costmap: {e}")
        solutions: Sequence[Placement] = ()
        try:
            solutions = reasoner.resolve(designator, n=n).solutions
        except DesignatorResolutionError as e:
            notes.append(f"no solution: {e}")
        poses = tuple(p.pose_in_world for p in solutions)
        placed = _placed_shapes(world, desig)
        field = None
        if costmap is not None:
            field = height_field(costmap, _base_z(world, costmap, poses, placed))
        look_at, position = _camera(world, poses[0] if poses else _peak(field))
        return ViewerScene(
            meshes,
            caption=desig.description_text(),
            costmap=field,
            solutions=poses,
            supports=tuple(p.support for p in solutions),
            placed=placed,
            note="; ".join(notes),
            camera_look_at=look_at,
            camera_position=position,
        )


def _peak(field: HeightField | None) -> Vector3 | None:
    """The highest vertex of the height field (its best cell), or None."""
    if field is None:
        return None
    x, y, z = (float(v) for v in field.vertices_in_world[np.argmax(field.vertices_in_world[:, 2])])
    return (x, y, z)


def _camera(world: World, target: Pose | Vector3 | None) -> tuple[Vector3, Vector3]:
    """The first camera: at ``target``'s surface (or the whole scene) from beyond the robot.

    It looks at the centre of the surface under ``target`` (without one: of the scene's
    surfaces, objects and robot) from the side away from the robot's base, 40 degrees down,
    far enough back to see the whole surface (at least 1 m).
    """
    from .scenarios.figures import world_bounds
    from .scenarios.pictures import surface_bounds

    point = target.position if isinstance(target, Pose) else target
    surface = None if point is None else world.surface_below(point[0], point[1], point[2] + 0.02)
    if surface is not None:
        xmin, ymin, xmax, ymax = surface_bounds(surface)
        z = float(surface.top_z_m)
    else:
        bounds = world_bounds(world) or (-1.0, -1.0, 1.0, 1.0)
        xmin, ymin, xmax, ymax = bounds
        z = 0.0 if point is None else float(point[2])
    cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    away = (0.0, -1.0)
    if world.robot is not None:
        rx, ry, _ = world.robot_base
        dx, dy = cx - rx, cy - ry
        if math.hypot(dx, dy) > 1e-6:
            away = (dx / math.hypot(dx, dy), dy / math.hypot(dx, dy))
    distance = max(1.0, 1.1 * math.hypot(xmax - xmin, ymax - ymin))
    pitch = math.radians(40.0)
    horizontal, up = distance * math.cos(pitch), distance * math.sin(pitch)
    return (cx, cy, z), (cx + away[0] * horizontal, cy + away[1] * horizontal, z + up)


def height_field(costmap: LocationCostmap, base_z_m: float = 0.0) -> HeightField | None:
    """The costmap's window as a :class:`HeightField`; None when it is zero everywhere.

    Each axis is max-pooled to at most :data:`HEIGHT_FIELD_CELLS` cells (a peak is never
    lost), and a ring of zeros is added round the window, so a window one cell wide has faces.

    Args:
        costmap: The costmap (its matrix is computed if needed).
        base_z_m: The height of value 0, m (the top the objects rest on; default the floor).
    """
    import cv2

    values = np.asarray(costmap.window_matrix, dtype=np.float32)
    peak = float(values.max()) if values.size else 0.0
    if not (peak > 0.0 and math.isfinite(peak)):
        return None
    window = costmap.window
    res = window.resolution_m
    axes = []
    for axis, centres in ((0, window.ys), (1, window.xs)):
        n = values.shape[axis]
        step = max(1, -(-n // HEIGHT_FIELD_CELLS))
        blocks = -(-n // step)
        if step > 1:  # max-pool blocks of step cells along this axis
            pad = [(0, 0), (0, 0)]
            pad[axis] = (0, blocks * step - n)
            padded = np.pad(values, pad)
            shape = (
                (blocks, step, values.shape[1]) if axis == 0 else (values.shape[0], blocks, step)
            )
            values = padded.reshape(shape).max(axis=axis + 1)
        first = float(centres[0])
        mid = first + (np.arange(blocks) * step + 0.5 * (step - 1)) * res
        axes.append(np.concatenate([[mid[0] - step * res], mid, [mid[-1] + step * res]]))
    values = np.pad(values, 1)  # the ring of zeros
    ys, xs = axes
    rows, cols = values.shape
    gx, gy = np.meshgrid(xs, ys)
    gz = base_z_m + HEIGHT_FIELD_LIFT_M + values / peak * HEIGHT_FIELD_M
    vertices = np.stack([gx, gy, gz], axis=-1).reshape(-1, 3).astype(np.float32)
    level = cv2.convertScaleAbs(values, alpha=255.0 / peak)
    colors = cv2.applyColorMap(level, cv2.COLORMAP_INFERNO)[:, :, ::-1].reshape(-1, 3)
    idx = np.arange(rows * cols, dtype=np.uint32).reshape(rows, cols)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    v = values.ravel()
    keep = (v[a] > 0) | (v[b] > 0) | (v[c] > 0) | (v[d] > 0)
    a, b, c, d = a[keep], b[keep], c[keep], d[keep]
    faces = np.concatenate([np.stack([a, b, d], 1), np.stack([a, d, c], 1)]).astype(np.uint32)
    return HeightField(vertices, faces, np.ascontiguousarray(colors), peak, float(base_z_m))


def _base_z(
    world: World,
    costmap: LocationCostmap,
    poses: Sequence[Pose],
    placed: Sequence[BodyMesh],
) -> float:
    """The height of the costmap's value 0: the top the solutions rest on, m.

    The lowest point of the placed object's shapes at the solutions; without its shapes, the
    top of the surface under the first solution; without a solution, the top of the surface
    under the costmap's best cell (else 0, the floor). Not a pose's height: an object's frame
    is often at its centre, above the table.
    """
    if poses and placed:
        return min(
            float((pose @ shape.pose_in_world).position[2] + _lowest_z(shape, pose))
            for pose in poses
            for shape in placed
        )
    if poses:
        x, y, z = poses[0].position
    else:
        values = costmap.window_matrix
        if values.size == 0:
            return 0.0
        r, c = np.unravel_index(int(np.argmax(values)), values.shape)
        x, y, z = float(costmap.window.xs[c]), float(costmap.window.ys[r]), math.inf
    surface = world.surface_below(x, y, z + 0.02)
    if surface is not None:
        return float(surface.top_z_m)
    return float(z) if poses else 0.0


def _lowest_z(shape: BodyMesh, pose: Pose) -> float:
    """The lowest vertex of ``shape`` with the object at ``pose``, below the shape's frame, m."""
    rotation = rotation_matrix((pose @ shape.pose_in_world).orientation)
    return float((shape.vertices_in_shape.astype(float) @ rotation[2]).min())


def _placed_shapes(world: World, designator: LocationDesignator) -> tuple[BodyMesh, ...]:
    """The shapes of the designator's ``(for OBJ)`` in OBJ's frame; () without geometry."""
    from .relations.context import type_from_name
    from .world import World as WorldClass

    name = designator.get("for")
    if name is None:
        return ()
    name = str(name)
    given = designator.get("type")
    if name in world.object_names:
        type_name = world.object_type(name)
    else:
        type_name = str(given) if given is not None else type_from_name(name)
    if type_name not in world.object_types:
        return ()
    # a throw-away world holding just the object at the origin: its shapes in its own frame
    with WorldClass(object_types=world.object_types, visual_shapes=world.visual_shapes) as alone:
        alone.add_object(name, type_name, Pose())
        return tuple(scene_meshes(alone, names=[name]))


class Viewer:
    """A viser server showing a :class:`ViewerScene` (see the module docstring).

    Start it with :meth:`World.show() <spatial_designators.world.World.show>`, the command
    ``spatial-designators view``, or directly; stop it with :meth:`close` (or a ``with``
    block). Safe to use from several threads.
    """

    def __init__(
        self, scene: ViewerScene, *, host: str = "127.0.0.1", port: int = DEFAULT_PORT
    ) -> None:
        """Start the server on ``host``:``port`` and send the scene.

        Args:
            scene: What to show.
            host: The interface to listen on (``"0.0.0.0"``: every interface).
            port: The TCP port, 0 for a free one; when it is taken, viser takes the next free
                one (:attr:`port` and :attr:`url` say which).

        Raises:
            ViewerUnavailableError: viser is not installed.
            InvalidInputError: a port outside 0..65535.
        """
        if isinstance(port, bool) or not (isinstance(port, int) and 0 <= port <= 65535):
            raise InvalidInputError(f"port must be an integer in 0..65535, got {port!r}")
        viser = import_viser()
        port = free_port(host, port)
        self.scene = scene
        self._closed = threading.Event()
        self._lock = threading.RLock()
        self._handles: dict[str, Any] = {}
        self._slider: Any = None
        self._selected = 0
        with _quiet():  # viser prints a banner with rich; the caller prints the URL it wants
            self._server = viser.ViserServer(host=host, port=port, verbose=False)
        try:
            self._send()
        except BaseException:
            self.close()
            raise

    @property
    def port(self) -> int:
        """The TCP port the server listens on."""
        return int(self._server.get_port())

    @property
    def url(self) -> str:
        """The address to open in a browser."""
        host = self._server.get_host()
        shown = "localhost" if host in ("127.0.0.1", "0.0.0.0", "::", "") else host
        if ":" in shown:  # an IPv6 address
            shown = f"[{shown}]"
        return f"http://{shown}:{self.port}"

    @property
    def node_names(self) -> list[str]:
        """The names of the scene nodes sent to viser, in the order they were sent."""
        with self._lock:
            return list(self._handles)

    def node_pose(self, name: str) -> Pose:
        """Where the scene node ``name`` (one of :attr:`node_names`) is now, in the world.

        Raises:
            UnknownNameError: no node has that name.
        """
        from .errors import UnknownNameError

        with self._lock:
            handle = self._handles.get(name)
            if handle is None:
                raise UnknownNameError("viewer node", name, self._handles)
            (px, py, pz), (w, x, y, z) = handle.position, handle.wxyz
        return Pose((float(px), float(py), float(pz)), (float(x), float(y), float(z), float(w)))

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called."""
        return self._closed.is_set()

    def select(self, index: int) -> None:
        """Show solution ``index`` (from 1) as the selected one (the slider does the same).

        Raises:
            InvalidInputError: there is no such solution, or the viewer is closed.
        """
        import operator

        count = len(self.scene.solutions)
        try:
            number = None if isinstance(index, bool) else operator.index(index)
        except TypeError:
            number = None
        if number is None or not 1 <= number <= count:
            raise InvalidInputError(f"solution index must be in 1..{count}, got {index!r}")
        index = number
        with self._lock:
            if self.closed:
                raise InvalidInputError("the viewer is closed")
            if index == self._selected:
                return
            self._selected = index
            pose = self.scene.solutions[index - 1]
            for k, shape in enumerate(self.scene.placed):
                handle = self._handles.get(f"/selected/{k}")
                if handle is not None:
                    at = pose @ shape.pose_in_world
                    handle.position, handle.wxyz = at.position, _wxyz(at)
            label = self._handles.get("/selected/label")
            if label is not None:
                label.position = (pose.position[0], pose.position[1], pose.position[2] + 0.08)
                label.text = self._label(index)
            for i in range(1, count + 1):
                frame = self._handles.get(f"/solutions/{i}")
                if frame is not None:
                    frame.axes_length = FRAME_AXES_M * (2.0 if i == index else 1.0)
            if self._slider is not None and int(self._slider.value) != index:
                self._slider.value = index  # every browser shows the same selection

    def wait(self, timeout_s: float | None = None) -> bool:
        """Block until :meth:`close` (from another thread) or ``timeout_s``; True if closed.

        Ctrl-C raises ``KeyboardInterrupt`` here as usual (the server keeps running until
        :meth:`close`; a ``with`` block closes it).
        """
        return self._closed.wait(timeout_s)

    def close(self) -> None:
        """Stop the server (idempotent); browsers lose the connection."""
        with self._lock:  # a select() in progress ends first; later ones see the flag
            if self._closed.is_set():
                return
            self._closed.set()
        with _quiet():  # outside the lock: stopping waits for viser's callbacks
            self._server.stop()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self.closed else self.url
        return (
            f"<Viewer {state}: {len(self.scene.body_names())} bodies, "
            f"{len(self.scene.solutions)} solution(s)>"
        )

    def _repr_html_(self) -> str:
        """In Jupyter: the viewer in an iframe (a link once it is closed)."""
        from html import escape

        if self.closed:
            return f"<p>{escape(repr(self))}</p>"
        url = escape(self.url, quote=True)
        return (
            f'<iframe src="{url}" width="100%" height="520" style="border:none"></iframe>'
            f'<p><a href="{url}" target="_blank">{url}</a></p>'
        )

    # --- sending --------------------------------------------------------------------------

    def _add(self, name: str, handle: Any) -> None:
        self._handles[name] = handle

    def _label(self, index: int) -> str:
        support = self.scene.supports[index - 1] if self.scene.supports else None
        x, y, z = self.scene.solutions[index - 1].position
        on = f" on {support}" if support else ""
        return f"{index}: ({x:+.3f}, {y:+.3f}, {z:+.3f}) m{on}"

    def _send(self) -> None:
        import trimesh

        server, scene = self._server, self.scene
        with self._lock:
            server.scene.set_up_direction("+z")
            camera = server.initial_camera
            camera.up = (0.0, 0.0, 1.0)
            camera.position = scene.camera_position
            camera.look_at = scene.camera_look_at
            for mesh in scene.meshes:
                name = f"/world/{mesh.name}"
                self._add(name, _add_mesh(server, name, mesh, mesh.pose_in_world))
            if scene.costmap is not None:
                field = scene.costmap
                tri = trimesh.Trimesh(
                    field.vertices_in_world, field.faces, vertex_colors=field.colors, process=False
                )
                self._add("/costmap", server.scene.add_mesh_trimesh("/costmap", tri))
            for i, pose in enumerate(scene.solutions, 1):
                name = f"/solutions/{i}"
                frame = server.scene.add_frame(
                    name,
                    axes_length=FRAME_AXES_M,
                    axes_radius=0.004,
                    position=pose.position,
                    wxyz=_wxyz(pose),
                )
                self._add(name, frame)
            if scene.solutions:
                first = scene.solutions[0]
                for k, shape in enumerate(scene.placed):
                    name = f"/selected/{k}"
                    at = first @ shape.pose_in_world
                    self._add(name, _add_mesh(server, name, shape, at, opacity=0.6))
                self._add(
                    "/selected/label",
                    server.scene.add_label("/selected/label", self._label(1)),
                )
            self._gui()
        if scene.solutions:
            self.select(1)

    def _gui(self) -> None:
        server, scene = self._server, self.scene
        text = f"**{_markdown(scene.caption)}**"
        if scene.costmap is not None:
            text += f"\n\nCostmap: height and colour = value (peak {scene.costmap.peak:.3g})."
        if scene.note:
            text += f"\n\n{_markdown(scene.note)}"
        server.gui.add_markdown(text)
        count = len(scene.solutions)
        if count > 1:
            slider = server.gui.add_slider("solution", min=1, max=count, step=1, initial_value=1)
            self._slider = slider

            @slider.on_update
            def _(_event: Any) -> None:
                with contextlib.suppress(InvalidInputError):
                    self.select(int(slider.value))


def import_viser() -> Any:
    """The viser module; :class:`ViewerUnavailableError` when the extra is not installed."""
    try:
        import viser
    except ImportError as e:
        raise ViewerUnavailableError(
            "the viewer needs viser: pip install 'spatial_designators[viewer]'"
        ) from e
    return viser


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Keep viser's own prints (its banner, "Server stopped") off the terminal.

    viser prints with rich's global console, from this thread and its server thread: that
    console is made quiet meanwhile, not ``sys.stdout`` redirected, so what other code prints
    is untouched.
    """
    import rich

    console = rich.get_console()
    before = console.quiet
    console.quiet = True
    try:
        yield
    finally:
        console.quiet = before


def free_port(host: str, port: int) -> int:
    """``port`` if ``host`` can listen on it, else the next free port (0: leave it to the OS).

    Checked here because viser, when it cannot listen, waits for its server thread forever.

    Raises:
        InvalidInputError: the host is not a name or address of this machine, or no port from
            ``port`` to 65535 is free.
    """
    import errno
    import socket

    if not isinstance(host, str) or not host:
        raise InvalidInputError(f"host must be a host name or address, got {host!r}")
    try:
        family, kind, proto, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
    except (socket.gaierror, UnicodeError, OverflowError) as e:
        raise InvalidInputError(f"cannot listen on {host!r}: {e}") from None
    for candidate in range(port, 65536) if port else (0,):
        try:
            with socket.socket(family, kind, proto) as probe:
                probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
                probe.bind((address[0], candidate, *address[2:]))
            return candidate
        except OSError as e:
            if e.errno != errno.EADDRINUSE:
                raise InvalidInputError(
                    f"cannot listen on {host}:{candidate}: {e.strerror or e}"
                ) from None
    raise InvalidInputError(f"no free port on {host} from {port} to 65535")


def _wxyz(pose: Pose) -> tuple[float, float, float, float]:
    """The quaternion in viser's order (w, x, y, z) from ours (x, y, z, w)."""
    x, y, z, w = pose.orientation
    return (w, x, y, z)


def _add_mesh(
    server: Any, name: str, mesh: BodyMesh, pose: Pose, opacity: float | None = None
) -> Any:
    r, g, b, a = mesh.rgba
    rgb = (round(255 * r), round(255 * g), round(255 * b))
    alpha = a if opacity is None else opacity * a
    return server.scene.add_mesh_simple(
        name,
        mesh.vertices_in_shape,
        mesh.faces,
        color=rgb,
        opacity=None if alpha >= 1.0 else alpha,
        position=pose.position,
        wxyz=_wxyz(pose),
    )


def _markdown(text: str) -> str:
    """``text`` with markdown's special characters escaped."""
    return "".join("\\" + c if c in "\\`*_{}[]()#+-.!|<>" else c for c in text)
