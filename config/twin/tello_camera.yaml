# The twin's Tello camera (bullet_world renders 960x720 at a 55 degree vertical field of
# view), as a calibration file in camera_info_manager's format. The principal point is where
# PyBullet's TinyRenderer puts the optical axis: (W/2, H/2 - 1). No distortion.
image_width: 960
image_height: 720
camera_name: tello_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [691.5536, 0.0, 480.0, 0.0, 691.5536, 359.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [691.5536, 0.0, 480.0, 0.0, 0.0, 691.5536, 359.0, 0.0, 0.0, 0.0, 1.0, 0.0]
