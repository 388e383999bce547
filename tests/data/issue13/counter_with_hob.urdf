<?xml version="1.0"?>
<!-- issue 13 test map: a counter with a hob set into its top, and nothing else (no floor link).
     counter_surface is ONE box 1.6 x 0.6 x 0.9 m standing on the floor: x [0, 1.6] m,
     y [0, 0.6] m, z [0, 0.90] m, top at 0.90 m. counter_hob (not a surface: its name does not
     end in _surface) is a thin box 0.6 x 0.5 x 0.004 m over x [1.0, 1.6] m, y [0.05, 0.55] m,
     z [0.899, 0.903] m: its top stands 3 mm above the counter's, its bottom 1 mm inside it.
     Both hang from counter_base at the origin, so the collision origins are the boxes'
     centres. Metres, kilograms. -->
<robot name="counter_with_hob_map">
  <link name="counter_base"/>
  <link name="counter_surface">
    <collision>
      <origin xyz="0.8 0.3 0.45" rpy="0 0 0"/>
      <geometry><box size="1.6 0.6 0.9"/></geometry>
    </collision>
  </link>
  <link name="counter_hob">
    <collision>
      <origin xyz="1.3 0.3 0.901" rpy="0 0 0"/>
      <geometry><box size="0.6 0.5 0.004"/></geometry>
    </collision>
  </link>
  <joint name="counter_surface_joint" type="fixed">
    <parent link="counter_base"/>
    <child link="counter_surface"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="counter_hob_joint" type="fixed">
    <parent link="counter_base"/>
    <child link="counter_hob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
