<?xml version="1.0"?>
<!-- spatial_designators tableware: tray, 0.40 m x 0.30 m outside, 0.05 m high: a bottom board
     0.40 x 0.30 x 0.01 m and four rim walls 0.01 m thick, 0.04 m high standing on it (the long
     walls 0.40 m along x at y = +-0.145, the short walls 0.28 m along y at x = +-0.195, between
     the long ones). Its interior is the bottom's top face inside the walls: x in [-0.19, 0.19],
     y in [-0.14, 0.14] (0.38 x 0.28 m) at z = -0.015. All collision boxes in one link.
     Frame: origin at the centre of the bounding box, z up; metres, kilograms. -->
<robot name="tray">
  <material name="wood">
    <color rgba="0.72 0.55 0.36 1"/>
  </material>
  <link name="tray">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.003854" ixy="0" ixz="0" iyy="0.006771" iyz="0" izz="0.010417"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.01"/></geometry>
      <material name="wood"/>
    </visual>
    <visual>
      <origin xyz="0 0.145 0.005" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.04"/></geometry>
      <material name="wood"/>
    </visual>
    <visual>
      <origin xyz="0 -0.145 0.005" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.04"/></geometry>
      <material name="wood"/>
    </visual>
    <visual>
      <origin xyz="0.195 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.01 0.28 0.04"/></geometry>
      <material name="wood"/>
    </visual>
    <visual>
      <origin xyz="-0.195 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.01 0.28 0.04"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.145 0.005" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.145 0.005" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.195 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.01 0.28 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.195 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.01 0.28 0.04"/></geometry>
    </collision>
  </link>
</robot>
