<launch>
  <!-- The whole graph against the simulated world: memory_server, planner, llm_client,
       skill_executor (sim backend) and sim_world. Headless unless rviz:=true. -->
  <arg name="resume" default="false"
       doc="Continue the journal's unfinished mission (after the whole launch crashed)."/>
  <arg name="backend" default="policy" doc="policy, openai_responses or openai_chat"/>
  <arg name="base_url" default="https://api.openai.com"/>
  <arg name="model" default="gpt-5-mini"/>
  <arg name="dialect" default="auto" doc="auto, openai, json_object_schema or json_object"/>
  <arg name="skill_profile" default="default" doc="default, or live_pilot (the paper's seven skills)"/>
  <arg name="skills_file" default="$(find adm)/config/skills.yaml"
       doc="the skills' signatures and primitives (a new skill on an existing primitive is one entry)"/>
  <arg name="query_schema" default="true" doc="false: every ask under config/plan.schema.json"/>
  <arg name="mission" default="$(find adm)/config/sim_mission.yaml"/>
  <arg name="robot_speed" default="0.0" doc="m/s; 0 takes the mission file's"/>
  <arg name="journal_path" default=""/>
  <arg name="respawn_memory" default="false"/>
  <arg name="respawn_delay_memory" default="0.5"/>
  <arg name="respawn_executor" default="false"/>
  <arg name="report" default="true" doc="print the mission summary and end the launch"/>
  <arg name="report_json" default="" doc="also write the summary to this file"/>
  <arg name="timeout" default="300"/>
  <arg name="rviz" default="false"/>
  <arg name="output" default="log"/>
  <arg name="record" default="" doc="bag file to record the inputs of memory and planner to"/>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="journal_path" value="$(arg journal_path)"/>
    <arg name="respawn" value="$(arg respawn_memory)"/>
    <arg name="respawn_delay" value="$(arg respawn_delay_memory)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="skills_file" value="$(arg skills_file)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find adm)/launch/planner.launch">
    <arg name="backend" value="$(arg backend)"/>
    <arg name="base_url" value="$(arg base_url)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="dialect" value="$(arg dialect)"/>
    <arg name="skill_profile" value="$(arg skill_profile)"/>
    <arg name="skills_file" value="$(arg skills_file)"/>
    <arg name="query_schema" value="$(arg query_schema)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <node pkg="adm" type="skill_executor" name="skill_executor" output="$(arg output)"
        respawn="$(arg respawn_executor)" respawn_delay="0.5">
    <param name="backend" value="sim"/>
    <param name="static_memory" value="$(find adm)/config/static_memory.yaml"/>
    <param name="skills_file" value="$(arg skills_file)"/>
  </node>
  <node pkg="adm" type="sim_world" name="sim_world" output="$(arg output)">
    <param name="mission" value="$(arg mission)"/>
    <param name="static_memory" value="$(find adm)/config/static_memory.yaml"/>
    <param name="robot_speed" value="$(arg robot_speed)"/>
    <!-- the synthetic sensors' verified absence: onboard_detector's radius and confidence -->
    <param name="classes" value="$(find adm)/config/perception_classes.yaml"/>
  </node>
  <node if="$(arg report)" pkg="adm" type="mission_report.py" name="mission_report"
        output="screen" required="true" args="--end-launch --timeout $(arg timeout) --truth sim_world/truth --json '$(arg report_json)'"/>
  <node unless="$(eval record == '')" pkg="rosbag" type="record" name="record"
        args="--lz4 -O $(arg record) /tf /observations/aerial /observations/onboard /skill_outcomes/executed"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find adm)/config/memory.rviz"/>
</launch>
