# hiwonder_arm_bridge on the stock JetRover: which bus servo drives each joint of the skill
# executor, the pulse at the joint's zero, and which way it turns. A servo runs 0..1000 over
# 240 degrees, centre 500 (../shared/JETROVER.md).
#
# The executor's angles: joint1 turns the arm left (+), joint2..joint4 pitch forward from
# straight up (+), joint5 rolls the wrist. The signs below follow Hiwonder's modified-DH
# relations (theta1 = +0.24 (p - 500), theta2..theta4 = offset - 0.24 (p - 500), theta5 =
# +0.24 (p - 500) degrees); with them the stock ready pose (500, 720, 100, 120, 500) leans the
# upper arm back 52.8 degrees and points the gripper forward and down, 0.11 m ahead of and
# 0.31 m above the floor, which is the pose the robot shows. They are not checked on a robot:
# README "On the JetRover" says how to check and correct a sign or a centre.
joints:
  joint1: {id: 1, sign: 1, centre: 500}
  joint2: {id: 2, sign: -1, centre: 500}
  joint3: {id: 3, sign: -1, centre: 500}
  joint4: {id: 4, sign: -1, centre: 500}
  joint5: {id: 5, sign: 1, centre: 500}
# The gripper (servo 10, URDF r_joint) as a closure: 0 at open_pulse, 1 at closed_pulse
# (200 open and 600 closed in Hiwonder's examples; one owner measured 540 on a can, 0.85).
gripper: {joint: r_joint, id: 10, open_pulse: 200, closed_pulse: 600}
ready_param: /hiwonder_servo_manager/init_finish
command_topic: /servo_controllers/port_id_1/multi_id_pos_dur
states_topic: /servo_controllers/port_id_1/servo_states
