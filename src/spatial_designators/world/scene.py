"""Scene files: a JSON description of an environment, a robot and objects, loaded as a World.

Format (paths are relative to the scene file, or to ``base_dir`` for a dict)::

    {
      "environment": "kitchen" | "path/to/environment.urdf",
      "packages": {"iai_kitchen": "path/to/iai_kitchen"},          (optional)
      "object_types": {"ycb_mug": {"mesh": "025_mug.stl", "mass_kg": 0.2},
                       "crate": {"urdf": "crate.urdf"}},            (optional)
      "containers": ["drawer_link", "sink_area_sink"],              (optional)
      "robot": {"type": "pr2", "base": [x, y, yaw],
                "torso_height_m": 0.2, "joint_positions": {...}},   (optional)
      "objects": [{"name": "plate-1", "type": "plate",
                   "position": [x, y] | [x, y, z], "yaw": 0.0,
                   "surface": "table_surface"}],                    (yaw, surface optional)
      "allow_overlaps": false,                                      (optional)
      "description": "free text"                                    (optional)
    }

``position: [x, y]`` rests the object on the highest surface whose rectangle contains (x, y)
(or on ``surface`` when given); with no surface there it rests on the floor (z = 0).
``[x, y, z]`` puts the object's frame there. ``containers`` names environment links that are
containers for ``(in LINK)`` (a drawer, a sink basin): each must be a link of the environment
whose geometry has an interior (:mod:`.containers`). ``robot.type`` is a type of
:mod:`spatial_designators.robot.specs` (default: the first built-in one);
``torso_height_m`` (m) sets that robot spec's ``torso_joint``, ``joint_positions`` any joint by
its URDF name. Every error is a :class:`SceneFileError` whose
``field`` is the JSON path of the offending value, e.g. ``objects[2].type``.

Hostile files end in that error too, never in a traceback or a hang:

- **encoding**: UTF-8 (a byte-order mark is allowed); UTF-16 and UTF-32 only with a byte-order
  mark. Anything else (Latin-1, UTF-16 without a mark) is refused with the line of the first
  bad byte and the advice to save the file as UTF-8.
- **structure**: JSON nested deeper than :data:`MAX_NESTING` levels (a scene needs 4) and a
  key given twice in one JSON object (at any depth; JSON parsers silently keep the last) are
  refused, naming the line or the key's path.
- **numbers**: a number written with more than :data:`MAX_NUMBER_CHARS` characters, and any
  coordinate beyond :data:`~.geometry.MAX_MODEL_LENGTH_M` or yaw beyond +-1000 rad (also NaN and
  infinities) are refused naming the field.
- **overlaps**: two objects whose collision shapes overlap by more than
  :data:`OVERLAP_TOLERANCE_M` are refused naming both and the penetration depth, unless the
  scene says ``"allow_overlaps": true``; objects that merely touch (resting on each other or
  side by side) are fine.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import rounding
from ..errors import ModelLoadError, SceneFileError, SpatialDesignatorError, UnknownNameError
from .geometry import MAX_MODEL_LENGTH_M
from .scene_json import MAX_NESTING as MAX_NESTING
from .scene_json import MAX_NUMBER_CHARS as MAX_NUMBER_CHARS
from .scene_json import _LongNumber, read_scene_json
from .world import World

MAX_YAW_RAD = 1000.0
"""Yaws (rad) are accepted in ``[-MAX_YAW_RAD, MAX_YAW_RAD]`` (any turn a computation may give;
huge values are refused rather than silently losing their precision)."""

MAX_MASS_KG = 1.0e3
"""The heaviest household object a scene may declare, kg."""

OVERLAP_TOLERANCE_M = 2.0e-3
"""Penetration depth (m) still counted as two objects touching, not overlapping."""

_TOP_KEYS = (
    "environment",
    "packages",
    "object_types",
    "robot",
    "objects",
    "containers",
    "allow_overlaps",
    "description",
)
_OBJECT_KEYS = ("name", "type", "position", "yaw", "surface")
_ROBOT_KEYS = ("type", "base", "torso_height_m", "joint_positions")


def _unknown_keys(data: Mapping[str, Any], allowed: tuple[str, ...], where: str) -> None:
    for key in data:
        if key not in allowed:
            prefix = f"{where}." if where else ""
            raise SceneFileError(f"{prefix}{key}", f"unknown field; known: {', '.join(allowed)}")


def _object(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, dict):
        raise SceneFileError(where, f"must be a JSON object, got {type(value).__name__}")
    return value


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise SceneFileError(where, f"must be a non-empty string, got {value!r}")
    return value


def _number(
    value: Any,
    where: str,
    low: float = -MAX_MODEL_LENGTH_M,
    high: float = MAX_MODEL_LENGTH_M,
) -> float:
    """``value`` as a float in ``[low, high]``; a :class:`SceneFileError` naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, int | float | _LongNumber):
        raise SceneFileError(where, f"must be a number, got {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise SceneFileError(where, f"must be finite, got {value!r}")
    if isinstance(value, _LongNumber) or not low <= value <= high:
        shown = repr(value) if isinstance(value, _LongNumber | float) else _integer_text(value)
        raise SceneFileError(where, f"must be within [{low:g}, {high:g}], got {shown}")
    return float(value)


def _integer_text(value: int) -> str:
    if abs(value) < 10**15:
        return str(value)
    return f"an integer of about {int(value.bit_length() * math.log10(2)) + 1} digits"


def _numbers(value: Any, where: str, lengths: tuple[int, ...]) -> list[float]:
    wanted = " or ".join(str(n) for n in lengths)
    if not isinstance(value, (list, tuple)) or len(value) not in lengths:
        raise SceneFileError(where, f"must be a list of {wanted} numbers, got {_short(value)}")
    return [_number(v, f"{where}[{i}]") for i, v in enumerate(value)]


def _yaw(value: Any, where: str) -> float:
    return _number(value, where, -MAX_YAW_RAD, MAX_YAW_RAD)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _path(value: Any, where: str, base_dir: Path) -> Path:
    path = Path(_string(value, where))
    return path if path.is_absolute() else base_dir / path


def _read(source: str | os.PathLike[str] | Mapping[str, Any]) -> tuple[Mapping[str, Any], Path]:
    if isinstance(source, Mapping):
        return source, Path.cwd()
    path = Path(source)
    return read_scene_json(path), path.resolve().parent


def load_scene(
    source: str | os.PathLike[str] | Mapping[str, Any],
    base_dir: str | os.PathLike[str] | None = None,
    *,
    visual_shapes: bool = True,
) -> World:
    """Build a :class:`World` from a scene file path or an already parsed dict.

    Args:
        source: The JSON file, or its content as a dict.
        base_dir: Folder that relative paths are relative to (default: the file's folder, or
            the working directory for a dict).
        visual_shapes: Passed to :class:`World`.

    Raises:
        SceneFileError: the file is unreadable or a field is wrong; ``field`` names it.
    """
    data, default_dir = _read(source)
    data = _object(data, "scene")
    root = Path(base_dir) if base_dir is not None else default_dir
    _unknown_keys(data, _TOP_KEYS, "")
    if not isinstance(data.get("description", ""), str):
        raise SceneFileError("description", f"must be a string, got {_short(data['description'])}")
    if "environment" not in data:
        raise SceneFileError("environment", "missing field ('kitchen' or a URDF path)")
    packages = {
        _string(k, "packages"): str(_path(v, f"packages.{k}", root))
        for k, v in _object(data.get("packages", {}), "packages").items()
    }
    world = World(visual_shapes=visual_shapes)
    try:
        _environment(world, data["environment"], packages, root)
        _containers(world, data.get("containers", []))
        _object_types(world, _object(data.get("object_types", {}), "object_types"), root)
        if data.get("robot") is not None:
            _robot(world, _object(data["robot"], "robot"))
        objects = data.get("objects", [])
        if not isinstance(objects, list):
            raise SceneFileError("objects", f"must be a list, got {type(objects).__name__}")
        for i, entry in enumerate(objects):
            _add_object(world, _object(entry, f"objects[{i}]"), f"objects[{i}]")
        allow_overlaps = data.get("allow_overlaps", False)
        if not isinstance(allow_overlaps, bool):
            raise SceneFileError("allow_overlaps", f"must be true or false, got {allow_overlaps!r}")
        if not allow_overlaps:
            check_overlaps(world)
    except BaseException:
        world.close()
        raise
    return world


def _environment(world: World, value: Any, packages: dict[str, str], root: Path) -> None:
    name = _string(value, "environment")
    if name != "kitchen":
        path = _path(name, "environment", root)
        if not path.is_file():
            raise SceneFileError(
                "environment",
                f"unknown environment '{name}'; known: kitchen, or a URDF file (no file {path})",
            )
    try:
        world.add_environment(name if name == "kitchen" else path, packages)
    except ModelLoadError as e:
        raise SceneFileError("environment", str(e)) from e


def _containers(world: World, value: Any) -> None:
    """Declare the scene's container links (:func:`.containers.declare_container_links`)."""
    from .containers import declare_container_links

    if not isinstance(value, list):
        raise SceneFileError("containers", f"must be a list of link names, got {_short(value)}")
    for i, name in enumerate(value):
        where = f"containers[{i}]"
        link = _string(name, where)
        try:
            declare_container_links(world, [link])
        except SpatialDesignatorError as e:
            raise SceneFileError(where, str(e)) from e


_TYPE_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")


def _object_types(world: World, types: Mapping[str, Any], root: Path) -> None:
    for name, spec in types.items():
        where = f"object_types.{name}"
        if not _TYPE_NAME.match(name):
            raise SceneFileError(
                where, "type names must start with a letter and hold only letters, digits, _ and -"
            )
        spec = _object(spec, where)
        _unknown_keys(spec, ("urdf", "mesh", "mass_kg", "scale"), where)
        try:
            if "urdf" in spec:
                world.object_types.register_urdf(name, _path(spec["urdf"], f"{where}.urdf", root))
            elif "mesh" in spec:
                world.object_types.register_mesh(
                    name,
                    _path(spec["mesh"], f"{where}.mesh", root),
                    mass_kg=_positive(spec.get("mass_kg", 0.1), f"{where}.mass_kg", MAX_MASS_KG),
                    scale=_positive(spec.get("scale", 1.0), f"{where}.scale", MAX_MODEL_LENGTH_M),
                )
            else:
                raise SceneFileError(where, "needs a 'urdf' or a 'mesh' file")
            world.object_types.shape(name)  # read and check the model now, not at first use
        except SceneFileError:
            raise
        except SpatialDesignatorError as e:
            raise SceneFileError(where, str(e)) from e


def _positive(value: Any, where: str, high: float) -> float:
    v = _number(value, where, 0.0, high)
    if v <= 0.0:
        raise SceneFileError(where, f"must be > 0, got {v!r}")
    return v


def _robot(world: World, spec: Mapping[str, Any]) -> None:
    """Add the scene's robot; its type and torso joint come from the robot package's specs."""
    from ..robot.specs import ROBOT_TYPES, robot_spec  # the robot package knows the types

    _unknown_keys(spec, _ROBOT_KEYS, "robot")
    robot_type = _string(spec.get("type", ROBOT_TYPES[0]), "robot.type")
    try:
        torso_joint = robot_spec(robot_type).torso_joint
    except UnknownNameError as e:
        raise SceneFileError("robot.type", str(e)) from e
    if "base" not in spec:
        raise SceneFileError("robot.base", "missing field ([x, y, yaw])")
    base = spec["base"]
    if not isinstance(base, (list, tuple)) or len(base) != 3:
        raise SceneFileError("robot.base", f"must be a list of 3 numbers, got {_short(base)}")
    x, y = (_number(base[i], f"robot.base[{i}]") for i in (0, 1))
    yaw = _yaw(base[2], "robot.base[2]")
    joints = {
        _string(k, "robot.joint_positions"): _number(v, f"robot.joint_positions.{k}")
        for k, v in _object(spec.get("joint_positions", {}), "robot.joint_positions").items()
    }
    positions = dict(joints)
    torso = spec.get("torso_height_m")
    if torso is not None:  # the torso joint of the robot's spec, m
        positions[torso_joint] = _number(torso, "robot.torso_height_m")
    try:
        world.add_robot(robot_type, base=(x, y, yaw), joint_positions=positions)
    except SceneFileError:
        raise
    except SpatialDesignatorError as e:
        field = "robot.joint_positions" if joints else "robot"
        raise SceneFileError(field, str(e)) from e


def _add_object(world: World, spec: Mapping[str, Any], where: str) -> None:
    _unknown_keys(spec, _OBJECT_KEYS, where)
    for key in ("name", "type", "position"):
        if key not in spec:
            raise SceneFileError(f"{where}.{key}", "missing field")
    name = _string(spec["name"], f"{where}.name")
    if name in world.object_names:
        raise SceneFileError(f"{where}.name", f"duplicate object name '{name}'")
    type_name = _string(spec["type"], f"{where}.type")
    if type_name not in world.object_types:
        message = str(UnknownNameError("type", type_name, world.object_types.names))
        raise SceneFileError(f"{where}.type", message)
    position = _numbers(spec["position"], f"{where}.position", (2, 3))
    yaw = _yaw(spec.get("yaw", 0.0), f"{where}.yaw")
    surface = spec.get("surface")
    if surface is not None:
        surface = _string(surface, f"{where}.surface")
        if surface not in world.surfaces:
            message = str(UnknownNameError("surface", surface, world.surfaces))
            raise SceneFileError(f"{where}.surface", message)
    try:
        world.add_object(name, type_name, position, yaw_rad=yaw, surface=surface)
    except ModelLoadError as e:
        raise SceneFileError(f"{where}.type", str(e)) from e


def check_overlaps(world: World, tolerance_m: float = OVERLAP_TOLERANCE_M) -> None:
    """Refuse a world in which two household objects overlap by more than ``tolerance_m``.

    Objects that touch (resting on each other, side by side: penetration up to ``tolerance_m``,
    m) are fine. The field named is the later object's, ``objects[j]`` in scene order.

    Raises:
        SceneFileError: naming both objects and the penetration depth (m).
    """
    names = world.object_names
    index = {n: i for i, n in enumerate(names)}
    for i, name in enumerate(names):
        report = world.contacts(name, penetration_tolerance_m=tolerance_m)
        for contact in report.penetrating("object"):
            j = index.get(contact.body)
            if j is None or j <= i:
                continue
            raise SceneFileError(
                f"objects[{j}]",
                f"'{contact.body}' overlaps '{name}' (objects[{i}]) by "
                f"{-contact.distance_m:.3f} m (penetration depth; objects may touch, up to "
                f'{tolerance_m * 1e3:g} mm); move them apart, or set "allow_overlaps": true',
            )


def scene_summary(world: World) -> dict[str, Any]:
    """Describe the world's surfaces, objects and robot as JSON-ready data.

        Returns ``{"surfaces": [{"name", "center": [x, y], "yaw", "size": [sx, sy], "top_z",
        "shape", "vertex_count", "area", "height", "level", "outline", "holes"}],
        "objects": [{"name", "type", "position": [x, y, z], "orientation": [qx, qy, qz, qw],
        "yaw", "aabb": [[xmin, ymin, zmin], [xmax, ymax, zmax]]}], "robot": {"type": "pr2",
        "base": [x, y, yaw]} | None}``: world frame, metres, radians; a surface's size is along
        its own x and y, its yaw that frame's rotation about z (for a region that is not a box,
    its minimum-area bounding rectangle). ``shape`` is ``"box"``, ``"disc"``, ``"union"`` or
    ``"mesh"``; ``vertex_count`` counts the vertices of all rings; ``area`` is in m^2 (holes
    excluded); ``height`` is the top's z (m); ``level`` is 0 for the lowest surface under the same
    footprint, 1 for the next up; ``outline`` and ``holes`` are the region's rings, each
    ``[[x, y], ...]`` counter-clockwise for an outline (several for a region in parts). Lengths
    are rounded to 0.1 mm, angles and quaternions to 1e-6, areas to 1e-8 m^2
    (:mod:`spatial_designators.rounding`).
    """
    surfaces = [
        {
            "name": s.name,
            "center": rounding.lengths(s.center_xy_in_world),
            "yaw": rounding.radians(s.yaw_rad),
            "size": rounding.lengths(s.size_xy_m),
            "top_z": rounding.metres(s.top_z_m),
            "shape": s.shape,
            "vertex_count": s.region.vertex_count,
            "area": rounding.square_metres(s.region.area_m2),
            "height": rounding.metres(s.top_z_m),
            "level": s.level,
            "outline": [[rounding.lengths(p) for p in ring] for ring in s.region.exteriors_xy()],
            "holes": [[rounding.lengths(p) for p in ring] for ring in s.region.holes_xy()],
        }
        for s in world.surfaces.values()
    ]
    objects = []
    for name in world.object_names:
        o = world.object(name)
        objects.append(
            {
                "name": name,
                "type": o.type,
                "position": rounding.lengths(o.pose_in_world.position),
                "orientation": rounding.quaternion(o.pose_in_world.orientation),
                "yaw": rounding.radians(o.pose_in_world.yaw),
                "aabb": [
                    rounding.lengths(o.aabb_in_world.min_m),
                    rounding.lengths(o.aabb_in_world.max_m),
                ],
            }
        )
    robot = None
    if world.robot is not None:
        robot = {"type": world.robot.type, "base": rounding.base_pose(world.robot_base)}
    return {"surfaces": surfaces, "objects": objects, "robot": robot}
