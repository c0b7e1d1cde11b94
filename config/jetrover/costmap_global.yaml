global_costmap:
  global_frame: map
  robot_base_frame: base_footprint
  update_frequency: 2.0
  publish_frequency: 1.0
  static_map: true             # the map comes from hector_mapping
  plugins:
    - {name: static_layer, type: "costmap_2d::StaticLayer"}
    - {name: low_obstacle_layer, type: "costmap_2d::StaticLayer"}
    - {name: obstacle_layer, type: "costmap_2d::ObstacleLayer"}
    - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
  # What the depth camera saw below the LiDAR's plane (onboard_detector's SeenSpace), on the
  # cells of hector's map: a second static layer resizes the master costmap to its grid, so
  # the two share one geometry. Its cells are 0 or 100, never unknown.
  low_obstacle_layer:
    map_topic: /perception/low_obstacles
    first_map_only: false
    track_unknown_space: false
    use_maximum: true
