<?xml version="1.0"?>
<!-- issue 13 test map: a round table and nothing else (no floor link). Its top
     round_table_surface is ONE cylinder of radius 0.45 m and length 0.03 m centred at
     (0.3, -0.2) m with its top at 0.72 m (z [0.69, 0.72] m): the surface is the disc of radius
     0.45 m around (0.3, -0.2). The leg round_table_leg is a cylinder of radius 0.05 m from the
     floor to the top's underside (z [0, 0.69] m) on the same axis. Metres, kilograms. -->
<robot name="round_table_map">
  <link name="round_table_base"/>
  <link name="round_table_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.45" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="round_table_leg">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.69"/></geometry>
    </collision>
  </link>
  <joint name="round_table_surface_joint" type="fixed">
    <parent link="round_table_base"/>
    <child link="round_table_surface"/>
    <origin xyz="0.3 -0.2 0.705" rpy="0 0 0"/>
  </joint>
  <joint name="round_table_leg_joint" type="fixed">
    <parent link="round_table_base"/>
    <child link="round_table_leg"/>
    <origin xyz="0.3 -0.2 0.345" rpy="0 0 0"/>
  </joint>
</robot>
