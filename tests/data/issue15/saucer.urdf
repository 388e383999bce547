<?xml version="1.0"?>
<!-- issue 15 test type: a saucer, a disc of radius 0.075 m and height 0.012 m.
     Frame: origin at the centre of the disc, z up; metres, kilograms. -->
<robot name="saucer">
  <link name="saucer">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000213" ixy="0" ixz="0" iyy="0.000213" iyz="0" izz="0.000422"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.012"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.012"/></geometry>
    </collision>
  </link>
</robot>
