<launch>
  <!-- The graph common to the JetRover (jetrover.launch) and its twin (twin.launch): memory,
       planner and llm_client, the skill executor with its jetrover backend, and, with
       perception:=true, the onboard detector on the RGB-D camera and the Tello bridge.
       Include it; it starts no driver, no SLAM and no navigation. jetrover.launch adds the
       robot's drivers, twin.launch a PyBullet world in their place. -->
  <arg name="resume" default="false"/>
  <arg name="journal_path" default=""/>
  <arg name="respawn_memory" default="false"/>
  <arg name="backend" default="policy" doc="policy, openai_responses or openai_chat"/>
  <arg name="base_url" default="https://api.openai.com"/>
  <arg name="model" default="gpt-5-mini"/>
  <arg name="dialect" default="auto"/>
  <arg name="expected_entities" default="0"
       doc="a known count of containers, checked against memory (0: unknown); never ends the mission"/>
  <arg name="static_memory" default="$(find adm)/config/static_memory.yaml"/>
  <arg name="skills_file" default="$(find adm)/config/skills.yaml"
       doc="the skills' signatures and primitives, for the planner and skill_executor"/>
  <arg name="executor_overrides" default="" doc="a yaml loaded over config/jetrover/executor.yaml"/>
  <arg name="perception" default="true" doc="run onboard_detector and tello_bridge"/>
  <arg name="camera" default="d435i"
       doc="the onboard RGB-D camera: d435i (the paper's lab) or dabai (the stock JetRover's wrist camera)"/>
  <arg name="cmd_vel" default="cmd_vel" doc="where the executor's approach drives the base"/>
  <arg name="base" default="omnidirectional"
       doc="the base's kinematics, as the executor's approach drives it: omnidirectional (the JetRover's mecanum) or differential"/>
  <arg name="joint_states" default="joint_states" doc="the arm's feedback, in the executor's angles"/>
  <arg name="tello_camera_info_url" default=""
       doc="calibration file of the Tello camera (camera_info_manager format); empty: tello/camera_info"/>
  <arg name="tello_machine" default="" doc="machine tag that runs the Tello bridge"/>
  <arg name="tello_max_rate" default="5.0" doc="Hz of Tello frames the bridge processes"/>
  <arg name="gripper_frame" default="gripper_base"
       doc="the gripper's TF frame: the Tello bridge does not report the can the robot carries"/>
  <arg name="output" default="log"/>
  <arg name="memory_mode" default="adm"
       doc="adm, or a baseline of Table III: unfiltered or static (config/memory_modes)"/>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="journal_path" value="$(arg journal_path)"/>
    <arg name="respawn" value="$(arg respawn_memory)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="static_memory" value="$(arg static_memory)"/>
    <arg name="skills_file" value="$(arg skills_file)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find adm)/launch/planner.launch">
    <arg name="backend" value="$(arg backend)"/>
    <arg name="base_url" value="$(arg base_url)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="dialect" value="$(arg dialect)"/>
    <arg name="expected_entities" value="$(arg expected_entities)"/>
    <arg name="static_memory" value="$(arg static_memory)"/>
    <arg name="skills_file" value="$(arg skills_file)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <!-- A baseline's values over memory.yaml and planner.yaml: loaded after them, so they win. -->
  <rosparam unless="$(eval memory_mode == 'adm')" command="load"
            file="$(find adm)/config/memory_modes/$(arg memory_mode).yaml"/>
  <node if="$(arg perception)" pkg="adm" type="onboard_detector" name="onboard_detector"
        output="$(arg output)">
    <param name="classes" value="$(find adm)/config/perception_classes.yaml"/>
    <param name="base_frame" value="base_footprint"/>
    <rosparam command="load" file="$(find adm)/config/cameras/$(arg camera).yaml"/>
    <rosparam command="load" ns="seen_space" file="$(find adm)/config/seen_space.yaml"/>
    <param name="gripper_frame" value="$(arg gripper_frame)"/>
    <param name="static_memory" value="$(arg static_memory)"/>
  </node>
  <!-- The Tello link, on the machine that runs the Tello driver: tello_driver publishes
       image_raw without a stamp, a frame or camera_info, so the intrinsics come from the
       calibration file and the camera pose from TF (motion capture or fiducials). -->
  <node if="$(arg perception)" machine="$(arg tello_machine)" pkg="adm" type="tello_bridge"
        name="tello_bridge" output="$(arg output)">
    <param name="classes" value="$(find adm)/config/perception_classes.yaml"/>
    <param name="image_topic" value="tello/image_raw"/>
    <param name="camera_info_url" value="$(arg tello_camera_info_url)"/>
    <param name="camera_frame" value="tello_camera"/>
    <param name="max_rate" value="$(arg tello_max_rate)"/>
    <param name="gripper_frame" value="$(arg gripper_frame)"/>
    <param name="static_memory" value="$(arg static_memory)"/>
  </node>
  <node pkg="adm" type="skill_executor" name="skill_executor" output="$(arg output)">
    <rosparam command="load" file="$(find adm)/config/jetrover/executor.yaml"/>
    <rosparam unless="$(eval executor_overrides == '')" command="load"
              file="$(arg executor_overrides)"/>
    <!-- Where the camera rides (on_wrist) decides the arm's pose to drive and to look in. -->
    <rosparam command="load" file="$(find adm)/config/cameras/$(arg camera).yaml" ns="camera"/>
    <param name="static_memory" value="$(arg static_memory)"/>
    <param name="skills_file" value="$(arg skills_file)"/>
    <param name="base" value="$(arg base)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
    <remap from="joint_states" to="$(arg joint_states)"/>
  </node>
</launch>
