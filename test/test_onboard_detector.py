#!/usr/bin/python3
"""onboard_detector on synthetic RGB-D frames: cans localized in map, the wrong-size object
rejected, absence evidence for a candidate in view that is missing (and none for one hidden
behind a can), the approach target in the base frame, and bad input skipped with reasons."""
from __future__ import annotations

import math
import os
import sys
import unittest

import rospy
import rostest
from adm.msg import EntityRecord, MemorySnapshot, ObservationArray
from diagnostic_msgs.msg import DiagnosticArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
import make_perception_bags as bags  # noqa: E402
from memory_helpers import wait_for  # noqa: E402

TOLERANCE = 0.03  # metres at 1 m
MISSING = (1.3, 0.3, 0.2)    # a memory candidate in plain view, nothing there
HIDDEN = (2.1, -0.2, 0.15)   # a memory candidate behind the red can


def record(rid: int, p) -> EntityRecord:
    r = EntityRecord(id=rid, class_name="red_can", status=EntityRecord.OBSERVED, confidence=0.8,
                     support=0.8, num_candidates=1)
    r.pose.position.x, r.pose.position.y, r.pose.position.z = p
    r.pose.orientation.w = 1.0
    return r


class OnboardDetector(unittest.TestCase):
    def test_synthetic_bag(self) -> None:
        rospy.init_node("test_onboard_detector")
        memory = rospy.Publisher("memory/records", MemorySnapshot, queue_size=1, latch=True)
        memory.publish(MemorySnapshot(records=[record(7, MISSING), record(8, HIDDEN)]))
        observations, targets, diagnostics = [], [], []
        rospy.Subscriber("observations/onboard", ObservationArray, lambda m: observations.extend(m.observations))
        rospy.Subscriber("perception/targets", ObservationArray, targets.append)
        rospy.Subscriber("/diagnostics", DiagnosticArray,
                         lambda m: diagnostics.extend(s for s in m.status if s.name == "onboard_detector"))
        self.assertTrue(wait_for(lambda: rospy.get_time() != 0, timeout=30.0))
        self.assertTrue(wait_for(lambda: len(diagnostics) > 0 and rospy.get_time() > 1003.5, timeout=30.0))

        positive = [o for o in observations if not o.absent]
        for cls, truth in bags.onboard_truth().items():
            mine = [o for o in positive if o.class_name == cls]
            self.assertTrue(mine, cls)
            worst = max(math.dist((o.pose.pose.position.x, o.pose.pose.position.y,
                                   o.pose.pose.position.z), truth) for o in mine)
            print(f"onboard localization {cls}: worst error {worst * 100:.2f} cm over {len(mine)}",
                  file=sys.stderr)
            for o in mine:
                p = o.pose.pose.position
                error = math.dist((p.x, p.y, p.z), truth)
                self.assertLess(error, TOLERANCE, f"{cls}: {error:.3f} m")
                self.assertEqual(o.pose.header.frame_id, "map")
                self.assertGreaterEqual(o.confidence, 0.55)
        self.assertEqual({o.class_name for o in positive}, {"red_can", "blue_can"})  # no wrong-size

        absent = [o for o in observations if o.absent]
        self.assertTrue(absent, "no absence evidence")
        for o in absent:
            p = o.pose.pose.position
            self.assertLess(math.dist((p.x, p.y, p.z), MISSING), 1e-6)  # never the hidden one
            self.assertEqual(o.source, "onboard")

        # Every detection, with its class, in base_link: the approach picks its own class.
        self.assertTrue(targets)
        last = {o.class_name: o for o in targets[-1].observations}
        self.assertEqual(set(last), {"red_can", "blue_can"})
        for cls, o in last.items():
            self.assertEqual(o.pose.header.frame_id, "base_link")
            p = o.pose.pose.position
            self.assertLess(math.dist((p.x, p.y, p.z), bags.onboard_truth()[cls]), TOLERANCE, cls)

        counters = {kv.key: int(kv.value) for kv in diagnostics[-1].values}
        for reason in ("no_camera_info", "empty_depth", "size_mismatch", "stale_tf", "wrong_size"):
            self.assertGreater(counters.get("rejected/" + reason, 0), 0, (reason, counters))


if __name__ == "__main__":
    rostest.rosrun("adm", "onboard_detector_bag", OnboardDetector, sys.argv)
