<?xml version="1.0"?>
<!-- spatial_designators tableware: fork, 0.2 x 0.027 x 0.016 m, tines towards +x.
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="fork">
  <material name="steel">
    <color rgba="0.78 0.8 0.82 1"/>
  </material>
  <link name="fork">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="3.283e-06" ixy="0" ixz="0" iyy="0.0001342" iyz="0" izz="0.0001358"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.027 0.016"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.027 0.016"/></geometry>
    </collision>
  </link>
</robot>
