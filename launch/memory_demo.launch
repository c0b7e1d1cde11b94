<launch>
  <!-- The main job until the full mission exists: memory_server fed a scripted observation
       stream (aerial and onboard reports, a false report, a relocation, skill outcomes).
       It prints the memory it ends with and shuts the launch down. -->
  <arg name="rviz" default="false"/>
  <arg name="rate" default="20.0" doc="Playback speed of the script, steps per second."/>

  <include file="$(find adm)/launch/memory.launch">
    <arg name="output" value="log"/>
  </include>

  <node pkg="tf2_ros" type="static_transform_publisher" name="map_to_camera"
        args="1.0 0.0 0.5 0 0 0 map camera_link"/>

  <node pkg="adm" type="scripted_observations.py" name="scripted_observations"
        output="screen" required="true" args="--rate $(arg rate)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find adm)/config/memory.rviz"/>
</launch>
