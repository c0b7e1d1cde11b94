<launch>
  <!-- The stock JetRover's arm behind the skill executor's interfaces: hiwonder_arm_bridge
       between arm_controller/command, gripper_controller/command and arm/joint_states on one
       side and Hiwonder's servo driver (hiwonder_bringup's servo controllers) on the other.
       Included by jetrover.launch. -->
  <arg name="servos" default="$(find adm)/config/jetrover/hiwonder_servos.yaml"
       doc="servo ids, signs and centres of the joints, and the gripper's pulses"/>
  <arg name="output" default="log"/>
  <node pkg="adm" type="hiwonder_arm_bridge" name="hiwonder_arm_bridge" output="$(arg output)">
    <rosparam command="load" file="$(arg servos)"/>
  </node>
</launch>
