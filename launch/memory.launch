<launch>
  <!-- The dynamic memory alone. Include it from the mission launch files. -->
  <arg name="journal_path" default="" doc="File for the audit journal; empty: no persistence."/>
  <arg name="static_memory" default="$(find adm)/config/static_memory.yaml"/>
  <arg name="skills_file" default="$(find adm)/config/skills.yaml"
       doc="the skills whose verified success advances a status are those with an effect"/>
  <arg name="respawn" default="false"/>
  <arg name="respawn_delay" default="0.5" doc="seconds before a respawn"/>
  <!-- A journal belongs to one mission. Each launch is a new mission (the old journal is
       moved aside, named after its mission); a respawn inside the launch keeps the id and
       resumes. resume:=true continues the journal's mission after the whole launch crashed. -->
  <arg name="mission_id" default="$(anon mission)"/>
  <arg name="resume" default="false"/>
  <arg name="output" default="screen"/>

  <node pkg="adm" type="memory_server" name="memory_server" output="$(arg output)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(find adm)/config/memory.yaml"/>
    <param name="static_memory" value="$(arg static_memory)"/>
    <param name="skills_file" value="$(arg skills_file)"/>
    <param name="journal_path" value="$(arg journal_path)"/>
    <param name="mission_id" value="$(arg mission_id)"/>
    <param name="resume" value="$(arg resume)"/>
  </node>
</launch>
