<?xml version="1.0"?>
<!-- The SCARA of the paper's evaluation (Sec. V) and of DESIGN.md: q1, q2, q3 revolute about
     vertical axes, q4 a prismatic quill moving down. Links of 0.4 m and 0.4 m (reach 0.8 m),
     shoulder 0.4 m above the base, so the flange is at z = 0.4 - q4 (0.16 m on the task's line
     at q4 = 0.24 m). Masses and inertias are those of aluminium box links (0.4 x 0.08 x 0.08 m,
     4 kg and 3 kg), a 0.5 kg wrist and a 1 kg quill rod of 0.3 m (uniform-solid formulas); the
     same robot as a DH table is scara_dh.csv. The limits are those of a fast industrial SCARA
     (joint rates of 12, 12 and 20 rad/s, 1 m/s for the quill): the paper's task crosses 1.49 m in
     about 1 s and passes 0.29 m from the base axis, where q1 and q2 turn at about 10 rad/s. -->
<robot name="scara">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.15" ixy="0" ixz="0" iyy="0.15" iyz="0" izz="0.05"/>
    </inertial>
  </link>

  <joint name="q1" type="revolute">
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="12.0" effort="600.0"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.004266667" ixy="0" ixz="0" iyy="0.055466667" iyz="0" izz="0.055466667"/>
    </inertial>
  </link>

  <joint name="q2" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="12.0" effort="150.0"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0032" ixy="0" ixz="0" iyy="0.0416" iyz="0" izz="0.0416"/>
    </inertial>
  </link>

  <!-- The wrist frame points down (roll pi): positive q4 lowers the quill. -->
  <joint name="q3" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0.4 0 0" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2" upper="6.2" velocity="20.0" effort="20.0"/>
  </joint>
  <link name="wrist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00178" ixy="0" ixz="0" iyy="0.00178" iyz="0" izz="0.000225"/>
    </inertial>
  </link>

  <joint name="q4" type="prismatic">
    <parent link="wrist"/>
    <child link="quill"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.35" velocity="1.0" effort="200.0"/>
  </joint>
  <link name="quill">
    <inertial>
      <!-- the rod reaches 0.3 m up from the flange; z of this frame points down -->
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0076" ixy="0" ixz="0" iyy="0.0076" iyz="0" izz="0.0002"/>
    </inertial>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="quill"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
