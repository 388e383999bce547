"""The PR2: base poses to reach and to see a plate, and a reachable put-down location.

Run: ``python examples/04_robot_reach.py [OUT_DIR]``
"""

from spatial_designators import SpatialReasoner
from spatial_designators.world import load_scene

world = load_scene(
    {
        "environment": "kitchen",
        "robot": {"type": "pr2", "base": [0.3, 1.5, 3.14159]},
        "objects": [{"name": "plate-1", "type": "plate", "position": [-0.9, 1.5]}],
    }
)
reasoner = SpatialReasoner(world, seed=0)

for description in ("((to reach) (obj plate-1))", "((to see) (obj plate-1))"):
    p = reasoner.resolve(description).solutions[0]
    x, y, _ = p.pose_in_world.position
    arm = f", arm {p.arm}" if p.arm else ""
    print(f"{description:28} base at ({x:+.2f}, {y:+.2f}) yaw {p.yaw:+.2f} rad{arm}")

put_down = (
    "((left-of plate-1) (near plate-1) (for fork-1) (on kitchen_island_surface) (reachable-by pr2))"
)
p = reasoner.resolve(put_down).solutions[0]
print(f"fork-1 at {tuple(round(v, 3) for v in p.pose_in_world.position)}")
print(f"  put there from base {tuple(round(v, 2) for v in p.base)} with the {p.arm} arm")
world.close()
