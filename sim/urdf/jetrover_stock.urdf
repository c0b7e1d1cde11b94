<?xml version="1.0"?>
<!-- The stock JetRover (mecanum) for the twin (twin.launch robot:=jetrover), with the
     dimensions of Hiwonder's own description files (../shared/JETROVER.md, "Geometry"):
     base_footprint -> base_link 0.11609 m up; the arm chain of arm.urdf.xacro (joint1 on
     base_link at (0.02513, 0, 0.07740) about -z, joint2..joint4 about +y 0.03386, 0.12942 and
     0.12944 m apart, joint5 about -z 0.05448 m beyond joint4, the end effector 0.08 m beyond
     link5, every joint within +-2.09 rad); the gripper servo r_joint (+-1.57 rad); the Orbbec
     Dabai on the wrist (link4 -> camera_connect_link -> depth_cam_link as the vendor mounts
     it); the LiDAR at (0.09, 0, 0.04052) from base_link. Joint names are the vendor's, so
     robot_state_publisher reads the vendor's /joint_states.
     Chosen here, not from the vendor: the chassis box (0.32 x 0.26, inside the executor's
     0.22 m footprint radius), the links' boxes and masses, and the fingers. Hiwonder's fingers
     are a linkage with five mimic joints; here two fingers slide on prismatic joints that
     mimic r_joint, so that the servo's pulses give the finger travel linearly: open 0.100 m
     between the fingers at pulse 200 (r_joint -1.2566), 0.060 m at pulse 600 (r_joint
     0.4189), so a 66 mm can stops them near pulse 540, as one owner measured.
     The D435i of the paper's lab is on the deck's front (camera_link), for camera:=d435i. -->
<robot name="jetrover_stock">
  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="metal"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>

  <link name="base_footprint">
    <inertial><origin xyz="0 0 0.07"/><mass value="5.0"/>
      <inertia ixx="0.03" iyy="0.045" izz="0.06" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.078"/><geometry><box size="0.32 0.26 0.076"/></geometry>
      <material name="dark"/></visual>
    <collision><origin xyz="0 0 0.078"/><geometry><box size="0.32 0.26 0.076"/></geometry></collision>
    <!-- The four mecanum wheels' contact, as one low box: the base slides where it is driven. -->
    <collision><origin xyz="0 0 0.02"/><geometry><box size="0.28 0.26 0.04"/></geometry></collision>
  </link>
  <link name="base_link"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/><origin xyz="0 0 0.11609"/>
  </joint>

  <!-- 2-D LiDAR (the vendor's lidar_frame), scanning in its own xy plane. -->
  <link name="lidar_frame"><visual><geometry><cylinder radius="0.035" length="0.035"/></geometry>
    <material name="black"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="lidar_joint" type="fixed"><parent link="base_link"/><child link="lidar_frame"/>
    <origin xyz="0.09 0 0.04052"/></joint>

  <!-- The paper's lab: a RealSense D435i on the deck's front, pitched 0.44 rad down. -->
  <link name="camera_link"><visual><geometry><box size="0.025 0.09 0.025"/></geometry>
    <material name="metal"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="camera_joint" type="fixed"><parent link="base_link"/><child link="camera_link"/>
    <origin xyz="0.15 0 0.03" rpy="0 0.44 0"/></joint>
  <link name="camera_color_optical_frame"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="camera_optical_joint" type="fixed"><parent link="camera_link"/>
    <child link="camera_color_optical_frame"/><origin rpy="-1.5708 0 -1.5708"/></joint>

  <!-- The arm of arm.urdf.xacro: joint1 yaw (about -z), joint2..joint4 pitch, joint5 roll. -->
  <link name="link1"><visual><origin xyz="0 0 0.017"/><geometry><box size="0.045 0.045 0.034"/></geometry>
    <material name="metal"/></visual>
    <inertial><origin xyz="0 0 0.017"/><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint1" type="revolute"><parent link="base_link"/><child link="link1"/>
    <origin xyz="0.02513 0 0.07740"/><axis xyz="0 0 -1"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link2"><visual><origin xyz="0 0 0.0647"/><geometry><box size="0.025 0.035 0.1294"/></geometry>
    <material name="metal"/></visual>
    <inertial><origin xyz="0 0 0.0647"/><mass value="0.1"/><inertia ixx="2e-4" iyy="2e-4" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.03386"/><axis xyz="0 1 0"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link3"><visual><origin xyz="0 0 0.0647"/><geometry><box size="0.025 0.035 0.1294"/></geometry>
    <material name="metal"/></visual>
    <inertial><origin xyz="0 0 0.0647"/><mass value="0.08"/><inertia ixx="2e-4" iyy="2e-4" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.12942"/><axis xyz="0 1 0"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link4"><visual><origin xyz="0 0 0.027"/><geometry><box size="0.025 0.035 0.054"/></geometry>
    <material name="metal"/></visual>
    <inertial><origin xyz="0 0 0.027"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.12944"/><axis xyz="0 1 0"/><limit lower="-2.09" upper="2.09" effort="3" velocity="2.0"/></joint>
  <link name="link5"><visual><origin xyz="0 0 0.01"/><geometry><box size="0.03 0.12 0.02"/></geometry>
    <material name="metal"/></visual>
    <inertial><origin xyz="0 0 0.01"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.05448"/><axis xyz="0 0 -1"/><limit lower="-2.09" upper="2.09" effort="1" velocity="2.0"/></joint>
  <link name="end_effector_link"><inertial><mass value="0.001"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="end_effector_joint" type="fixed"><parent link="link5"/><child link="end_effector_link"/>
    <origin xyz="0 0 0.08"/></joint>

  <!-- The gripper servo (ID 10) and the fingers that follow it. -->
  <link name="r_link"><inertial><mass value="0.001"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="r_joint" type="revolute"><parent link="link5"/><child link="r_link"/>
    <origin xyz="0 0 0.02"/><axis xyz="1 0 0"/><limit lower="-1.57" upper="1.57" effort="1" velocity="2.0"/></joint>
  <!-- Fingers 0.06 m long, centred on the end effector; each slides inward 0.011937 m per
       radian of r_joint, 0 at pulse 200 (r_joint -1.2566). -->
  <link name="r_finger"><visual><origin xyz="0 0 0.08"/><geometry><box size="0.02 0.008 0.06"/></geometry>
    <material name="black"/></visual>
    <collision><origin xyz="0 0 0.08"/><geometry><box size="0.02 0.008 0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0.08"/><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="r_finger_joint" type="prismatic"><parent link="link5"/><child link="r_finger"/>
    <origin xyz="0 -0.054 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.0338" effort="20" velocity="0.1"/>
    <mimic joint="r_joint" multiplier="0.011937" offset="0.015"/></joint>
  <link name="l_finger"><visual><origin xyz="0 0 0.08"/><geometry><box size="0.02 0.008 0.06"/></geometry>
    <material name="black"/></visual>
    <collision><origin xyz="0 0 0.08"/><geometry><box size="0.02 0.008 0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0.08"/><mass value="0.02"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="l_finger_joint" type="prismatic"><parent link="link5"/><child link="l_finger"/>
    <origin xyz="0 0.054 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.0338" effort="20" velocity="0.1"/>
    <mimic joint="r_joint" multiplier="0.011937" offset="0.015"/></joint>

  <!-- The Orbbec Dabai DCW on the wrist, as the vendor mounts it: its x axis (and the optical
       z axis) along link4's z, the way the gripper points. -->
  <link name="camera_connect_link"><visual><origin xyz="0 0 0.007"/><geometry><box size="0.02 0.06 0.014"/></geometry>
    <material name="black"/></visual><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="camera_connect_joint" type="fixed"><parent link="link4"/><child link="camera_connect_link"/>
    <origin xyz="-0.05071 0 0.05054" rpy="0 0 -1.5708"/></joint>
  <link name="depth_cam_link"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="depth_cam_joint" type="fixed"><parent link="camera_connect_link"/><child link="depth_cam_link"/>
    <origin xyz="0 0 0.014475" rpy="3.14159 -1.5708 -1.5708"/></joint>
  <link name="depth_cam_color_optical_frame"><inertial><mass value="0.001"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="depth_cam_optical_joint" type="fixed"><parent link="depth_cam_link"/>
    <child link="depth_cam_color_optical_frame"/><origin rpy="-1.5708 0 -1.5708"/></joint>
</robot>
