#!/usr/bin/python3
"""Write the small synthetic bags of the perception tests under test/bags/.

tello_synthetic.bag: a downward-looking Tello camera 1.5 m above the floor with known
intrinsics and TF, two cans at known poses, a red object of the wrong size, and the bad
inputs the bridge must skip (a frame before any camera_info, one with the wrong size, frames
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
BGR = {"red": (30, 30, 220), "blue": (220, 80, 30)}
START = 1000.0


def render(width: int = WIDTH, height: int = HEIGHT) -> np.ndarray:
    image = np.full((height, width, 3), 110, np.uint8)
    scale = width / WIDTH
    for colour, (x, y), diameter in CANS:
        p = R.T @ (np.array([x, y, 0.0]) - CAMERA)
        u, v = F * p[0] / p[2] + WIDTH / 2, F * p[1] / p[2] + HEIGHT / 2
        radius = F * diameter / 2 / p[2]
        # Draw at 8x sub-pixel precision so centroids are exact.
        cv2.circle(image, (int(round(u * scale * 8)), int(round(v * scale * 8))),
                   int(round(radius * scale * 8)), BGR[colour], -1, cv2.LINE_AA, shift=3)
    return image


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
            frame = small if i == 15 else good
            bag.write("/tello/image_raw", image_msg(frame, stamp), stamp)
        # two more seconds of silence for the watchdog
        bag.write("/tf", tf_msg(rospy.Time(START + 2.95)), rospy.Time(START + 5.5))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "test" / "bags")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    write_tello(args.out / "tello_synthetic.bag")
    print(f"wrote {args.out / 'tello_synthetic.bag'}")


if __name__ == "__main__":
    main()
