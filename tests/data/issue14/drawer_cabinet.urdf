<?xml version="1.0"?>
<!-- issue 14 test map: a cabinet with a drawer pulled out in front of it (no floor link).
     cabinet: one box 0.5 x 0.5 x 0.85 m centred at (1.0, 0.0, 0.425) (y in [-0.25, 0.25]);
     cabinet_top_surface: a box 0.55 x 0.55 x 0.03 m centred at (1.0, 0.0, 0.865), top 0.88 m.
     drawer_link: its frame at (1.0, 0.5, 0.55) yawed +90 deg (its x along world +y, its y
     along world -x); all its boxes in one link, in the link frame:
       bottom board 0.50 x 0.40 x 0.012 at (0, 0, 0.006): x in [-0.25, 0.25], y in [-0.2, 0.2],
         top at z = 0.012;
       back panel 0.012 x 0.40 x 0.10 at (-0.244, 0, 0.062) standing on the bottom (x in
         [-0.25, -0.238]);
       side panels 0.488 x 0.012 x 0.10 at (0.006, +-0.194, 0.062) standing on the bottom
         (x in [-0.238, 0.25], |y| in [0.188, 0.2]);
       front panel 0.012 x 0.44 x 0.14 at (0.256, 0, 0.05) beside the bottom (x in
         [0.25, 0.262], z in [-0.02, 0.12]).
     The drawer's interior: x in [-0.238, 0.25], |y| <= 0.188 in the link frame at z = 0.012,
     i.e. in the world x in [0.812, 1.188], y in [0.262, 0.75] at z = 0.562 (0.488 m along
     world y, 0.376 m along world x). Metres, kilograms. -->
<robot name="drawer_cabinet_map">
  <link name="cabinet_base"/>
  <link name="cabinet">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.5 0.85"/></geometry>
    </collision>
  </link>
  <link name="cabinet_top_surface">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.55 0.55 0.03"/></geometry>
    </collision>
  </link>
  <link name="drawer_link">
    <collision>
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><box size="0.5 0.4 0.012"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.244 0 0.062" rpy="0 0 0"/>
      <geometry><box size="0.012 0.4 0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.006 0.194 0.062" rpy="0 0 0"/>
      <geometry><box size="0.488 0.012 0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.006 -0.194 0.062" rpy="0 0 0"/>
      <geometry><box size="0.488 0.012 0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.256 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.012 0.44 0.14"/></geometry>
    </collision>
  </link>
  <joint name="cabinet_joint" type="fixed">
    <parent link="cabinet_base"/>
    <child link="cabinet"/>
    <origin xyz="1.0 0 0.425" rpy="0 0 0"/>
  </joint>
  <joint name="cabinet_top_joint" type="fixed">
    <parent link="cabinet_base"/>
    <child link="cabinet_top_surface"/>
    <origin xyz="1.0 0 0.865" rpy="0 0 0"/>
  </joint>
  <joint name="drawer_joint" type="fixed">
    <parent link="cabinet_base"/>
    <child link="drawer_link"/>
    <origin xyz="1.0 0.5 0.55" rpy="0 0 1.5707963267948966"/>
  </joint>
</robot>
