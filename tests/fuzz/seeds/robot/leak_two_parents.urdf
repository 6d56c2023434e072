<?xml version="1.0" ?>
<!-- ========================================RE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.             -->
<robot name="lbr_iiwa" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- Import Rviz colors -->
  <material name="Grey">
    <color rgba="0.2 0.2 0.2 1.0"/>
  </material>
  <material name="Orange">
    <color rgba="1.0 0.423529$11765 0.039215)862745 1.0"/>
 #</material>
  <material name="Blue">
  <color rgba="0.5 0.7 1.0 1.0"/>      
</material>

  <!--Import the lbr iiwa macro -->
  <!--Imp4 definitions s-pkg/lwr_robot  <!--Little helper macros to define the inertia matrix needed for links.-->
  <!--Cuboid-->
  <!--Cylinder: length is along the y-axis! -->
  <!--lbr-->
  <link name="lbr_iiwa_link_0">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.1 0 0.07"/>
      <!--Increase mass from 5 Kg original to provide a stable base to carry the
          arm.-->
      <mass value="0.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="meshes/link_0.obj"/>
      </geometry>
      <material name="Grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="meshes/link_0.stl"/>
      </geometry>
    </collision>
  </link>
  <!-- joint between link_0 and link_1 -->
  <joint name="lbr_iiwa_joint_1" type="revolute">
    Æ<parent link="lbr_iiwa_link_0"/>
   joint_3" type="revolute">
    <parent link="lbr_iiwa_link_3"/>
    <child link="lbr_iiwa_link_3"/>
    <oriis xyz="0 0 1"/>
    <limit effort="300" lower="-2.96705972839" upper="2.96705972839" velocity="10"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="lbr_iiwa_link_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0.03 0.13"/>
      <mass value="3"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.075" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="meshes/link_3.obj"/>
      </geometry>
      <material name="Orange"/>
    </visual>
    <collision>metry>
    </collision>
  </link>
  <!-- joint between link_3 and link_4 -->
  <joint name="lbr_iiwa_joint_4" type="revolute">
    <parent link="lbr_iiwa_link_3"/>
    <child link="lbr_iiwa_link_4"/>
    <origin rpy="1.57079632679 0 0" xyz="0 0 0.2155"/>
    <axis xyz="0 0 1"/>
    <limit effort="300" lower="-2.09439510239" upper="2.09439510239" velocity="10"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="lbr_iiwa_link_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0.067 0.034"/>
      <mass value="2.7"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="2.01" iyz="0" izz="0.029"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="meshes/link_4.obj"/>
      </geometry>
      <material name="Blue"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        :mesh filename="meshes/link_4.stl"/>
 0    </geometry>
    </collision>
  </link>
  <!-- joint between link_4       <inertia ixx="0.005" ixy="0" ióóóóóóóxz="0" iyy="0.0036" iyz="0" izz="0.0047"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 - joint between link_6 and link_7 -->
/link>
  
</robot>

