base_frame: base_footprint
odom_frame: odom
map_frame: map
pub_map_odom_transform: true
map_resolution: 0.05
map_size: 1024
scan_topic: scan
laser_max_dist: 8.0
