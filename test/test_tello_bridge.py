#!/usr/bin/python3
"""tello_bridge localizes the cans of the synthetic bag on the ground, rejects the object of
the wrong size, skips bad input with a reason, and its watchdog reports the stale link. While
the drone hovers, its sweeps stop growing and end each window (1 s here)."""
from __future__ import annotations

import math
import os
import sys
import unittest

import rospy
import rostest
from adm.msg import AerialSweep, ObservationArray
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from nav_msgs.msg import OccupancyGrid

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for  # noqa: E402

TRUTH = {"red_can": (0.8, 0.3), "blue_can": (1.3, 0.7)}
WRONG_SIZE = (1.4, 0.1)
TOLERANCE = 0.03  # metres, at 1.5 m altitude


class TelloBridge(unittest.TestCase):
    def test_synthetic_bag(self) -> None:
        rospy.init_node("test_tello_bridge")
        observations = []
        diagnostics = []
        rospy.Subscriber("observations/aerial", ObservationArray,
                         lambda m: observations.extend((rospy.get_time(), o) for o in m.observations))
        rospy.Subscriber("/diagnostics", DiagnosticArray,
                         lambda m: diagnostics.extend(s for s in m.status if s.name.startswith("tello")))
        sweeps = []
        rospy.Subscriber("aerial/sweeps", AerialSweep, sweeps.append)
        # The robot's floor as a grid whose data does not fit its size: refused and counted.
        robot_floor = rospy.Publisher("perception/floor_seen", OccupancyGrid, queue_size=1,
                                      latch=True)
        bad = OccupancyGrid()
        bad.header.frame_id = "map"
        bad.info.resolution, bad.info.width, bad.info.height = 0.05, 4, 4
        bad.data = [0] * 3
        robot_floor.publish(bad)
        self.assertTrue(wait_for(lambda: rospy.get_time() != 0, timeout=30.0))
        # The watchdog turns to ERROR once the frames stop (bag time 3.5 s).
        self.assertTrue(wait_for(lambda: any(d.level == DiagnosticStatus.ERROR and
                                             d.message == "stale frames" for d in diagnostics),
                                 timeout=30.0), [d.message for d in diagnostics])
        self.assertTrue(observations)
        for cls, (x, y) in TRUTH.items():
            mine = [o for _, o in observations if o.class_name == cls]
            self.assertTrue(mine, cls)
            worst = max(math.hypot(o.pose.pose.position.x - x, o.pose.pose.position.y - y) for o in mine)
            print(f"aerial localization {cls}: worst error {worst * 100:.2f} cm over {len(mine)}",
                  file=sys.stderr)
            for o in mine:
                error = math.hypot(o.pose.pose.position.x - x, o.pose.pose.position.y - y)
                self.assertLess(error, TOLERANCE, f"{cls}: {error:.3f} m")
                self.assertEqual(o.source, "aerial")
                self.assertEqual(o.pose.header.frame_id, "map")
                self.assertGreaterEqual(o.confidence, 0.55)
        for _, o in observations:
            self.assertGreater(math.hypot(o.pose.pose.position.x - WRONG_SIZE[0],
                                          o.pose.pose.position.y - WRONG_SIZE[1]), 0.1)
        # Rate limited to 5 Hz of 10 Hz frames: about 13 good frames, two cans each.
        self.assertLessEqual(len(observations), 2 * 16)
        counters = {kv.key: int(kv.value) for kv in diagnostics[-1].values if kv.value.isdigit()}
        for reason in ("no_camera_info", "size_mismatch", "no_pose", "wrong_size",
                       "bad_robot_floor"):
            self.assertGreater(counters.get("rejected/" + reason, 0), 0, (reason, counters))
        # Nothing was published while the link was stale.
        stale_since = 1000.0 + 3.0
        self.assertTrue(all(t < stale_since + 0.05 for t, _ in observations))
        # A hover of about 2.5 s of good frames: at least one sweep ended, each over a window of
        # frames and covering a part of the 5 x 5 m arena, but not all of it.
        self.assertTrue(sweeps)
        for sweep in sweeps:
            self.assertEqual(sweep.header.frame_id, "map")
            self.assertGreaterEqual((sweep.header.stamp - sweep.started).to_sec(), 1.0)
            self.assertGreater(sweep.coverage, 0.0)
            self.assertLess(sweep.coverage, 0.5)
        self.assertEqual(counters.get("sweeps"), len(sweeps))


if __name__ == "__main__":
    rostest.rosrun("adm", "tello_bridge_bag", TelloBridge, sys.argv)
