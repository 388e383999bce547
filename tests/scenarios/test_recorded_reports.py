"""The PR2's 4-set table setting reproduces the reports recorded for seeds 0, 1 and 2.

``tests/data/pr2_reports/seed_S.json`` were written by this library: first with issue 11
landed (they held through issues 12 to 14), re-recorded for issue 15, a deliberate behaviour
change (each set solved as an arrangement, staging spread over the surfaces by a fill budget,
a pick's closest-corner search given up after 10 rejections: the same 16 objects on the same
supports, at other poses). A refactoring that keeps behaviour gives the same objects in the same
order, on the same supports, at the same positions (to 0.1 mm), with the same arms and base
poses (to 0.1 mm / 1e-4 rad). Re-record only for a deliberate behaviour change, and say so in
the commit.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from spatial_designators.scenarios.table_setting import (
    TableSetting,
    TableSettingConfig,
    kitchen_scene,
)
from spatial_designators.world import load_scene

RECORDED = Path(__file__).parent.parent / "data" / "pr2_reports"
POSITION_TOLERANCE_M = 1e-4
ANGLE_TOLERANCE_RAD = 1e-4


def _close(a: list[float], b: list[float], tolerance: float) -> bool:
    return len(a) == len(b) and all(
        math.isclose(x, y, abs_tol=tolerance) for x, y in zip(a, b, strict=True)
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_four_sets_match_the_recorded_report(seed):
    recorded = json.loads((RECORDED / f"seed_{seed}.json").read_text())
    with load_scene(kitchen_scene()) as world:
        report = TableSetting(world, TableSettingConfig(sets=4, seed=seed)).run().to_json()
    assert report["success"] == recorded["success"]
    assert [(f["object"], f["stage"]) for f in report["failures"]] == [
        (f["object"], f["stage"]) for f in recorded["failures"]
    ]
    got, want = report["placements"], recorded["placements"]
    assert [(p["object"], p["type"], p["support"], p["arm"]) for p in got] == [
        (p["object"], p["type"], p["support"], p["arm"]) for p in want
    ]
    for g, w in zip(got, want, strict=True):
        assert _close(g["position"], w["position"], POSITION_TOLERANCE_M), g["object"]
        assert _close(g["orientation"], w["orientation"], ANGLE_TOLERANCE_RAD), g["object"]
        assert (g["base"] is None) == (w["base"] is None), g["object"]
        if w["base"] is not None:
            assert _close(g["base"][:2], w["base"][:2], POSITION_TOLERANCE_M), g["object"]
            yaw_gap = math.remainder(g["base"][2] - w["base"][2], 2 * math.pi)
            assert abs(yaw_gap) < ANGLE_TOLERANCE_RAD, g["object"]
