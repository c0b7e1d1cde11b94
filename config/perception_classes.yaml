# Colour classes of the containers for onboard_detector and tello_bridge: HSV ranges in
# OpenCV's scale (H 0-180, S and V 0-255), the diameter and the height of an upright can,
# metres (tello_bridge expects the silhouette of that cylinder at the view's tilt).
# A blob of the right colour whose size is off by more than size_tolerance is rejected.
# onboard_detector white-balances each frame first (white patch) and, in a dim scene, lowers
# the V floor to relative_value_floor of the scene's bright level, never below min_value.
size_tolerance: 0.5         # relative: accept 0.5x .. 1.5x the expected diameter
relative_value_floor: 0.3
min_value: 12
classes:
  - name: red_can
    hsv: [[0, 120, 70], [8, 255, 255]]            # brown and orange start at H 11-15
    hsv_wrap: [[170, 120, 70], [180, 255, 255]]   # red wraps around H = 0
    diameter: 0.066
    height: 0.12
  - name: blue_can
    hsv: [[100, 120, 70], [130, 255, 255]]
    diameter: 0.066
    height: 0.12
