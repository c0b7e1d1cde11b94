#!/usr/bin/python3
"""tello_bridge works with the common Tello driver. The test is the driver's stand-in, copied
from anqixu/tello_driver (src/tello_driver_node.py, framegrabber_loop): every frame goes out
as CvBridge().cv2_to_imgmsg(img, 'rgb8') on `image_raw` and nothing is set on it, so the
stamp is zero and the frame_id empty, and the driver publishes no camera_info. The frames are
the synthetic Tello scene (scripts/make_perception_bags.py) seen through the lens of
test/fixtures/tello_synthetic_calibration.yaml."""
from __future__ import annotations

import math
import sys
import unittest
from pathlib import Path

import cv2
import numpy as np
import rospy
import rostest
import yaml
from adm.msg import ObservationArray
from cv_bridge import CvBridge
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import Image

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "scripts"))
from make_perception_bags import render  # noqa: E402
from memory_helpers import wait_for  # noqa: E402

TRUTH = {"red_can": (0.8, 0.3), "blue_can": (1.3, 0.7)}
TOLERANCE = 0.03  # metres, at 1.5 m altitude, as for the bag
FRAMES = 20


def through_the_lens(ideal: np.ndarray) -> np.ndarray:
    """The ideal pinhole image as the calibrated (distorted) lens records it."""
    calibration = yaml.safe_load((HERE / "fixtures" / "tello_synthetic_calibration.yaml").read_text())
    K = np.array(calibration["camera_matrix"]["data"]).reshape(3, 3)
    D = np.array(calibration["distortion_coefficients"]["data"])
    h, w = ideal.shape[:2]
    grid = np.stack(np.meshgrid(np.arange(w), np.arange(h)), -1).reshape(-1, 1, 2).astype(np.float32)
    source = cv2.undistortPoints(grid, K, D, P=K).reshape(h, w, 2)
    return cv2.remap(ideal, source[..., 0], source[..., 1], cv2.INTER_LINEAR)


def tello_driver_and_bridge_output(queue_size: int):
    """The driver's stand-in publisher, once the bridge has subscribed, and the lists the
    bridge's aerial observations and tello diagnostics collect in (the node is initialized)."""
    observations, diagnostics = [], []
    rospy.Subscriber("observations/aerial", ObservationArray,
                     lambda m: observations.extend(m.observations))
    rospy.Subscriber("/diagnostics", DiagnosticArray,
                     lambda m: diagnostics.extend(s for s in m.status if s.name.startswith("tello")))
    driver = rospy.Publisher("tello/image_raw", Image, queue_size=queue_size)
    connected = wait_for(lambda: driver.get_num_connections() > 0, timeout=20)
    return driver, connected, observations, diagnostics


class TelloDriverCompat(unittest.TestCase):
    def test_frames_as_tello_driver_publishes_them(self) -> None:
        rospy.init_node("test_tello_driver_compat")
        driver, connected, observations, diagnostics = tello_driver_and_bridge_output(FRAMES)
        self.assertTrue(connected)
        rgb = cv2.cvtColor(through_the_lens(render()), cv2.COLOR_BGR2RGB)
        bridge = CvBridge()
        streaming_since = len(diagnostics)
        for _ in range(FRAMES):
            msg = bridge.cv2_to_imgmsg(rgb, "rgb8")  # what tello_driver sends: nothing else set
            self.assertTrue(msg.header.stamp.is_zero() and msg.header.frame_id == "")
            driver.publish(msg)
            rospy.sleep(0.1)
        counts = lambda d: {kv.key: int(kv.value) for kv in d.values}  # noqa: E731
        # Frames seen plus frames its queue dropped (counted from header.seq) are monotone:
        # wait until they account for the whole stream.
        seen = lambda d: counts(d)["frames"] + counts(d)["dropped"]  # noqa: E731
        self.assertTrue(wait_for(lambda: diagnostics and seen(diagnostics[-1]) == FRAMES,
                                 timeout=10), [counts(d) for d in diagnostics[-3:]])
        during = diagnostics[streaming_since:]
        # While frames arrived the link was fresh: the watchdog said so.
        self.assertTrue(any(d.level == DiagnosticStatus.OK for d in during),
                        [d.message for d in during])
        counters = counts(diagnostics[-1])
        print(f"tello_driver frames: {counters}", file=sys.stderr)
        self.assertEqual(counters["restamped"], counters["frames"])
        self.assertGreater(counters["rate_limited"], 0)
        self.assertNotIn("rejected/no_camera_info", counters)
        self.assertNotIn("rejected/no_pose", counters)
        for cls, (x, y) in TRUTH.items():
            mine = [o for o in observations if o.class_name == cls]
            self.assertTrue(mine, (cls, counters))
            worst = max(math.hypot(o.pose.pose.position.x - x, o.pose.pose.position.y - y)
                        for o in mine)
            print(f"through tello_driver, {cls}: worst error {worst * 100:.2f} cm over "
                  f"{len(mine)}", file=sys.stderr)
            self.assertLess(worst, TOLERANCE)
            for o in mine:
                self.assertFalse(o.pose.header.stamp.is_zero())  # stamped on receipt
                self.assertEqual(o.pose.header.frame_id, "map")


if __name__ == "__main__":
    rostest.rosrun("adm", "tello_driver_compat", TelloDriverCompat, sys.argv)
