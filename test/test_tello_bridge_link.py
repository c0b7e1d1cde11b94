#!/usr/bin/python3
"""tello_bridge's watchdog says what is wrong with the link, and only then. The test owns the
clock (use_sim_time) and stands in for both ends of the link:
  - the Tello, as anqixu/tello_driver publishes its frames (src/tello_driver_node.py: each
    frame as CvBridge().cv2_to_imgmsg(img, 'rgb8') on `image_raw`, nothing set on it, no
    camera_info), 5 a second;
  - the camera's pose, map -> tello_camera on /tf 10 times a second, as a motion-capture
    system publishes it.

  before   frames before the first /clock: refused as no_clock, the link unharmed.
  0-4 s    frames and pose: the link is OK throughout, although the bridge processes only one
           frame a second (~max_rate 1): the pose's age is that of TF, not of the last frame
           processed.
  4-6 s    the pose stops, frames go on: "stale pose", and nothing is published.
  6-9 s    the pose is back: OK again, and the bridge publishes again.
  9-12 s   the frames stop, the pose goes on: "stale frames".
Every diagnostic is kept and the phases are judged afterwards by their stamps, so no state
can come and go unseen."""
from __future__ import annotations

import os
import sys
import time
import unittest
from typing import List, Tuple

import rospy
import rostest
from cv_bridge import CvBridge
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
from make_perception_bags import render  # noqa: E402
from memory_helpers import wait_for  # noqa: E402

START = 100.0  # s of simulated time when the test starts its clock
STEP = 0.02    # s per clock tick; one tick per 20 ms of wall time (1x real time)


class TelloBridgeLink(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("test_tello_bridge_link")
        self.diagnostics: List[Tuple[float, int, str, dict]] = []  # stamp, level, message, values
        self.published: List[float] = []  # s since START
        self.clock = rospy.Publisher("/clock", Clock, queue_size=10)
        self.tf = rospy.Publisher("/tf", TFMessage, queue_size=10)
        self.driver = rospy.Publisher("tello/image_raw", Image, queue_size=10)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics, queue_size=100)
        rospy.Subscriber("observations/aerial", rospy.AnyMsg,
                         lambda _: self.published.append(self.now - START), queue_size=100)
        self.now = START
        self.frame = CvBridge().cv2_to_imgmsg(render()[:, :, ::-1].copy(), "rgb8")

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == "tello_bridge: link":
                self.diagnostics.append((msg.header.stamp.to_sec() - START, status.level,
                                         status.message, {kv.key: kv.value for kv in status.values}))

    def pose(self) -> TFMessage:
        t = TransformStamped()
        t.header.stamp = rospy.Time.from_sec(self.now)
        t.header.frame_id, t.child_frame_id = "map", "tello_camera"
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = 1.0, 0.5, 1.5
        t.transform.rotation.x = 1.0  # looking straight down
        return TFMessage(transforms=[t])

    def run_link(self, until: float, frames: bool, pose: bool) -> None:
        """Advance the clock to START + until, sending what the link sends meanwhile."""
        while self.now < START + until - 1e-9:
            self.now = round(self.now + STEP, 6)
            self.clock.publish(Clock(clock=rospy.Time.from_sec(self.now)))
            tick = round((self.now - START) / STEP)
            if pose and tick % 5 == 0:
                self.tf.publish(self.pose())
            if frames and tick % 10 == 0:
                self.driver.publish(self.frame)
            time.sleep(STEP)

    def phase(self, start: float, end: float) -> List[Tuple[float, int, str, dict]]:
        return [d for d in self.diagnostics if start <= d[0] < end]

    def test_the_watchdog_follows_the_link(self) -> None:
        self.assertTrue(wait_for(lambda: self.driver.get_num_connections() > 0
                                 and self.tf.get_num_connections() > 0
                                 and self.clock.get_num_connections() > 0, timeout=30))
        # Frames before the first /clock: the bridge has no time to place them at, refuses
        # them (no_clock), and takes the frames that come once the clock runs.
        for _ in range(3):
            self.driver.publish(self.frame)
            time.sleep(0.2)
        self.run_link(4.0, frames=True, pose=True)
        self.run_link(6.0, frames=True, pose=False)
        self.run_link(9.0, frames=True, pose=True)
        self.run_link(12.0, frames=False, pose=True)
        time.sleep(0.5)  # the last diagnostics and observations in flight
        summary = [(round(t, 2), message) for t, _, message, _ in self.diagnostics]

        flowing = self.phase(1.0, 4.0)
        self.assertGreaterEqual(len(flowing), 4, summary)
        self.assertTrue(all(level == DiagnosticStatus.OK for _, level, _, _ in flowing), summary)
        self.assertTrue(any(t < 4.0 for t in self.published), "nothing published with the link up")

        # The pose's last stamp is 4.0; it is stale from 4.5 (~pose_timeout 0.5).
        no_pose = self.phase(4.6, 6.0)
        self.assertTrue(no_pose and all(m == "stale pose" for _, _, m, _ in no_pose), summary)
        self.assertFalse([t for t in self.published if 4.7 <= t < 6.0])

        back = self.phase(6.6, 9.0)
        self.assertTrue(back and all(level == DiagnosticStatus.OK for _, level, _, _ in back),
                        summary)
        self.assertTrue([t for t in self.published if 6.0 <= t < 9.5],
                        "nothing published once the pose was back")

        # The last frame is at 9.0; stale from 10.0 (~frame_timeout 1.0).
        no_frames = self.phase(10.1, 12.0)
        self.assertTrue(no_frames and all(m == "stale frames" for _, _, m, _ in no_frames), summary)
        values = self.diagnostics[-1][3]
        print(f"tello_bridge link: {summary}; counters {values}", file=sys.stderr)
        self.assertGreater(int(values["rate_limited"]), 0)
        self.assertGreater(int(values.get("rejected/no_clock", 0)), 0, values)
        self.assertNotIn("rejected/internal_error", values)


if __name__ == "__main__":
    rostest.rosrun("adm", "tello_bridge_link", TelloBridgeLink, sys.argv)
