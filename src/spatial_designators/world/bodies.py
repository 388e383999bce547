"""pybullet plumbing: clients, URDF loading, base frames.

pybullet's importers print warnings from C to the process's file descriptor 1 (standard
output). The library leaves them there, as pybullet prints them: redirecting descriptor 1 is a
change to the whole process and would swallow what other threads print meanwhile. The command
line keeps them off its stdout by pointing descriptor 1 at stderr while a command runs (see
:mod:`spatial_designators.cli`); a program that needs a clean stdout can do the same.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from pathlib import Path

import pybullet

from ..errors import ModelLoadError

Position = tuple[float, float, float]
Orientation = tuple[float, float, float, float]


class Client:
    """One pybullet DIRECT physics client; ``close()`` disconnects it (idempotent)."""

    def __init__(self) -> None:
        """Connect a new DIRECT client (never the implicit default client)."""
        self.id: int = pybullet.connect(pybullet.DIRECT)
        if self.id < 0:
            raise ModelLoadError("pybullet could not start a DIRECT client")
        self.connected = True

    def close(self) -> None:
        """Disconnect the client if still connected."""
        if self.connected:
            self.connected = False
            with contextlib.suppress(pybullet.error):
                pybullet.disconnect(physicsClientId=self.id)


def load_urdf_file(
    client: int, path: Path, *, fixed_base: bool, visual_shapes: bool, what: str
) -> int:
    """Load a URDF file (absolute mesh paths) at the origin; return the body id.

    Raises:
        ModelLoadError: pybullet refuses the file.
    """
    flags = pybullet.URDF_USE_IMPLICIT_CYLINDER | pybullet.URDF_USE_INERTIA_FROM_FILE
    if not visual_shapes:
        flags |= pybullet.URDF_IGNORE_VISUAL_SHAPES
    try:
        return pybullet.loadURDF(
            str(path), useFixedBase=fixed_base, flags=flags, physicsClientId=client
        )
    except pybullet.error as e:
        raise ModelLoadError(f"pybullet cannot load {what} from '{path}': {e}") from e


def link_names(client: int, body: int) -> tuple[str, ...]:
    """Link names by pybullet link index + 1 (entry 0 is the base link, index -1)."""
    base = pybullet.getBodyInfo(body, physicsClientId=client)[0].decode()
    n = pybullet.getNumJoints(body, physicsClientId=client)
    names = [pybullet.getJointInfo(body, i, physicsClientId=client)[12].decode() for i in range(n)]
    return (base, *names)


@dataclass(frozen=True)
class BaseFrame:
    """How pybullet's base frame (the root link's inertial frame) sits in the root link frame.

    pybullet's ``resetBasePositionAndOrientation`` and ``getBasePositionAndOrientation`` act on
    the inertial frame; ``link_to_base`` converts a root-link-frame pose to it.
    """

    position_in_link: Position
    orientation_in_link: Orientation

    @property
    def is_identity(self) -> bool:
        """Whether the inertial frame coincides with the link frame."""
        return self.position_in_link == (0.0, 0.0, 0.0) and self.orientation_in_link == (
            0.0,
            0.0,
            0.0,
            1.0,
        )

    @classmethod
    def of(cls, client: int, body: int) -> BaseFrame:
        """Read the base inertial frame of ``body``."""
        info = pybullet.getDynamicsInfo(body, -1, physicsClientId=client)
        (px, py, pz), (qx, qy, qz, qw) = info[3], info[4]
        return cls((float(px), float(py), float(pz)), (float(qx), float(qy), float(qz), float(qw)))

    def link_to_base(
        self, position: Position, orientation: Orientation
    ) -> tuple[Position, Orientation]:
        """Return the base (inertial) frame pose for a root-link frame pose, both in the world."""
        if self.is_identity:
            return position, orientation
        return pybullet.multiplyTransforms(
            position, orientation, self.position_in_link, self.orientation_in_link
        )


def set_base_pose(
    client: int, body: int, frame: BaseFrame, position: Position, orientation: Orientation
) -> None:
    """Put the root link frame of ``body`` at ``position``/``orientation`` in the world."""
    p, q = frame.link_to_base(position, orientation)
    pybullet.resetBasePositionAndOrientation(body, p, q, physicsClientId=client)
