"""Written numbers are rounded: 0.1 mm for lengths, 1e-6 for angles, no float noise."""

from __future__ import annotations

import json

from spatial_designators import rounding
from spatial_designators.world import load_scene, scene_summary


def floats(value):
    """Every float in a JSON-ready value."""
    if isinstance(value, float):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from floats(v)
    elif isinstance(value, (list, tuple)):
        for v in value:
            yield from floats(v)


def decimals(x: float) -> int:
    text = repr(x)
    assert "e" not in text, text  # no 6.1e-17 noise
    return len(text.split(".")[1]) if "." in text else 0


def test_the_helpers_round_and_drop_negative_zeros():
    assert rounding.metres(1.3149999999999995) == 1.315
    assert rounding.metres(0.00004) == 0.0
    assert repr(rounding.metres(-0.00001)) == "0.0"
    assert rounding.radians(6.123233995736766e-17) == 0.0
    assert rounding.radians(3.14159265358979) == 3.141593
    assert rounding.base_pose((1.00004, -2.00006, 1.5707963267)) == [1.0, -2.0001, 1.570796]
    assert rounding.seconds(0.0123456789) == 0.012346  # a given number, not a measured time
    assert rounding.ms(12.3456789) == 12.346


def test_the_scene_summary_has_no_float_noise():
    scene = {
        "environment": "kitchen",
        "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.3449999999999998]}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        summary = scene_summary(world)
    values = list(floats(summary))
    assert values
    assert max(decimals(v) for v in values) <= 8  # areas keep 1e-8 m^2
    plate = summary["objects"][0]
    assert all(decimals(v) <= 4 for v in plate["position"])
    assert all(decimals(v) <= 6 for v in plate["orientation"])
    assert plate["position"][1] == 1.345
    json.dumps(summary)  # still plain JSON


def test_resolve_and_arrange_json_are_rounded():
    from spatial_designators import SpatialReasoner

    scene = {
        "environment": "kitchen",
        "objects": [{"name": "plate-1", "type": "plate", "position": [-1.0, 1.3449999999999998]}],
    }
    with load_scene(scene, visual_shapes=False) as world:
        r = SpatialReasoner(world, seed=0)
        resolved = r.resolve("((left-of plate-1) (near plate-1) (for fork-1))", n=2).to_json()
        arranged = r.arrange(
            {"fork-1": "((left-of plate-1) (near plate-1))", "knife-1": "((right-of plate-1))"}
        ).to_json()
    for document in (resolved, arranged):
        assert all(decimals(v) <= 6 for v in floats(document))
    for solution in resolved["solutions"]:
        assert all(decimals(v) <= 4 for v in solution["position"])
    for placed in arranged["placements"].values():
        assert all(decimals(v) <= 4 for v in placed["position"])
