<launch>
  <!-- memory_server under a flood of observation messages. Prints what it took, what it
       dropped and counted, and what was lost uncounted; then shuts down. -->
  <arg name="array_size" default="1"/>
  <arg name="duration" default="5.0"/>
  <arg name="journal_path" default="" doc="Set to measure with the journal on."/>
  <arg name="durability" default="group" doc="journal_durability: none, group, per_entry"/>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="output" value="log"/>
    <arg name="journal_path" value="$(arg journal_path)"/>
  </include>
  <param name="memory_server/journal_durability" value="$(arg durability)"/>
  <node pkg="adm" type="memory_flood_bench" name="memory_flood_bench" output="screen"
        required="true">
    <param name="array_size" value="$(arg array_size)"/>
    <param name="duration" value="$(arg duration)"/>
  </node>
</launch>
