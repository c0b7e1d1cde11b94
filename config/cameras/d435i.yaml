# onboard_detector on a RealSense D435i (the paper's lab): realsense2_camera started with
# align_depth:=true; depth is uint16 millimetres registered to colour.
color_topic: camera/color/image_raw
depth_topic: camera/aligned_depth_to_color/image_raw
camera_info_topic: camera/color/camera_info
on_wrist: false  # it is fixed to the deck (skill_executor: drivingPose)
