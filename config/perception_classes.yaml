# Colour classes of the containers for onboard_detector and tello_bridge: HSV ranges in
# OpenCV's scale (H 0-180, S and V 0-255), the diameter and the height of an upright can,
# metres (tello_bridge expects the silhouette of that cylinder at the view's tilt).
# A blob of the right colour whose size is off by more than size_tolerance is rejected.
# Both detectors (onboard_detector, C++; tello_bridge, Python) segment by the same rules and
# read every segmentation value below: each frame is white-balanced first (white patch: the
# illuminant is the mean of the brightest white_patch_share of the less saturated pixels, a
# channel raised by at most max_white_gain) and, in a dim scene, the V floor drops to
# relative_value_floor of the scene's bright level, never below min_value.
size_tolerance: 0.5         # relative: accept 0.5x .. 1.5x the expected diameter
relative_value_floor: 0.3
min_value: 12
white_patch_share: 0.05
max_white_gain: 3.0
# Pixels: the smallest blob each camera's detector takes. The wrist camera sees a can from
# 0.2-2 m as hundreds to thousands of pixels; the drone, from metres up, as a few dozen.
min_area_onboard: 30
min_area_aerial: 12
# Verified absence (adm/memory/absence.hpp, one rule for onboard_detector and the synthetic
# sensors; tello_bridge reports none): a candidate that a can standing there would make
# clearly visible, with no can of its class sighted within absence_match_radius (metres) of
# it, is reported absent with absence_confidence. 0.15 m is several times the wrist camera's
# centroid noise and well under the 0.5 m between two containers.
absence_match_radius: 0.15
absence_confidence: 0.9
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
