<?xml version="1.0"?>
<!-- spatial_designators tableware: bowl, 0.16 m diameter, 0.06 m high (a solid cylinder).
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="bowl">
  <material name="white">
    <color rgba="0.95 0.95 0.95 1"/>
  </material>
  <link name="bowl">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00057" ixy="0" ixz="0" iyy="0.00057" iyz="0" izz="0.00096"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.06"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.06"/></geometry>
    </collision>
  </link>
</robot>
