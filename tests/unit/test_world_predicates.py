"""World queries in the rule engine: object, surface, supported-by, contact, above."""

from __future__ import annotations

import pytest

from spatial_designators import SpatialReasoner
from spatial_designators.world import load_scene


@pytest.fixture(scope="module")
def rb():
    world = load_scene(
        {
            "environment": "kitchen",
            "objects": [
                {"name": "plate-1", "type": "plate", "position": [-1.0, 1.5]},
                {"name": "cup-1", "type": "cup", "position": [-1.0, 2.2]},
                {"name": "plate-2", "type": "plate", "position": [1.5, 0.8]},
                {"name": "cup-2", "type": "cup", "position": [-1.0, 1.5, 0.931]},
            ],
        }
    )
    yield SpatialReasoner(world).resolver.rule_base
    world.close()


def values(rb, query, var):
    return sorted(s[var] for s in rb.query(query))


def test_supported_by_enumerates_the_island(rb):
    assert values(rb, "(supported-by ?o kitchen_island_surface)", "?o") == ["cup-1", "plate-1"]
    assert values(rb, "(supported-by plate-2 ?s)", "?s") == ["sink_area_surface"]
    assert values(rb, "(supported-by cup-2 ?s)", "?s") == []  # it stands on the plate


def test_objects_types_poses_and_surfaces(rb):
    assert values(rb, "(object ?o)", "?o") == ["cup-1", "cup-2", "plate-1", "plate-2"]
    assert values(rb, "(object-type ?o plate)", "?o") == ["plate-1", "plate-2"]
    ((position, orientation),) = values(rb, "(object-pose plate-1 ?p)", "?p")
    assert position[:2] == pytest.approx((-1.0, 1.5)) and len(orientation) == 4
    assert "table_surface" in values(rb, "(surface ?s)", "?s")
    assert values(rb, "(supporting-surface cup-1 ?s)", "?s") == ["kitchen_island_surface"]


def test_contact_and_above(rb):
    assert values(rb, "(above ?a plate-1)", "?a") == ["cup-2"]
    assert values(rb, "(contact cup-2 ?b)", "?b") == ["plate-1"]
    assert values(rb, "(contact cup-1 ?b)", "?b") == []


def test_rules_can_use_world_queries(rb):
    rb.add("(<- (on-island ?o) (supported-by ?o kitchen_island_surface) (object-type ?o cup))")
    assert values(rb, "(on-island ?o)", "?o") == ["cup-1"]


def test_the_predicates_live_beside_the_rules_and_install_on_any_rule_base():
    """``relations.world_predicates`` binds a world to a bare rule base; ``world/`` has no logic."""
    from spatial_designators.logic import RuleBase
    from spatial_designators.relations.world_predicates import install_world_predicates

    with load_scene(
        {
            "environment": "kitchen",
            "objects": [{"name": "cup-1", "type": "cup", "position": [-1.0, 2.2]}],
        }
    ) as world:
        bare = RuleBase()
        install_world_predicates(bare, world)
        assert values(bare, "(supported-by ?o ?s)", "?s") == ["kitchen_island_surface"]


def test_no_module_of_the_world_package_imports_the_logic_engine():
    """Every import statement under world/ (lazy ones too) stays clear of ``logic``."""
    import ast
    from pathlib import Path

    import spatial_designators.world as world_package

    for path in Path(world_package.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                names = [("." * node.level) + (node.module or "")]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            assert not any(n.split(".")[-1] == "logic" or ".logic" in n for n in names), path
