<?xml version="1.0"?>
<!-- issue 11 test room: a 1.2 x 0.8 m table top (link table_surface, 0.73 m high) on one leg,
     turned 30 degrees (0.5235987755982988 rad) about z and standing at (0.5, 0.3) m, on a
     4 x 4 m floor. Metres, kilograms. -->
<robot name="rotated_table_room">
  <link name="world"/>
  <link name="floor">
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="4 4 0.05"/></geometry>
    </collision>
  </link>
  <link name="table">
    <collision>
      <origin xyz="0 0 0.355" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.71"/></geometry>
    </collision>
  </link>
  <link name="table_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.2 0.8 0.04"/></geometry>
    </collision>
  </link>
  <joint name="floor_joint" type="fixed">
    <parent link="world"/>
    <child link="floor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="table_joint" type="fixed">
    <parent link="world"/>
    <child link="table"/>
    <origin xyz="0.5 0.3 0" rpy="0 0 0.5235987755982988"/>
  </joint>
  <joint name="table_surface_joint" type="fixed">
    <parent link="table"/>
    <child link="table_surface"/>
    <origin xyz="0 0 0.73" rpy="0 0 0"/>
  </joint>
</robot>
