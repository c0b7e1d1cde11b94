# onboard_detector on the stock JetRover's Orbbec Dabai DCW (orbbec_camera, node depth_cam,
# 640x360 at 30 fps, depth registered; ../shared/JETROVER.md). It rides on the wrist (link4),
# so its pose comes from TF at each frame's stamp, as the detector always takes it.
color_topic: /depth_cam/rgb/image_raw
depth_topic: /depth_cam/depth/image_raw
camera_info_topic: /depth_cam/rgb/camera_info
on_wrist: true  # it rides on link4 and sees where the arm points it (skill_executor: drivingPose)
