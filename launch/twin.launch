<launch>
  <!-- The twin: the graph of stack.launch on a PyBullet world (bullet_world) that stands in
       for the JetRover's drivers, the Tello and its motion capture, with a move_base stand-in
       (move_base and TEB are not packaged for Debian; jetrover.launch runs the real ones).
       Everything runs on simulated time, as fast as max_real_time_factor allows.
       sensors:=rendered runs onboard_detector and tello_bridge on rendered images;
       sensors:=synthetic publishes noisy detections straight from the physics' truth. -->
  <arg name="sensors" default="rendered" doc="rendered or synthetic"/>
  <arg name="robot" default="twin"
       doc="twin (our interfaces, config/twin/executor.yaml's arm) or jetrover (the stock robot: its URDF, its drivers' interfaces, jetrover_graph.launch)"/>
  <arg name="camera" default="$(eval 'dabai' if arg('robot') == 'jetrover' else 'd435i')"
       doc="the grasp camera: d435i (the paper's lab, on the deck) or dabai (the stock wrist camera; robot:=jetrover)"/>
  <arg name="base" default="omnidirectional"
       doc="omnidirectional (the JetRover's mecanum base) or differential (a diff-drive controller's interface: cmd_vel's linear.x and angular.z; robot:=twin only)"/>
  <arg name="mission" default="$(find adm)/config/twin/mission.yaml"/>
  <arg name="static_memory" default="$(find adm)/config/twin/static_memory.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="world_seed" default="-1"
       doc="a seeded random world (adm_sim/worlds.py) on the mission's arena; -1: the mission file's"/>
  <arg name="backend" default="policy" doc="policy, openai_responses or openai_chat"/>
  <arg name="base_url" default="https://api.openai.com"/>
  <arg name="model" default="gpt-5-mini"/>
  <arg name="max_real_time_factor" default="10.0" doc="0: as fast as the CPU allows"/>
  <arg name="clock_rate" default="60.0" doc="Hz of /clock; must divide the physics' 120 Hz"/>
  <arg name="d435_width" default="424"/>
  <arg name="d435_height" default="240"/>
  <!-- Each camera is rendered at the rate its node consumes it (render cost on one core:
       424x240 RGB-D 29 ms, 640x480 86 ms, the Tello's 960x720 202 ms); the grasp camera's
       in bullet_world's render process, on the second core. -->
  <arg name="camera_rate" default="5.0" doc="Hz of the grasp camera's frames"/>
  <arg name="tello_rate" default="2.0"/>
  <arg name="report" default="true" doc="print the mission summary and end the launch"/>
  <arg name="report_json" default="" doc="also write the summary to this file"/>
  <arg name="memory_mode" default="adm" doc="adm, unfiltered or static (Table III)"/>
  <arg name="timeout" default="600" doc="simulated seconds"/>
  <arg name="stall" default="0" doc="end when no skill finished for this long (0: never)"/>
  <arg name="rviz" default="false"/>
  <arg name="output" default="log"/>

  <param name="/use_sim_time" value="true"/>
  <arg name="urdf" value="$(eval find('adm') + '/sim/urdf/jetrover_' + ('stock' if robot == 'jetrover' else 'twin') + '.urdf')"/>
  <param name="robot_description" textfile="$(arg urdf)"/>

  <node pkg="adm" type="bullet_world" name="bullet_world" output="$(arg output)" required="true">
    <param name="mission" value="$(arg mission)"/>
    <param name="static_memory" value="$(arg static_memory)"/>
    <param name="urdf" value="$(arg urdf)"/>
    <!-- the synthetic sensors' verified absence: onboard_detector's radius and confidence -->
    <param name="classes" value="$(find adm)/config/perception_classes.yaml"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="base" value="$(arg base)"/>
    <param name="camera" value="$(arg camera)"/>
    <param name="sensors" value="$(arg sensors)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="world_seed" value="$(arg world_seed)"/>
    <param name="max_real_time_factor" value="$(arg max_real_time_factor)"/>
    <param name="clock_rate" value="$(arg clock_rate)"/>
    <param name="d435_width" value="$(arg d435_width)"/>
    <param name="d435_height" value="$(arg d435_height)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
    <param name="tello_rate" value="$(arg tello_rate)"/>
  </node>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  <node pkg="adm" type="twin_move_base" name="move_base" output="$(arg output)">
    <!-- The twin's 0.30 x 0.22 base (half-diagonal 0.186), or the stock one's 0.32 x 0.26
         (0.206; the executor's footprint_radius 0.22). -->
    <param name="footprint_radius" value="$(eval 0.22 if robot == 'jetrover' else 0.2)"/>
    <param name="max_vel_x" value="0.4"/>
    <!-- TEB's names: a differential base has no lateral velocity, and turns in place at the
         goal once the position is within tolerance. -->
    <param name="max_vel_y" value="$(eval 0.0 if base == 'differential' else 0.4)"/>
    <param name="latch_xy_goal_tolerance" value="$(eval base == 'differential')"/>
    <remap if="$(eval robot == 'jetrover')" from="cmd_vel" to="/hiwonder_controller/cmd_vel"/>
  </node>

  <include if="$(eval robot == 'jetrover')" file="$(find adm)/launch/jetrover_graph.launch">
    <arg name="backend" value="$(arg backend)"/>
    <arg name="base_url" value="$(arg base_url)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="static_memory" value="$(arg static_memory)"/>
    <arg name="perception" value="$(eval sensors == 'rendered')"/>
    <arg name="camera" value="$(arg camera)"/>
    <arg name="tello_camera_info_url" value="file://$(find adm)/config/twin/tello_camera.yaml"/>
    <arg name="memory_mode" value="$(arg memory_mode)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include unless="$(eval robot == 'jetrover')" file="$(find adm)/launch/stack.launch">
    <arg name="backend" value="$(arg backend)"/>
    <arg name="base_url" value="$(arg base_url)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="static_memory" value="$(arg static_memory)"/>
    <arg name="executor_overrides" value="$(find adm)/config/twin/executor.yaml"/>
    <arg name="base" value="$(arg base)"/>
    <arg name="perception" value="$(eval sensors == 'rendered')"/>
    <arg name="tello_camera_info_url" value="file://$(find adm)/config/twin/tello_camera.yaml"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="memory_mode" value="$(arg memory_mode)"/>
  </include>

  <node if="$(arg report)" pkg="adm" type="mission_report.py" name="mission_report"
        output="screen" required="true" args="--end-launch --timeout $(arg timeout) --stall $(arg stall) --truth twin/truth --json '$(arg report_json)'"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find adm)/config/twin.rviz">
    <!-- config/twin.rviz shows the D435i's image; the Dabai's is on the vendor's topic. -->
    <remap if="$(eval camera == 'dabai')" from="/camera/color/image_raw" to="/depth_cam/rgb/image_raw"/>
  </node>
</launch>
