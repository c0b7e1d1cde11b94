<launch>
  <!-- Play a recorded bag (scripts/record_sim_bag.sh) into memory_server and a dry-run
       planner on simulated time: memory rebuilds the mission from its observations and the
       executed outcomes, and the planner shows the replan decisions they cause. -->
  <arg name="bag" default="$(find adm)/test/bags/sim_mission.bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="output" default="log"/>
  <param name="use_sim_time" value="true"/>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="output" value="$(arg output)"/>
  </include>
  <param name="memory_server/outcome_topic" value="skill_outcomes/executed"/>
  <include file="$(find adm)/launch/planner.launch">
    <arg name="output" value="$(arg output)"/>
  </include>
  <param name="planner/dry_run" value="true"/>
  <node pkg="rosbag" type="play" name="play" args="--clock --delay 2 --rate $(arg rate) $(arg bag)"/>
</launch>
