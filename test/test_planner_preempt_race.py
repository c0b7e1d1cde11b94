#!/usr/bin/python3
"""A preempt against a goal that finishes at the same moment ends in exactly one outcome, and
the planner goes on: for each held goal the test moves its target (a memory change that
meets D(P)) and, in the same instant, tells the stand-in executor to finish the goal; the
executor also finishes a goal whose cancel reaches it first. Each iteration waits for the
next held goal, a latched message that stays until the next one replaces it."""
from __future__ import annotations

import json
import os
import random
import sys
import unittest

import rospy
import rostest
from std_msgs.msg import Empty, String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from memory_helpers import MemoryClient, observation, wait_for  # noqa: E402


class PreemptRace(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_planner_preempt_race")
        cls.client = MemoryClient()
        cls.held = None
        rospy.Subscriber("racing_executor/held", String, cls.on_held)
        cls.finish = rospy.Publisher("racing_executor/finish", Empty, queue_size=10)
        cls.rng = random.Random(7)

    @classmethod
    def on_held(cls, msg: String) -> None:
        cls.held = json.loads(msg.data)

    def test_every_race_ends_and_the_planner_goes_on(self) -> None:
        iterations = int(rospy.get_param("~iterations", 30))
        for _ in range(3):
            self.client.publish([observation("red_can", 1.0, 0.0, confidence=0.9)])
            rospy.sleep(0.1)
        for i in range(1, iterations + 1):
            self.assertTrue(wait_for(lambda: self.held is not None and self.held["count"] >= i,
                                     timeout=30),
                            f"iteration {i}: the planner sent no goal after the last race "
                            f"(last held: {self.held})")
            held = self.held
            target = next((r for r in self.client.snapshot().records
                           if r.id == held["entity_id"]), None)
            self.assertIsNotNone(target, held)
            # Odd iterations: only the change, and the executor finishes the goal when the
            # cancel reaches it. Even ones: the finish follows the change by 0-30 ms, about
            # the change's own way through memory_server, so either may reach the planner
            # first.
            x = 1.3 if i % 2 else 1.0  # 0.3 m each time, back and forth
            self.client.publish([observation(target.class_name, x, 0.0, source="onboard")],
                                onboard=True)
            if i % 2 == 0:
                rospy.sleep(self.rng.uniform(0.0, 0.03))
                self.finish.publish(Empty())


if __name__ == "__main__":
    rostest.rosrun("adm", "planner_preempt_race", PreemptRace, sys.argv)
