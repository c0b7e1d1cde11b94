TebLocalPlannerROS:
  # Omnidirectional base: lateral motion allowed, no car-like constraints.
  max_vel_x: 0.35
  max_vel_x_backwards: 0.25
  max_vel_y: 0.30
  max_vel_theta: 1.0
  acc_lim_x: 0.5
  acc_lim_y: 0.5
  acc_lim_theta: 1.0
  min_turning_radius: 0.0
  weight_kinematics_nh: 1.0    # low: holonomic
  weight_kinematics_forward_drive: 1.0
  footprint_model: {type: polygon, vertices: [[0.17, 0.13], [0.17, -0.13], [-0.17, -0.13], [-0.17, 0.13]]}
  xy_goal_tolerance: 0.05
  yaw_goal_tolerance: 0.08
  min_obstacle_dist: 0.12
  dt_ref: 0.3
  global_plan_overwrite_orientation: true
  enable_homotopy_class_planning: false   # Jetson Orin CPU budget
