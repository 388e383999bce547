"""Scene files: a JSON description of an environment, a robot and objects, loaded as a World.

Format (paths are relative to the scene file, or to ``base_dir`` for a dict)::

    {
      "environment": "kitchen" | "path/to/environment.urdf",
      "packages": {"iai_kitchen": "path/to/iai_kitchen"},          (optional)
      "object_types": {"ycb_mug": {"mesh": "025_mug.stl", "mass_kg": 0.2},
                       "tray": {"urdf": "tray.urdf"}},              (optional)
      "robot": {"type": "pr2", "base": [x, y, yaw],
                "torso_height_m": 0.2, "joint_positions": {...}},   (optional)
      "objects": [{"name": "plate-1", "type": "plate",
                   "position": [x, y] | [x, y, z], "yaw": 0.0,
                   "surface": "table_surface"}],                    (yaw, surface optional)
      "description": "free text"                                    (optional)
    }

``position: [x, y]`` rests the object on the highest surface whose rectangle contains (x, y)
(or on ``surface`` when given); with no surface there it rests on the floor (z = 0).
``[x, y, z]`` puts the object's frame there. Every error is a :class:`SceneFileError` whose
``field`` is the JSON path of the offending value, e.g. ``objects[2].type``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import ModelLoadError, SceneFileError, SpatialDesignatorError, UnknownNameError
from .world import World

_TOP_KEYS = ("environment", "packages", "object_types", "robot", "objects", "description")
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


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SceneFileError(where, f"must be a number, got {value!r}")
    if not math.isfinite(value):
        raise SceneFileError(where, f"must be finite, got {value!r}")
    return float(value)


def _numbers(value: Any, where: str, lengths: tuple[int, ...]) -> list[float]:
    wanted = " or ".join(str(n) for n in lengths)
    if not isinstance(value, (list, tuple)) or len(value) not in lengths:
        raise SceneFileError(where, f"must be a list of {wanted} numbers, got {value!r}")
    return [_number(v, f"{where}[{i}]") for i, v in enumerate(value)]


def _path(value: Any, where: str, base_dir: Path) -> Path:
    path = Path(_string(value, where))
    return path if path.is_absolute() else base_dir / path


def _read(source: str | os.PathLike[str] | Mapping[str, Any]) -> tuple[Mapping[str, Any], Path]:
    if isinstance(source, Mapping):
        return source, Path.cwd()
    path = Path(source)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise SceneFileError("scene", f"cannot read '{path}': {e.strerror or e}") from e
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise SceneFileError("scene", f"invalid JSON in '{path}': {e}") from e
    if not isinstance(data, dict):
        raise SceneFileError("scene", f"must be a JSON object, got {type(data).__name__}")
    return data, path.resolve().parent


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
    if "environment" not in data:
        raise SceneFileError("environment", "missing field ('kitchen' or a URDF path)")
    packages = {
        _string(k, "packages"): str(_path(v, f"packages.{k}", root))
        for k, v in _object(data.get("packages", {}), "packages").items()
    }
    world = World(visual_shapes=visual_shapes)
    try:
        _environment(world, data["environment"], packages, root)
        _object_types(world, _object(data.get("object_types", {}), "object_types"), root)
        if data.get("robot") is not None:
            _robot(world, _object(data["robot"], "robot"))
        objects = data.get("objects", [])
        if not isinstance(objects, list):
            raise SceneFileError("objects", f"must be a list, got {type(objects).__name__}")
        for i, entry in enumerate(objects):
            _add_object(world, _object(entry, f"objects[{i}]"), f"objects[{i}]")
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


def _object_types(world: World, types: Mapping[str, Any], root: Path) -> None:
    for name, spec in types.items():
        where = f"object_types.{name}"
        spec = _object(spec, where)
        _unknown_keys(spec, ("urdf", "mesh", "mass_kg", "scale"), where)
        try:
            if "urdf" in spec:
                world.object_types.register_urdf(name, _path(spec["urdf"], f"{where}.urdf", root))
            elif "mesh" in spec:
                world.object_types.register_mesh(
                    name,
                    _path(spec["mesh"], f"{where}.mesh", root),
                    mass_kg=_number(spec.get("mass_kg", 0.1), f"{where}.mass_kg"),
                    scale=_number(spec.get("scale", 1.0), f"{where}.scale"),
                )
            else:
                raise SceneFileError(where, "needs a 'urdf' or a 'mesh' file")
        except SceneFileError:
            raise
        except SpatialDesignatorError as e:
            raise SceneFileError(where, str(e)) from e


def _robot(world: World, spec: Mapping[str, Any]) -> None:
    _unknown_keys(spec, _ROBOT_KEYS, "robot")
    robot_type = _string(spec.get("type", "pr2"), "robot.type")
    if robot_type != "pr2":
        raise SceneFileError("robot.type", f"unknown robot type '{robot_type}'; known: pr2")
    if "base" not in spec:
        raise SceneFileError("robot.base", "missing field ([x, y, yaw])")
    x, y, yaw = _numbers(spec["base"], "robot.base", (3,))
    joints = {
        _string(k, "robot.joint_positions"): _number(v, f"robot.joint_positions.{k}")
        for k, v in _object(spec.get("joint_positions", {}), "robot.joint_positions").items()
    }
    torso = spec.get("torso_height_m")
    try:
        world.add_robot(
            robot_type,
            base=(x, y, yaw),
            torso_height_m=None if torso is None else _number(torso, "robot.torso_height_m"),
            joint_positions=joints,
        )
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
    yaw = _number(spec.get("yaw", 0.0), f"{where}.yaw")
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


def _r(value: float) -> float:
    return round(float(value), 9) + 0.0  # drop float noise and negative zeros


def scene_summary(world: World) -> dict[str, Any]:
    """Describe the world's surfaces, objects and robot as JSON-ready data.

    Returns ``{"surfaces": [{"name", "center": [x, y], "yaw", "size": [sx, sy], "top_z"}],
    "objects": [{"name", "type", "position": [x, y, z], "orientation": [qx, qy, qz, qw],
    "yaw", "aabb": [[xmin, ymin, zmin], [xmax, ymax, zmax]]}], "robot": {"type": "pr2",
    "base": [x, y, yaw]} | None}``: world frame, metres, radians; a surface's size is along
    its own x and y, its yaw that frame's rotation about z. Values are rounded to 1e-9.
    """
    surfaces = [
        {
            "name": s.name,
            "center": [_r(v) for v in s.center_xy_in_world],
            "yaw": _r(s.yaw_rad),
            "size": [_r(v) for v in s.size_xy_m],
            "top_z": _r(s.top_z_m),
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
                "position": [_r(v) for v in o.pose_in_world.position],
                "orientation": [_r(v) for v in o.pose_in_world.orientation],
                "yaw": _r(o.pose_in_world.yaw),
                "aabb": [
                    [_r(v) for v in o.aabb_in_world.min_m],
                    [_r(v) for v in o.aabb_in_world.max_m],
                ],
            }
        )
    robot = None
    if world.robot is not None:
        robot = {"type": world.robot.type, "base": [_r(v) for v in world.robot_base]}
    return {"surfaces": surfaces, "objects": objects, "robot": robot}
