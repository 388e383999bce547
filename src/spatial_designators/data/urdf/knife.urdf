<?xml version="1.0"?>
<!-- spatial_designators tableware: knife, 0.215 x 0.021 x 0.02 m, blade towards +x.
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="knife">
  <material name="steel">
    <color rgba="0.78 0.8 0.82 1"/>
  </material>
  <link name="knife">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="4.205e-06" ixy="0" ixz="0" iyy="0.0002331" iyz="0" izz="0.0002333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.215 0.021 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.215 0.021 0.02"/></geometry>
    </collision>
  </link>
</robot>
