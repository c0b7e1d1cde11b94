#!/usr/bin/python3
"""A can the drone never sees (test/fixtures/twin_hidden_can.yaml): the planner explores the
floor nobody has seen, the robot's camera finds the can from a lookout, and the mission ends
with both cans in their bins per the physics' truth. No aerial report ever lands near it."""
from __future__ import annotations

import math
import os
import sys
import threading
import unittest

import rospy
import rostest
import yaml
from adm.msg import ObservationArray, PlannerStatus
from diagnostic_msgs.msg import DiagnosticArray
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import wait_for_sim  # noqa: E402

HIDDEN = (1.7, 1.55)  # c2 in the fixture
NEAR = 0.4            # m: an aerial report this close would be the drone seeing it


class TwinHiddenCan(unittest.TestCase):
    def setUp(self) -> None:
        rospy.init_node("test_twin_hidden_can")
        self.lock = threading.Lock()
        self.status = None
        self.truth = {}
        self.aerial_near = []
        self.lookouts = 0
        rospy.Subscriber("planner/status", PlannerStatus, self.on_status)
        rospy.Subscriber("twin/truth", String, self.on_truth)
        rospy.Subscriber("observations/aerial", ObservationArray, self.on_aerial)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)

    def on_status(self, msg: PlannerStatus) -> None:
        self.status = msg

    def on_truth(self, msg: String) -> None:
        with self.lock:
            self.truth = yaml.safe_load(msg.data)

    def on_aerial(self, msg: ObservationArray) -> None:
        for o in msg.observations:
            p = o.pose.pose.position
            if math.hypot(p.x - HIDDEN[0], p.y - HIDDEN[1]) < NEAR:
                with self.lock:
                    self.aerial_near.append((round(p.x, 2), round(p.y, 2)))

    def on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            for kv in status.values:
                if kv.key == "lookouts sent":
                    with self.lock:
                        self.lookouts = max(self.lookouts, int(kv.value))

    def test_exploration_finds_the_can_the_drone_never_sees(self) -> None:
        self.assertTrue(wait_for_sim(lambda: rospy.get_time() > 0, 60), "no /clock")
        done = wait_for_sim(lambda: self.status is not None and self.status.state == "done", 800)
        with self.lock:
            truth, near, lookouts = dict(self.truth), list(self.aerial_near), self.lookouts
        self.assertTrue(done, f"no mission end: {self.status}; truth {truth}")
        self.assertEqual(near, [], "the drone reported a can where only the hidden one stands")
        self.assertEqual(truth.get("correct"), 2, truth)
        # Found by exploring: at least one lookout went out.
        self.assertGreaterEqual(lookouts, 1, "the mission ended without a lookout")
        print(f"twin hidden can: {truth.get('correct')} delivered, {lookouts} lookouts, "
              f"{self.status.skills_executed} skills", file=sys.stderr)


if __name__ == "__main__":
    rostest.rosrun("adm", "twin_hidden_can", TwinHiddenCan, sys.argv)
