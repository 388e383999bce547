<?xml version="1.0"?>
<!-- spatial_designators tableware: spoon, 0.186 x 0.04 x 0.02 m, bowl towards +x.
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="spoon">
  <material name="steel">
    <color rgba="0.78 0.8 0.82 1"/>
  </material>
  <link name="spoon">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="6.667e-06" ixy="0" ixz="0" iyy="0.0001167" iyz="0" izz="0.0001207"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.186 0.04 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.186 0.04 0.02"/></geometry>
    </collision>
  </link>
</robot>
