#!/usr/bin/python3
"""Write the small synthetic bags of the perception tests under test/bags/.

onboard_synthetic.bag: RealSense colour + aligned depth (16UC1, mm) + camera_info of two cans
and a red object of the wrong size in front of the robot, with TF map -> base_link ->
camera_color_optical_frame, and bad input (frames before camera_info, an empty depth image,
a depth image of the wrong size, frames after the TF stops).

tello_synthetic.bag: a downward-looking Tello camera 1.5 m above the floor with known
intrinsics and TF, two cans at known poses, a red object of the wrong size, and the bad
inputs the bridge must skip (a frame before any camera_info, two with the wrong size, frames
after the TF stops, then no frames at all for the watchdog)."""
from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

WIDTH, HEIGHT, F = 320, 240, 250.0
CAMERA = np.array([1.0, 0.5, 1.5])   # optical centre in map
# optical frame: z down to the floor, x along map x, y along map -y (180 degrees about x)
R = np.diag([1.0, -1.0, -1.0])
CANS = [("red", (0.8, 0.3), 0.066), ("blue", (1.3, 0.7), 0.066), ("red", (1.4, 0.1), 0.30)]
CAN_HEIGHT = 0.12  # upright cylinders: the top disc and, off nadir, the side
BGR = {"red": (30, 30, 220), "blue": (220, 80, 30)}
START = 1000.0


def render_view(K: np.ndarray, R_map_opt: np.ndarray, camera: np.ndarray, width: int,
                height: int, cans=CANS, can_height: float = CAN_HEIGHT) -> np.ndarray:
    """The cans as upright cylinders seen by a pinhole camera at `camera` (map) with optical
    axes R_map_opt: the convex hull of their top and bottom circles, nearest drawn last."""
    image = np.full((height, width, 3), 110, np.uint8)
    angles = np.linspace(0.0, 2.0 * np.pi, 180, endpoint=False)
    order = sorted(cans, key=lambda c: -np.linalg.norm(np.array([*c[1], 0.0]) - camera))
    for colour, (x, y), diameter in order:
        rim = np.stack([np.cos(angles), np.sin(angles)], 1) * diameter / 2 + [x, y]
        points = np.concatenate([np.column_stack([rim, np.zeros(len(rim))]),
                                 np.column_stack([rim, np.full(len(rim), can_height)])])
        p = (points - camera) @ R_map_opt  # into the optical frame
        uv = (p[:, :2] / p[:, 2:3]) * [K[0, 0], K[1, 1]] + [K[0, 2], K[1, 2]]
        hull = cv2.convexHull(np.round(uv * 8).astype(np.int32))
        # 8x sub-pixel precision so centroids are exact.
        cv2.fillConvexPoly(image, hull, BGR[colour], cv2.LINE_AA, shift=3)
    return image


def render(width: int = WIDTH, height: int = HEIGHT) -> np.ndarray:
    scale = width / WIDTH
    K = np.array([[F * scale, 0, WIDTH / 2 * scale], [0, F * scale, HEIGHT / 2 * scale], [0, 0, 1]])
    return render_view(K, R, CAMERA, width, height)


def image_msg(image: np.ndarray, stamp: rospy.Time) -> Image:
    msg = Image()
    msg.header.stamp, msg.header.frame_id = stamp, "tello_camera"
    msg.height, msg.width = image.shape[:2]
    msg.encoding, msg.step = "bgr8", image.shape[1] * 3
    msg.data = image.tobytes()
    return msg


def info_msg(stamp: rospy.Time) -> CameraInfo:
    msg = CameraInfo()
    msg.header.stamp, msg.header.frame_id = stamp, "tello_camera"
    msg.width, msg.height = WIDTH, HEIGHT
    msg.K = [F, 0, WIDTH / 2, 0, F, HEIGHT / 2, 0, 0, 1]
    msg.P = [F, 0, WIDTH / 2, 0, 0, F, HEIGHT / 2, 0, 0, 0, 1, 0]
    msg.distortion_model = "plumb_bob"
    msg.D = [0.0] * 5
    return msg


def tf_msg(stamp: rospy.Time) -> TFMessage:
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, "map", "tello_camera"
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = CAMERA
    t.transform.rotation.x, t.transform.rotation.w = 1.0, 0.0  # 180 degrees about x
    return TFMessage([t])


def write_tello(path: Path) -> None:
    good, small = render(), render(WIDTH // 2, HEIGHT // 2)
    with rosbag.Bag(str(path), "w", compression="lz4") as bag:
        bag.write("/tello/image_raw", image_msg(good, rospy.Time(START)), rospy.Time(START))
        for i in range(1, 36):
            stamp = rospy.Time(START + 0.1 * i)
            if i < 30:  # TF stops after 2.9 s: the last frames have no pose
                bag.write("/tf", tf_msg(stamp), stamp)
                bag.write("/tello/camera_info", info_msg(stamp), stamp)
            # Two frames in a row of the wrong size: one of them falls in a 5 Hz slot.
            frame = small if i in (15, 16) else good
            bag.write("/tello/image_raw", image_msg(frame, stamp), stamp)
        # two more seconds of silence for the watchdog
        bag.write("/tf", tf_msg(rospy.Time(START + 2.95)), rospy.Time(START + 5.5))


# Onboard: 640 x 480, the D435i's colour intrinsics at that size.
OW, OH, OF = 640, 480, 615.0
CAMERA_IN_BASE = np.array([0.1, 0.0, 0.25])
# optical axes in base: x_opt = -y_base, y_opt = -z_base, z_opt = x_base
R_BASE_OPT = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
ONBOARD_CANS = [("red", (0.10, 0.05, 1.00), 0.066), ("blue", (-0.20, 0.0, 1.40), 0.066),
                ("red", (0.35, 0.0, 1.20), 0.30)]   # optical frame (x, y, z of the axis)


def onboard_truth() -> dict:
    """Map positions of the real cans (the robot sits at the map origin)."""
    out = {}
    for colour, p, diameter in ONBOARD_CANS[:2]:
        out[colour + "_can"] = tuple(R_BASE_OPT @ np.array(p) + CAMERA_IN_BASE)
    return out


def render_rgbd(empty_depth: bool = False):
    image = np.full((OH, OW, 3), 110, np.uint8)
    depth = np.full((OH, OW), 2500, np.uint16)   # a wall 2.5 m away, millimetres
    for colour, (x, y, z), diameter in ONBOARD_CANS:
        front = z - diameter / 2
        u, v = OF * x / z + OW / 2, OF * y / z + OH / 2
        hw, hh = int(round(OF * diameter / 2 / front)), int(round(OF * 0.06 / front))
        x0, y0 = int(round(u)) - hw, int(round(v)) - hh
        image[y0:y0 + 2 * hh, x0:x0 + 2 * hw] = BGR[colour]
        depth[y0:y0 + 2 * hh, x0:x0 + 2 * hw] = int(round(front * 1000))
    if empty_depth:
        depth[:] = 0
    return image, depth


def onboard_tf(stamp: rospy.Time) -> TFMessage:
    base = TransformStamped()
    base.header.stamp, base.header.frame_id, base.child_frame_id = stamp, "map", "base_link"
    base.transform.rotation.w = 1.0
    cam = TransformStamped()
    cam.header.stamp, cam.header.frame_id, cam.child_frame_id = stamp, "base_link", "camera_color_optical_frame"
    cam.transform.translation.x, cam.transform.translation.y, cam.transform.translation.z = CAMERA_IN_BASE
    cam.transform.rotation.x, cam.transform.rotation.y = -0.5, 0.5
    cam.transform.rotation.z, cam.transform.rotation.w = -0.5, 0.5
    return TFMessage([base, cam])


def write_onboard(path: Path) -> None:
    good_image, good_depth = render_rgbd()
    _, empty = render_rgbd(empty_depth=True)
    frame = "camera_color_optical_frame"

    def images(image, depth, stamp):
        colour = image_msg(image, stamp)
        colour.header.frame_id = frame
        d = Image()
        d.header.stamp, d.header.frame_id = stamp, frame
        d.height, d.width = depth.shape
        d.encoding, d.step = "16UC1", depth.shape[1] * 2
        d.data = depth.tobytes()
        return colour, d

    with rosbag.Bag(str(path), "w", compression="lz4") as bag:
        for i in range(0, 25):
            stamp = rospy.Time(START + 0.1 * i)
            if i < 20:
                bag.write("/tf", onboard_tf(stamp), stamp)
            if i >= 2:
                info = info_msg(stamp)
                info.header.frame_id = frame
                info.width, info.height = OW, OH
                info.K = [OF, 0, OW / 2, 0, OF, OH / 2, 0, 0, 1]
                info.P = [OF, 0, OW / 2, 0, 0, OF, OH / 2, 0, 0, 0, 1, 0]
                bag.write("/camera/color/camera_info", info, stamp)
            depth = empty if i == 8 else good_depth
            if i == 12:
                depth = good_depth[::2, ::2].copy()
            colour, d = images(good_image, depth, stamp)
            bag.write("/camera/color/image_raw", colour, stamp)
            bag.write("/camera/aligned_depth_to_color/image_raw", d, stamp)
        # keep the clock running a second longer, so a last diagnostics cycle reports it all
        late = rospy.Time(START + 3.6)
        info = info_msg(late)
        info.header.frame_id, info.width, info.height = frame, OW, OH
        bag.write("/camera/color/camera_info", info, late)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "test" / "bags")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    write_tello(args.out / "tello_synthetic.bag")
    write_onboard(args.out / "onboard_synthetic.bag")
    print(f"wrote {args.out / 'tello_synthetic.bag'} and {args.out / 'onboard_synthetic.bag'}")


if __name__ == "__main__":
    main()
