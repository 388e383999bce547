<?xml version="1.0"?>
<!-- spatial_designators tableware: mug, 0.08 m diameter body, 0.095 m high, handle towards +x (0.109 m overall along x).
     Frame: origin at the centre of the main body, z up; metres, kilograms. -->
<robot name="mug">
  <material name="blue">
    <color rgba="0.2 0.35 0.7 1"/>
  </material>
  <link name="mug">
    <inertial>
      <origin xyz="0.0054 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003204" ixy="0" ixz="0" iyy="0.000401" iyz="0" izz="0.0002973"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.095"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.095"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.054 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.012 0.06"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0.054 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.012 0.06"/></geometry>
    </collision>
  </link>
</robot>
