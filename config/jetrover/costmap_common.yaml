footprint: [[0.17, 0.13], [0.17, -0.13], [-0.17, -0.13], [-0.17, 0.13]]
footprint_padding: 0.02
obstacle_layer:
  observation_sources: scan
  scan: {sensor_frame: laser_frame, data_type: LaserScan, topic: scan, marking: true, clearing: true}
inflation_layer:
  inflation_radius: 0.35
  cost_scaling_factor: 5.0
