<?xml version="1.0"?>
<!-- issue 13 test map: a shelf unit with three boards, no floor link. Every board is a
     0.40 x 1.0 x 0.02 m box (0.40 m deep along world x, 1.0 m wide along world y) centred at
     (0, 0) in xy, so its footprint is x [-0.2, 0.2] m, y [-0.5, 0.5] m; the front edge is
     x = -0.2, the back edge x = +0.2. Tops: shelf_1_surface 0.10 m (lowest), shelf_2_surface
     0.45 m, shelf_3_surface 0.80 m. The side panels shelf_side_left (y [0.5, 0.52] m, on the
     left of a viewer at the front facing +x) and shelf_side_right (y [-0.52, -0.5] m) are
     0.40 x 0.02 x 0.82 m boxes standing on the floor (z [0, 0.82] m); the back panel
     shelf_back, 0.02 x 1.04 x 0.82 m, covers x [0.2, 0.22] m, y [-0.52, 0.52] m, z [0, 0.82] m.
     Metres, kilograms. -->
<robot name="shelf_unit">
  <link name="shelf_base"/>
  <link name="shelf_1_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 1.0 0.02"/></geometry>
    </collision>
  </link>
  <link name="shelf_2_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 1.0 0.02"/></geometry>
    </collision>
  </link>
  <link name="shelf_3_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 1.0 0.02"/></geometry>
    </collision>
  </link>
  <link name="shelf_side_left">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.02 0.82"/></geometry>
    </collision>
  </link>
  <link name="shelf_side_right">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.02 0.82"/></geometry>
    </collision>
  </link>
  <link name="shelf_back">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 1.04 0.82"/></geometry>
    </collision>
  </link>
  <joint name="shelf_1_joint" type="fixed">
    <parent link="shelf_base"/>
    <child link="shelf_1_surface"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
  </joint>
  <joint name="shelf_2_joint" type="fixed">
    <parent link="shelf_base"/>
    <child link="shelf_2_surface"/>
    <origin xyz="0 0 0.44" rpy="0 0 0"/>
  </joint>
  <joint name="shelf_3_joint" type="fixed">
    <parent link="shelf_base"/>
    <child link="shelf_3_surface"/>
    <origin xyz="0 0 0.79" rpy="0 0 0"/>
  </joint>
  <joint name="shelf_side_left_joint" type="fixed">
    <parent link="shelf_base"/>
    <child link="shelf_side_left"/>
    <origin xyz="0 0.51 0.41" rpy="0 0 0"/>
  </joint>
  <joint name="shelf_side_right_joint" type="fixed">
    <parent link="shelf_base"/>
    <child link="shelf_side_right"/>
    <origin xyz="0 -0.51 0.41" rpy="0 0 0"/>
  </joint>
  <joint name="shelf_back_joint" type="fixed">
    <parent link="shelf_base"/>
    <child link="shelf_back"/>
    <origin xyz="0.21 0 0.41" rpy="0 0 0"/>
  </joint>
</robot>
