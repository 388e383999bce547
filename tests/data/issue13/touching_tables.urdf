<?xml version="1.0"?>
<!-- issue 13 test room: two tables side by side on a 4 x 4 m floor, tops 0.75 m high.
     table_a_surface: 1.0 x 0.8 x 0.04 m box centred at (-0.5, 0), footprint x [-1.0, 0.0] m,
     y [-0.4, 0.4] m. table_b_surface: the same box centred at (0.5, 0), footprint x [0.0, 1.0] m,
     y [-0.4, 0.4] m: A's right edge (x = 0) is B's left edge. Metres, kilograms. -->
<robot name="touching_tables_room">
  <link name="world"/>
  <link name="floor">
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="4 4 0.05"/></geometry>
    </collision>
  </link>
  <link name="table_a_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.0 0.8 0.04"/></geometry>
    </collision>
  </link>
  <link name="table_b_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.0 0.8 0.04"/></geometry>
    </collision>
  </link>
  <joint name="floor_joint" type="fixed">
    <parent link="world"/>
    <child link="floor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="table_a_joint" type="fixed">
    <parent link="world"/>
    <child link="table_a_surface"/>
    <origin xyz="-0.5 0 0.73" rpy="0 0 0"/>
  </joint>
  <joint name="table_b_joint" type="fixed">
    <parent link="world"/>
    <child link="table_b_surface"/>
    <origin xyz="0.5 0 0.73" rpy="0 0 0"/>
  </joint>
</robot>
