"""Plans (issue 16): designators of one shape share a derivation while nothing changes."""

from __future__ import annotations

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.world import load_scene

ISLAND = "kitchen_island_surface"
SCENE = {
    "environment": "kitchen",
    "objects": [
        {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
        {"name": "cup-1", "type": "cup", "position": [-1.2, 2.2]},
    ],
}


@pytest.fixture
def world():
    with load_scene(SCENE, visual_shapes=False) as w:
        yield w


def costmap(reasoner, text):
    return reasoner.resolver.costmaps.costmap(reasoner.location(text))


def shared(a, b) -> bool:
    """Whether two designators' costmaps come from one derivation (one computed matrix)."""
    return a.window_matrix is b.window_matrix


def test_one_shape_one_costmap_until_the_world_or_the_rules_change(world):
    r = SpatialReasoner(world, seed=0)
    a = costmap(r, f"((on {ISLAND}) (for plate-7))")
    assert shared(costmap(r, f"((on {ISLAND}) (for plate-8))"), a)  # a new name: its type
    assert not shared(costmap(r, f"((on {ISLAND}) (for cup-7))"), a)  # another type
    assert not shared(
        costmap(r, f"((on {ISLAND}) (for cup-1))"), costmap(r, f"((on {ISLAND}) (for cup-2))")
    )
    near = costmap(r, "((left-of plate-1) (near plate-1) (for fork-3))")
    assert shared(costmap(r, "((left-of plate-1) (near plate-1) (for fork-4))"), near)
    world.move_object("plate-1", (-1.0, 1.2))  # the reference moved: derived again
    moved = costmap(r, "((left-of plate-1) (near plate-1) (for fork-5))")
    assert not shared(moved, near)
    assert moved.window != near.window
    r.resolver.rule_base.add("(some-fact 1)", module="test")
    assert not shared(costmap(r, "((left-of plate-1) (near plate-1) (for fork-6))"), moved)


def test_plans_give_the_same_poses_as_fresh_derivations(world):
    texts = [f"((on {ISLAND}) (for plate-{k}))" for k in range(2, 6)] + [
        f"((left-of plate-1) (near plate-1) (for fork-{k}))" for k in range(1, 5)
    ]

    def run(plans: bool) -> list:
        r = SpatialReasoner(world, seed=3)
        if not plans:
            r.resolver.costmaps.set_plan_key(None)
        return [r.resolve(t, n=3).solutions for t in texts]

    snapshot = world.snapshot()
    with_plans = run(True)
    world.restore(snapshot)
    assert with_plans == run(False)


def test_the_world_revision_counts_changes_not_probes(world):
    before = world.revision
    world.add_object("cup-2", "cup", (-1.0, 2.0))
    world.move_object("cup-2", (-1.1, 2.0))
    assert world.revision == before + 2
    snap = world.snapshot()
    world.contacts("cup-2", world.object_pose("cup-2"))
    world.probe_contacts("cup", world.object_pose("cup-2"))
    world.settle(["cup-2"], duration_s=0.05)
    assert world.revision == before + 2  # probes put everything back
    world.remove_object("cup-2")
    world.restore(snap)
    assert world.revision == before + 4


def test_the_rule_base_revision_counts_changes(world):
    rb = SpatialReasoner(world).resolver.rule_base
    before = rb.revision
    rb.add("(colour red)", module="test")
    rb.register("double", lambda x: 2 * x)
    rb.remove_module("test")
    assert rb.revision == before + 3


def test_a_type_registered_again_is_derived_again(world):
    """Re-registering a type (other geometry) must not reuse a costmap eroded by the old one."""
    r = SpatialReasoner(world, seed=0)
    a = costmap(r, f"((on {ISLAND}) (for bowl-7))")
    before = world.object_types.revision
    world.object_types.register(world.object_types.get("bowl"), replace=True)
    assert world.object_types.revision == before + 1
    assert not shared(costmap(r, f"((on {ISLAND}) (for bowl-8))"), a)


def test_other_knowledge_is_derived_again(world):
    from spatial_designators.knowledge import Knowledge

    r = SpatialReasoner(world, seed=0)
    a = costmap(r, f"((on {ISLAND}) (for bowl-7))")
    r.knowledge = Knowledge.default()  # an equal but other knowledge base
    r.context.knowledge = r.knowledge
    assert not shared(costmap(r, f"((on {ISLAND}) (for bowl-8))"), a)


def test_a_nested_designator_has_no_plan(world):
    """A nested designator is not plain data: its resolution could differ each time."""
    from spatial_designators.relations.rules import plan_key

    r = SpatialReasoner(world, seed=0)
    rb = r.resolver.rule_base
    nested = r.location(f"((on {ISLAND}) (for plate-2))")
    assert plan_key(r.context, rb, r.location((("location", nested), ("for", "plate-3")))) is None
    plain = plan_key(r.context, rb, r.location(f"((on {ISLAND}) (for plate-4))"))
    assert plain is not None
    assert plain == plan_key(r.context, rb, r.location(f"((on {ISLAND}) (for plate-5))"))


def test_plans_are_bounded(world):
    from spatial_designators.designators.costmap_rules import MAX_PLANS

    r = SpatialReasoner(world, seed=0)
    for k in range(MAX_PLANS + 10):  # every x another shape
        costmap(r, f"((on {ISLAND}) (for plate-1) (context table-setting) (object-count {k + 1}))")
    assert len(r.resolver.costmaps._plans) == MAX_PLANS


def test_groundings_are_queried_once_per_designator(world, monkeypatch):
    """The grounding validator judges every candidate against the designator's groundings,
    queried once (was: a rule query per candidate)."""
    from spatial_designators.designators import rules

    calls = []
    real = rules.grounding_solutions

    def counting(rb, predicate, designator):
        calls.append(designator)
        return real(rb, predicate, designator)

    monkeypatch.setattr(rules, "grounding_solutions", counting)
    r = SpatialReasoner(world, seed=0)
    entry = r.resolver._validators["location-grounding"]
    judged = []
    validate = entry.function
    entry.function = lambda d, c: judged.append(d) or validate(d, c)
    text = f"((on {ISLAND}) (for plate-9) (sampler random))"
    result = r.resolve(text, n=6)
    assert len(result.solutions) == 6
    assert len(calls) == len({id(d) for d in calls})  # one query per designator of the chain
    assert len(judged) >= len(calls) and len(calls) <= 6
    # a designator judged many times: still one query
    d = r.location(text)
    calls.clear()
    for _ in range(5):
        entry.function(d, result.solutions[0].pose_in_world)
    assert len(calls) == 1


def test_a_given_pose_is_still_honoured(world):
    r = SpatialReasoner(world, seed=0)
    pose = r.resolve(f"((on {ISLAND}) (for plate-9))").solutions[0].pose_in_world
    given = f"((pose ({pose.x} {pose.y} {pose.z})) (on {ISLAND}) (for plate-9))"
    again = r.resolve(given).solutions[0].pose_in_world
    assert abs(again.x - pose.x) < 0.025 and abs(again.y - pose.y) < 0.025


def test_an_int_and_a_float_are_other_shapes(world):
    """``2`` and ``2.0`` are equal in Python, yet a rule refuses one of them."""
    from spatial_designators.errors import InvalidInputError

    r = SpatialReasoner(world, seed=0)
    shape = f"((on {ISLAND}) (context table-setting) (object-count 2) (for plate-7))"
    assert r.resolve(shape).solutions
    with pytest.raises(InvalidInputError, match="whole number"):
        r.resolve(shape.replace("(object-count 2)", "(object-count 2.0)").replace("-7", "-8"))


def test_a_rule_naming_the_new_object_keeps_its_name_in_the_key(world):
    r = SpatialReasoner(world, seed=0)
    rb = r.resolver.rule_base
    from spatial_designators.costmaps import GaussianCost

    rb.register("vip-gauss", lambda: GaussianCost.isotropic((-1.0, 1.5), 0.2))
    rb.add(
        "(<- (desig-costmap ?d ?cm) (desig-prop ?d (for cup-7)) (costmap ?cm)"
        " (costmap-add-function vip (vip-gauss) ?cm))",
        module="test",
    )
    vip = costmap(r, f"((on {ISLAND}) (for cup-7))")
    other = costmap(r, f"((on {ISLAND}) (for cup-8))")
    assert any("vip" in name for name in vip.function_names)
    assert not any("vip" in name for name in other.function_names)


def test_what_one_caller_adds_to_its_costmap_stays_its_own(world):
    from spatial_designators.costmaps import GaussianCost

    r = SpatialReasoner(world, seed=0)
    mine = costmap(r, f"((on {ISLAND}) (for cup-7))")
    mine.add_function(GaussianCost.isotropic((-1.0, 1.5), 0.05, name="mine"))
    theirs = costmap(r, f"((on {ISLAND}) (for cup-8))")
    assert shared(mine, theirs)
    assert "mine" not in theirs.function_names
    assert len(r.resolve(f"((on {ISLAND}) (for cup-9))").solutions) == 1
