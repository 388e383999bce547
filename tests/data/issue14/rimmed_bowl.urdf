<?xml version="1.0"?>
<!-- issue 14 test type: a bowl with a rim, modelled from primitives so that it has an interior
     (the built-in bowl is one solid cylinder). A bottom cylinder of radius 0.08 m, 0.01 m thick
     (z in [-0.03, -0.02], top at z = -0.02) and 12 wall boxes 0.01 m thick (radially), 0.043 m
     long and 0.05 m high standing on it (z in [-0.02, 0.03]), centred at radius 0.075 m at
     yaws k * 30 deg: their inner faces form a regular 12-gon of apothem 0.07 m around the
     axis. Frame: the axis, z up; metres, kilograms. -->
<robot name="rimmed_bowl">
  <link name="rimmed_bowl">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.001"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.075000 0.000000 0.005" rpy="0 0 0.000000000"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.064952 0.037500 0.005" rpy="0 0 0.523598776"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.037500 0.064952 0.005" rpy="0 0 1.047197551"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.000000 0.075000 0.005" rpy="0 0 1.570796327"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.037500 0.064952 0.005" rpy="0 0 2.094395102"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.064952 0.037500 0.005" rpy="0 0 2.617993878"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.075000 0.000000 0.005" rpy="0 0 3.141592654"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.064952 -0.037500 0.005" rpy="0 0 3.665191429"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.037500 -0.064952 0.005" rpy="0 0 4.188790205"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.000000 -0.075000 0.005" rpy="0 0 4.712388980"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.037500 -0.064952 0.005" rpy="0 0 5.235987756"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.064952 -0.037500 0.005" rpy="0 0 5.759586532"/>
      <geometry><box size="0.01 0.043 0.05"/></geometry>
    </collision>
  </link>
</robot>
