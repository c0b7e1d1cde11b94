<launch>
  <!-- The graph on the JetRover: HECTOR SLAM, move_base with TEB, memory, planner,
       llm_client, the skill executor, the onboard detector on the RealSense D435i, and the
       Tello bridge on the ground station machine. Start the realsense2_camera driver with
       align_depth:=true and the Tello driver beside it.
       Needs hector_mapping, move_base and teb_local_planner from the ROS apt repository. -->
  <arg name="resume" default="false"
       doc="Continue the journal's unfinished mission (after the whole launch crashed)."/>
  <arg name="backend" default="policy"/>
  <arg name="expected_entities" default="0"
       doc="a known count of containers, checked against memory (0: unknown); never ends the mission"/>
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
  </node>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="journal_path" value="$(env HOME)/.ros/adm_journal.jsonl"/>
    <arg name="respawn" value="true"/>
    <arg name="resume" value="$(arg resume)"/>
  </include>
  <include file="$(find adm)/launch/planner.launch">
    <arg name="backend" value="$(arg backend)"/>
    <arg name="expected_entities" value="$(arg expected_entities)"/>
  </include>
  <node pkg="adm" type="onboard_detector" name="onboard_detector" output="log">
    <param name="classes" value="$(find adm)/config/perception_classes.yaml"/>
    <param name="base_frame" value="base_footprint"/>
  </node>
  <!-- The Tello link: on the ground station that runs the Tello driver. -->
  <node machine="ground_station" pkg="adm" type="tello_bridge" name="tello_bridge" output="log">
    <param name="classes" value="$(find adm)/config/perception_classes.yaml"/>
    <param name="image_topic" value="tello/image_raw"/>
    <param name="camera_info_topic" value="tello/camera_info"/>
  </node>
  <node pkg="adm" type="skill_executor" name="skill_executor" output="screen">
    <rosparam command="load" file="$(find adm)/config/jetrover/executor.yaml"/>
    <param name="static_memory" value="$(find adm)/config/static_memory.yaml"/>
  </node>
</launch>
