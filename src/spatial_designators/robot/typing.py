"""Type aliases and option sets of the robot designators (no heavy imports)."""

from __future__ import annotations

from typing import Literal, TypeAlias

BaseXYYaw: TypeAlias = tuple[float, float, float]
"""A robot base pose on the floor: ``(x, y, yaw)`` in m, m, rad (world frame)."""

Goal: TypeAlias = Literal["reach", "see"]
"""What a robot location designator's ``(to GOAL)`` asks for."""
GOALS: tuple[Goal, ...] = ("reach", "see")

GraspKind: TypeAlias = Literal["top", "side"]
"""How the gripper holds an object (:mod:`spatial_designators.robot.grasps`)."""
GRASP_KINDS: tuple[GraspKind, ...] = ("top", "side")
