"""Inverse kinematics of one robot arm (torso fixed) by damped least squares on Pinocchio.

Each attempt iterates full Gauss-Newton steps ``dq = J^T (J J^T + lambda I)^-1 e`` and clamps
the joints to their limits; a 6D target uses the tool frame's LOCAL Jacobian with the LOCAL
error ``log6(oMtool^-1 oMtarget)``, a position-only target the LOCAL_WORLD_ALIGNED linear
Jacobian with the position error in the base frame. The first attempt starts from the caller's
warm start or the middle of the joint ranges; a bounded number of restarts start from random
configurations drawn from the caller's ``numpy.random.Generator``.

Before iterating, a target beyond the arm's geometric reach (:class:`ArmReach`, measured from
the model) is rejected in microseconds with ``iterations == 0`` and the distance in ``reason``.
Targets are in the robot base frame (``base_footprint``), or in the world when the base pose is
given. Metres and radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..errors import InvalidInputError
from ..pose import Pose
from .arm_chain import ArmChain, read_only_array
from .kinematics import Arm, RobotKinematics, as_joint_vector

_solve = np.linalg.solve  # public API only; numpy's private gufunc would save ~3 us a step


@dataclass(frozen=True)
class IKOptions:
    """Tolerances and budgets of the solver.

    Attributes:
        position_tolerance_m: Largest accepted tool position error, m.
        angle_tolerance_rad: Largest accepted tool orientation error (6D targets), radians.
        max_iterations: Iteration cap of one attempt.
        max_restarts: Random restarts after the first attempt fails.
        damping: The ``lambda`` added to ``J J^T``, dimensionless (m^2 for positions).
        stall_window: An attempt is abandoned as stalled when, from iteration
            ``2 * stall_window`` on, its error has not shrunk by ``stall_ratio`` over the last
            ``stall_window`` iterations. The error is ``(position / position_tolerance)^2 +
            (angle / angle_tolerance)^2``.
        stall_ratio: See ``stall_window``; in (0, 1], 1 only abandons when the error grows.
    """

    position_tolerance_m: float = 1e-3
    angle_tolerance_rad: float = 1e-2
    max_iterations: int = 100
    max_restarts: int = 10
    damping: float = 1e-3
    stall_window: int = 5
    stall_ratio: float = 0.8

    def __post_init__(self) -> None:
        for name in ("position_tolerance_m", "angle_tolerance_rad", "damping"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise InvalidInputError(
                    f"IKOptions.{name} must be a positive number, got {value!r}"
                )
        for name, least in (("max_iterations", 1), ("max_restarts", 0), ("stall_window", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise InvalidInputError(
                    f"IKOptions.{name} must be an int >= {least}, got {value!r}"
                )
        if not (isinstance(self.stall_ratio, int | float) and 0.0 < self.stall_ratio <= 1.0):
            raise InvalidInputError(
                f"IKOptions.stall_ratio must be in (0, 1], got {self.stall_ratio!r}"
            )


@dataclass(frozen=True)
class IKResult:
    """The outcome of one IK query.

    Attributes:
        success: Whether a configuration within the tolerances was found.
        joint_positions: The 7 arm joint angles (radians, continuous ones in (-pi, pi]), shape
            (7,), read-only; ``None`` on failure.
        position_error_m: Tool position error of the returned (or best) configuration, m.
        angle_error_rad: Tool orientation error, radians; 0.0 for position-only targets;
            ``inf`` when the target was rejected before iterating.
        iterations: Iterations over all attempts (0 when rejected by the reach bound).
        restarts: Random restarts used.
        reason: ``"converged"``, ``"out of reach (...)"`` or why iterating failed.
    """

    success: bool
    joint_positions: np.ndarray | None
    position_error_m: float
    angle_error_rad: float
    iterations: int
    restarts: int
    reason: str = field(default="converged")


class ArmIK:
    """IK solver for every arm of a :class:`RobotKinematics`; owns its Pinocchio work data.

    Without ``options`` the solver uses :class:`IKOptions` with the robot spec's
    ``ik_max_restarts`` (the PR2: the default 10; TIAGo: 20). One instance must not be used
    from several threads at once.
    """

    def __init__(self, kinematics: RobotKinematics, options: IKOptions | None = None) -> None:
        self.kinematics = kinematics
        restarts = kinematics.spec.ik_max_restarts
        self.options = options if options is not None else IKOptions(max_restarts=restarts)
        self._data = {arm: kinematics.chain(arm).model.createData() for arm in kinematics.arm_names}

    def solve(
        self,
        arm: Arm,
        target_pose: Pose,
        torso_height_m: float = 0.0,
        *,
        initial: npt.ArrayLike | None = None,
        rng: np.random.Generator | None = None,
        base_pose_in_world: Pose | None = None,
        options: IKOptions | None = None,
    ) -> IKResult:
        """Find arm joint angles putting ``arm``'s tool frame at ``target_pose`` (6D).

        Args:
            arm: One of the robot's arms (the PR2: ``"left"`` or ``"right"``).
            target_pose: Desired tool frame pose in the base frame, or in the world if
                ``base_pose_in_world`` is given.
            torso_height_m: Torso lift joint position, m, within the URDF limits.
            initial: Warm start, 7 joint angles in radians.
            rng: Source of the restart configurations; without one a generator seeded with 0
                is made when a restart is needed, so results are reproducible.
            base_pose_in_world: The robot base pose in the world (planar x, y, yaw).
            options: Overrides the solver's options for this call.
        """
        return self._solve(
            arm, target_pose, None, torso_height_m, initial, rng, base_pose_in_world, options
        )

    def solve_position(
        self,
        arm: Arm,
        target_position: npt.ArrayLike,
        torso_height_m: float = 0.0,
        *,
        initial: npt.ArrayLike | None = None,
        rng: np.random.Generator | None = None,
        base_pose_in_world: Pose | None = None,
        options: IKOptions | None = None,
    ) -> IKResult:
        """Find arm joint angles putting ``arm``'s tool frame origin at ``target_position``.

        The orientation is free. ``target_position`` is 3 numbers in metres, in the base
        frame or in the world if ``base_pose_in_world`` is given; the other arguments are as
        in :meth:`solve`.
        """
        try:
            p = np.asarray(target_position, dtype=float)
        except (TypeError, ValueError) as e:
            raise InvalidInputError(
                f"target_position must be 3 numbers, got {target_position!r}"
            ) from e
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise InvalidInputError(f"target_position must be 3 finite numbers, got {p.tolist()}")
        return self._solve(arm, None, p, torso_height_m, initial, rng, base_pose_in_world, options)

    # --- implementation ----------------------------------------------------------------------

    def _solve(
        self,
        arm: Arm,
        target_pose: Pose | None,
        target_position: np.ndarray | None,
        torso_height_m: float,
        initial: npt.ArrayLike | None,
        rng: np.random.Generator | None,
        base_pose_in_world: Pose | None,
        options: IKOptions | None,
    ) -> IKResult:
        opts = self.options if options is None else options
        chain = self.kinematics.chain(arm)
        torso = self.kinematics.check_torso_height(torso_height_m)
        warm = None if initial is None else as_joint_vector(initial, "initial")
        reach = self.kinematics.reach(arm)
        pose_target: pin.SE3 | None = None
        point_target: np.ndarray | None = None
        if target_pose is not None:
            if not isinstance(target_pose, Pose):
                raise InvalidInputError(f"target_pose must be a Pose, got {target_pose!r}")
            if base_pose_in_world is not None:
                target_pose = base_pose_in_world.inverse() @ target_pose
            pose_target = pin.XYZQUATToSE3(
                np.array((*target_pose.position, *target_pose.orientation))
            )
            wrist = pose_target.act(np.asarray(reach.wrist_in_tool))
            margin = opts.position_tolerance_m + reach.tool_offset_m * opts.angle_tolerance_rad
            rejection = reach.rejection(tuple(wrist), torso, is_wrist=True, margin_m=margin)
        elif target_position is not None:
            if base_pose_in_world is not None:
                target_position = base_pose_in_world.inverse().transform_point(target_position)
            point_target = np.array(target_position, dtype=float)
            rejection = reach.rejection(
                tuple(point_target), torso, is_wrist=False, margin_m=opts.position_tolerance_m
            )
        else:
            raise InvalidInputError("a target pose or a target position is required")
        if rejection is not None:
            return IKResult(False, None, math.inf, math.inf, 0, 0, rejection)

        data = self._data[arm]
        lower, upper = chain.sample_lower, chain.sample_upper
        seed = warm if warm is not None else 0.5 * (lower + upper)
        iterations = 0
        best = (math.inf, math.inf, math.inf)  # (normalised error, position, angle)
        for attempt in range(opts.max_restarts + 1):
            if attempt > 0:
                if rng is None:
                    rng = np.random.default_rng(0)
                seed = rng.uniform(lower, upper)
            q0 = chain.configuration(seed, torso)
            np.minimum(q0, chain.q_upper, out=q0)
            np.maximum(q0, chain.q_lower, out=q0)
            if pose_target is not None:
                q, ok, n, pos_err, ang_err = _iterate_pose(chain, data, q0, pose_target, opts)
            elif point_target is not None:
                q, ok, n, pos_err, ang_err = _iterate_position(chain, data, q0, point_target, opts)
            iterations += n
            if ok:
                joints = read_only_array(chain.joint_positions(q))
                return IKResult(True, joints, pos_err, ang_err, iterations, attempt)
            score = (pos_err / opts.position_tolerance_m) ** 2 + (
                ang_err / opts.angle_tolerance_rad
            ) ** 2
            if score < best[0]:
                best = (score, pos_err, ang_err)
        return IKResult(
            False,
            None,
            best[1],
            best[2],
            iterations,
            opts.max_restarts,
            f"no convergence in {opts.max_restarts + 1} attempt(s) of up to "
            f"{opts.max_iterations} iterations (best position error {best[1]:.4f} m, "
            f"angle error {best[2]:.4f} rad)",
        )


PR2IK = ArmIK
"""The former name of :class:`ArmIK` (it solves any robot's arms)."""


def _iterate_pose(
    chain: ArmChain, data: pin.Data, q: np.ndarray, target: pin.SE3, opts: IKOptions
) -> tuple[np.ndarray, bool, int, float, float]:
    """Damped Gauss-Newton on the 6D LOCAL error; returns (q, converged, iterations, errors)."""
    model, fid, lo, hi = chain.model, chain.tool_frame_id, chain.q_lower, chain.q_upper
    fk, place, jac, log6, integrate = (
        pin.forwardKinematics,
        pin.updateFramePlacement,
        pin.computeFrameJacobian,
        pin.log6,
        pin.integrate,
    )
    local = pin.LOCAL
    damping = opts.damping * np.eye(6)
    tol_p2, tol_a2 = opts.position_tolerance_m**2, opts.angle_tolerance_rad**2
    window, ratio = opts.stall_window, opts.stall_ratio
    history: list[float] = []
    v = np.zeros(model.nv)
    pos2 = ang2 = math.inf
    for it in range(opts.max_iterations + 1):
        fk(model, data, q)
        error_in_tool = place(model, data, fid).actInv(target)
        e = log6(error_in_tool).vector
        t = error_in_tool.translation
        w = e[3:]
        pos2, ang2 = float(t @ t), float(w @ w)
        if pos2 <= tol_p2 and ang2 <= tol_a2:
            return q, True, it, math.sqrt(pos2), math.sqrt(ang2)
        history.append(pos2 / tol_p2 + ang2 / tol_a2)
        if it == opts.max_iterations or (
            it >= 2 * window and it % window == 0 and history[-1] > ratio * history[-1 - window]
        ):
            return q, False, it, math.sqrt(pos2), math.sqrt(ang2)
        j = jac(model, data, q, fid, local)[:, 1:]
        v[1:] = j.T @ _solve(j @ j.T + damping, e)
        q = integrate(model, q, v)
        np.minimum(q, hi, out=q)
        np.maximum(q, lo, out=q)
    raise AssertionError("unreachable")  # pragma: no cover - the loop always returns


def _iterate_position(
    chain: ArmChain, data: pin.Data, q: np.ndarray, target: np.ndarray, opts: IKOptions
) -> tuple[np.ndarray, bool, int, float, float]:
    """Damped Gauss-Newton on the position error in the base frame (orientation free)."""
    model, fid, lo, hi = chain.model, chain.tool_frame_id, chain.q_lower, chain.q_upper
    jac, integrate, aligned = pin.computeFrameJacobian, pin.integrate, pin.LOCAL_WORLD_ALIGNED
    oMf = data.oMf
    damping = opts.damping * np.eye(3)
    tol_p2 = opts.position_tolerance_m**2
    window, ratio = opts.stall_window, opts.stall_ratio
    history: list[float] = []
    v = np.zeros(model.nv)
    for it in range(opts.max_iterations + 1):
        j = jac(model, data, q, fid, aligned)[:3, 1:]  # also updates oMf[fid]
        e = target - oMf[fid].translation
        pos2 = float(e @ e)
        if pos2 <= tol_p2:
            return q, True, it, math.sqrt(pos2), 0.0
        history.append(pos2)
        if it == opts.max_iterations or (
            it >= 2 * window and it % window == 0 and pos2 > ratio * history[-1 - window]
        ):
            return q, False, it, math.sqrt(pos2), 0.0
        v[1:] = j.T @ _solve(j @ j.T + damping, e)
        q = integrate(model, q, v)
        np.minimum(q, hi, out=q)
        np.maximum(q, lo, out=q)
    raise AssertionError("unreachable")  # pragma: no cover - the loop always returns
