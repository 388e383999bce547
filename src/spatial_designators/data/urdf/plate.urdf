<?xml version="1.0"?>
<!-- spatial_designators tableware: plate, 0.26 m diameter, 0.02 m high.
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="plate">
  <material name="white">
    <color rgba="0.95 0.95 0.95 1"/>
  </material>
  <link name="plate">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.001703" ixy="0" ixz="0" iyy="0.001703" iyz="0" izz="0.00338"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.13" length="0.02"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.13" length="0.02"/></geometry>
    </collision>
  </link>
</robot>
