# One typed skill call a = (l, theta) of a plan. Unused arguments keep their defaults.
string skill
uint32 entity_id             # 0: no entity argument
string station_id            # empty: no station argument
bool has_pose
geometry_msgs/Pose2D pose    # in map, used when has_pose
