<?xml version="1.0"?>
<!-- issue 13 test map: an L-shaped counter and nothing else (no floor link). ONE link
     l_counter_surface holds TWO box collisions, both 0.90 m tall standing on the floor
     (z [0, 0.9] m, tops at 0.90 m): box A, 2.0 x 0.6 m, covers x [0, 2.0] m, y [0, 0.6] m;
     box B, 0.6 x 1.4 m, covers x [0, 0.6] m, y [0.6, 2.0] m. They share the edge y = 0.6 on
     x [0, 0.6] m; the L's missing corner is x (0.6, 2.0] m, y (0.6, 2.0] m. The link frame is
     at the origin, so the collision origins are the boxes' centres. Metres, kilograms. -->
<robot name="l_counter_map">
  <link name="l_counter_base"/>
  <link name="l_counter_surface">
    <collision>
      <origin xyz="1.0 0.3 0.45" rpy="0 0 0"/>
      <geometry><box size="2.0 0.6 0.9"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.3 1.3 0.45" rpy="0 0 0"/>
      <geometry><box size="0.6 1.4 0.9"/></geometry>
    </collision>
  </link>
  <joint name="l_counter_surface_joint" type="fixed">
    <parent link="l_counter_base"/>
    <child link="l_counter_surface"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
