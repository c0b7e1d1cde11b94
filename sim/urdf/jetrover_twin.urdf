<?xml version="1.0"?>
<!-- A JetRover-like robot for the twin (launch/twin.launch): a mecanum base (driven
     holonomically by bullet_world from cmd_vel; the rollers are not modelled), the RealSense
     D435i on its mount, the 2-D LiDAR, and a 5-DOF arm with a two-finger gripper.
     The gripper servo is r_joint (each finger slides inward by r_joint metres; l_joint
     mimics it). The arm poses of config/twin/executor.yaml are the IK of this geometry: the
     shoulder (joint2) 0.10 m ahead of and 0.16 m above base_footprint, upper arm 0.13 m,
     forearm 0.13 m, wrist (joint4) to the grasp point between the fingers 0.08 m.
     The same file drives bullet_world and robot_state_publisher. -->
<robot name="jetrover_twin">
  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="metal"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>

  <link name="base_footprint">
    <inertial><origin xyz="0 0 0.08"/><mass value="4.0"/>
      <inertia ixx="0.02" iyy="0.035" izz="0.045" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.085"/><geometry><box size="0.30 0.22 0.09"/></geometry>
      <material name="dark"/></visual>
    <collision><origin xyz="0 0 0.085"/><geometry><box size="0.30 0.22 0.09"/></geometry></collision>
    <!-- The four mecanum wheels' contact, as one low box: the base slides where cmd_vel says. -->
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.26 0.24 0.04"/></geometry></collision>
  </link>
  <link name="base_link"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="base_link_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/><origin xyz="0 0 0.04"/>
  </joint>
  <!-- Wheels, drawn only. -->
  <link name="wheel_fl"><visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="metal"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wheel_fr"><visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="metal"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wheel_rl"><visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="metal"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="wheel_rr"><visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry><material name="metal"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="wheel_fl_joint" type="fixed"><parent link="base_footprint"/><child link="wheel_fl"/><origin xyz="0.10 0.13 0.04"/></joint>
  <joint name="wheel_fr_joint" type="fixed"><parent link="base_footprint"/><child link="wheel_fr"/><origin xyz="0.10 -0.13 0.04"/></joint>
  <joint name="wheel_rl_joint" type="fixed"><parent link="base_footprint"/><child link="wheel_rl"/><origin xyz="-0.10 0.13 0.04"/></joint>
  <joint name="wheel_rr_joint" type="fixed"><parent link="base_footprint"/><child link="wheel_rr"/><origin xyz="-0.10 -0.13 0.04"/></joint>

  <!-- 2-D LiDAR on the deck, scanning in its own xy plane. -->
  <link name="laser"><visual><geometry><cylinder radius="0.035" length="0.04"/></geometry>
    <material name="dark"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="laser_joint" type="fixed"><parent link="base_footprint"/><child link="laser"/>
    <origin xyz="-0.08 0 0.155"/></joint>

  <!-- RealSense D435i on the front of the deck, ahead of the arm's base and pitched 0.44 rad
       down: it sees a can whole from 0.21 m to 1.1 m ahead of the lens, and the arm stowed
       at carry (folded back over the deck) is behind it. -->
  <link name="camera_link"><visual><geometry><box size="0.025 0.09 0.025"/></geometry>
    <material name="metal"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="camera_joint" type="fixed"><parent link="base_footprint"/><child link="camera_link"/>
    <origin xyz="0.14 0 0.20" rpy="0 0.44 0"/></joint>
  <link name="camera_color_optical_frame"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="camera_optical_joint" type="fixed"><parent link="camera_link"/>
    <child link="camera_color_optical_frame"/><origin rpy="-1.5708 0 -1.5708"/></joint>

  <!-- The arm: joint1 yaw, joint2-joint4 pitch, joint5 wrist roll. -->
  <link name="arm_base"><visual><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.03" length="0.03"/></geometry>
    <material name="metal"/></visual>
    <inertial><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="arm_base_joint" type="fixed"><parent link="base_footprint"/><child link="arm_base"/>
    <origin xyz="0.10 0 0.13"/></joint>
  <link name="link1"><visual><origin xyz="0 0 0.015"/><geometry><box size="0.04 0.04 0.03"/></geometry>
    <material name="orange"/></visual>
    <inertial><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint1" type="revolute"><parent link="arm_base"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link2"><visual><origin xyz="0 0 0.065"/><geometry><box size="0.025 0.03 0.13"/></geometry>
    <material name="orange"/></visual>
    <inertial><origin xyz="0 0 0.065"/><mass value="0.1"/><inertia ixx="2e-4" iyy="2e-4" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.03"/><axis xyz="0 1 0"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link3"><visual><origin xyz="0 0 0.065"/><geometry><box size="0.025 0.03 0.13"/></geometry>
    <material name="orange"/></visual>
    <inertial><origin xyz="0 0 0.065"/><mass value="0.08"/><inertia ixx="2e-4" iyy="2e-4" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.13"/><axis xyz="0 1 0"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link4"><visual><origin xyz="0 0 0.02"/><geometry><box size="0.025 0.03 0.04"/></geometry>
    <material name="orange"/></visual>
    <inertial><origin xyz="0 0 0.02"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.13"/><axis xyz="0 1 0"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="gripper_base"><visual><origin xyz="0 0 0.01"/><geometry><box size="0.03 0.11 0.02"/></geometry>
    <material name="metal"/></visual>
    <inertial><origin xyz="0 0 0.01"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="gripper_base"/>
    <origin xyz="0 0 0.04"/><axis xyz="0 0 1"/><limit lower="-2.09" upper="2.09" effort="1" velocity="2.0"/></joint>
  <!-- Fingers: 0.06 m long from the gripper base, open 0.09 m apart, each closing by r_joint. -->
  <link name="r_finger"><visual><origin xyz="0 0 0.04"/><geometry><box size="0.02 0.008 0.06"/></geometry>
    <material name="dark"/></visual>
    <collision><origin xyz="0 0 0.04"/><geometry><box size="0.02 0.008 0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0.04"/><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="r_joint" type="prismatic"><parent link="gripper_base"/><child link="r_finger"/>
    <origin xyz="0 -0.049 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.045" effort="20" velocity="0.1"/></joint>
  <link name="l_finger"><visual><origin xyz="0 0 0.04"/><geometry><box size="0.02 0.008 0.06"/></geometry>
    <material name="dark"/></visual>
    <collision><origin xyz="0 0 0.04"/><geometry><box size="0.02 0.008 0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0.04"/><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="l_joint" type="prismatic"><parent link="gripper_base"/><child link="l_finger"/>
    <origin xyz="0 0.049 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.045" effort="20" velocity="0.1"/>
    <mimic joint="r_joint"/></joint>
</robot>
