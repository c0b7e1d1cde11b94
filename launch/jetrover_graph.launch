<launch>
  <!-- The stock JetRover's graph above its drivers: hiwonder_arm_bridge (the arm in the
       executor's angles, over Hiwonder's servo driver) and stack.launch pointed at the vendor's
       topics. jetrover.launch runs it on the robot with hector_mapping and move_base;
       twin.launch robot:=jetrover runs the same file on bullet_world's stand-in for the
       vendor's drivers. Nothing here is set twice: what differs between the two is an arg. -->
  <arg name="resume" default="false"/>
  <arg name="journal_path" default=""/>
  <arg name="respawn_memory" default="false"/>
  <arg name="backend" default="policy" doc="policy, openai_responses or openai_chat"/>
  <arg name="base_url" default="https://api.openai.com"/>
  <arg name="model" default="gpt-5-mini"/>
  <arg name="static_memory" default="$(find adm)/config/static_memory.yaml"/>
  <arg name="perception" default="true"/>
  <arg name="camera" default="dabai" doc="dabai (stock, on the wrist) or d435i (the paper's lab)"/>
  <arg name="cmd_vel" default="/hiwonder_controller/cmd_vel"
       doc="the chassis controller's own command (the app's /cmd_vel is clamped to 0.2 m/s)"/>
  <arg name="servos" default="$(find adm)/config/jetrover/hiwonder_servos.yaml"/>
  <arg name="tello_camera_info_url" default="file://$(find adm)/config/jetrover/tello_camera.yaml"
       doc="your Tello's calibration (camera_info_manager format)"/>
  <arg name="tello_machine" default=""/>
  <arg name="gripper_frame" default="link5"
       doc="the gripper's TF frame in Hiwonder's URDF (the wrist roll link, 0.08 m short of the fingers)"/>
  <arg name="memory_mode" default="adm"/>
  <arg name="output" default="screen"/>

  <include file="$(find adm)/launch/hiwonder.launch">
    <arg name="servos" value="$(arg servos)"/>
  </include>
  <include file="$(find adm)/launch/stack.launch">
    <arg name="resume" value="$(arg resume)"/>
    <arg name="journal_path" value="$(arg journal_path)"/>
    <arg name="respawn_memory" value="$(arg respawn_memory)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="base_url" value="$(arg base_url)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="static_memory" value="$(arg static_memory)"/>
    <arg name="perception" value="$(arg perception)"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="cmd_vel" value="$(arg cmd_vel)"/>
    <arg name="joint_states" value="arm/joint_states"/>
    <arg name="tello_camera_info_url" value="$(arg tello_camera_info_url)"/>
    <arg name="tello_machine" value="$(arg tello_machine)"/>
    <arg name="gripper_frame" value="$(arg gripper_frame)"/>
    <arg name="memory_mode" value="$(arg memory_mode)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
