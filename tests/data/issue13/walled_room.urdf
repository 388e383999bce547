<?xml version="1.0"?>
<!-- issue 13 test room: four walls and one table, no floor link. The walls are boxes 2.5 m
     high and 0.1 m thick whose inner faces enclose x [-2, 2] m, y [-2, 2] m: wall_east and
     wall_west are 0.1 x 4.2 m centred at x = +-2.05, wall_north and wall_south 4.2 x 0.1 m
     centred at y = +-2.05 (they overlap at the corners, so the room is closed). The table top
     room_table_surface is a 1.0 x 0.6 x 0.04 m box centred at (0, 0.5) with its top at
     0.75 m (footprint x [-0.5, 0.5] m, y [0.2, 0.8] m), on four 0.04 x 0.04 x 0.71 m legs
     inset 0.05 m from its corners. Metres, kilograms. -->
<robot name="walled_room">
  <link name="world"/>
  <link name="wall_east">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 4.2 2.5"/></geometry>
    </collision>
  </link>
  <link name="wall_west">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 4.2 2.5"/></geometry>
    </collision>
  </link>
  <link name="wall_north">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="4.2 0.1 2.5"/></geometry>
    </collision>
  </link>
  <link name="wall_south">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="4.2 0.1 2.5"/></geometry>
    </collision>
  </link>
  <link name="room_table_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.0 0.6 0.04"/></geometry>
    </collision>
  </link>
  <link name="room_table_legs">
    <collision>
      <origin xyz="0.43 0.23 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.71"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.43 0.23 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.71"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.43 -0.23 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.71"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.43 -0.23 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.71"/></geometry>
    </collision>
  </link>
  <joint name="wall_east_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_east"/>
    <origin xyz="2.05 0 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="wall_west_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_west"/>
    <origin xyz="-2.05 0 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="wall_north_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_north"/>
    <origin xyz="0 2.05 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="wall_south_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_south"/>
    <origin xyz="0 -2.05 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="room_table_surface_joint" type="fixed">
    <parent link="world"/>
    <child link="room_table_surface"/>
    <origin xyz="0 0.5 0.73" rpy="0 0 0"/>
  </joint>
  <joint name="room_table_legs_joint" type="fixed">
    <parent link="world"/>
    <child link="room_table_legs"/>
    <origin xyz="0 0.5 0.355" rpy="0 0 0"/>
  </joint>
</robot>
