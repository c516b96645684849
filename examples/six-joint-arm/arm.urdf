<?xml version="1.0"?>
<!-- A six-joint arm with the kinematics and masses of the Universal Robots UR5e, written for
     rrbench's docs/adding-a-problem.md from Universal Robots' published table "DH parameters for
     calculations of kinematics and dynamics" (UR5e: d1 = 0.1625, a2 = -0.425, a3 = -0.3922,
     d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 m; alpha = pi/2, 0, 0, pi/2, -pi/2, 0; masses 3.761,
     8.058, 2.846, 1.37, 1.3, 0.365 kg; centres of mass in the DH frames), with UR's rated joint
     torques for the UR5e (150 N m at the base, shoulder and elbow, 28 N m at the wrists) and the
     +-2 pi joint ranges. The table gives no inertia tensors: those below are an approximation
     (solid cylinders about each centre of mass, of the link's length and a 0.05 m radius, along x
     for the two long links and along z for the others), so this
     is an example arm, not an identified model. Standard DH: joint i turns about z of frame i-1,
     then Tz(d_i) Tx(a_i) Rx(alpha_i); that fixed part is the origin of the next joint here. -->
<robot name="six-joint-arm">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.14" effort="150"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.00193 0.13689" rpy="0 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.0094025" ixy="0" ixz="0" iyy="0.0094025" iyz="0" izz="0.00470125"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.14" effort="150"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.0100725" ixy="0" ixz="0" iyy="0.126326" iyz="0" izz="0.126326"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.14" effort="150"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="-0.2422 0 0.0265" rpy="0 0 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.0035575" ixy="0" ixz="0" iyy="0.0382227" iyz="0" izz="0.0382227"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.14" effort="28"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 -0.01634 0.1315" rpy="0 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.00250025" ixy="0" ixz="0" iyy="0.00250025" iyz="0" izz="0.0017125"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.14" effort="28"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0.01634 0.0979" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.0023725" ixy="0" ixz="0" iyy="0.0023725" iyz="0" izz="0.001625"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963268 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307" upper="6.283185307" velocity="3.14" effort="28"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.098441" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.000304167" ixy="0" ixz="0" iyy="0.000304167" iyz="0" izz="0.00045625"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
