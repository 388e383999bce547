<?xml version="1.0"?>
<!-- spatial_designators default kitchen: boxes only, metres, REP-103.
     Room x -4..2, y -2.5..3.5 (6 m x 6 m); the island and the sink counter are placed like
     the IAI kitchen's (island box centre (-1.0675, 1.7192), top 0.861; sink counter box
     centre (1.535, 0.515), top 0.85, link yawed 180 deg with its box offset (0, -0.225));
     a dining table (1.2 x 0.8, top 0.75) centred at (-2.5, -1.2). -->
<robot name="kitchen">
  <material name="floor">
    <color rgba="0.45 0.42 0.4 1"/>
  </material>
  <material name="wall">
    <color rgba="0.9 0.88 0.82 1"/>
  </material>
  <material name="wood">
    <color rgba="0.72 0.55 0.36 1"/>
  </material>
  <material name="counter">
    <color rgba="0.35 0.35 0.38 1"/>
  </material>
  <link name="world">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <link name="floor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="6 6 0.05"/></geometry>
      <material name="floor"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="6 6 0.05"/></geometry>
    </collision>
  </link>
  <link name="wall_x_max">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 6.2 2.5"/></geometry>
      <material name="wall"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 6.2 2.5"/></geometry>
    </collision>
  </link>
  <link name="wall_x_min">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 6.2 2.5"/></geometry>
      <material name="wall"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 6.2 2.5"/></geometry>
    </collision>
  </link>
  <link name="wall_y_max">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="6.2 0.1 2.5"/></geometry>
      <material name="wall"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="6.2 0.1 2.5"/></geometry>
    </collision>
  </link>
  <link name="wall_y_min">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="6.2 0.1 2.5"/></geometry>
      <material name="wall"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="6.2 0.1 2.5"/></geometry>
    </collision>
  </link>
  <link name="kitchen_island_footprint">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <link name="kitchen_island">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0105" rpy="0 0 0"/>
      <geometry><box size="0.76 2.41 0.821"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0105" rpy="0 0 0"/>
      <geometry><box size="0.76 2.41 0.821"/></geometry>
    </collision>
  </link>
  <link name="kitchen_island_surface">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 2.45 0.04"/></geometry>
      <material name="counter"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 2.45 0.04"/></geometry>
    </collision>
  </link>
  <link name="sink_area_footprint">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <link name="sink_area">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.225 0.005" rpy="0 0 0"/>
      <geometry><box size="0.555 1.58 0.83"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0 -0.225 0.005" rpy="0 0 0"/>
      <geometry><box size="0.555 1.58 0.83"/></geometry>
    </collision>
  </link>
  <link name="sink_area_surface">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.225 0" rpy="0 0 0"/>
      <geometry><box size="0.575 1.6 0.02"/></geometry>
      <material name="counter"/>
    </visual>
    <collision>
      <origin xyz="0 -0.225 0" rpy="0 0 0"/>
      <geometry><box size="0.575 1.6 0.02"/></geometry>
    </collision>
  </link>
  <link name="dining_table">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="-0.55 -0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="-0.55 -0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.55 0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="-0.55 0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.55 -0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0.55 -0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.55 0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0.55 0.35 0.355" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.71"/></geometry>
    </collision>
  </link>
  <link name="table_surface">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.2 0.8 0.04"/></geometry>
      <material name="wood"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="1.2 0.8 0.04"/></geometry>
    </collision>
  </link>
  <joint name="floor_joint" type="fixed">
    <parent link="world"/>
    <child link="floor"/>
    <origin xyz="-1 0.5 0" rpy="0 0 0"/>
  </joint>
  <joint name="wall_x_max_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_x_max"/>
    <origin xyz="2.05 0.5 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="wall_x_min_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_x_min"/>
    <origin xyz="-4.05 0.5 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="wall_y_max_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_y_max"/>
    <origin xyz="-1 3.55 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="wall_y_min_joint" type="fixed">
    <parent link="world"/>
    <child link="wall_y_min"/>
    <origin xyz="-1 -2.55 1.25" rpy="0 0 0"/>
  </joint>
  <joint name="kitchen_island_footprint_joint" type="fixed">
    <parent link="world"/>
    <child link="kitchen_island_footprint"/>
    <origin xyz="-1.365 0.59 0" rpy="0 0 0"/>
  </joint>
  <joint name="kitchen_island_joint" type="fixed">
    <parent link="kitchen_island_footprint"/>
    <child link="kitchen_island"/>
    <origin xyz="0.2975 1.1292 0.421" rpy="0 0 0"/>
  </joint>
  <joint name="kitchen_island_surface_joint" type="fixed">
    <parent link="kitchen_island"/>
    <child link="kitchen_island_surface"/>
    <origin xyz="0 0 0.42" rpy="0 0 0"/>
  </joint>
  <joint name="sink_area_footprint_joint" type="fixed">
    <parent link="world"/>
    <child link="sink_area_footprint"/>
    <origin xyz="1.825 1.32 0" rpy="0 0 3.14159265359"/>
  </joint>
  <joint name="sink_area_joint" type="fixed">
    <parent link="sink_area_footprint"/>
    <child link="sink_area"/>
    <origin xyz="0.29 1.03 0.41" rpy="0 0 0"/>
  </joint>
  <joint name="sink_area_surface_joint" type="fixed">
    <parent link="sink_area"/>
    <child link="sink_area_surface"/>
    <origin xyz="0 0 0.43" rpy="0 0 0"/>
  </joint>
  <joint name="dining_table_joint" type="fixed">
    <parent link="world"/>
    <child link="dining_table"/>
    <origin xyz="-2.5 -1.2 0" rpy="0 0 0"/>
  </joint>
  <joint name="table_surface_joint" type="fixed">
    <parent link="dining_table"/>
    <child link="table_surface"/>
    <origin xyz="0 0 0.73" rpy="0 0 0"/>
  </joint>
</robot>
