<?xml version="1.0"?>
<!-- issue 13 test map: an uneven counter and nothing else (no floor link). ONE link
     counter_surface holds TWO box collisions standing on the floor, side by side: the lower,
     0.8 x 0.6 x 0.90 m, covers x [0, 0.8] m, y [0, 0.6] m, top at 0.90 m; the higher,
     0.8 x 0.6 x 0.908 m, covers x [0.8, 1.6] m, y [0, 0.6] m, top at 0.908 m. The tops differ
     by 8 mm, less than the 1 cm band of one surface, so they form one region of
     1.6 x 0.6 m with a step at x = 0.8 m. The link frame is at the origin, so the collision
     origins are the boxes' centres. Metres, kilograms. -->
<robot name="uneven_counter_map">
  <link name="counter_base"/>
  <link name="counter_surface">
    <collision>
      <origin xyz="0.4 0.3 0.45" rpy="0 0 0"/>
      <geometry><box size="0.8 0.6 0.9"/></geometry>
    </collision>
    <collision>
      <origin xyz="1.2 0.3 0.454" rpy="0 0 0"/>
      <geometry><box size="0.8 0.6 0.908"/></geometry>
    </collision>
  </link>
  <joint name="counter_surface_joint" type="fixed">
    <parent link="counter_base"/>
    <child link="counter_surface"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
