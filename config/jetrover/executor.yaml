# skill_executor on the stock JetRover (backend jetrover), through hiwonder_arm_bridge
# (config/jetrover/hiwonder_servos.yaml) to Hiwonder's servo driver. The twin loads
# config/twin/executor.yaml over this file for what its arm does differently.
backend: jetrover
map_frame: map
base_frame: base_footprint
move_base_action: move_base
target_topic: perception/targets  # every detection with its class, in the base frame
arm_command_topic: arm_controller/command
gripper_command_topic: gripper_controller/command
arm_joints: [joint1, joint2, joint3, joint4, joint5]
# The arm chain of Hiwonder's arm.urdf.xacro (../shared/JETROVER.md), not measured here:
# joint1 0.02513 ahead of base_link, the shoulder 0.11609 (mecanum base_footprint ->
# base_link) + 0.07740 + 0.03386 = 0.22735 above the floor (Hiwonder's own IK says 0.22736),
# links 0.12942 and 0.12944, the grasp point 0.05448 + 0.08 beyond joint4 (the URDF's end
# effector; Hiwonder's IK uses a 0.117 m tool from the wrist servo), joints within +-2.09.
# The grasp and the place are solved by IK at run time (levelGraspIk, topGraspIk).
arm_geometry: {shoulder_x: 0.02513, shoulder_z: 0.22735, upper: 0.12942, fore: 0.12944,
               reach: 0.13448, joint_limit: 2.09}
# Named poses: that IK for fixed points in base_footprint. pre_grasp (0.28, 0, 0.14), 2 cm
# short of and 8 cm above the grasp; carry (0.10, 0, 0.38), folded over the deck; place
# (0.36, 0, 0.15), over the bin station_standoff leaves ahead. On this arm a level grasp
# reaches a standing can's centre (0.06 m up) 0.26..0.35 m ahead; at 0.35 joint2 is at 2.088.
arm_poses:
  pre_grasp: [0.0, 1.2397, 1.9174, -1.5862, 0.0]
  carry:     [0.0, -1.2577, 1.7706, 1.0579, 0.0]
  place:     [0.0, 1.3471, 1.1841, -0.9604, 0.0]
  # look: the vendor's ready pose (IDs 1..5 at 500, 720, 100, 120, 500 through
  # hiwonder_servos.yaml): the upper arm 52.8 degrees back, the gripper 44 degrees below the
  # horizon ahead. With the camera on the wrist (the Dabai) the arm holds it to drive and approach
  # empty-handed, and the camera sees the floor 0.17 to 1.2 m ahead (drivingPose).
  look:      [0.0, -0.9215, 1.6755, 1.5917, 0.0]
grasp_distance: 0.30           # m: the approach leaves the can this far ahead
grasp_height: 0.06             # m: a standing can's centre
lying_grasp_height: 0.035      # m: a lying can's axis is 0.033 up
lying_grasp_distance: 0.24     # m: pointing down, the wrist servo 0.134 above, the arm reaches 0.27
place_distance: 0.34           # m: the bin's next slot at least this far ahead
# The chassis' front edge from base_footprint (sim/urdf/jetrover_stock.urdf's 0.32 x 0.26 box,
# chosen there, not the vendor's: measure yours). deliver places a far slot from further
# back, so this edge stops place_clearance outside the bin's footprint (placeDistance).
base_outline: {front: 0.16, width: 0.26}
place_clearance: 0.02          # m: alignOn stops within 1 cm, and 1 cm to spare
place_height: 0.15             # m: the grasp point over a bin
# The gripper as hiwonder_arm_bridge gives it: a closure, 0 open, 1 closed on nothing (servo
# 10 at 200 and 600 pulses). Closed on a 66 mm can it stops near 540, 0.85.
gripper_joint: r_joint
gripper_open: 0.0
gripper_closed: 1.0
capture_min: 0.3
capture_max: 0.95
release_tolerance: 0.05
arm_move_time: 1.5
entity_standoff: 0.45          # m: navigate stops short of the can, approach finishes
station_standoff: 0.44         # m: a bin 0.31 m across (the twin's: measure yours) + footprint_radius + 6.5 cm
footprint_radius: 0.22         # m, JetRover base
container_radius: 0.06         # m a container on the floor reaches: a lying can's half-length (standoffs keep clear of it)
approach_gain: 1.5
approach_speed: 0.15           # m/s during centring
approach_timeout: 15.0
navigation_timeout: 90.0
# Each bin takes its cans in turn at these points of its own frame (x, y, m): the place
# lowers a can's bottom below the top of one already standing in the bin. A triangle 0.12 m
# a side leaves open fingers clear of a neighbour and each can 4 cm inside the walls (0.145 m
# from the centre).
place_slots: [[0.06, 0.0], [-0.04, 0.07], [-0.04, -0.07]]
