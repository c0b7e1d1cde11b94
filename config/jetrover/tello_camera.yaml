# A Tello's camera as a calibration file in camera_info_manager's format: tello_driver
# publishes image_raw at 960x720 with no camera_info, so tello_bridge takes the intrinsics
# from here. These are one public Tello's figures from ROS camera_calibration (fx 921.17,
# fy 919.02, centre (459.90, 351.24)); lenses differ from drone to drone: calibrate yours
# (README "On the JetRover") and pass it as tello_camera_info_url:=file://...
image_width: 960
image_height: 720
camera_name: tello_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [921.170702, 0.0, 459.904354, 0.0, 919.018377, 351.238301, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.033458, 0.105152, 0.001256, -0.006647, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [921.170702, 0.0, 459.904354, 0.0, 0.0, 919.018377, 351.238301, 0.0, 0.0, 0.0, 1.0, 0.0]
