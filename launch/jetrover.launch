<launch>
  <!-- The stock JetRover: jetrover_graph.launch (the graph twin.launch robot:=jetrover tests)
       on the robot's drivers.
       Start Hiwonder's bringup first (hiwonder_bringup bringup.launch: chassis controller,
       odometry and EKF, servo controllers, the Dabai camera) and the Tello driver on the
       ground station; README "On the JetRover". This file adds what the stock image lacks:
       hiwonder_arm_bridge (the arm in the executor's angles), HECTOR SLAM, and move_base
       with TEB (hector_mapping, move_base and teb_local_planner from the ROS apt repository),
       and points the graph at the vendor's topics. -->
  <arg name="resume" default="false"
       doc="Continue the journal's unfinished mission (after the whole launch crashed)."/>
  <arg name="backend" default="policy" doc="policy, openai_responses or openai_chat"/>
  <arg name="base_url" default="https://api.openai.com"/>
  <arg name="model" default="gpt-5-mini"/>
  <arg name="camera" default="dabai" doc="dabai (stock, on the wrist) or d435i (the paper's lab)"/>
  <arg name="cmd_vel" default="/hiwonder_controller/cmd_vel"
       doc="the chassis controller's own command (the app's /cmd_vel is clamped to 0.2 m/s)"/>
  <arg name="servos" default="$(find adm)/config/jetrover/hiwonder_servos.yaml"/>
  <arg name="tello_camera_info_url" default="file://$(find adm)/config/jetrover/tello_camera.yaml"
       doc="your Tello's calibration (camera_info_manager format)"/>
  <arg name="gripper_frame" default="link5"
       doc="the gripper's TF frame in Hiwonder's URDF (the wrist roll link, 0.08 m short of the fingers)"/>
  <arg name="ground_station" default="localhost" doc="host that runs the Tello bridge"/>
  <arg name="ground_station_env" default="/opt/ros/noetic/env.sh"/>

  <machine name="jetrover" address="localhost" default="true"/>
  <machine name="ground_station" address="$(arg ground_station)"
           env-loader="$(arg ground_station_env)" default="never"/>

  <node pkg="hector_mapping" type="hector_mapping" name="hector_mapping" output="log">
    <rosparam command="load" file="$(find adm)/config/jetrover/hector_mapping.yaml"/>
  </node>
  <node pkg="move_base" type="move_base" name="move_base" output="log">
    <rosparam command="load" file="$(find adm)/config/jetrover/move_base.yaml"/>
    <rosparam command="load" file="$(find adm)/config/jetrover/costmap_common.yaml" ns="global_costmap"/>
    <rosparam command="load" file="$(find adm)/config/jetrover/costmap_common.yaml" ns="local_costmap"/>
    <rosparam command="load" file="$(find adm)/config/jetrover/costmap_global.yaml"/>
    <rosparam command="load" file="$(find adm)/config/jetrover/costmap_local.yaml"/>
    <rosparam command="load" file="$(find adm)/config/jetrover/teb_local_planner.yaml"/>
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
  </node>

  <include file="$(find adm)/launch/jetrover_graph.launch">
    <arg name="resume" value="$(arg resume)"/>
    <arg name="journal_path" value="$(env HOME)/.ros/adm_journal.jsonl"/>
    <arg name="respawn_memory" value="true"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="base_url" value="$(arg base_url)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="cmd_vel" value="$(arg cmd_vel)"/>
    <arg name="servos" value="$(arg servos)"/>
    <arg name="tello_camera_info_url" value="$(arg tello_camera_info_url)"/>
    <arg name="tello_machine" value="ground_station"/>
    <arg name="gripper_frame" value="$(arg gripper_frame)"/>
  </include>
</launch>
