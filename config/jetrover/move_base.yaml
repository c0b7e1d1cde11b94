# move_base with TEB for the JetRover's omnidirectional (mecanum) base.
base_global_planner: global_planner/GlobalPlanner
base_local_planner: teb_local_planner/TebLocalPlannerROS
controller_frequency: 10.0
planner_frequency: 1.0
recovery_behavior_enabled: true
clearing_rotation_allowed: false
