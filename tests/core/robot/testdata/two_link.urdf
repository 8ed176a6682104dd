<?xml version="1.0"?>
<!-- A small arm used by the loader tests: a base, a revolute shoulder, a massless frame on a
     fixed joint, a prismatic slider and a mimic joint. -->
<robot name="two_link">
  <link name="base">
    <inertial><mass value="2.0"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="3"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0.3 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.012" iyz="0" izz="0.004"/>
    </inertial>
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.03" length="0.3"/></geometry></collision>
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.03" length="0.3"/></geometry>
      <material name="blue"><color rgba="0 0 1 1"/></material></visual>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="upper"/><child link="tool_frame"/>
    <origin xyz="0 0 0.3" rpy="0 0 1.5707963"/>
  </joint>
  <link name="tool_frame"/>
  <joint name="slider" type="prismatic">
    <parent link="tool_frame"/><child link="finger"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="0" velocity="0"/>
  </joint>
  <link name="finger">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <joint name="slider_mirror" type="prismatic">
    <parent link="tool_frame"/><child link="finger2"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.2"/>
    <mimic joint="slider" multiplier="1.0" offset="0.0"/>
  </joint>
  <link name="finger2">
    <inertial><mass value="0.1"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <joint name="wrist" type="continuous">
    <parent link="upper"/><child link="hand"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 2"/>
  </joint>
  <link name="hand">
    <inertial><mass value="0.3"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><geometry><mesh filename="package://test_meshes/meshes/cube.stl" scale="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>
