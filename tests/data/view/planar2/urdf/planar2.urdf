<?xml version="1.0"?>
<!-- A planar arm of two revolute joints about z, links of 0.5 m and 0.3 m, drawn with every
     visual geometry jb view reads: a box, a cylinder, a sphere, a named material, and an STL
     mesh by package:// on a link fixed to the second (the tool). The 3D view's test
     (tests/browser) replays a trace of it whose flange positions come from the formulas
     x = 0.5 cos q1 + 0.3 cos(q1 + q2), y = 0.5 sin q1 + 0.3 sin(q1 + q2), z = 0.1. -->
<robot name="planar2">
  <material name="blue"><color rgba="0.2 0.35 0.6 1"/></material>
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="5" effort="100"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.25 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.05 0.04"/></geometry>
      <material name="grey"><color rgba="0.7 0.7 0.72 1"/></material>
    </visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="5" effort="50"/>
  </joint>
  <link name="fore">
    <inertial><origin xyz="0.15 0 0"/><mass value="1"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual>
      <geometry><sphere radius="0.035"/></geometry>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.015" length="0.3"/></geometry>
    </visual>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="fore"/><child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <visual>
      <geometry><mesh filename="package://planar2/meshes/tool.stl" scale="1 1 1"/></geometry>
      <material name="orange"><color rgba="0.9 0.45 0.1 1"/></material>
    </visual>
  </link>
</robot>
