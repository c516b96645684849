<?xml version="1.0"?>
<!-- KUKA LBR iiwa 14 R820, written for rrbench from Drake's description:
     RobotLocomotion/drake, manipulation/models/iiwa_description/urdf/iiwa14_no_collision.urdf.
     Joint origins (xyz/rpy), axes, position limits, velocity limits and the inertials of links 1-7
     are that file's. Of the mass sets its comments list for links 2-7 (KUKA CAD values, the
     original Drake URDF values, and the values in force), the values in force are used: they are
     the ones Drake simulates with, so the model can be compared with Drake's.
     Torque limits 320, 320, 176, 176, 110, 40, 40 N m: as quoted in Drake's iiwa_description
     README (the same as the effort attributes of the file above).
     Left out: link 0's inertial (the fixed base does not enter the dynamics), visuals, the
     <dynamics damping="0.5"/> elements, drake:acceleration limits, Gazebo and transmission
     elements: a rigid-body model without armature, damping or friction.
     The flange iiwa_link_ee is 0.045 m along link 7's z (Drake's tool0_joint). -->
<robot name="iiwa14">
  <link name="base"/>
  <joint name="iiwa_base_joint" type="fixed">
    <parent link="base"/>
    <child link="iiwa_link_0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="iiwa_link_0"/>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_1 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" velocity="1.4835298641951802" effort="320"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_1 -->
  <link name="iiwa_link_1">
    <inertial>
      <origin xyz="0 -0.03 0.12" rpy="0 0 0"/>
      <mass value="5.76"/>
      <inertia ixx="0.033" ixy="0" ixz="0" iyy="0.0333" iyz="0" izz="0.0123"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_2 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.570796326794897 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" velocity="1.4835298641951802" effort="320"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_2 -->
  <link name="iiwa_link_2">
    <inertial>
      <origin xyz="0.0003 0.059 0.042" rpy="0 0 0"/>
      <mass value="6.35"/>
      <inertia ixx="0.0305" ixy="0" ixz="0" iyy="0.0304" iyz="0" izz="0.011"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_3 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.570796326794897 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" velocity="1.7453292519943295" effort="176"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_3 -->
  <link name="iiwa_link_3">
    <inertial>
      <origin xyz="0 0.03 0.13" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.0238" iyz="0" izz="0.0076"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_4 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" velocity="1.3089969389957472" effort="176"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_4 -->
  <link name="iiwa_link_4">
    <inertial>
      <origin xyz="0 0.067 0.034" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.017" ixy="0" ixz="0" iyy="0.0164" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_5 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.570796326794897 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" velocity="2.2689280275926285" effort="110"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_5 -->
  <link name="iiwa_link_5">
    <inertial>
      <origin xyz="0.0001 0.021 0.076" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.0087" iyz="0" izz="0.00449"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_6 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" velocity="2.356194490192345" effort="40"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_6 -->
  <link name="iiwa_link_6">
    <inertial>
      <origin xyz="0 0.0006 0.0004" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0049" ixy="0" ixz="0" iyy="0.0047" iyz="0" izz="0.0036"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_joint_7 (effort: Drake's iiwa_description README) -->
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.570796326794897 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05432619099" upper="3.05432619099" velocity="2.356194490192345" effort="40"/>
  </joint>
  <!-- Drake iiwa14_no_collision.urdf: iiwa_link_7 -->
  <link name="iiwa_link_7">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <!-- Drake iiwa14_no_collision.urdf: tool0_joint, the flange -->
  <joint name="tool0_joint" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 -1.570796326794897 0"/>
  </joint>
  <link name="iiwa_link_ee"/>
</robot>
