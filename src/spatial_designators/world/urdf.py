"""Reading URDF files without a simulator: ``package://`` resolution, link poses, geometry.

A :class:`UrdfModel` is the file's kinematic tree evaluated at zero joint values (every link's
pose in the model's root frame) plus each link's collision geometry, with every mesh path
resolved to an absolute file. ``resolved_text`` is the URDF with those absolute paths, ready for
a loader (pybullet) that does not understand ``package://``.

Mesh references are resolved as: ``package://NAME/rest`` -> ``packages[NAME] / rest``;
``file:///abs`` and absolute paths as they are; relative paths against the URDF's folder.

Every file is checked before anything reaches pybullet (which segfaults on a link with two
parents, and whose importer this module's own traversal would follow round a joint cycle
forever): the text must be UTF-8; the links and joints must form one tree (unique non-empty
names, joints naming existing links, at most one parent joint per link, no link its own child,
no cycle, exactly one root); and every number pybullet reads (origins, geometry sizes, mesh
scales, masses, inertias, joint axes, limits and dynamics) must be finite, lengths at most
:data:`~spatial_designators.world.geometry.MAX_MODEL_LENGTH_M` in magnitude and joint axes not
zero. Each violation is a :class:`~spatial_designators.errors.ModelLoadError` naming the file and
the link or joint.

Why this reader and not yourdfpy (issue 17, ``bench/dependencies.py``, medians of two runs):
yourdfpy checks none of the above. It loads a link with two parents, a joint cycle, two roots,
NaN and 1e308 sizes and Latin-1 text, silently recovers from malformed XML (lxml ``recover``)
and fails on a nameless link or a box without size with a bare ``KeyError``. Every check here
would still run, so its parse comes on top: these checks + ``yourdfpy.URDF.load`` (no scene,
no meshes) + building this model from its objects take 1.6-1.7x :func:`read_urdf` (kitchen
3.9-4.1 ms vs 2.5-2.6 ms; PR2 22-24 ms vs 14-15 ms), the extra being 7 % of a warm
``load_scene`` of the kitchen and 18-19 % of one with the PR2; and its first import (trimesh,
lxml) takes 470-530 ms, 14-16x a first ``load_scene`` of the kitchen. Its ``filename_handler``
is not even called when meshes are not loaded, so ``package://`` would still be
:func:`resolve_uri`.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import cast

from ..errors import ModelLoadError, UnknownNameError
from ..pose import Pose, Quaternion, Vector3, quaternion_multiply
from ..typing import GeometryKind as GeometryKind
from ..typing import JointType as JointType
from ..typing import vector3
from .geometry import MAX_MODEL_LENGTH_M
from .urdf_tree import tree_root as _tree_root

PackageMap = Mapping[str, "str | os.PathLike[str]"]
"""ROS package name -> folder holding that package's files."""


@dataclass(frozen=True)
class Geometry:
    """One ``<collision>`` element of a link.

    ``origin_in_link`` is the collision origin in the link frame. ``size_m`` is the full box
    size for a box, ``(2 r, 2 r, length)`` for a z-axis cylinder, ``(2 r,) * 3`` for a sphere,
    and the scale factors for a mesh (``mesh_path`` then names the resolved file).
    """

    kind: GeometryKind
    origin_in_link: Pose
    size_m: Vector3
    mesh_path: Path | None = None


@dataclass(frozen=True)
class UrdfLink:
    """A link: its frame in the model root frame at zero joints, its collision geometry."""

    name: str
    pose_in_root: Pose
    collisions: tuple[Geometry, ...]
    mass_kg: float = 0.0


@dataclass(frozen=True)
class UrdfJoint:
    """A joint: type, parent and child link, origin of the child frame in the parent frame."""

    name: str
    type: JointType
    parent: str
    child: str
    origin_in_parent: Pose


@dataclass(frozen=True)
class UrdfModel:
    """A parsed URDF file (see the module docstring)."""

    path: Path
    name: str
    root_link: str
    links: Mapping[str, UrdfLink]
    joints: tuple[UrdfJoint, ...]
    resolved_text: str = field(repr=False)

    def link(self, name: str) -> UrdfLink:
        """Return the link called ``name``; :class:`UnknownNameError` lists the known links."""
        try:
            return self.links[name]
        except KeyError:
            raise UnknownNameError(f"link of {self.name}", name, self.links) from None


def quaternion_from_rpy(roll_rad: float, pitch_rad: float, yaw_rad: float) -> Quaternion:
    """URDF ``rpy`` (fixed axes x, then y, then z) as a quaternion ``(x, y, z, w)``."""

    def axis(i: int, a: float) -> Quaternion:
        q = [0.0, 0.0, 0.0, math.cos(0.5 * a)]
        q[i] = math.sin(0.5 * a)
        return (q[0], q[1], q[2], q[3])

    q = quaternion_multiply(axis(2, yaw_rad), axis(1, pitch_rad))
    return quaternion_multiply(q, axis(0, roll_rad))


def _floats(
    text: str | None, n: int, default: float, where: str, limit: float | None = None
) -> tuple[float, ...]:
    """Parse ``n`` finite numbers (one number stands for all ``n``), each ``|v| <= limit``."""
    if text is None:
        return (default,) * n
    wanted = "a number" if n == 1 else f"{n} numbers"
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError as e:
        raise ModelLoadError(f"{where}: expected {wanted}, got {text[:80]!r}") from e
    if len(values) == 1 and n > 1:
        values = values * n
    if len(values) != n:
        raise ModelLoadError(f"{where}: expected {wanted}, got {text[:80]!r}")
    if not all(math.isfinite(v) for v in values):
        raise ModelLoadError(f"{where}: expected finite numbers, got {text[:80]!r}")
    if limit is not None and any(abs(v) > limit for v in values):
        raise ModelLoadError(f"{where}: expected numbers within +-{limit:g}, got {text[:80]!r}")
    return values


def _extents(text: str | None, n: int, where: str) -> tuple[float, ...]:
    values = _floats(text, n, 0.0, where, MAX_MODEL_LENGTH_M)
    if any(v < 0.0 for v in values):
        raise ModelLoadError(f"{where}: expected numbers >= 0, got {(text or '')[:80]!r}")
    return values


def _origin(element: ET.Element | None, where: str) -> Pose:
    if element is None:
        return Pose()
    xyz = _floats(element.get("xyz"), 3, 0.0, f"{where} origin xyz", MAX_MODEL_LENGTH_M)
    rpy = _floats(element.get("rpy"), 3, 0.0, f"{where} origin rpy")
    roll, pitch, yaw = rpy
    return Pose(vector3(xyz), quaternion_from_rpy(roll, pitch, yaw))


_FINITE_ATTRIBUTES = {
    "mass": ("value",),
    "inertia": ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
    "limit": ("lower", "upper", "effort", "velocity"),
    "dynamics": ("damping", "friction"),
}
"""Numbers pybullet reads besides origins and geometry: they must be finite when given."""


def _check_numbers(element: ET.Element, where: str) -> None:
    """Check every number of a ``<link>`` or ``<joint>`` that pybullet reads (see the module)."""
    for e in element.iter():
        tag = e.tag
        if tag == "origin":
            _origin(e, where)
        elif tag == "box":
            _extents(e.get("size"), 3, f"{where} box size")
        elif tag in ("cylinder", "sphere"):
            _extents(e.get("radius"), 1, f"{where} {tag} radius")
            if tag == "cylinder":
                _extents(e.get("length"), 1, f"{where} cylinder length")
        elif tag == "mesh":
            _floats(e.get("scale"), 3, 1.0, f"{where} mesh scale", MAX_MODEL_LENGTH_M)
        elif tag == "axis":
            axis = _floats(e.get("xyz"), 3, 0.0, f"{where} axis xyz")
            moving = element.tag == "joint" and element.get("type") != "fixed"
            if moving and e.get("xyz") is not None and not any(axis):
                # a fixed joint's axis is ignored (TIAGo's fixed joints say "0 0 0")
                raise ModelLoadError(f"{where} axis xyz: must not be zero, got {e.get('xyz')!r}")
        for name in _FINITE_ATTRIBUTES.get(tag, ()):
            value = _floats(e.get(name), 1, 0.0, f"{where} <{tag}> {name}")[0]
            if tag == "mass" and value < 0.0:
                raise ModelLoadError(f"{where} mass: must be >= 0 kg, got {value!r}")


def resolve_uri(uri: str, packages: PackageMap, base_dir: Path) -> Path:
    """Resolve a URDF file reference to an existing absolute path.

    Raises:
        ModelLoadError: the package is not in ``packages`` or the file does not exist.
    """
    if uri.startswith("package://"):
        package, _, rest = uri[len("package://") :].partition("/")
        if package not in packages:
            known = ", ".join(sorted(packages)) or "none"
            raise ModelLoadError(
                f"cannot resolve '{uri}': package '{package}' is not in the package map "
                f"(known: {known})"
            )
        path = Path(packages[package]) / rest
    elif uri.startswith("file://"):
        path = Path(uri[len("file://") :])
    else:
        path = Path(uri)
        if not path.is_absolute():
            path = base_dir / path
    path = path.resolve()
    if not path.is_file():
        raise ModelLoadError(f"file '{path}' (referenced as '{uri}') does not exist")
    return path


def _geometry(collision: ET.Element, where: str, resolved: dict[str, Path]) -> Geometry | None:
    geometry = collision.find("geometry")
    shape = None if geometry is None else next(iter(geometry), None)
    if shape is None:
        return None
    origin = _origin(collision.find("origin"), where)
    if shape.tag == "box":
        size = _extents(shape.get("size"), 3, f"{where} box size")
        return Geometry("box", origin, vector3(size))
    if shape.tag in ("cylinder", "sphere"):
        r = _extents(shape.get("radius"), 1, f"{where} radius")[0]
        if shape.tag == "sphere":
            return Geometry("sphere", origin, (2 * r, 2 * r, 2 * r))
        length = _extents(shape.get("length"), 1, f"{where} length")[0]
        return Geometry("cylinder", origin, (2 * r, 2 * r, length))
    if shape.tag == "mesh":
        scale = _floats(shape.get("scale"), 3, 1.0, f"{where} mesh scale", MAX_MODEL_LENGTH_M)
        path = resolved.get(shape.get("filename", ""))
        if path is None:
            raise ModelLoadError(f"{where}: mesh without a filename")
        return Geometry("mesh", origin, vector3(scale), path)
    raise ModelLoadError(f"{where}: unsupported geometry <{shape.tag}>")


def read_urdf(path: str | os.PathLike[str], packages: PackageMap | None = None) -> UrdfModel:
    """Parse a URDF file; resolve and check every mesh it uses.

    Args:
        path: The URDF file.
        packages: ROS package name -> folder, for ``package://NAME/...`` references.

    Raises:
        ModelLoadError: missing file, XML or URDF error, unknown package or missing mesh; the
            message names the file, package or element.
    """
    urdf_path = Path(path).resolve()
    packages = dict(packages or {})
    try:
        data = urdf_path.read_bytes()
    except OSError as e:
        raise ModelLoadError(f"cannot read URDF '{urdf_path}': {e.strerror or e}") from e
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise ModelLoadError(
            f"URDF '{urdf_path}' is not UTF-8 text (byte 0x{data[e.start]:02x} on line {line}); "
            "save it as UTF-8"
        ) from e
    try:
        robot = ET.fromstring(text)
    except ET.ParseError as e:
        raise ModelLoadError(f"URDF '{urdf_path}' does not parse: {e}") from e
    if robot.tag != "robot":
        raise ModelLoadError(f"URDF '{urdf_path}': root element is <{robot.tag}>, not <robot>")
    where_file = f"URDF '{urdf_path}'"

    resolved: dict[str, Path] = {}
    for element in robot.iter():
        uri = element.get("filename")
        if uri and uri not in resolved:
            try:
                resolved[uri] = resolve_uri(uri, packages, urdf_path.parent)
            except ModelLoadError as e:
                if element.tag == "mesh":  # textures are optional decoration
                    raise ModelLoadError(f"{where_file}: {e}") from e

    joints: list[UrdfJoint] = []
    for j in robot.findall("joint"):
        name = j.get("name", "")
        parent, child = j.find("parent"), j.find("child")
        if parent is None or child is None:
            raise ModelLoadError(f"{where_file}: joint '{name}' lacks <parent> or <child>")
        joint_type = j.get("type", "")
        if joint_type not in ("fixed", "revolute", "continuous", "prismatic", "floating", "planar"):
            raise ModelLoadError(f"{where_file}: joint '{name}' has unknown type '{joint_type}'")
        origin = _origin(j.find("origin"), f"{where_file} joint '{name}'")
        joints.append(
            UrdfJoint(
                name,
                cast(JointType, joint_type),  # checked against the URDF joint types above
                parent.get("link", ""),
                child.get("link", ""),
                origin,
            )
        )

    link_list = robot.findall("link")
    root = _tree_root(where_file, [link.get("name", "") for link in link_list], joints)
    for element in robot.findall("joint"):
        _check_numbers(element, f"{where_file} joint '{element.get('name', '')}'")
    link_elements = {link.get("name", ""): link for link in link_list}
    by_parent: dict[str, list[UrdfJoint]] = {}
    for joint in joints:
        by_parent.setdefault(joint.parent, []).append(joint)
    poses = {root: Pose()}
    stack = [root]
    while stack:  # a tree (checked above): each link is reached exactly once
        parent_name = stack.pop()
        for joint in by_parent.get(parent_name, ()):
            poses[joint.child] = poses[parent_name] @ joint.origin_in_parent
            stack.append(joint.child)

    links: dict[str, UrdfLink] = {}
    for name, element in link_elements.items():
        where = f"{where_file} link '{name}'"
        _check_numbers(element, where)
        geometries = tuple(
            g
            for c in element.findall("collision")
            if (g := _geometry(c, f"{where} collision", resolved)) is not None
        )
        mass = element.find("inertial/mass")
        mass_kg = _floats(None if mass is None else mass.get("value"), 1, 0.0, where)[0]
        links[name] = UrdfLink(name, poses[name], geometries, mass_kg)

    def absolute(match: re.Match[str]) -> str:
        uri = match.group(2)
        return f"filename={match.group(1)}{resolved.get(uri, uri)}{match.group(1)}"

    resolved_text = re.sub(r"filename\s*=\s*([\"'])(.*?)\1", absolute, text)
    return UrdfModel(
        path=urdf_path,
        name=robot.get("name", urdf_path.stem),
        root_link=root,
        links=MappingProxyType(links),
        joints=tuple(joints),
        resolved_text=resolved_text,
    )
