"""The thesis designators on the built-in kitchen: plates, cutlery and a cup around plate-1.

Resolves each designator, places the object at the pose (so the next one avoids it),
checks the relations with ``describe``, and draws the fork's costmap over a top view.

Run: ``python examples/02_kitchen_relations.py [OUT_DIR]`` (pictures go to ``out/`` by default).
"""

import sys
from pathlib import Path

from spatial_designators import SpatialReasoner, describe
from spatial_designators.costmaps import render_png
from spatial_designators.world import load_scene
from spatial_designators.world.topview import top_view

out_dir = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
out_dir.mkdir(parents=True, exist_ok=True)
ISLAND = "kitchen_island_surface"

world = load_scene({"environment": "kitchen"})
reasoner = SpatialReasoner(world, seed=0)

plate = reasoner.resolve(
    f"((on {ISLAND}) (context table-setting) (object-count 4) (for plate-1))"
).solutions[0]
world.add_object("plate-1", "plate", plate.pose_in_world)
print(f"plate-1 at {plate.pose_in_world.position} on {plate.support}")

designators = {
    "fork-1": f"((left-of plate-1) (near plate-1) (for fork-1) (on {ISLAND}))",
    "knife-1": f"((right-of plate-1) (near plate-1) (for knife-1) (on {ISLAND}))",
    "cup-1": f"((right-of plate-1) (behind plate-1) (near plate-1) (for cup-1) (on {ISLAND}))",
}
for name, description in designators.items():
    if name == "fork-1":
        cm = reasoner.costmap(description)
        render_png(cm, out_dir / "fork_costmap.png", background=top_view(world, cm.grid))
    result = reasoner.resolve(description)
    placement = result.solutions[0]
    world.add_object(name, name.split("-")[0], placement.pose_in_world)
    x, y, z = placement.pose_in_world.position
    print(
        f"{name:8} at ({x:+.3f}, {y:+.3f}, {z:.3f}) yaw {placement.yaw:+.3f} rad, "
        f"{result.candidates} candidate(s), {1000 * result.seconds:.1f} ms; "
        f"holds: {sorted(describe(world, name, 'plate-1'))}"
    )

print(f"wrote {out_dir / 'fork_costmap.png'}")
world.close()
