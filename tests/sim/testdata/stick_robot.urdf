<?xml version="1.0"?>
<!-- A robot for the floor and balance checks: a torso post on a foot plate (20 x 10 cm), and a
     heavy 0.8-m arm on shoulder joints at 0.85 m that can swing down to the floor or out sideways. The
     "dummy" link has no geometry, so the arm's nearest geometric ancestor is the torso. -->
<robot name="stick_robot">
  <link name="torso">
    <inertial><origin xyz="0 0 0.5"/><mass value="10"/>
      <inertia ixx="0.8" ixy="0" ixz="0" iyy="0.8" iyz="0" izz="0.05"/></inertial>
    <collision><origin xyz="0 0 0.45"/><geometry><box size="0.1 0.1 0.7"/></geometry></collision>
  </link>
  <joint name="ankle" type="revolute">
    <parent link="torso"/><child link="foot"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="200" velocity="5"/>
  </joint>
  <link name="foot">
    <inertial><mass value="1"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/></inertial>
    <collision><origin xyz="0 0 -0.025"/><geometry><box size="0.2 0.1 0.05"/></geometry></collision>
  </link>
  <joint name="shoulder_roll" type="revolute">
    <parent link="torso"/><child link="dummy"/>
    <origin xyz="0 0.1 0.85"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="dummy">
    <inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="dummy"/><child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.4"/><mass value="8"/>
      <inertia ixx="0.11" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.004"/></inertial>
    <collision><origin xyz="0 0 -0.4"/><geometry><cylinder radius="0.03" length="0.8"/></geometry></collision>
  </link>
</robot>
