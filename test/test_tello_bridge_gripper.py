#!/usr/bin/python3
"""tello_bridge never reports the can the robot carries, even while the gripper's TF lags.

The robot lifts the red can at (0.8, 0.3): its gripper, 3 m away until then, is over the can
from the moment it grips. The test stands in for robot_state_publisher, which publishes each
link at its joint_states' stamp: it publishes map -> gripper stamped LAG seconds late, where
the gripper was at that stamp. The frames go out as tello_driver sends them (zero stamp), so
the bridge stamps them on receipt, and the gripper's pose at that stamp has not come yet.
While the lag exceeds the bridge's ~gripper_timeout (0.5 s), every frame is refused
(`no_gripper_pose`); the gripper's newest pose, 3 m away, would have let the held can through
as a can on the floor. With a short lag, the held can is dropped as `in_gripper` and the blue
can is reported."""
from __future__ import annotations

import math
import sys
import threading
import unittest
from pathlib import Path

import cv2
import rospy
import rostest
import tf2_ros
from cv_bridge import CvBridge
from geometry_msgs.msg import TransformStamped

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "scripts"))
from make_perception_bags import render  # noqa: E402
from memory_helpers import wait_for  # noqa: E402
from test_tello_driver_compat import through_the_lens, tello_driver_and_bridge_output  # noqa: E402

HELD = (0.8, 0.3)  # the red can of the synthetic scene, now in the gripper
BLUE = (1.3, 0.7)
LONG_LAG, SHORT_LAG = 1.5, 0.05  # seconds behind the clock the gripper's TF is published
FRAMES = 12  # per phase, at 10 Hz


class GripperTf(threading.Thread):
    """robot_state_publisher's stand-in: map -> gripper, stamped `lag` seconds ago, where the
    gripper was then (away until `gripped_at`, over the held can after)."""

    def __init__(self, gripped_at: float) -> None:
        super().__init__(daemon=True)
        self.gripped_at = gripped_at
        self.lag = LONG_LAG
        self.broadcaster = tf2_ros.TransformBroadcaster()

    def run(self) -> None:
        rate = rospy.Rate(50)
        while not rospy.is_shutdown():
            stamp = rospy.Time.now() - rospy.Duration(self.lag)
            msg = TransformStamped()
            msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, "map", "gripper"
            held = stamp.to_sec() >= self.gripped_at
            x, y = HELD if held else (3.0, 3.0)
            msg.transform.translation.x, msg.transform.translation.y = x, y
            msg.transform.translation.z = 0.25
            msg.transform.rotation.w = 1.0
            self.broadcaster.sendTransform(msg)
            rate.sleep()


class TelloBridgeGripper(unittest.TestCase):
    def test_the_held_can_is_never_reported(self) -> None:
        rospy.init_node("test_tello_bridge_gripper")
        driver, connected, observations, diagnostics = tello_driver_and_bridge_output(FRAMES)
        self.assertTrue(connected)
        gripper = GripperTf(gripped_at=rospy.Time.now().to_sec() + 0.5)
        gripper.start()
        rospy.sleep(1.0)  # TF now has the gripper, far away; the can is gripped since 0.5 s
        frame = CvBridge().cv2_to_imgmsg(cv2.cvtColor(through_the_lens(render()), cv2.COLOR_BGR2RGB),
                                         "rgb8")
        counts = lambda: {kv.key: int(kv.value) for kv in diagnostics[-1].values} if diagnostics else {}  # noqa: E731
        held = lambda: [o for o in observations if o.class_name == "red_can" and math.hypot(  # noqa: E731
            o.pose.pose.position.x - HELD[0], o.pose.pose.position.y - HELD[1]) < 0.25]

        for _ in range(FRAMES):  # the gripper's TF 1.5 s late: it still says 3 m away
            driver.publish(frame)
            rospy.sleep(0.1)
        # Either outcome is final: the counter only grows, a report is never taken back.
        wait_for(lambda: held() or counts().get("rejected/no_gripper_pose", 0) > 0, timeout=10)
        self.assertEqual(held(), [], "the can in the gripper was reported as one on the floor")
        self.assertGreater(counts().get("rejected/no_gripper_pose", 0), 0, counts())
        gripper.lag = SHORT_LAG
        for _ in range(FRAMES):
            driver.publish(frame)
            rospy.sleep(0.1)
        self.assertTrue(wait_for(lambda: counts().get("rejected/in_gripper", 0) > 0 and
                                 any(o.class_name == "blue_can" for o in observations),
                                 timeout=10), counts())
        print(f"tello_bridge with a lagging gripper: {counts()}", file=sys.stderr)
        self.assertEqual(held(), [], "the can in the gripper was reported as one on the floor")
        for o in observations:
            if o.class_name == "blue_can":
                self.assertLess(math.hypot(o.pose.pose.position.x - BLUE[0],
                                           o.pose.pose.position.y - BLUE[1]), 0.03)


if __name__ == "__main__":
    rostest.rosrun("adm", "tello_bridge_gripper", TelloBridgeGripper, sys.argv)
