"""The kinematic-tree check of a URDF, run before anything is given to pybullet.

Links and joints need unique, non-empty names; joints must name existing links; no link may be
its own child or have two parents; there must be no cycle and exactly one root. (pybullet
segfaults on a link with two parents and :func:`~.urdf.read_urdf` would loop on a cycle.)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from ..errors import ModelLoadError

if TYPE_CHECKING:
    from .urdf import UrdfJoint


def tree_root(where: str, link_names: Sequence[str], joints: Sequence[UrdfJoint]) -> str:
    """Check that links and joints form one tree (see the module docstring); return its root.

    Raises:
        ModelLoadError: naming the link or joint at fault.
    """
    links: set[str] = set()
    for name in link_names:
        if not name:
            raise ModelLoadError(f"{where}: a <link> has no name")
        if name in links:
            raise ModelLoadError(f"{where}: link name '{name}' is used twice")
        links.add(name)
    if not links:
        raise ModelLoadError(f"{where}: no <link>")
    parent_joint: dict[str, UrdfJoint] = {}
    joint_names: set[str] = set()
    for j in joints:
        if not j.name:
            raise ModelLoadError(f"{where}: a <joint> has no name")
        if j.name in joint_names:
            raise ModelLoadError(f"{where}: joint name '{j.name}' is used twice")
        joint_names.add(j.name)
        for end in (j.parent, j.child):
            if end not in links:
                raise ModelLoadError(f"{where}: joint '{j.name}' names unknown link '{end}'")
        if j.parent == j.child:
            raise ModelLoadError(f"{where}: joint '{j.name}' makes link '{j.child}' its own child")
        other = parent_joint.get(j.child)
        if other is not None:
            raise ModelLoadError(
                f"{where}: link '{j.child}' has two parent joints, '{other.name}' and "
                f"'{j.name}' (a URDF is a tree: each link has at most one parent)"
            )
        parent_joint[j.child] = j
    roots = [n for n in link_names if n not in parent_joint]
    if len(roots) > 1:
        raise ModelLoadError(f"{where}: expected one root link, found {roots}")
    children: dict[str, list[str]] = {}
    for j in joints:
        children.setdefault(j.parent, []).append(j.child)
    reached = set(roots)
    stack = list(roots)
    while stack:
        for child in children.get(stack.pop(), ()):
            if child not in reached:
                reached.add(child)
                stack.append(child)
    stray = [n for n in link_names if n not in reached]
    if stray:  # every link has one parent, so climbing from a stray link must go round a cycle
        path = [stray[0]]
        while path.count(path[-1]) < 2:
            path.append(parent_joint[path[-1]].parent)
        cycle = path[path.index(path[-1]) :][::-1]
        cycle_joints = ", ".join(f"'{parent_joint[c].name}'" for c in cycle[1:])
        raise ModelLoadError(
            f"{where}: the joints form a cycle: link "
            + " -> ".join(f"'{c}'" for c in cycle)
            + f" (joints {cycle_joints})"
            + ("" if roots else "; there is no root link")
        )
    return roots[0]
