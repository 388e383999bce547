<?xml version="1.0"?>
<!-- issue 15 test map: a small side table and nothing else (no floor link). Its top
     side_table_surface is ONE box of 0.70 x 0.30 x 0.03 m centred at (0.5, 0.0, 0.705) m, yaw 0:
     the surface is the rectangle x [0.15, 0.85] m, y [-0.15, 0.15] m with its top at 0.72 m.
     The leg side_table_leg is a box of 0.1 x 0.1 x 0.69 m under its centre. Two plates (0.26 m
     across, nearly its width) need 0.52 m of its 0.70 m length, so one placed anywhere near the
     middle leaves no room for the other. Metres, kilograms. -->
<robot name="side_table_map">
  <link name="side_table_base"/>
  <link name="side_table_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.70 0.30 0.03"/></geometry>
    </collision>
  </link>
  <link name="side_table_leg">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.69"/></geometry>
    </collision>
  </link>
  <joint name="side_table_surface_joint" type="fixed">
    <parent link="side_table_base"/>
    <child link="side_table_surface"/>
    <origin xyz="0.5 0.0 0.705" rpy="0 0 0"/>
  </joint>
  <joint name="side_table_leg_joint" type="fixed">
    <parent link="side_table_base"/>
    <child link="side_table_leg"/>
    <origin xyz="0.5 0.0 0.345" rpy="0 0 0"/>
  </joint>
</robot>
