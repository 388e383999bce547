"""Can a robot's head camera see a target from a base pose? Rays in the pybullet world.

The head is pointed at the target: pan from the pan link's origin, tilt from the tilt link's
origin (the spec's ``tilt_down_sign`` says whether a positive tilt looks down, as on the PR2, or
up, as on TIAGo), both within the URDF limits or the target is not visible. The eye is then the
spec's camera frame (the PR2: ``wide_stereo_optical_frame``) by Pinocchio forward kinematics at
the robot's torso height. Rays go from the eye to sample points of the target: the centre of its
bounding box and its 8 corners pulled ``SAMPLE_SHRINK`` of the way back towards the centre (so
that no ray merely grazes the support), or the point itself for a pose target. A ray is
unoccluded when its first hit lies in the target's box (grown by ``HIT_TOLERANCE_M``), or no
closer than the sample point less that tolerance, or when it hits nothing.

The robot's own body and the objects it holds are transparent: the robot stands elsewhere in
the world while a candidate base pose is judged (and its tucked arms do not block the head's
view). A ray hitting them is cast on from just past the hit.

The target is visible when the unoccluded fraction of the rays is at least
:data:`VISIBLE_FRACTION_THRESHOLD` (0.5: half the object can be seen). Nothing in the world
moves.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet

from ..pose import Pose

if TYPE_CHECKING:
    from ..world import OrientedBox, World
    from .kinematics import RobotKinematics

CAMERA_FRAME = "wide_stereo_optical_frame"
"""The PR2 camera the rays start from (other robots: their spec's ``head.camera_frame``)."""
VISIBLE_FRACTION_THRESHOLD = 0.5
"""Least fraction of unoccluded rays for a target to count as visible."""
SAMPLE_SHRINK = 0.6
"""Box corners are sampled at this fraction of the way from the box centre."""
HIT_TOLERANCE_M = 0.01
"""Slack of the "the ray reached the target" tests, m."""
_RAY_OVERSHOOT_M = 0.02  # rays end this far beyond their sample point
_PASS_STEP_M = 1e-3  # a ray through a transparent body restarts this far past the hit
_MAX_PASSES = 4


@dataclass(frozen=True)
class ViewTarget:
    """What is to be seen.

    Attributes:
        point_in_world: The point the head looks at (box centre, or the pose's position), m.
        box_in_world: The target object's bounding box, or None for a bare point.
    """

    point_in_world: tuple[float, float, float]
    box_in_world: OrientedBox | None = None

    def sample_points(self) -> np.ndarray:
        """The points the rays aim at, world frame, m: ``(9, 3)`` for a box, ``(1, 3)`` else."""
        if self.box_in_world is None:
            return np.asarray([self.point_in_world], dtype=float)
        box = self.box_in_world
        centre = np.asarray(box.center.position, dtype=float)
        corners = box.corners()
        return np.vstack([centre, centre + SAMPLE_SHRINK * (corners - centre)])


@dataclass(frozen=True)
class View:
    """The outcome of one visibility query.

    Attributes:
        visible_fraction: Unoccluded rays / rays, in [0, 1] (0 when the head cannot aim).
        eye_in_world: The ray origin (camera frame position), m, or None.
        pan_rad: The head pan joint value used, rad.
        tilt_rad: The head tilt joint value used, rad (the joint's own sign).
        reason: Why nothing could be seen, or "" .
    """

    visible_fraction: float
    eye_in_world: tuple[float, float, float] | None
    pan_rad: float
    tilt_rad: float
    reason: str = ""

    def visible(self, threshold: float = VISIBLE_FRACTION_THRESHOLD) -> bool:
        """Whether at least ``threshold`` of the rays are unoccluded."""
        return self.eye_in_world is not None and self.visible_fraction >= threshold


class HeadCamera:
    """A robot's head: aiming and the eye position from Pinocchio (no pybullet state).

    Args:
        kinematics: The robot's kinematics; its spec names the head links and camera.
        camera_frame: Overrides the spec's camera frame.
    """

    def __init__(self, kinematics: RobotKinematics, camera_frame: str | None = None) -> None:
        self.kinematics = kinematics
        head = kinematics.spec.head
        self.camera_frame = head.camera_frame if camera_frame is None else camera_frame
        self._pan_link, self._tilt_link = head.pan_link, head.tilt_link
        self._tilt_sign = head.tilt_down_sign
        q0 = kinematics.neutral_configuration()
        for frame in (self.camera_frame, self._pan_link, self._tilt_link):
            kinematics.frame_pose(frame, q0)  # check the names

    def aim(
        self, base_in_world: Pose, point_in_world: Sequence[float], torso_height_m: float
    ) -> tuple[float, float, np.ndarray | None]:
        """Head pan and tilt (rad) that point the head at a world point; also the eye.

        Returns:
            ``(pan, tilt, eye)`` with ``eye`` the camera position in the world (m, (3,)),
            or ``(pan, tilt, None)`` when the angles exceed the head's limits.
        """
        kin = self.kinematics
        point = base_in_world.inverse().transform_point(point_in_world)
        q = kin.full_configuration(None, torso_height_m, (0.0, 0.0))
        pan_axis = kin.frame_pose(self._pan_link, q).position
        pan = math.atan2(point[1] - pan_axis[1], point[0] - pan_axis[0])
        (pan_lo, pan_hi), (tilt_lo, tilt_hi) = kin.head_limits_rad
        if not pan_lo <= pan <= pan_hi:
            return pan, 0.0, None
        q = kin.full_configuration(None, torso_height_m, (pan, 0.0))
        tilt_origin = kin.frame_pose(self._tilt_link, q).position
        horizontal = math.hypot(point[0] - tilt_origin[0], point[1] - tilt_origin[1])
        tilt = self._tilt_sign * math.atan2(tilt_origin[2] - point[2], horizontal)
        if not tilt_lo <= tilt <= tilt_hi:
            return pan, tilt, None
        q = kin.full_configuration(None, torso_height_m, (pan, tilt))
        eye = kin.frame_pose(self.camera_frame, q, base_in_world).position
        return pan, tilt, np.asarray(eye, dtype=float)

    def view(
        self,
        world: World,
        base_in_world: Pose,
        target: ViewTarget,
        torso_height_m: float,
    ) -> View:
        """Aim the head from ``base_in_world`` at ``target`` and cast the rays."""
        pan, tilt, eye = self.aim(base_in_world, target.point_in_world, torso_height_m)
        if eye is None:
            return View(0.0, None, pan, tilt, "the head cannot point at the target")
        fraction = unoccluded_fraction(world, eye, target)
        return View(fraction, (float(eye[0]), float(eye[1]), float(eye[2])), pan, tilt)


def _inside(box: OrientedBox, point: np.ndarray, tolerance_m: float) -> bool:
    local = box.center.inverse().transform_point(point)
    return bool(np.all(np.abs(local) <= np.asarray(box.half_extents_m) + tolerance_m))


def unoccluded_fraction(world: World, eye: np.ndarray, target: ViewTarget) -> float:
    """The fraction of rays from ``eye`` (m) to ``target``'s sample points that reach it."""
    points = target.sample_points()
    directions = points - eye
    distances = np.linalg.norm(directions, axis=1)
    directions = directions / np.maximum(distances, 1e-12)[:, None]
    ends = points + _RAY_OVERSHOOT_M * directions
    robot = world.robot
    robot_body = robot.body if robot is not None else None
    held = [world.object(n).box_in_world for n in world.attachments]
    starts = np.repeat(eye[None, :], len(points), axis=0)
    visible = np.zeros(len(points), dtype=bool)
    pending = list(range(len(points)))
    cid = world.client_id
    for _ in range(_MAX_PASSES):
        if not pending:
            break
        hits = pybullet.rayTestBatch(
            starts[pending].tolist(), ends[pending].tolist(), physicsClientId=cid
        )
        again: list[int] = []
        for i, hit in zip(pending, hits, strict=True):
            body, position = hit[0], np.asarray(hit[3], dtype=float)
            if body < 0:
                visible[i] = True
            elif body == robot_body or any(_inside(b, position, 1e-3) for b in held):
                starts[i] = position + _PASS_STEP_M * directions[i]
                again.append(i)
            elif target.box_in_world is not None and _inside(
                target.box_in_world, position, HIT_TOLERANCE_M
            ):
                visible[i] = True
            else:
                visible[i] = float(np.linalg.norm(position - eye)) >= distances[i] - HIT_TOLERANCE_M
        pending = again
    return float(np.count_nonzero(visible)) / len(points)
