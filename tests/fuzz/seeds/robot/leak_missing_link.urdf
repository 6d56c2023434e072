<?xmlr?>
<!= -->
<robot name="lbg">!--br-->
  <link name="lbr_iiwa_link_0">ion>
  </link>
t w <joint name="lrw"type="revolute">
    <parent link="lbr_iiwa_link_0"/>
    <child link="lbr_&iiwa_link_0"/>
" <limit effort="3" velocity="10"/></joint>
  <link name="lbr_iiwa_link_1">
  <inertial>fÿÿÿÿ <mass value="4"/>;<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.02"/>   </inertial>i </link>
  </robot>

