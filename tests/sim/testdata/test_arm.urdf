<?xml version="1.0"?>
<!-- Hand-written arm for the Bullet builder tests: every inertial is offset, rotated and
     non-diagonal; it has a fixed joint with an inertial child, a geometry-less dummy link behind
     a fixed joint, a prismatic, a continuous joint, a tilted axis and a scaled mesh. -->
<robot name="test_arm">
  <link name="base">
    <inertial>
      <origin xyz="0.02 -0.01 0.05" rpy="0.1 0.2 0.3"/>
      <mass value="3.0"/>
      <inertia ixx="0.03" ixy="0.002" ixz="-0.001" iyy="0.025" iyz="0.003" izz="0.02"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0.2"/>
      <geometry><box size="0.2 0.15 0.1"/></geometry>
    </collision>
  </link>

  <joint name="shoulder" type="revolute">
    <origin xyz="0.05 0.02 0.15" rpy="0.3 -0.2 0.5"/>
    <parent link="base"/>
    <child link="upper"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.0" upper="1.5" effort="40" velocity="5"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.12 0.01 -0.02" rpy="-0.4 0.3 0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0.0004" ixz="0.0002" iyy="0.012" iyz="-0.0003" izz="0.011"/>
    </inertial>
    <collision>
      <origin xyz="0.12 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.03" length="0.2"/></geometry>
    </collision>
  </link>

  <joint name="slide" type="prismatic">
    <origin xyz="0.25 0 0" rpy="0 0 0.4"/>
    <parent link="upper"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.05" upper="0.1" effort="100" velocity="0.5"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.01 0.02 0.0" rpy="0.5 0 -0.3"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="-0.0001" ixz="0.00005" iyy="0.0015" iyz="0.0001" izz="0.0012"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0.1 0.2 0.3"/>
      <geometry><box size="0.06 0.05 0.04"/></geometry>
    </collision>
  </link>

  <joint name="tool_mount" type="fixed">
    <origin xyz="0.05 0.0 0.02" rpy="1.0 0.2 -0.5"/>
    <parent link="carriage"/>
    <child link="tool"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.0 0.01 0.03" rpy="0.2 0.4 0.6"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0.00002" ixz="-0.00001" iyy="0.0002" iyz="0.00003" izz="0.00025"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>

  <joint name="wrist" type="continuous">
    <origin xyz="0.0 0.0 0.06" rpy="0 0.3 0"/>
    <parent link="tool"/>
    <child link="gripper"/>
    <axis xyz="1 0 0"/>
    <limit effort="5" velocity="8"/>
  </joint>
  <link name="gripper">
    <inertial>
      <origin xyz="0.02 0.0 0.01" rpy="0 0 0.7"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0.00001" ixz="0.0" iyy="0.00012" iyz="0.00001" izz="0.00009"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.02 0" rpy="0.2 0 0"/>
      <geometry><mesh filename="meshes/wedge.obj" scale="0.04 0.04 0.03"/></geometry>
    </collision>
  </link>

  <joint name="sensor_mount" type="fixed">
    <origin xyz="-0.05 0.05 0.12" rpy="0 0.5 1.0"/>
    <parent link="base"/>
    <child link="sensor_frame"/>
  </joint>
  <link name="sensor_frame"/>

  <joint name="pan" type="revolute">
    <origin xyz="0 0 0.03" rpy="0.2 0 0"/>
    <parent link="sensor_frame"/>
    <child link="camera"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="2" velocity="3"/>
  </joint>
  <link name="camera">
    <inertial>
      <origin xyz="0.01 0 0.02" rpy="0.3 0.3 0.3"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002" ixy="0.00001" ixz="0.00002" iyy="0.00025" iyz="0.0" izz="0.0003"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.04 0.06 0.03"/></geometry>
    </collision>
  </link>
</robot>
