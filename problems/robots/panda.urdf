<?xml version="1.0"?>
<!-- Franka Emika Panda arm without the hand, written for rrbench from published numbers.
     Kinematics (joint origins xyz/rpy, every axis z): franka_description, robots/common/franka_arm.xacro;
       the same as the modified DH table of Gaz et al. (below).
     Position limits and velocity limits: franka_description, robots/panda/joint_limits.yaml.
     Torque limits 87, 87, 87, 87, 12, 12, 12 N m: the same joint_limits.yaml (effort).
     Inertials (mass, centre of mass in the link frame, inertia about the centre of mass in link axes):
       C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic Identification of the
       Franka Emika Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based
       Optimization", IEEE RA-L 4(4), 2019, as given in franka_description robots/common/inertial.yaml.
       Link 1's centre-of-mass z is franka_description's -0.04762 (Gaz et al. give 0); it does not
       change the arm's dynamics, link 1 turning about z.
     Link 0 (the fixed base, 0.629769 kg) has no inertial here: a fixed base does not enter the
     dynamics. The flange panda_link8 is 0.107 m along link 7's z (fixed joint panda_joint8).
     No armature, damping or friction: a rigid-body model. -->
<robot name="panda">
  <link name="panda_link0"/>
  <!-- franka_arm.xacro: origin of joint 1; joint_limits.yaml: limits of joint 1 -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 1 -->
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: origin of joint 2; joint_limits.yaml: limits of joint 2 -->
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 2 -->
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: origin of joint 3; joint_limits.yaml: limits of joint 3 -->
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 3 -->
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: origin of joint 4; joint_limits.yaml: limits of joint 4 -->
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 4 -->
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: origin of joint 5; joint_limits.yaml: limits of joint 5 -->
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 5 -->
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: origin of joint 6; joint_limits.yaml: limits of joint 6 -->
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 6 -->
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: origin of joint 7; joint_limits.yaml: limits of joint 7 -->
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <!-- Gaz et al. 2019 (inertial.yaml): link 7 -->
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
  </link>
  <!-- franka_arm.xacro: the flange, 0.107 m along link 7's z -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8"/>
</robot>
