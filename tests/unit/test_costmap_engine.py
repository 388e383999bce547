"""Costmaps in the rule engine: desig-costmap rules, the costmap generator and validator."""

from __future__ import annotations

import pytest

from spatial_designators import DesignatorResolutionError, Pose
from spatial_designators.costmaps import (
    GaussianCost,
    LocationCostmap,
    OrientedBoxCost,
    constant_height_generator,
)
from spatial_designators.designators import Resolver, Verdict
from spatial_designators.errors import UnknownNameError

BOX_RULES = """
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (in-box (?x ?y ?hx ?hy)))
    (costmap ?cm)
    (costmap-add-function ?_ (box ?x ?y ?hx ?hy) ?cm)
    (costmap-add-height-generator (height 0.8) ?cm))
(<- (desig-costmap ?d ?cm)
    (desig-prop ?d (peak-at (?x ?y)))
    (costmap ?cm)
    (costmap-add-function peak (peak ?x ?y) ?cm))
"""


def make_resolver(seed: int = 0) -> Resolver:
    r = Resolver(rng=seed)
    rb = r.rule_base
    rb.register(
        "box", lambda x, y, hx, hy: OrientedBoxCost((x, y), 0.0, (hx, hy), name=f"box-{x}-{y}")
    )
    rb.register("peak", lambda x, y: GaussianCost.isotropic((x, y), 0.2, name="peak"))
    rb.register("height", constant_height_generator)
    rb.add(BOX_RULES, module="test-boxes")
    r.register_keys("location", ("in-box", "peak-at"))
    return r


def test_costmap_predicate_uses_metadata_facts():
    r = Resolver()
    (solution,) = list(r.rule_base.query("(costmap ?cm)"))
    cm = solution["?cm"]
    assert isinstance(cm, LocationCostmap)
    assert cm.grid.resolution_m == 0.01
    assert cm.grid.shape == (700, 700)
    assert cm.grid.origin_xy_m == (-3.5, -3.5)


def test_samples_lie_in_the_box_at_the_generated_height():
    r = make_resolver()
    d = r.location("((in-box (1.0 -0.5 0.2 0.1)))")
    poses = [s for s, _ in zip(d.solutions(), range(50), strict=False)]
    assert len(poses) == 50
    for p in poses:
        assert isinstance(p, Pose)
        assert 0.8 <= p.x <= 1.2 and -0.6 <= p.y <= -0.4
        assert p.z == pytest.approx(0.8)


def test_several_desig_costmaps_multiply():
    r = make_resolver()
    d = r.location("((in-box (0.0 0.0 0.5 0.5)) (in-box (0.4 0.4 0.5 0.5)))")
    for p, _ in zip(d.solutions(), range(30), strict=False):
        assert -0.1 <= p.x <= 0.5 and -0.1 <= p.y <= 0.5


def test_priority_sampler_property_gives_the_peak_first():
    r = make_resolver()
    d = r.location("((peak-at (0.503 -0.247)) (sampler priority))")
    p = d.reference()
    assert p.x == pytest.approx(0.505) and p.y == pytest.approx(-0.245)
    nxt = d.next_solution().reference()
    assert nxt.distance_to(p) == pytest.approx(0.01)


def test_unknown_sampler_is_named():
    r = make_resolver()
    with pytest.raises(UnknownNameError, match="sampler"):
        r.location("((peak-at (0.5 0.5)) (sampler best))").reference()


def make_resolver_with(sampler: str, seed: int = 0) -> Resolver:
    r = Resolver(rng=seed, sampler=sampler)
    r.rule_base.register("peak", lambda x, y: GaussianCost.isotropic((x, y), 0.2, name="peak"))
    r.rule_base.add(BOX_RULES, module="test-boxes")
    r.register_keys("location", ("in-box", "peak-at"))
    return r


def test_the_sampler_policy_is_a_resolver_argument():
    """ "priority" forces the best cell first; "random" and "auto" (no rule installed) draw."""
    desc = "((peak-at (0.503 -0.247)))"
    first = make_resolver_with("priority").location(desc).reference()
    assert first.x == pytest.approx(0.505) and first.y == pytest.approx(-0.245)
    for policy in ("random", "auto"):
        r = make_resolver_with(policy)
        assert r.costmaps.sampler == policy
        assert r.costmaps.choose_sampler(r.location(desc)) == "random"
    assert make_resolver_with("auto").location(desc).reference() != first


def test_the_auto_policy_asks_the_installed_choice_and_properties_win():
    r = make_resolver_with("auto")
    r.costmaps.set_auto_sampler(lambda d: "priority")
    d = r.location("((peak-at (0.503 -0.247)))")
    assert r.costmaps.choose_sampler(d) == "priority"
    assert d.reference().x == pytest.approx(0.505)
    forced = make_resolver_with("random")
    forced.costmaps.set_auto_sampler(lambda d: "priority")
    assert forced.costmaps.choose_sampler(d) == "random"  # a forced policy ignores the choice
    own = forced.location("((peak-at (0.503 -0.247)) (sampler priority))")
    assert own.reference().x == pytest.approx(0.505)  # the designator's property wins


def test_an_unknown_sampler_policy_is_named():
    with pytest.raises(UnknownNameError, match=r"policy .best.; known: auto, priority, random"):
        Resolver(sampler="best")
    r = make_resolver_with("auto")
    r.costmaps.set_auto_sampler(lambda d: "best")
    with pytest.raises(UnknownNameError, match="sampler"):
        r.costmaps.choose_sampler(r.location("((peak-at (0.5 0.5)))"))


def test_same_seed_same_poses():
    desc = "((in-box (0.0 0.0 1.0 1.0)))"
    a = [p for p, _ in zip(make_resolver(7).location(desc).solutions(), range(10), strict=False)]
    b = [p for p, _ in zip(make_resolver(7).location(desc).solutions(), range(10), strict=False)]
    c = [p for p, _ in zip(make_resolver(8).location(desc).solutions(), range(10), strict=False)]
    assert a == b and a != c


def test_vanished_product_is_reported():
    r = make_resolver()
    d = r.location("((in-box (-2.0 -2.0 0.2 0.2)) (in-box (2.0 2.0 0.2 0.2)))")
    with pytest.raises(DesignatorResolutionError) as info:
        d.reference()
    message = str(info.value)
    assert "box--2.0--2.0" in message and "box-2.0-2.0" in message
    assert info.value.candidates == 0


def test_no_costmap_rule_means_no_costmap_candidates():
    r = make_resolver()
    assert r.location("((pose (1 2 3)))").reference() == Pose((1, 2, 3))
    with pytest.raises(DesignatorResolutionError, match="no generator produced"):
        r.location().reference()


def test_costmap_validator_threshold_and_height():
    r = make_resolver()
    d = r.location("((peak-at (0.0 0.0)))")
    validate = r.costmaps.validate
    assert validate(d, Pose((0.0, 0.0, 0.0))) is Verdict.ACCEPT
    assert validate(d, Pose((1.0, 1.0, 0.0))) is Verdict.REJECT  # far below 20 % of the max
    assert validate(d, "not a pose") is Verdict.UNKNOWN
    boxed = r.location("((in-box (0.0 0.0 0.2 0.2)))")
    assert validate(boxed, Pose((0.0, 0.0, 0.8))) is Verdict.ACCEPT
    assert validate(boxed, Pose((0.0, 0.0, 0.75))) is Verdict.REJECT  # wrong height
    assert validate(r.location(), Pose((0, 0, 0))) is Verdict.UNKNOWN  # no costmap


def test_candidates_of_other_generators_are_checked_against_the_costmap():
    r = make_resolver()
    outside, inside = Pose((2.0, 2.0, 0.8)), Pose((0.05, 0.0, 0.8))
    r.register_generator("fixed", lambda d: [outside, inside], priority=1)
    d = r.location("((in-box (0.0 0.0 0.2 0.2)))")
    assert d.reference() == inside
    assert d.stream.stats.rejections == {"location-costmap": 1}


def test_costmap_is_cached_per_chain():
    r = make_resolver()
    d = r.location("((in-box (0.0 0.0 0.2 0.2)))")
    d2 = d.reference() and d.next_solution()
    assert r.costmaps.costmap(d) is r.costmaps.costmap(d2)
