"""Environments with 128 or more joints work: pybullet 3.2.7's getLinkState is never needed."""

from __future__ import annotations

import pytest

from spatial_designators.world import World

N_LINKS = 140


def _big_urdf(path):
    links = ['<link name="base"/>']
    joints = []
    for i in range(N_LINKS):
        name = f"shelf_{i}_surface" if i in (3, 135) else f"block_{i}"
        links.append(
            f'<link name="{name}"><collision><origin xyz="0 0 0.49"/>'
            '<geometry><box size="0.3 0.3 0.02"/></geometry></collision></link>'
        )
        joints.append(
            f'<joint name="j{i}" type="fixed"><parent link="base"/><child link="{name}"/>'
            f'<origin xyz="{0.5 * i} 0 0"/></joint>'
        )
    path.write_text(
        '<?xml version="1.0"?>\n<robot name="big">\n' + "\n".join(links + joints) + "\n</robot>\n"
    )
    return path


@pytest.mark.parametrize("index", [3, 135])
def test_surfaces_and_contacts_in_an_environment_with_many_joints(tmp_path, index):
    with World(visual_shapes=False) as world:
        world.add_environment(_big_urdf(tmp_path / "big.urdf"))
        surface = world.surface(f"shelf_{index}_surface")
        assert surface.center_xy_in_world == pytest.approx((0.5 * index, 0.0))
        assert surface.top_z_m == pytest.approx(0.5)
        world.add_object("cup-1", "cup", (0.5 * index, 0.0))
        assert world.object("cup-1").aabb_in_world.min_m[2] == pytest.approx(0.5)
        report = world.contacts("cup-1")
        assert [c.link for c in report.environment] == [f"shelf_{index}_surface"]
        assert report.is_free
        sunk = world.object_pose("cup-1")
        assert world.contacts("cup-1", type(sunk)((sunk.x, sunk.y, sunk.z - 0.01))).collides()
