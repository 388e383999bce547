"""Issue 11: every goal of a robot designator is honoured, or the designator is refused.

``((to see) (to reach) (obj cup-1))`` once validated only the first goal. Now the base pose
must let the robot both see and reach the target; each solution is re-checked here
independently of the validators: distance to the target within the reach ring, an arm
configuration whose forward kinematics meets the grasp, and the head camera's rays.
"""

from __future__ import annotations

import math

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.costmaps import OutsideCostmapError
from spatial_designators.errors import InvalidInputError, UnknownNameError
from spatial_designators.pose import Pose
from spatial_designators.relations.properties import ConflictingValuesError
from spatial_designators.robot.grasps import grasp_pose
from spatial_designators.robot.visibility import HeadCamera, ViewTarget
from spatial_designators.world import load_scene

TORSO_UP = 0.31
SCENE = {
    "environment": "kitchen",
    "robot": {"type": "pr2", "base": [0.5, 0.0, 0.0], "torso_height_m": TORSO_UP},
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-0.85, 1.72]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.3]},
        {"name": "far-plate", "type": "plate", "position": [50.0, 1.5, 0.0]},
    ],
}


@pytest.fixture(scope="module")
def world():
    with load_scene(SCENE, visual_shapes=False) as w:
        yield w


@pytest.fixture(scope="module")
def reasoner(world):
    return SpatialReasoner(world, seed=5)


def _base_pose(base):
    return Pose.from_xyz_yaw(base[0], base[1], 0.0, base[2])


@pytest.mark.parametrize("goals", ["(to see) (to reach)", "(to reach) (to see)"])
def test_see_and_reach_gives_a_base_that_does_both(world, reasoner, goals):
    result = reasoner.resolve(f"({goals} (obj cup-1))", n=2)
    kin = reasoner.robot.kinematics
    camera = HeadCamera(kin)
    cup = world.object("cup-1").box_in_world
    cx, cy = cup.center.position[:2]
    assert len(result.solutions) == 2
    for placement in result.solutions:
        x, y, yaw = placement.base
        # the reach ring (0.2-1.0 m), not the wider see ring (up to 3 m)
        assert 0.2 <= math.hypot(x - cx, y - cy) <= 1.0
        assert abs(math.remainder(yaw - math.atan2(cy - y, cx - x), 2 * math.pi)) <= 0.35
        # an arm reaches the grasp: forward kinematics of the reported joints
        assert placement.arm in ("left", "right") and placement.joint_positions is not None
        shoulder = reasoner.robot.checker.shoulder_xy_in_world(
            placement.arm, _base_pose(placement.base), TORSO_UP
        )
        grasp = grasp_pose(cup, shoulder).tool_pose_in_world
        reached = kin.forward(
            placement.arm,
            placement.joint_values(kin.arm_joint_names(placement.arm)),
            TORSO_UP,
            _base_pose(placement.base),
        )
        assert reached.distance_to(grasp) <= 1e-3
        # the head camera sees the cup from there
        view = camera.view(
            world, _base_pose(placement.base), ViewTarget(cup.center.position, cup), TORSO_UP
        )
        assert view.visible(0.5)


def test_both_validators_run_on_a_see_and_reach_candidate(reasoner):
    """A base that sees the cup from 2 m is refused because nothing reaches from there."""
    robot = reasoner.robot
    d = reasoner.location("((to see) (to reach) (obj cup-1))")
    cx, cy = reasoner.world.object("cup-1").box_in_world.center.position[:2]
    far = Pose.from_xyz_yaw(cx + 2.0, cy, 0.0, math.pi)  # on free floor, facing the cup
    see_only = reasoner.location("((to see) (obj cup-1))")
    assert robot.validate_visibility(see_only, far).value == "accept"
    assert robot.validate_geometry(see_only, far).value == "accept"
    assert robot.validate_geometry(d, far).value == "reject"  # beyond the reach ring
    assert robot.validate_visibility(d, far).value == "accept"
    assert robot.validate_reach(d, far).value == "reject"
    assert robot.ring(d).max_m == pytest.approx(1.0)


@pytest.mark.parametrize(
    "designator",
    [
        "((to fly) (obj cup-1))",
        "((to see) (to fly) (obj cup-1))",
        "((to reach) (to 3) (obj cup-1))",
    ],
)
def test_an_unknown_goal_is_named_with_the_known_ones(reasoner, designator):
    with pytest.raises(UnknownNameError, match=r"robot location goal \(to \.\.\.\).*reach, see"):
        reasoner.resolve(designator)
    with pytest.raises(UnknownNameError, match="reach, see"):
        reasoner.costmap(designator)


@pytest.mark.parametrize(
    ("designator", "key"),
    [
        ("((to reach) (obj cup-1) (obj plate-1))", "obj"),
        ("((to reach) (obj cup-1) (arm left) (arm right))", "arm"),
        ("((to reach) (pose (0.5 -0.5 0.9)) (pose (0.4 -0.5 0.9)))", "pose"),
    ],
)
def test_a_robot_key_with_two_different_values_is_refused(reasoner, designator, key):
    with pytest.raises(ConflictingValuesError, match=f"key '{key}' 2 different values") as e:
        reasoner.resolve(designator)
    assert e.value.key == key and isinstance(e.value, InvalidInputError)


def test_repeating_a_robot_key_with_the_same_value_is_harmless(reasoner):
    a = reasoner.robot.target(reasoner.location("((to reach) (to reach) (obj cup-1) (obj cup-1))"))
    assert a.goals == ("reach",) and a.name == "cup-1"


def test_obj_and_pose_together_are_refused(reasoner):
    with pytest.raises(InvalidInputError, match=r"both \(obj NAME\) and \(pose P\)"):
        reasoner.resolve("((to reach) (obj cup-1) (pose (0.5 -0.5 0.9)))")


def test_two_reachable_by_values_are_refused(reasoner):
    with pytest.raises(ConflictingValuesError, match="reachable-by"):
        reasoner.resolve("((near plate-1) (for fork-1) (reachable-by pr2) (reachable-by none))")


@pytest.mark.parametrize(
    "designator", ["((to reach) (obj far-plate))", "((to see) (pose (50 1.5 0.9)))"]
)
def test_a_target_off_the_map_names_it_and_the_extent(reasoner, designator):
    with pytest.raises(OutsideCostmapError, match=r"robot target '.+' at \(50\.00, 1\.50\) m") as e:
        reasoner.resolve(designator)
    assert "costmap extent x [" in str(e.value) and "robot-range" not in str(e.value)
    with pytest.raises(OutsideCostmapError):
        reasoner.costmap(designator)
