<?xml version="1.0"?>
<!-- issue 13 test map: a lone desk and nothing else (no floor link, no walls). The desk top
     desk_surface is a 1.2 x 0.6 x 0.04 m box centred at (0, 0) with its top at 0.74 m, so its
     footprint is x [-0.6, 0.6] m, y [-0.3, 0.3] m. Metres, kilograms. -->
<robot name="lone_desk_map">
  <link name="world"/>
  <link name="desk_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.2 0.6 0.04"/></geometry>
    </collision>
  </link>
  <joint name="desk_surface_joint" type="fixed">
    <parent link="world"/>
    <child link="desk_surface"/>
    <origin xyz="0 0 0.72" rpy="0 0 0"/>
  </joint>
</robot>
