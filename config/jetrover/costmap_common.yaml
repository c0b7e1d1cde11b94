footprint: [[0.17, 0.13], [0.17, -0.13], [-0.17, -0.13], [-0.17, 0.13]]
footprint_padding: 0.02
obstacle_layer:
  observation_sources: scan
  # The frame is the scan's own (Hiwonder's driver: lidar_frame), so none is named here.
  scan: {data_type: LaserScan, topic: scan, marking: true, clearing: true}
inflation_layer:
  inflation_radius: 0.35
  cost_scaling_factor: 5.0
