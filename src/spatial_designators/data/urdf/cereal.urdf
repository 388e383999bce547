<?xml version="1.0"?>
<!-- spatial_designators clutter: a cereal box, 0.19 m x 0.07 m x 0.28 m.
     Frame: origin at the centre of the box, z up; metres, kilograms. -->
<robot name="cereal">
  <material name="yellow">
    <color rgba="0.9 0.75 0.2 1"/>
  </material>
  <link name="cereal">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0028" ixy="0" ixz="0" iyy="0.0038" iyz="0" izz="0.0014"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.07 0.28"/></geometry>
      <material name="yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.19 0.07 0.28"/></geometry>
    </collision>
  </link>
</robot>
