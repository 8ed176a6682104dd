<?xml version="1.0"?>
<!-- Three unit-cube meshes (STL, OBJ, DAE) scaled to 0.2 m, side by side along y, each in its
     own URDF colour: red, green, blue. -->
<robot name="mesh_robot">
  <material name="red"><color rgba="0.9 0.1 0.1 1"/></material>
  <material name="green"><color rgba="0.1 0.9 0.1 1"/></material>
  <material name="blue"><color rgba="0.1 0.1 0.9 1"/></material>
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual>
      <origin xyz="0.1 -0.3 0.1"/>
      <geometry><mesh filename="meshes/cube.stl" scale="0.2 0.2 0.2"/></geometry>
      <material name="red"/>
    </visual>
  </link>
  <link name="middle">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual>
      <origin xyz="0.1 0 0.1"/>
      <geometry><mesh filename="meshes/cube.obj" scale="0.2 0.2 0.2"/></geometry>
      <material name="green"/>
    </visual>
  </link>
  <link name="left">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual>
      <origin xyz="0.1 0.3 0.1"/>
      <geometry><mesh filename="meshes/cube.dae" scale="0.2 0.2 0.2"/></geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="middle_joint" type="fixed"><parent link="base"/><child link="middle"/></joint>
  <joint name="left_joint" type="fixed"><parent link="base"/><child link="left"/></joint>
</robot>
