<?xml version="1.0"?>
<!-- spatial_designators tableware: cup, 0.08 m diameter, 0.1 m high.
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="cup">
  <material name="white">
    <color rgba="0.95 0.95 0.95 1"/>
  </material>
  <link name="cup">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000185" ixy="0" ixz="0" iyy="0.000185" iyz="0" izz="0.00012"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.1"/></geometry>
    </collision>
  </link>
</robot>
