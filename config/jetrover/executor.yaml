# skill_executor on the JetRover (backend jetrover). Joint names and poses of the Hiwonder
# arm; the approach skill leaves the can 0.35 m ahead on the camera axis, so fixed joint
# poses reach it and no IK solve is needed at run time.
backend: jetrover
map_frame: map
base_frame: base_footprint
move_base_action: move_base
target_topic: perception/targets  # every detection with its class, in the base frame
arm_command_topic: arm_controller/command
gripper_command_topic: gripper_controller/command
arm_joints: [joint1, joint2, joint3, joint4, joint5]
arm_poses:                     # radians, from the arm's teach pendant
  pre_grasp: [0.0, -0.6, 1.2, 0.9, 0.0]
  grasp:     [0.0, -1.0, 1.1, 1.3, 0.0]
  carry:     [0.0,  0.2, 0.9, 0.6, 0.0]
  place:     [0.0, -0.4, 0.6, 1.2, 0.0]
gripper_joint: r_joint
gripper_open: 0.0
gripper_closed: 1.5
capture_min: 0.3               # servo stops between these when closed on a can
capture_max: 1.3
arm_move_time: 1.5
entity_standoff: 0.45          # m: navigate stops short of the can, approach finishes
station_standoff: 0.35
footprint_radius: 0.22         # m, JetRover base
grasp_distance: 0.35
approach_gain: 1.5
approach_speed: 0.15           # m/s during centring
approach_timeout: 15.0
navigation_timeout: 90.0
