<?xml version="1.0"?>
<!-- spatial_designators clutter: a bottle, 0.07 m diameter, 0.25 m high.
     Frame: origin at the centre of the body, z up; metres, kilograms. -->
<robot name="bottle">
  <material name="green">
    <color rgba="0.2 0.6 0.3 1"/>
  </material>
  <link name="bottle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0045" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
      <material name="green"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.25"/></geometry>
    </collision>
  </link>
</robot>
