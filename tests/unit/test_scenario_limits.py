"""The scenario's temporary limits, and its re-check of an arranged put-down."""

from __future__ import annotations

import pytest

from spatial_designators.pose import Pose
from spatial_designators.reasoner import Placement
from spatial_designators.scenarios.limits import lowered
from spatial_designators.scenarios.table_setting import (
    TableSetting,
    TableSettingConfig,
    kitchen_scene,
)
from spatial_designators.world import load_scene


class Owner:
    limit = 12


def test_a_lowered_limit_comes_back_also_after_an_error():
    owner = Owner()
    with lowered(owner, "limit", 4):
        assert owner.limit == 4
    assert owner.limit == 12
    with lowered(owner, "limit", 40):  # never raised: at most the value
        assert owner.limit == 12
    with pytest.raises(RuntimeError), lowered(owner, "limit", 3):
        raise RuntimeError("a failing step")
    assert owner.limit == 12
    with pytest.raises(KeyboardInterrupt), lowered(owner, "limit", 3):
        raise KeyboardInterrupt
    assert owner.limit == 12


def test_an_arranged_put_down_is_searched_again_when_its_base_is_blocked():
    with load_scene(kitchen_scene()) as world:
        run = TableSetting(world, TableSettingConfig(sets=1, seed=4))
        assert run.prepare() == []
        robot = run.reasoner.robot
        plate = run.reasoner.resolve(run.items[0].designator).solutions[0].pose_in_world
        world.move_object("plate-1", plate)
        item = run.items[1]  # cup-1
        designator = run.reasoner.location(run._designator_text(item))
        pose = run.reasoner.resolve(designator).solutions[0]
        assert pose.base is not None and pose.arm is not None
        kept = run._at_planned(item, designator, pose)
        assert kept is not None and kept[0] is pose  # still free: used as it is
        # a cereal box where the arranged base stands: another base for the same pose
        world.add_object("cereal-9", "cereal", (pose.base[0], pose.base[1], 0.0))
        moved = run._at_planned(item, designator, pose)
        assert moved is not None
        assert moved[0].pose_in_world == pose.pose_in_world and moved[0].base != pose.base
        assert robot.checker.still_free(
            moved[0].base, moved[0].arm, moved[0].joint_positions, (item.name,)
        )
        # a pose 2 m up: no base reaches it, so the object's own designator takes over
        p = pose.pose_in_world
        high = Pose((p.x, p.y, 2.5), p.orientation)
        unreachable = Placement(high, pose.support, pose.base, pose.arm, pose.joint_positions)
        assert run._at_planned(item, designator, unreachable) is None
