<launch>
  <!-- Loopback latency of memory_server at 1 kHz input. Prints p50/p99 and shuts down. -->
  <arg name="rate" default="1000.0"/>
  <arg name="duration" default="10.0"/>
  <arg name="journal_path" default="" doc="Set to measure with the journal on."/>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="output" value="log"/>
    <arg name="journal_path" value="$(arg journal_path)"/>
  </include>
  <node pkg="adm" type="memory_latency_bench" name="memory_latency_bench" output="screen"
        required="true">
    <param name="rate" value="$(arg rate)"/>
    <param name="duration" value="$(arg duration)"/>
  </node>
</launch>
